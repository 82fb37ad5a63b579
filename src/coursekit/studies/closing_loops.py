"""The data of the chapters' closing sections: the discrete PID in the sampled loop, beside the sources' figures.

Every chapter that produces a plant or a controller ends with a section
"Closing the loop": the discrete PID of Section 5.4 (cintra2021) runs in the
sampled-data loop of :mod:`coursekit.sim.loops` (zero-order hold, exact between
samples) on the chapter's plants, and the result is set beside what the
sources' figures show. This module computes that data, one function per
chapter; it draws nothing (the notebooks plot, :mod:`coursekit.claimsets.closing_loops`
turns the numbers into claims).

* **Robot** (chapters 3, 4, 5): the thesis's PID, Eqs. (86)-(88)
  (:data:`~coursekit.studies.discrete_pid.THESIS_PID`), at the thesis's 5 ms
  (Section 5.4), with ``e = r - y``, on the ``"published"`` plant (Eq. (64)) and
  the ``"corrected"`` one (chapter 3). The thesis's Chapter 7 figures
  (Figs. 43-46) are set beside it: chapter 3 releases the robot from the
  Fig. 43 tilt, chapter 4 pushes it (Fig. 44) and closes the loop with a
  proportional gain alone (Section 5.2, sampled), chapter 5 steps the tilt
  reference (the simulated curve of Fig. 43) and runs the set-point programme
  of Figs. 45-46 as steps and as ramps.
* **Propeller** (chapters 11, 12): teles2019's printed controllers that are PIDs,
  the pole-placement PID of Section 3.6 (Figure 14, Section 4.3) and the
  Ziegler-Nichols PI of Section 3.3 (Figure 13, Section 4.2), on the
  ``"printed"`` and the ``"identified"`` plant. The report simulates in
  continuous time and prints no sample time; the loop runs at the plant's
  default, the 20 ms that chapter 6 chooses from the closed loop's rise time
  (:func:`coursekit.studies.sample_time.propeller_rate_choice`).

A run *from an initial state* (released, pushed) starts with the wheels at rest
and the tilt and tilt rate given: the plant state is solved from the output and
its derivative in the realization the loop uses. A tilt that passes the
firmware's stop angle (Apêndice XI: 40 deg) counts as a fall; ``fall_time`` is
the first sample past it (``inf`` if none). The runs of an unstable loop are
reported as computed; they grow without bound (in the linear model), and a
loop's stability is decided by its poles, never by a finite run.

Bad input raises :class:`ValueError` naming the parameter.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from coursekit import validators
from coursekit.design.discretization import THESIS_SAMPLE_TIME
from coursekit.plants import PROPELLER, ROBOT
from coursekit.sim.loops import sampled_data_loop
from coursekit.sim.poles import loop_poles
from coursekit.sim.zoh import as_siso_state_space, zoh_plant_polynomials
from coursekit.sources import cintra2021, teles2019
from coursekit.studies.discrete_pid import (
    PROPELLER_PID,
    PROPELLER_REQUIREMENTS,
    THESIS_PID,
    ContinuousLoop,
    DiscreteLoopStudy,
    continuous_loop,
    discrete_pid_study,
    twip_thesis_loop,
)
from coursekit.studies.firmware import FIRMWARE
from coursekit.studies.sampling import growth_per_sample

__all__ = [
    "FIGURES",
    "PROPELLER_SAMPLE_TIME",
    "PROPELLER_VERSIONS",
    "PUSH_TILT_RATE_DEG",
    "REPORT_ZN_PI_GAINS",
    "ROBOT_SAMPLE_TIME",
    "ROBOT_VERSIONS",
    "SETPOINT_STEP_DEG",
    "Closing03",
    "Closing04",
    "Closing05",
    "Closing09",
    "Closing10",
    "PropellerLoop",
    "PublishedFigure",
    "TiltRun",
    "chapter03",
    "chapter04",
    "chapter05",
    "chapter09",
    "chapter10",
    "poles_text",
    "setpoint_programme",
    "tilt_run",
]

#: The robot's plant versions every closing section runs.
ROBOT_VERSIONS: tuple[str, str] = ("published", "corrected")
#: The propeller's plant versions every closing section runs.
PROPELLER_VERSIONS: tuple[str, str] = ("printed", "identified")
#: cintra2021 Section 5.4: T_a = 5 ms.
ROBOT_SAMPLE_TIME: float = THESIS_SAMPLE_TIME
#: teles2019 prints no sample time; the propeller's default (chapter 6's choice, 20 ms).
PROPELLER_SAMPLE_TIME: float = PROPELLER.default_sample_time
#: teles2019 Section 3.3's PI as printed, "7.47 + 0.14/s", as ``(K_p, K_i, K_d)``.
REPORT_ZN_PI_GAINS: tuple[float, float, float] = (*teles2019.SECTION_3_3_PI.value, 0.0)
#: The tilt rate a push leaves the upright robot with (deg/s). Fig. 44's push is not
#: quantified; in the linear loop its size only scales the response.
PUSH_TILT_RATE_DEG: float = 10.0
#: Size of the set-point changes of the Figs. 45-46 programme (deg). The thesis gives
#: none; in the linear loop it only scales the response.
SETPOINT_STEP_DEG: float = 1.0
#: Apêndice XI: balancing stops past this tilt (deg); the closing sections call it a fall.
_STOP_ANGLE_DEG = float(cintra2021.APPENDIX_XI_STOP_ANGLE.value)


# --------------------------------------------------------------------------
# what the sources' figures show
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class PublishedFigure:
    """One figure of a source: its name, where the claims cite it, its caption (translated; ``""``
    when it has none) and what the text around it says, in our words.

    ``numbers``: the numbers the text gives, read from :mod:`coursekit.sources`;
    ``recoverable``: whether its data can be recomputed from what the source prints
    (a measured curve cannot), and ``why`` not.
    """

    source: str
    label: str
    where: str
    caption: str
    description: str
    numbers: Mapping[str, float] = field(default_factory=dict)
    recoverable: bool = True
    why: str = ""

    def summary(self) -> str:
        """One paragraph (Markdown) for a chapter to show beside its own curve."""
        who = {"cintra2021": "thesis", "teles2019": "report"}.get(self.source, self.source)
        head = f"**The {who}'s {self.label}**"
        if self.where != self.label:
            head += f" ({self.where})"
        if self.caption:
            head += f', "{self.caption}"'
        text = f"{head}. {self.description}"
        if not self.recoverable:
            text += f" Its data cannot be recomputed: {self.why}."
        return text


_MEASURED = "a measured curve of the prototype; the thesis publishes no data for it"
_C, _T = cintra2021, teles2019

#: The sources' figures the closing sections are checked against, by key.
FIGURES: dict[str, PublishedFigure] = {
    "fig43": PublishedFigure(
        "cintra2021", "Fig. 43", "Fig. 43", "Comparison of the simulated system and the prototype",
        f"The simulated response (red, the Tustin loop of Apêndice IX) beside the prototype's measured "
        f"tilt (blue) after a release by hand at about {_C.FIG43_RELEASE_ANGLE.value:g} deg; the text says "
        f"the robot balances with small oscillations within the required settling time "
        f"({_C.SECTION_5_3_SETTLING_TIME.value:g} s), overshooting more than the designed "
        f"{_C.SECTION_5_3_OVERSHOOT.value:g} %.",
        {"release_angle_deg": _C.FIG43_RELEASE_ANGLE.value, "settling_time": _C.SECTION_5_3_SETTLING_TIME.value,
         "overshoot_pct": _C.SECTION_5_3_OVERSHOOT.value},
        recoverable=False, why="the blue curve is " + _MEASURED),
    "fig44": PublishedFigure(
        "cintra2021", "Fig. 44", "Fig. 44", "Response of the pendulum to a disturbance",
        "The prototype's measured tilt while it balances and is pushed; the text says it soon returns "
        "to equilibrium. The push is not quantified.",
        recoverable=False, why="it is " + _MEASURED),
    "fig45": PublishedFigure(
        "cintra2021", "Fig. 45", "Fig. 45", "Step response of the prototype",
        f"The prototype's measured tilt under a programmed routine that changes the set-point every "
        f"{_C.FIG45_SETPOINT_PERIOD.value:g} s, after a start near {_C.FIG45_START_ANGLE.value:g} deg; the "
        f"text says it answers at once, with an unwanted overshoot that is quickly corrected.",
        {"start_angle_deg": _C.FIG45_START_ANGLE.value, "setpoint_period": _C.FIG45_SETPOINT_PERIOD.value},
        recoverable=False, why="it is " + _MEASURED),
    "fig46": PublishedFigure(
        "cintra2021", "Fig. 46", "Fig. 46", "Ramp response of the prototype",
        "The same routine with ramped set-point changes; the text says the overshoot is smaller and "
        "that the peaks come from the test floor's imperfections.",
        recoverable=False, why="it is " + _MEASURED),
    "figure13": PublishedFigure(
        "teles2019", "Figure 13", "Section 4.2", "",
        f"The simulated step response with the Ziegler-Nichols PI in unity feedback; the text reads an "
        f"overshoot of about {_T.SECTION_4_2_PI_OVERSHOOT.value:g} %, a settling time of "
        f"{_T.SECTION_4_2_PI_SETTLING_TIME.value:g} s and a final value equal to the reference.",
        {"overshoot_pct": _T.SECTION_4_2_PI_OVERSHOOT.value, "settling_time": _T.SECTION_4_2_PI_SETTLING_TIME.value}),
    "figure14": PublishedFigure(
        "teles2019", "Figure 14", "Section 4.3", "",
        f"The simulated response to a {_T.SECTION_3_3_REFERENCE.value:g} deg reference with the "
        f"pole-placement PID; the text reads an overshoot of {_T.SECTION_4_3_OVERSHOOT.value:g} % and a "
        f"settling time of {_T.SECTION_4_3_SETTLING_TIME.value:g} s, inside the "
        f"{_T.ABSTRACT_MAX_SETTLING_TIME.value:g} s the design aimed at.",
        {"overshoot_pct": _T.SECTION_4_3_OVERSHOOT.value, "settling_time": _T.SECTION_4_3_SETTLING_TIME.value,
         "reference_deg": _T.SECTION_3_3_REFERENCE.value}),
}


def poles_text(poles: object, digits: int = 4) -> str:
    """Poles as short text that reads the same on every machine: largest ``|z|`` first, a real
    pole as one number, a conjugate pair once as ``a ± bj`` (``digits`` decimals)."""
    n = validators.integer("digits", digits, minimum=0)
    p = np.asarray(poles, dtype=complex).reshape(-1)
    tiny = 0.5 * 10.0 ** (-n)
    items = []
    for z in sorted(p, key=lambda z: (-round(abs(z), n), -round(z.real, n), -z.imag)):
        re_ = round(z.real, n) + 0.0  # + 0.0: no "-0.0000"
        if abs(z.imag) < tiny:
            items.append(f"{re_:.{n}f}")
        elif z.imag > 0:
            items.append(f"{re_:.{n}f} ± {abs(z.imag):.{n}f}j")
    return ", ".join(items)


# --------------------------------------------------------------------------
# the robot: runs of the sampled loop
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class TiltRun:
    """One run of the robot's sampled loop, angles in degrees.

    ``stable``/``radius``: of the loop (its poles), not of the run; ``fall_time``:
    the first sample with ``|tilt|`` past the stop angle (s), ``inf`` if none.
    """

    version: str
    label: str
    gains: tuple[float, float, float]
    t: np.ndarray
    reference_deg: np.ndarray
    tilt_deg: np.ndarray
    stable: bool
    radius: float
    fall_time: float

    @property
    def falls(self) -> bool:
        return bool(math.isfinite(self.fall_time))


def _robot_version(version: object) -> str:
    if not isinstance(version, str) or version not in ROBOT.versions:
        raise ValueError(f"version must be one of {tuple(ROBOT.versions)}, got {version!r}")
    return version


def _initial_state(plant: object, tilt: float, tilt_rate: float) -> np.ndarray:
    """The plant state with output ``tilt`` and output rate ``tilt_rate`` while the input is 0."""
    A, _B, C = as_siso_state_space(plant)  # type: ignore[arg-type]
    observability = np.vstack([C, C @ A])
    return np.linalg.solve(observability, np.array([tilt, tilt_rate]))


def tilt_run(version: str, label: str, t_final: float, *, gains: tuple[float, float, float] = THESIS_PID,
             tilt_deg: float = 0.0, tilt_rate_deg: float = 0.0,
             reference_deg: float | Callable[[np.ndarray], np.ndarray] = 0.0) -> TiltRun:
    """The robot's sampled loop at 5 ms from a tilt and tilt rate (wheels at rest), reference in degrees."""
    v = _robot_version(version)
    g = validators.gain_triple(gains)
    tf_ = validators.positive("t_final", t_final)
    tilt0 = validators.finite_number("tilt_deg", tilt_deg)
    rate0 = validators.finite_number("tilt_rate_deg", tilt_rate_deg)
    if callable(reference_deg):
        ref_fn = reference_deg

        def reference(t: np.ndarray) -> np.ndarray:
            return np.radians(np.asarray(ref_fn(t), dtype=float))
        ref: float | Callable[[np.ndarray], np.ndarray] = reference
    else:
        ref = math.radians(validators.finite_number("reference_deg", reference_deg))
    G = ROBOT.transfer_function(v)
    x0 = _initial_state(G, math.radians(tilt0), math.radians(rate0))
    with np.errstate(over="ignore", invalid="ignore"):
        res = sampled_data_loop(G, g, ROBOT_SAMPLE_TIME, tf_, reference=ref, initial_state=x0)
        tilt = np.degrees(res.y)
    past = np.flatnonzero(~(np.abs(tilt) <= _STOP_ANGLE_DEG))
    fall = float(res.t[past[0]]) if past.size else math.inf
    lp = loop_poles(G, g, ROBOT_SAMPLE_TIME)
    radius = float(lp.radius[0])
    return TiltRun(v, label, g, res.t, np.degrees(res.r), tilt, radius < 1.0, radius, fall)


