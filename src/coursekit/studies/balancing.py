"""Chapter 10: controllers that balance the robot, designed by the course's methods and compared on the twin.

The designs (all on the corrected plant, for the firmware's 5 ms loop):

* :func:`rootlocus_design`: the Section 5.3 method redone with a derivative filter
  (:mod:`coursekit.design.redesign`), checked in the zero-order-hold loop;
* :func:`cascade_design`: the firmware's structure designed: the root-locus PID as
  the inner (tilt) loop, an outer PI on the ground speed placed a factor
  :data:`BANDWIDTH_SEPARATION` below it;
* :func:`lqr_design`: discrete LQR on the four-state model with a steady-state
  Kalman filter on the IMU's tilt, its rate and the step count
  (:mod:`coursekit.design.lqr`, :mod:`coursekit.models.twip_statespace`).

Each becomes a balance law (:mod:`coursekit.sim.laws`) run inside the thesis's
program on the twin (:func:`law_for`), next to the thesis's designed PID and the
firmware's own gains; :func:`comparison` is the chapter's table.

The course's firmware shell differs from the listing in one number: it engages
within :data:`COURSE_ENGAGE_ANGLE` (10°) instead of 5°, so that a 5° release can
be tested at all.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import control
import numpy as np

from coursekit import validators
from coursekit.design import redesign as rd
from coursekit.plants import ROBOT
from coursekit.sim.firmware import FirmwareOptions
from coursekit.sim.laws import CascadeLaw, PIDLaw, Units
from coursekit.sim.twin import Hardware, Push, Scenario, TwinRun, corrected_params, run
from coursekit.sources import cintra2021 as src
from coursekit.studies import twin as st
from coursekit.studies import twin_review as rv

__all__ = [
    "BANDWIDTH_SEPARATION",
    "COURSE_ENGAGE_ANGLE",
    "DESIGNS",
    "Comparison",
    "cascade_design",
    "comparison",
    "law_for",
    "options_for",
    "rootlocus_design",
]

#: The course's firmware engages below this tilt, degrees (the listing: 5).
COURSE_ENGAGE_ANGLE = 10.0
#: The derivative filter's time constant of the redesign, s (its pole at 100 rad/s, below the
#: 628 rad/s Nyquist frequency of a 5 ms loop).
RL_TAU = 0.01
#: Outer-loop bandwidth = inner natural frequency / this.
BANDWIDTH_SEPARATION = 10.0
#: The designs of the comparison, in the table's order.
DESIGNS = ("thesis PID", "firmware gains", "root-locus redesign", "cascade", "LQR")
_T = src.SECTION_5_4_SAMPLE_TIME.value
_REQ_OS = src.SECTION_5_3_OVERSHOOT.value
_REQ_TS = src.SECTION_5_3_SETTLING_TIME.value


def plant() -> control.TransferFunction:
    """The corrected robot (wheel rate relative to the chassis -> tilt)."""
    return ROBOT.transfer_function("corrected")


@lru_cache(maxsize=1)
def rootlocus_design() -> tuple[rd.Redesign, rd.SampledCheck]:
    """The redesign that meets Section 5.3's overshoot and settling time in the loop sampled at 5 ms."""
    return rd.redesign_for_sampled_loop(plant(), _REQ_OS, _REQ_TS, RL_TAU, _T)


def ground_acceleration_gain() -> float:
    """``x'' / theta`` when the tilt is held (linearized Eqs. (43)-(44) with ``theta'' = 0``), m/s^2 per rad.

    ``0 = m_p l g theta - (m_p l + R M) x''`` with ``M = m_p + 2 m_r + 2 J_r/R^2``.
    """
    p = corrected_params()
    M = p.m_p + 2 * p.m_r + 2 * p.J_r / p.R**2
    return p.m_p * p.l * p.g / (p.m_p * p.l + p.R * M)


@dataclass(frozen=True)
class CascadeDesign:
    inner: rd.Redesign
    inner_bandwidth: float       # rad/s, -3 dB of tilt reference -> tilt (continuous)
    outer_frequency: float       # rad/s
    outer_damping: float
    outer_kp: float              # rad of tilt per m/s
    outer_ki: float              # rad of tilt per m
    speed_filter: float          # s, the speed measurement's low-pass: 1/sqrt(inner bandwidth x outer frequency)


