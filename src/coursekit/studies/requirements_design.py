"""Chapter 5's worked design from requirements, on the course's (corrected) robot plant.

The pattern of a design worked from requirements: state what the loop must do, turn it into a
region of the s-plane and a design pole (:mod:`coursekit.design.specs`), place the PID's zeros
with the angle condition and set its gain with the magnitude condition
(:mod:`coursekit.design.rootlocus`), then check the finished loop and say what fails and why.

The requirements (:data:`REQUIREMENTS`) are a tilt-reference step with overshoot at most 5 % and a
2 % settling time of at most 1 s, zero steady-state tilt error, and a loop that still works when
the PID runs as the thesis's difference equation (Section 5.4) every 5 ms behind a zero-order hold.

The design (:func:`worked_design`):

* the controller gain is *negative*: on ``G(s) = b s/(s^2 - a)`` with ``b < 0`` the characteristic
  polynomial of a PID is ``(1 + b K_d) s^2 + b K_p s + (b K_i - a)``; with ``K < 0`` its
  coefficients are all positive once ``b K_i > a``, while with ``K > 0`` (the thesis's sign) they
  are all negative only while ``b K_d < -1``, a pole that has passed through infinity and that the
  sampled loop does not keep. ``K < 0`` makes the root-locus gain positive: the 180° rules;
* the PI's pole at ``s = 0`` is part of the loop before any zero is placed; the two zeros are put
  at one point (a double zero), each supplying half of the angle the loop ``G(s)/s`` lacks at
  the design pole;
* the gain ``|K| = 1/|L(P_d)|`` from the magnitude condition.

After the factor ``s`` that the PI and the plant share is cancelled the closed loop is of second
order, so both of its poles sit exactly at ``P_d`` and its conjugate; the cancelled pole at
``s = 0`` (``z = 1`` sampled) stays, hidden from the tilt.

The checks: the closed-loop poles (``control.feedback``), the step metrics
(:mod:`coursekit.metrics`, against the reference and against the final value), the sampled loop
(``control.sample_system`` with the difference equation of :func:`coursekit.design.pid.pid_coefficients`),
and the high-frequency gain of the discrete PID (``|C(z = -1)|``), which multiplies sensor noise.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import control
import numpy as np

from coursekit import metrics, validators
from coursekit.design import rootlocus as rl
from coursekit.design import specs
from coursekit.design.pid import pid_coefficients
from coursekit.plants import ROBOT
from coursekit.sources import cintra2021

__all__ = ["REQUIREMENTS", "Requirements", "WorkedDesign", "design_for", "discrete_pid",
           "high_frequency_gain", "steady_state_error_needs", "worked_design"]


@dataclass(frozen=True)
class Requirements:
    """What the loop must do: a tilt-reference step's overshoot (%) and 2 % settling time (s), the
    steady-state tilt error (a fraction of the step), and the sample time (s) it must run at."""

    overshoot_pct: float
    settling_time: float
    steady_state_error: float
    sample_time: float

    def __post_init__(self) -> None:
        specs.design_pole(self.overshoot_pct, self.settling_time)       # validates both
        e = validators.finite_number("steady_state_error", self.steady_state_error)
        if e < 0.0:
            raise ValueError(f"steady_state_error must be >= 0, got {e}")
        validators.sample_time(self.sample_time)


#: The worked design's requirements (the robot's firmware samples every 5 ms).
REQUIREMENTS = Requirements(overshoot_pct=5.0, settling_time=1.0, steady_state_error=0.0,
                            sample_time=ROBOT.default_sample_time)


def discrete_pid(gains: tuple[float, float, float], sample_time: float) -> control.TransferFunction:
    """The thesis's Section 5.4 difference equation as ``C(z) = (a z^2 + b z + c)/(z^2 - z)``."""
    a, b, c = pid_coefficients(*gains, sample_time)
    return control.tf([a, b, c], [1.0, -1.0, 0.0], sample_time)


def high_frequency_gain(gains: tuple[float, float, float], sample_time: float) -> float:
    """``|C(z = -1)|`` of :func:`discrete_pid`: how much sample-to-sample noise reaches the wheels."""
    a, b, c = pid_coefficients(*gains, sample_time)
    return abs(a - b + c) / 2.0


@dataclass(frozen=True, eq=False)
class WorkedDesign:
    """Every number of the worked design (see the module doc)."""

    requirements: Requirements
    plant: control.TransferFunction
    b: float                          # G(s) = b s/(s^2 - a)
    a: float
    zeta: float
    wn: float
    design_pole: complex
    rules_sign: int                   # +1: the 180° rules, for K < 0
    angle_needed: float               # deg the two zeros must add at P_d (G(s)/s lacks it)
    zero: float                       # the double zero sits at s = -zero
    gain: float                       # K (< 0)
    gains: tuple[float, float, float]  # (Kp, Ki, Kd)
    poles: np.ndarray                 # of control.feedback(C G, 1): P_d, its conjugate, and s = 0
    hidden_pole: complex
    t: np.ndarray
    y: np.ndarray                     # the tilt's unit-step response (continuous)
    feedthrough: float                # y(0+)
    final_value: float                # T(0)
    overshoot_ref_pct: float          # against the reference 1
    overshoot_final_pct: float        # against the final value
    settling_final: float             # 2 % band of the final value
    sampled_poles: np.ndarray         # the 5 ms loop's poles (z)
    sampled_radius: float             # largest |z| without the hidden z = 1
    t_sampled: np.ndarray
    y_sampled: np.ndarray
    sampled_final_value: float
    sampled_overshoot_final_pct: float
    sampled_settling_final: float
    noise_gain: float                 # |C(-1)| of this PID at the sample time
    thesis_noise_gain: float          # the same for the thesis's printed PID

    @property
    def steady_state_error(self) -> float:
        """``1 - T(0)``: negative, the tilt settles past the reference."""
        return 1.0 - self.final_value

    @property
    def dc_loop_gain(self) -> float:
        """``L(0)`` after the cancellation at ``s = 0``: ``b K_i / (-a)``."""
        return self.b * self.gains[1] / -self.a