def setpoint_programme(period: float = cintra2021.FIG45_SETPOINT_PERIOD.value,
                       step_deg: float = SETPOINT_STEP_DEG,
                       ramp_rate: float | None = None) -> Callable[[np.ndarray], np.ndarray]:
    """The Figs. 45-46 routine as a reference (deg): from 0 to ``step_deg`` at ``t = 0``, back
    after ``period``, and so on; with ``ramp_rate`` (deg/s) each change is a ramp at that rate."""
    P = validators.positive("period", period)
    A = validators.finite_number("step_deg", step_deg)
    rate = None if ramp_rate is None else validators.positive("ramp_rate", ramp_rate)

    def reference(t: np.ndarray) -> np.ndarray:
        tt = np.asarray(t, dtype=float)
        k = np.floor(tt / P + 1e-9)
        up = (k % 2) == 0                       # change k goes up to A (k even) or back to 0
        new, old = np.where(up, A, 0.0), np.where(up, 0.0, A)
        if rate is None or A == 0.0:
            return new
        frac = np.clip(rate * (tt - k * P) / abs(A), 0.0, 1.0)
        return old + (new - old) * frac
    return reference


# --------------------------------------------------------------------------
# chapter 3: the plants, released from Fig. 43's tilt
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class Closing03:
    """Chapter 3: each plant with the thesis's PID, and without control, released from 3 deg.

    ``open_loop_growth``: ``e^{p T}`` of the plant's unstable pole ``p``, how much
    the tilt of the uncontrolled robot grows per sample (against the loop's ``radius``).
    """

    loops: dict[str, DiscreteLoopStudy]
    released: dict[str, TiltRun]
    uncontrolled: dict[str, TiltRun]
    open_loop_growth: dict[str, float]
    figure: PublishedFigure