@lru_cache(maxsize=1)
def cascade_design(damping: float = 0.9) -> CascadeDesign:
    """Inner loop first (the root-locus PID), then the outer PI on the speed, ``BANDWIDTH_SEPARATION`` slower.

    With the inner loop fast, the tilt follows its reference and the speed
    integrates ``g_eff theta`` (:func:`ground_acceleration_gain`): the outer plant
    is ``g_eff / s``, and a PI ``kp + ki/s`` gives ``s^2 + g_eff kp s + g_eff ki``.
    """
    inner, _ = rootlocus_design()
    cl = control.feedback(inner.pid.transfer_function() * plant(), 1)
    bw = float(control.bandwidth(control.minreal(cl, verbose=False)))
    wn = abs(inner.design_pole)
    wo = wn / BANDWIDTH_SEPARATION
    g = ground_acceleration_gain()
    return CascadeDesign(inner, bw, wo, damping, 2 * damping * wo / g, wo**2 / g, 1.0 / math.sqrt(bw * wo))


def options_for(design: str) -> FirmwareOptions:
    """The firmware options each design runs with: the course's engage angle, and motor 1's direction
    taken from its limited speed as motor 2's is (the listing takes it from the command, which can
    disagree in sign with the limited speed while it ramps, and then steps the wheel against its
    speed: ``twip.twin.code.motor1_direction``); the listing's gains otherwise."""
    base = st.CONFIGS["stability"].with_(engage_angle=COURSE_ENGAGE_ANGLE, motor1_direction="speedMotor1")
    if design == "thesis PID":
        return base.with_(ta_as_printed=False)
    return base


def law_for(design: str, microstep: int) -> Any:
    """The balance law of ``design`` for ``microstep`` (``None``: the listing's own PID)."""
    validators.choice("design", design, DESIGNS)
    units = Units(microstep)
    if design == "firmware gains":
        return None
    if design == "thesis PID":
        kp, ki, kd = src.EQS86_88_PID_GAINS.value
        return PIDLaw(kp, ki, kd, RL_TAU, units, _T)
    if design == "root-locus redesign":
        p = rootlocus_design()[0].pid
        return PIDLaw(p.kp, p.ki, p.kd, p.tau, units, _T)
    if design == "cascade":
        c = cascade_design()
        p = c.inner.pid
        return CascadeLaw(PIDLaw(p.kp, p.ki, p.kd, p.tau, units, _T), c.outer_kp, c.outer_ki,
                          corrected_params().R, math.radians(src.APPENDIX_XI_ANGLE_LIMIT.value), c.speed_filter)
    from coursekit.studies.balancing_lqr import lqr_law

    return lqr_law(units)


def run_design(design: str, microstep: int, scenario: Scenario, **hardware: Any) -> TwinRun:
    """``scenario`` on the twin with ``design``'s law in the thesis's program."""
    return run(scenario, Hardware(microstep=microstep, **hardware), options_for(design),
               law=law_for(design, microstep))


def _bisect(ok: Any, lo: float, hi: float, tol: float) -> float:
    """The largest value in ``[lo, hi]`` that is ``ok`` (to ``tol``), 0 if even ``lo`` is not."""
    return st.bisect_largest(ok, lo, hi, tol) if ok(lo) else 0.0


@dataclass(frozen=True)
class Comparison:
    """One row of the chapter's table: a design on the twin in one micro-step mode."""

    design: str
    microstep: int
    balanced_5deg: bool
    recoverable_tilt: float      # deg, from rest, engage angle widened to 30 deg
    largest_push: float          # N s over 0.1 s
    drift: float                 # m, axle position 3 s after a 0.2 N s push
    peak_speed: float            # speed units (limit 300), in the 5 deg release
    accel_limited: float         # share of the release's periods in which MAX_ACCEL cut the command
    command_noise: float         # speed units, std of controlOutput over the last 2 s with sensor noise