def design_for(requirements: Requirements, version: str = "corrected", t_final: float = 3.0,
               n_samples: int = 6001) -> WorkedDesign:
    """The worked design for ``requirements`` on the robot's plant ``version``."""
    if not isinstance(requirements, Requirements):
        raise ValueError(f"requirements must be a Requirements, got {requirements!r}")
    t_final = validators.positive("t_final", validators.finite_number("t_final", t_final))
    n_samples = validators.integer("n_samples", n_samples, minimum=2)
    G = ROBOT.linear(version).tf
    b = float(G.num[0][0][0] / G.den[0][0][0])
    a = float(-G.den[0][0][-1] / G.den[0][0][0])
    zeta = specs.damping_ratio(requirements.overshoot_pct)
    wn = specs.natural_frequency(zeta, requirements.settling_time)
    Pd = specs.design_pole(requirements.overshoot_pct, requirements.settling_time)
    rules = rl.rule_sign(G, controller_gain=-1.0)
    with_pi_pole = G * control.tf([1.0], [1.0, 0.0])
    theta = rl.angle_deficiency(with_pi_pole, Pd, gain_sign=rules)
    z = rl.zero_for_angle(Pd, theta / 2.0)
    K = -rl.gain_for_point(with_pi_pole * control.tf([1.0, 2.0 * z, z * z], [1.0]), Pd)
    gains = tuple(float(g) for g in rl.pid_gains(z, z, K))
    C = rl.pid(*gains)
    poles = control.poles(control.feedback(C * G, 1))
    poles = np.array(sorted(poles, key=lambda p: (p.real, p.imag)))
    hidden = complex(poles[np.argmin(np.abs(poles))])
    T = rl.closed_loop(G, C)                                 # the common factor s cancelled
    t = np.linspace(0.0, t_final, n_samples)
    _, y = control.step_response(T, t)
    y = np.asarray(y, dtype=float)
    final = float(control.dcgain(T))
    # the sampled loop
    h = requirements.sample_time
    Cd = discrete_pid(gains, h)
    Gd = control.sample_system(G, h, "zoh")
    Td = control.feedback(Cd * Gd, 1)
    zp = np.asarray(control.poles(Td), dtype=complex)
    visible = zp[np.abs(zp - 1.0) > 1e-6]
    Td_min = control.minreal(Td, tol=1e-9, verbose=False)
    n = int(round(t_final / h))
    td = np.arange(n + 1) * h
    _, yd = control.step_response(Td_min, td)
    yd = np.asarray(yd, dtype=float)
    final_d = float(control.dcgain(Td_min))
    return WorkedDesign(
        requirements=requirements, plant=G, b=b, a=a, zeta=zeta, wn=wn, design_pole=Pd,
        rules_sign=rules, angle_needed=float(theta), zero=float(z), gain=float(K), gains=gains,
        poles=poles, hidden_pole=hidden, t=t, y=y, feedthrough=float(y[0]), final_value=final,
        overshoot_ref_pct=metrics.overshoot_pct(t, y, 1.0),
        overshoot_final_pct=metrics.overshoot_pct(t, y, final),
        settling_final=metrics.settling_time(t, y, final),
        sampled_poles=zp, sampled_radius=float(np.max(np.abs(visible))), t_sampled=td, y_sampled=yd,
        sampled_final_value=final_d,
        sampled_overshoot_final_pct=metrics.overshoot_pct(td, yd, final_d),
        sampled_settling_final=metrics.settling_time(td, yd, final_d),
        noise_gain=high_frequency_gain(gains, h),
        thesis_noise_gain=high_frequency_gain(tuple(cintra2021.EQS86_88_PID_GAINS.value), h),
    )


@lru_cache(maxsize=1)
def worked_design() -> WorkedDesign:
    """:func:`design_for` the chapter's :data:`REQUIREMENTS` on the corrected plant."""
    return design_for(REQUIREMENTS)


def steady_state_error_needs(requirements: Requirements = REQUIREMENTS, version: str = "corrected",
                             error: float = 0.02) -> float:
    """The integral gain ``K_i`` a PID needs for a steady-state error of ``error`` on a step:
    ``T(0) = L(0)/(1 + L(0))`` with ``L(0) = b K_i/(-a)``, so ``|1 - T(0)| = error`` needs
    ``|L(0)| = 1/error + 1`` for ``L(0) < 0`` (``K < 0``): ``|K_i| = (1/error + 1) a/|b|``."""
    e = validators.finite_number("error", error)
    if not 0.0 < e < 1.0:
        raise ValueError(f"error must be strictly between 0 and 1, got {e}")
    d = design_for(requirements, version, n_samples=2)
    return (1.0 / e + 1.0) * d.a / abs(d.b)