@lru_cache(maxsize=4)
def chapter03(t_final: float = 0.3) -> Closing03:
    """The data of chapter 3's closing section (runs of ``t_final`` seconds)."""
    tilt0 = cintra2021.FIG43_RELEASE_ANGLE.value
    loops = {v: twip_thesis_loop(v, ROBOT_SAMPLE_TIME) for v in ROBOT_VERSIONS}
    released = {v: tilt_run(v, "thesis PID, released", t_final, tilt_deg=tilt0) for v in ROBOT_VERSIONS}
    free = {v: tilt_run(v, "no control, released", t_final, gains=(0.0, 0.0, 0.0), tilt_deg=tilt0)
            for v in ROBOT_VERSIONS}
    growth = {}
    for v in ROBOT_VERSIONS:
        poles = np.asarray(np.roots(ROBOT.transfer_function(v).den[0][0]), dtype=complex)
        growth[v] = growth_per_sample(float(max(poles.real)), ROBOT_SAMPLE_TIME)
    return Closing03(loops, released, free, growth, FIGURES["fig43"])


# --------------------------------------------------------------------------
# chapter 4: a proportional gain, sampled, and a push (Fig. 44)
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class Closing04:
    """Chapter 4: the sampled loop with a gain ``K`` alone, and the thesis's PID after a push.

    ``gains``: the ``K`` swept (both signs); ``p_radius[v]``: the loop's largest
    ``|z|`` for each; ``zoh_den_at_one[v]``: the ZOH plant's denominator at
    ``z = 1``, which is the characteristic polynomial at ``z = 1`` for every ``K``
    (the plant's zero at ``s = 0`` puts a zero of the held plant at ``z = 1``).
    """

    gains: np.ndarray
    p_radius: dict[str, np.ndarray]
    zoh_den_at_one: dict[str, float]
    loops: dict[str, DiscreteLoopStudy]
    pushed: dict[str, TiltRun]
    figure: PublishedFigure

    def min_p_radius(self, version: str) -> float:
        return float(np.min(self.p_radius[version]))