@lru_cache(maxsize=64)
def comparison_row(design: str, microstep: int) -> Comparison:
    """The :class:`Comparison` of ``design`` in ``microstep``."""
    release = run_design(design, microstep, Scenario(6.0, 5.0))
    wide = options_for(design).with_(engage_angle=30.0)

    def from_tilt(tilt: float) -> bool:
        return run(Scenario(4.0, tilt), Hardware(microstep=microstep), wide,
                   law=law_for(design, microstep)).balanced

    def push_ok(impulse: float) -> bool:
        p = Push(1.0, st.PUSH_DURATION, impulse / st.PUSH_DURATION)
        return run_design(design, microstep, Scenario(4.0, 0.0, push=p)).balanced

    tilt = _bisect(from_tilt, 0.5, 25.0, 0.1)
    push = _bisect(push_ok, 0.02, 1.5, 0.01)
    pushed = run_design(design, microstep, Scenario(4.0, 0.0, push=Push(1.0, st.PUSH_DURATION, 2.0)))
    noisy = run_design(design, microstep, Scenario(6.0, 0.0), noise=True, bias=True, seed=1)
    last = noisy.t >= noisy.t[-1] - 2.0
    drive = release.driving
    cut = np.abs(release.command - release.motor_speed[:, 1]) > 1e-9
    return Comparison(design, microstep, release.balanced, tilt, push,
                      float(abs(pushed.position[-1])) if not pushed.fell else math.inf,
                      float(np.max(np.abs(release.motor_speed))),
                      float(np.mean(cut[drive])) if drive.any() else math.nan,
                      float(np.std(noisy.command[last])) if not noisy.fell else math.inf)


def comparison(modes: tuple[int, ...] = (4, 8, 16)) -> list[Comparison]:
    """Every design in every mode the hardware allows (the table of the chapter)."""
    return [comparison_row(d, m) for d in DESIGNS for m in modes]



# ----------------------------------------------------------------------------- robustness
@dataclass
class _Delayed:
    """A law whose output reaches the motors one period late (a 5 ms transport delay)."""

    law: Any
    _last: float = 0.0

    def reset(self) -> None:
        self._last = 0.0
        self.law.reset()

    def update(self, fw: Any, dt: float) -> float:
        out, self._last = self._last, self.law.update(fw, dt)
        return out


@dataclass(frozen=True)
class Margins:
    """Margins of the loop broken at the plant input.

    ``lower_gain_margin``: the factor the loop gain may drop to before the loop goes unstable
    (< 1; ``nan`` when no phase crossover limits it downwards); ``upper_gain_margin``: the factor
    it may rise to (> 1; ``inf`` when nothing limits it upwards). For an open-loop unstable plant
    both can exist. ``phase_margin`` (deg), ``crossover`` (rad/s, where ``|L| = 1``) and
    ``peak_sensitivity`` (``max |1/(1 + L)|``, the reciprocal of the smallest distance from
    ``L`` to ``-1``). ``stable``: whether the unity-feedback loop at the nominal gain is stable,
    the pole that a cancellation at ``s = 0`` (``z = 1``) hides left out (margins of an unstable
    loop mean nothing).
    """

    stable: bool
    lower_gain_margin: float
    upper_gain_margin: float
    phase_margin: float
    crossover: float        # rad/s, where |L| = 1
    peak_sensitivity: float

    @property
    def gain_margin(self) -> float:
        """The gain margin that limits the loop first: the lower one when there is one."""
        return self.lower_gain_margin if math.isfinite(self.lower_gain_margin) else self.upper_gain_margin


#: A phase crossover where ``|L|`` exceeds this is a pole of ``L`` on the boundary (an integrator
#: at z = 1 or s = 0), not a gain the loop could be scaled to.
_POLE_MAGNITUDE = 1e3


def reduced(L: Any) -> Any:
    """``L`` with its cancelling pole-zero pairs removed (``control.minreal``): the integrator that
    cancels the plant's zero at ``s = 0`` (``z = 1``) leaves a hidden closed-loop pole there, which
    the loop seen at the plant input no longer has."""
    if isinstance(L, control.TransferFunction):
        return control.minreal(L, tol=1e-6 if L.isdtime() else 1e-9, verbose=False)
    return L