@lru_cache(maxsize=4)
def chapter04(t_final: float = 0.5, n_gains: int = 401) -> Closing04:
    """The data of chapter 4's closing section (``n_gains`` values of ``|K|`` from 1e-3 to 1e4 per sign)."""
    n = validators.integer("n_gains", n_gains, minimum=2)
    mag = np.geomspace(1e-3, 1e4, n)
    K = np.concatenate([-mag[::-1], mag])
    rows = np.column_stack([K, np.zeros_like(K), np.zeros_like(K)])
    p_radius, at_one = {}, {}
    for v in ROBOT_VERSIONS:
        G = ROBOT.transfer_function(v)
        p_radius[v] = np.asarray(loop_poles(G, rows, ROBOT_SAMPLE_TIME).radius, dtype=float)
        _num, den = zoh_plant_polynomials(G, ROBOT_SAMPLE_TIME)
        at_one[v] = float(np.polyval(den, 1.0))
    loops = {v: twip_thesis_loop(v, ROBOT_SAMPLE_TIME) for v in ROBOT_VERSIONS}
    pushed = {v: tilt_run(v, "thesis PID, pushed", t_final, tilt_rate_deg=PUSH_TILT_RATE_DEG)
              for v in ROBOT_VERSIONS}
    return Closing04(K, p_radius, at_one, loops, pushed, FIGURES["fig44"])


# --------------------------------------------------------------------------
# chapter 5: the designed PID, a tilt step (Fig. 43) and the set-point programme (Figs. 45-46)
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class Closing05:
    """Chapter 5: the continuous design, the sampled loop's unit step, and the Figs. 45-46 programme.

    ``continuous``: the design on the published plant (what the chapter computes);
    ``loops[v]``: unit step in the tilt reference, sampled (the set-up of Fig. 43's
    simulated curve); ``steps[v]``/``ramps[v]``: the programme with steps and with
    ramps at the firmware's set-point rate (Apêndice XI, ``FIRMWARE.angle_ramp_rate``).
    """

    continuous: ContinuousLoop
    loops: dict[str, DiscreteLoopStudy]
    steps: dict[str, TiltRun]
    ramps: dict[str, TiltRun]
    ramp_rate: float
    figures: tuple[PublishedFigure, ...]


@lru_cache(maxsize=4)
def chapter05(t_final: float = 1.0) -> Closing05:
    """The data of chapter 5's closing section (runs of ``t_final`` seconds)."""
    tf_ = validators.positive("t_final", t_final)
    cont = continuous_loop(ROBOT.transfer_function("published"), THESIS_PID, t_final=tf_, label="published")
    loops = {v: twip_thesis_loop(v, ROBOT_SAMPLE_TIME, t_final=tf_) for v in ROBOT_VERSIONS}
    rate = float(FIRMWARE.angle_ramp_rate)
    steps = {v: tilt_run(v, "set-point steps", tf_, reference_deg=setpoint_programme()) for v in ROBOT_VERSIONS}
    ramps = {v: tilt_run(v, "set-point ramps", tf_, reference_deg=setpoint_programme(ramp_rate=rate))
             for v in ROBOT_VERSIONS}
    figs = (FIGURES["fig43"], FIGURES["fig45"], FIGURES["fig46"])
    return Closing05(cont, loops, steps, ramps, rate, figs)