def loop_is_stable(L: Any) -> bool:
    """Whether the unity-feedback loop around :func:`reduced` ``L`` is stable."""
    poles = np.asarray(control.poles(control.feedback(reduced(L), 1)))
    return bool(np.all(np.abs(poles) < 1.0) if L.isdtime() else np.all(poles.real < 0.0))


def gain_margins(L: Any) -> tuple[float, float]:
    """``(lower, upper)`` gain margins of ``L`` from every phase crossover (``control.stability_margins``
    with ``returnall``). A continuous transfer function is reduced first (``control.minreal``), so that
    a controller's integrator that cancels the plant's zero at ``s = 0`` leaves ``L(0)`` finite and its
    crossover at ``w = 0`` is found."""
    import warnings

    if isinstance(L, control.TransferFunction) and not L.isdtime():
        L = reduced(L)
    with warnings.catch_warnings(), np.errstate(invalid="ignore", divide="ignore"):
        warnings.simplefilter("ignore")
        gms = np.atleast_1d(control.stability_margins(L, returnall=True)[0]).astype(float)
    gms = gms[np.isfinite(gms) & (gms > 1.0 / _POLE_MAGNITUDE)]
    lower, upper = gms[gms < 1.0], gms[gms > 1.0]
    return (float(lower.max()) if lower.size else math.nan, float(upper.min()) if upper.size else math.inf)


def _margins(L: Any, discrete: bool) -> Margins:
    """Margins from :func:`gain_margins` and the frequency response on a dense grid (up to the Nyquist
    frequency, pi/T, when sampled).

    Phase margin: at each crossing of ``|L| = 1`` (bracketed on the grid, then solved to full
    precision by Brent's method on ``log |L|``), ``180 deg + arg L`` wrapped into ``(-180, 180]``;
    the smallest is reported. Peak sensitivity: ``max |1/(1 + L)|`` over the grid.
    """
    from scipy.optimize import brentq

    lower, upper = gain_margins(L)
    w = np.geomspace(1e-2, math.pi / L.dt * (1 - 1e-9) if discrete else 3e3, 20000)

    def at(x: Any) -> Any:
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.asarray(L(np.exp(1j * x * L.dt)) if discrete else L(1j * x)).reshape(-1)

    resp = at(w)
    mag = np.abs(resp)
    idx = np.flatnonzero(np.diff(np.sign(mag - 1.0)) != 0)
    pms = []
    for i in idx:
        wc_i = brentq(lambda x: float(np.log(np.abs(at(np.array([x]))[0]))), w[i], w[i + 1], xtol=1e-14, rtol=1e-13)
        pms.append((math.degrees(np.angle(-at(np.array([wc_i]))[0])), float(wc_i)))
    pm, wc = min(pms) if pms else (math.inf, math.nan)
    S = 1.0 / (1.0 + resp)
    return Margins(loop_is_stable(L), lower, upper, float(pm), float(wc), float(np.max(np.abs(S))))


def loop_at_input(design: str, sample_time: float | None = None) -> Any:
    """The open loop broken at the plant input, continuous or sampled (PID designs: C G; LQR: see balancing_lqr)."""
    validators.choice("design", design, ("thesis PID", "root-locus redesign", "cascade", "firmware gains", "LQR"))
    if design == "LQR":
        from coursekit.studies.balancing_lqr import lqr_loop_at_input

        return lqr_loop_at_input(sample_time)
    if design == "firmware gains":
        k = rv.effective_gains(8)
        pid = rd.FilteredPID(-k[0], -k[1], -k[2], RL_TAU)      # the wiring's sign, 1/8 step
    elif design == "thesis PID":
        pid = rd.FilteredPID(*src.EQS86_88_PID_GAINS.value, RL_TAU)
    else:
        pid = rootlocus_design()[0].pid
    if sample_time is None:
        return pid.transfer_function() * plant()
    return pid.discrete(sample_time) * control.sample_system(plant(), sample_time, "zoh")


#: The designs whose continuous loop is a transfer function (the LQR's is a state-space model).
PID_DESIGNS = ("thesis PID", "root-locus redesign", "cascade", "firmware gains")


@dataclass(frozen=True)
class NyquistCount:
    """The Nyquist criterion on a continuous loop ``L``: ``Z = N + P``."""

    open_loop_unstable: int       # P: poles of L in the right half-plane
    encirclements: int            # N: clockwise encirclements of -1 by L(jw), w from -inf to +inf

    @property
    def closed_loop_unstable(self) -> int:
        """Z = N + P: the closed loop's poles in the right half-plane."""
        return self.encirclements + self.open_loop_unstable


def reduced_loop(design: str) -> control.TransferFunction:
    """The continuous loop of a PID ``design`` at the plant input, with the pole and zero at ``s = 0``
    that the integrator and the plant share cancelled (``control.minreal``): what the tilt sees. The
    cancelled pole is the hidden pole, the wheels' drift, which the Nyquist count leaves out."""
    validators.choice("design", design, PID_DESIGNS)
    return control.minreal(loop_at_input(design, None), tol=1e-9, verbose=False)


def nyquist_count(design: str) -> NyquistCount:
    """P and N for the reduced loop of ``design`` (python-control's ``nyquist_response`` counts N)."""
    L = reduced_loop(design)
    P = int(np.sum(np.real(control.poles(L)) > 0.0))
    return NyquistCount(P, int(control.nyquist_response(L).count))


def closed_loop_unstable_poles(design: str) -> list[complex]:
    """The poles of the reduced closed loop ``L/(1 + L)`` in the right half-plane, largest first."""
    poles = control.poles(control.feedback(reduced_loop(design), 1))
    return sorted((complex(p) for p in poles if p.real > 0.0), key=lambda p: -p.real)


def margins(design: str, sample_time: float | None = _T) -> Margins:
    """:class:`Margins` of ``design`` (sampled at ``sample_time``, or continuous with ``None``)."""
    return _margins(loop_at_input(design, sample_time), sample_time is not None)


ROBUSTNESS_CASES = ("nominal", "J_p as Eq. (62)", "10 ms loop", "5 ms delay", "sensor noise")


@lru_cache(maxsize=64)
def robustness(design: str, microstep: int = 8) -> dict[str, bool]:
    """Whether ``design`` still balances a 5° release in each of :data:`ROBUSTNESS_CASES` on the twin."""
    from coursekit.params import TwoWheeledPendulumParams
    from coursekit.sim.body import body_for

    sc = Scenario(6.0, 5.0)
    law = law_for(design, microstep)
    out = {"nominal": run_design(design, microstep, sc).balanced}
    body = body_for(TwoWheeledPendulumParams(chassis_inertia="eq62-as-printed"))
    out["J_p as Eq. (62)"] = run(sc, Hardware(microstep=microstep), options_for(design), body=body,
                                 law=law_for(design, microstep)).balanced
    out["10 ms loop"] = run(sc, Hardware(microstep=microstep, loop_period=2 * _T), options_for(design),
                            law=law_for(design, microstep)).balanced
    out["5 ms delay"] = (run(sc, Hardware(microstep=microstep), options_for(design),
                             law=_Delayed(law) if law is not None else None).balanced if law is not None
                         else math.nan)
    out["sensor noise"] = run_design(design, microstep, sc, noise=True, bias=True, seed=2).balanced
    return out


#: The design the course recommends flashing, and the micro-step mode it is built for: the cascade balances
#: in every mode the hardware allows, comes back to its place after a push, survives a 10 ms loop, a 5 ms
#: delay and sensor noise, and has the quietest command (the chapter's tables).
RECOMMENDED = ("cascade", 8)


def recommended() -> tuple[Any, FirmwareOptions]:
    """``(law, options)`` of :data:`RECOMMENDED`, as :func:`coursekit.views.firmware_source.render_firmware` takes them."""
    design, microstep = RECOMMENDED
    return law_for(design, microstep), options_for(design)