# --------------------------------------------------------------------------
# chapters 11 and 12: the propeller's printed PIDs on both plants
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class PropellerLoop:
    """One printed controller of teles2019 on one plant version, sampled at 20 ms.

    ``meets``: stable and within the report's requirement (below 40 %, within 4 s);
    ``final_value``: the mean output over the last 5 % of the run, for a unit step.
    """

    controller: str
    version: str
    study: DiscreteLoopStudy
    meets: bool

    @property
    def final_value(self) -> float:
        return 1.0 - self.study.metrics.steady_state_error_pct / 100.0


def _propeller_loop(controller: str, gains: tuple[float, float, float], version: str,
                    t_final: float) -> PropellerLoop:
    G = PROPELLER.transfer_function(version)
    st = discrete_pid_study(G, gains, PROPELLER_SAMPLE_TIME, t_final, label=f"{controller}, {version}")
    meets = st.stable and all(PROPELLER_REQUIREMENTS.met_by(st.metrics).values())
    return PropellerLoop(controller, version, st, bool(meets))


@dataclass(frozen=True)
class Closing09:
    """Chapter 11: the report's pole-placement PID (Section 3.6) on both plants, sampled.

    ``reference_deg``: the report's set point (Section 4.3 plots the response to 45 deg;
    the loop is linear, so the unit-step response scaled by it is that response).
    """

    loops: dict[str, PropellerLoop]
    reference_deg: float
    figure: PublishedFigure


@lru_cache(maxsize=4)
def chapter09(t_final: float = 20.0) -> Closing09:
    """The data of chapter 11's closing section."""
    tf_ = validators.positive("t_final", t_final)
    loops = {v: _propeller_loop("pole-placement PID", PROPELLER_PID, v, tf_) for v in PROPELLER_VERSIONS}
    return Closing09(loops, float(teles2019.SECTION_3_3_REFERENCE.value), FIGURES["figure14"])


@dataclass(frozen=True)
class Closing10:
    """Chapter 12: both printed PIDs of the report (Figures 13 and 14) on both plants, sampled.

    ``loops[(controller, version)]`` with ``controller`` ``"zn-pi"`` (Section 3.3,
    run for ``t_final_pi``: its slow pole needs minutes) or ``"pp-pid"`` (Section 3.6).
    """

    loops: dict[tuple[str, str], PropellerLoop]
    figures: tuple[PublishedFigure, ...]


@lru_cache(maxsize=4)
def chapter10(t_final: float = 20.0, t_final_pi: float = 600.0) -> Closing10:
    """The data of chapter 12's closing section."""
    tf_ = validators.positive("t_final", t_final)
    tf_pi = validators.positive("t_final_pi", t_final_pi)
    loops: dict[tuple[str, str], PropellerLoop] = {}
    for v in PROPELLER_VERSIONS:
        loops[("zn-pi", v)] = _propeller_loop("Ziegler-Nichols PI", REPORT_ZN_PI_GAINS, v, tf_pi)
    pid = chapter09(tf_)
    for v in PROPELLER_VERSIONS:
        loops[("pp-pid", v)] = pid.loops[v]
    return Closing10(loops, (FIGURES["figure13"], FIGURES["figure14"]))
