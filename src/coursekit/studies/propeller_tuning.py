"""Chapter 12's study: every tuning method of teles2019 on its plant, the report's designs and the course's.

This module computes the data of the chapter (the designs, their closed loops
and step metrics, the comparison with the identified plant, the four damping
coefficients the report prints), and the report's PID and the course's run as
discrete PIDs (:func:`propeller_discrete_designs`, how chapter 12 ends);
:mod:`coursekit.views.figures.propeller` and
:mod:`coursekit.views.figures.discrete_pid` turn them into tables and figures.
The methods themselves live in :mod:`coursekit.design` (one module per method;
:mod:`coursekit.design.loops` has the map). The report's numbers are read from
:mod:`coursekit.sources.teles2019`.

**Step metrics** (:func:`closed_loop_metrics`) are measured the way MATLAB's
step-plot "characteristics" (``stepinfo``) measure them, because that is how the
report's Section 4 numbers were obtained: overshoot and the 2 % settling band
relative to the loop's *final value*, the steady-state error ``1 - final value``
for a unit step (a reference of 45 gives the same percentages: the loops are
linear). :mod:`coursekit.metrics` does the measuring.

Bad input raises :class:`ValueError` naming the parameter.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import control
import numpy as np

from coursekit import validators
from coursekit.design.frequency import pid_frequency_response
from coursekit.design.leadlag import LeadLag, lead_lag_pole_placement
from coursekit.design.loops import as_lti, as_siso_tf, second_order_coefficients, unity_feedback
from coursekit.design.pid import PID
from coursekit.design.pole_placement import design_poles, pid_pole_cancellation, pid_pole_placement
from coursekit.design.stability import ultimate_gain
from coursekit.design.state_feedback import (
    StateFeedbackLaw,
    ackermann,
    companion_form,
    reference_gain,
    state_feedback_integral,
)
from coursekit.design.ziegler_nichols import ziegler_nichols
from coursekit.metrics import step_metrics
from coursekit.params import TELES2019_PRINTED_PLANT, PropellerPendulumParams
from coursekit.plants import PROPELLER
from coursekit.sources import teles2019
from coursekit.studies.discrete_pid import PROPELLER_PID, PROPELLER_REQUIREMENTS, DiscreteLoopStudy, discrete_pid_study
from coursekit.studies.sample_time import propeller_rate_choice

__all__ = [
    "DESIGN_OVERSHOOT_PCT",
    "DESIGN_SETTLING_TIME",
    "FAR_POLE_FACTOR",
    "FR_CROSSOVER",
    "FR_PHASE_MARGIN",
    "REPORT_C",
    "REPORT_J",
    "REPORT_LEAD_LAG",
    "REPORT_PP_PID",
    "REPORT_PP_THIRD_POLE",
    "REPORT_REFERENCE_DEG",
    "REPORT_S310_A1",
    "REPORT_STATE_GAIN",
    "REPORT_ZN_KCR",
    "REPORT_ZN_PCR",
    "REPORT_ZN_PI",
    "REQUIREMENT",
    "DampingVariant",
    "Design",
    "DiscreteDesign",
    "LoopMetrics",
    "Requirement",
    "RobustnessCase",
    "closed_loop_for",
    "closed_loop_metrics",
    "damping_variants",
    "designs",
    "disturbance_loop",
    "propeller_discrete_designs",
    "robustness",
    "step_samples",
]


# --------------------------------------------------------------------------------------
# step metrics of a closed loop (Section 4)
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Requirement:
    """teles2019's requirement (Abstract): overshoot below 40 %, settling within 4 s."""

    max_overshoot_pct: float = teles2019.ABSTRACT_MAX_OVERSHOOT.value
    max_settling_time: float = teles2019.ABSTRACT_MAX_SETTLING_TIME.value


REQUIREMENT = Requirement()


@dataclass(frozen=True)
class LoopMetrics:
    """Step metrics of a closed loop, measured as MATLAB's ``stepinfo`` does (module doc).

    An unstable loop has ``stable = False``, ``overshoot_pct = nan``,
    ``settling_time = inf`` and ``steady_state_error = nan``.
    """

    stable: bool
    overshoot_pct: float
    settling_time: float
    steady_state_error: float
    final_value: float
    poles: tuple[complex, ...] = field(default=())

    def meets(self, requirement: Requirement = REQUIREMENT) -> bool:
        """Overshoot below the limit and settled (2 % of the final value) within the time."""
        return bool(self.stable and self.overshoot_pct < requirement.max_overshoot_pct
                    and self.settling_time <= requirement.max_settling_time)

    @property
    def tracks_reference(self) -> bool:
        """Steady-state error within 2 % of the reference."""
        return bool(self.stable and abs(self.steady_state_error) <= 0.02)


def step_samples(system: object, t: Sequence[float] | np.ndarray) -> np.ndarray:
    """Unit-step response of a stable LTI system at the times ``t``, exactly.

    With ``A = V diag(lambda) V^-1`` (modal form), ``y(t) = C V diag((e^(lambda t) - 1)/lambda)
    V^-1 B + D``: one vectorised expression, no time stepping. Falls back to
    :func:`control.step_response` when ``A`` is close to defective (ill-conditioned
    ``V``) or singular.
    """
    T = as_lti("system", system)
    tt = np.asarray(t, dtype=float).reshape(-1)
    ss = control.ss(T)
    A, B = np.asarray(ss.A, dtype=float), np.asarray(ss.B, dtype=float)
    C, D = np.asarray(ss.C, dtype=float), float(np.asarray(ss.D, dtype=float).reshape(-1)[0])
    if A.shape[0] == 0:
        return np.full(tt.shape, D)
    lam, V = np.linalg.eig(A)
    if np.linalg.cond(V) < 1e8 and np.min(np.abs(lam)) > 1e-12:
        left = (C @ V).reshape(-1)
        right = np.linalg.solve(V, B).reshape(-1)
        weights = left * right / lam
        y = np.real((np.exp(np.outer(tt, lam)) - 1.0) @ weights) + D
        return y
    return np.asarray(control.step_response(T, tt).outputs, dtype=float).reshape(-1)


def closed_loop_metrics(closed_loop: object, t_final: float | None = None) -> LoopMetrics:
    """Unit-step metrics of a closed loop ``r -> y`` (see the module docstring).

    The horizon defaults to 12 time constants of the slowest pole (at least
    10 s, at most 5000 s), sampled finely enough for the fastest oscillation.
    The response is computed exactly at the samples (:func:`step_samples`).
    """
    T = as_lti("closed_loop", closed_loop)
    poles = control.poles(T)
    pol = tuple(complex(p) for p in poles)
    if np.any(poles.real >= 0):
        return LoopMetrics(False, math.nan, math.inf, math.nan, math.nan, pol)
    final = float(np.real(control.dcgain(T)))
    if t_final is None:
        slow = float(np.min(-poles.real))
        tf = min(max(12.0 / slow, 10.0), 5000.0)
    else:
        tf = validators.positive("t_final", t_final)
    fast = float(np.max(np.abs(poles)))
    n = int(min(max(20001, tf * fast * 20), 200001))
    t = np.linspace(0.0, tf, n)
    y = step_samples(T, t)
    if final == 0.0:
        return LoopMetrics(True, math.nan, math.nan, 1.0, 0.0, pol)
    sm = step_metrics(t, y, final)
    return LoopMetrics(True, float(sm.overshoot_pct), float(sm.settling_time), 1.0 - final, final, pol)


# --------------------------------------------------------------------------------------
# the report's designs and the course's, side by side (Section 4)
# --------------------------------------------------------------------------------------
#: Design target for the course's designs: 10 % overshoot and a 2 s settling time,
#: a safety factor on teles2019's requirement (below 40 %, within 4 s).
DESIGN_OVERSHOOT_PCT = 10.0
DESIGN_SETTLING_TIME = 2.0
#: How much faster than the dominant pair the extra poles of the course's designs are.
FAR_POLE_FACTOR = 5.0
#: Frequency-response PID: crossover (rad/s) and phase margin (degrees).
FR_CROSSOVER = 8.0
FR_PHASE_MARGIN = 60.0

#: teles2019's controllers exactly as printed (read from :mod:`coursekit.sources.teles2019`).
_ZN_PI_KP, _ZN_PI_KI = teles2019.SECTION_3_3_PI.value
REPORT_ZN_PI = PID(kp=_ZN_PI_KP, ki=_ZN_PI_KI, kd=0.0)   # Section 3.3, "7.47 + 0.14/s"
REPORT_ZN_KCR = teles2019.SECTION_3_3_ULTIMATE_GAIN.value    # Section 3.3
REPORT_ZN_PCR = teles2019.SECTION_3_3_ULTIMATE_PERIOD.value  # Section 3.3
REPORT_PP_PID = PID(*teles2019.SECTION_3_6_PID_GAINS.value)  # Section 3.6 / 4.3
REPORT_PP_THIRD_POLE = teles2019.SECTION_3_6_THIRD_POLE.value  # Section 3.6
_LL_K, _LL_Z1, _LL_Z2, _LL_P1, _LL_P2 = teles2019.SECTION_3_9_LEAD_LAG.value
REPORT_LEAD_LAG = LeadLag(_LL_K, (_LL_Z1, _LL_Z2), (_LL_P1, _LL_P2))  # Section 3.9 / 4.4
REPORT_STATE_GAIN = teles2019.SECTION_3_10_STATE_GAIN.value  # Section 3.10
REPORT_REFERENCE_DEG = teles2019.SECTION_3_3_REFERENCE.value  # Sections 3.3, 4.1, 4.3: the set point, degrees
REPORT_C = teles2019.SECTION_3_1_FRICTION.value              # Section 3.1: c as printed
REPORT_J = teles2019.SECTION_3_1_INERTIA.value               # Section 3.1: J as printed
REPORT_S310_A1 = teles2019.SECTION_3_10_OPEN_LOOP_POLYNOMIAL.value[0]  # Section 3.10: a1 of p_a


@dataclass(frozen=True)
class Design:
    """One design of one method: who made it, the controller in words, the closed loop."""

    method: str
    where: str
    by: Literal["teles2019", "course"]
    controller: str
    closed_loop: Any = None  # an LTI system r -> y, or None when there is no design to simulate
    note: str = ""
    law: Any = None  # the PID, LeadLag or StateFeedbackLaw, to close the loop around another plant

    def metrics(self) -> LoopMetrics | None:
        return None if self.closed_loop is None else _metrics_cached(self)


def closed_loop_for(law: PID | LeadLag | StateFeedbackLaw, plant: object) -> Any:
    """The closed loop ``r -> y`` of a control law around ``plant``."""
    if isinstance(law, StateFeedbackLaw):
        return law.closed_loop(plant)
    if isinstance(law, (PID, LeadLag)):
        return unity_feedback(law, plant)
    raise ValueError(f"law must be a PID, LeadLag or StateFeedbackLaw, got {type(law).__name__}")


_METRICS_CACHE: dict[tuple[str, str, str], LoopMetrics] = {}


def _metrics_cached(d: Design) -> LoopMetrics:
    key = (d.method, d.controller, repr(control.poles(d.closed_loop).round(9).tolist()))
    if key not in _METRICS_CACHE:
        _METRICS_CACHE[key] = closed_loop_metrics(d.closed_loop)
    return _METRICS_CACHE[key]


def _fmt_pid(c: PID) -> str:
    return f"Kp = {c.kp:.4g}, Ki = {c.ki:.4g}, Kd = {c.kd:.4g}"


def _fmt_lead_lag(c: LeadLag) -> str:
    def z(v: complex) -> str:
        v = complex(v)
        return f"{v.real:.4g}" if abs(v.imag) < 1e-12 else f"{v.real:.4g}{v.imag:+.4g}j"
    return (f"K = {c.gain:.4g}, z = ({z(c.zeros[0])}, {z(c.zeros[1])}), "
            f"p = ({c.poles[0]:.4g}, {c.poles[1]:.4g})")


def designs(plant: object = None) -> list[Design]:
    """Every method of teles2019 Sections 3.3-3.10: the report's design and a correct one.

    ``plant`` defaults to the report's G(s) as printed. The report's controllers
    are simulated exactly as printed, in unity feedback (state feedback:
    ``u = r - K x``, no reference gain, as Section 4.5 describes).
    """
    G = PROPELLER.transfer_function("printed") if plant is None else as_siso_tf("plant", plant)
    b0, a1, a0 = second_order_coefficients(G)
    pair = design_poles(DESIGN_OVERSHOOT_PCT, DESIGN_SETTLING_TIME)
    sigma = -pair[0].real
    far = -FAR_POLE_FACTOR * sigma
    A, B, C = companion_form(G)
    zn = ziegler_nichols(REPORT_ZN_KCR, REPORT_ZN_PCR, "PI")
    pp_own = pid_pole_placement(G, [REPORT_PP_THIRD_POLE, *np.roots([1.0, a1, a0])])
    pp_spec = pid_pole_placement(G, [*pair, far])
    cancel = pid_pole_cancellation(G, sigma)
    fr = pid_frequency_response(G, FR_CROSSOVER, FR_PHASE_MARGIN)
    ll = lead_lag_pole_placement(G, [*pair, far, 1.2 * far], REPORT_LEAD_LAG.poles[0])
    K = ackermann(A, B, pair)
    nbar = reference_gain(A, B, C, K)
    Ki, ki = state_feedback_integral(A, B, C, [*pair, far])
    ug = ultimate_gain(G)
    spec = (f"poles {pair[0].real:.3g} ± j{abs(pair[0].imag):.3g} "
            f"(OS {DESIGN_OVERSHOOT_PCT:g} %, t_s {DESIGN_SETTLING_TIME:g} s)")
    sf_report = StateFeedbackLaw(REPORT_STATE_GAIN, 1.0)
    sf = StateFeedbackLaw((float(K[0]), float(K[1])), nbar)
    sfi = StateFeedbackLaw((float(Ki[0]), float(Ki[1])), 1.0, ki)

    def D(method: str, where: str, by: Literal["teles2019", "course"], text: str, law: Any = None,
          note: str = "") -> Design:
        return Design(method, where, by, text, None if law is None else closed_loop_for(law, G), note, law)

    return [
        D("Ziegler-Nichols (ultimate gain)", "3.3, 4.2", "teles2019", "PI printed: 7.47 + 0.14/s", REPORT_ZN_PI),
        D("Ziegler-Nichols (ultimate gain)", "3.3", "course",
          f"Kcr = {REPORT_ZN_KCR:g}, Pcr = {REPORT_ZN_PCR:g} s used correctly: "
          f"PI {zn.kp:.4g} (1 + 1/({zn.ti:.4g} s))", zn.pid),
        D("Ziegler-Nichols (ultimate gain)", "3.3", "course",
          "on the model: " + ("no finite ultimate gain, method does not apply" if ug is None
                              else f"Kcr = {ug.k_cr:.4g}, Pcr = {ug.p_cr:.4g} s")),
        D("PID by root locus", "3.4, 4.1", "teles2019", "gains not printed (reported 5.7 %, 2.98 s)",
          note="chapter 5's explorer finds one"),
        D("Frequency response", "3.5", "teles2019", "declared impossible"),
        D("Frequency response", "3.5", "course",
          f"PID, crossover {FR_CROSSOVER:g} rad/s, PM {FR_PHASE_MARGIN:g} deg: {_fmt_pid(fr)}", fr),
        D("PID by pole placement", "3.6, 4.3", "teles2019", "printed: " + _fmt_pid(REPORT_PP_PID), REPORT_PP_PID),
        D("PID by pole placement", "3.6", "course",
          "the report's target, correct polynomial: " + _fmt_pid(pp_own), pp_own),
        D("PID by pole placement", "3.6", "course", f"{spec}, third pole {far:.3g}: " + _fmt_pid(pp_spec), pp_spec),
        D("Pole cancellation", "3.7", "teles2019", "not used"),
        D("Pole cancellation", "3.7", "course",
          f"PID zeros on the plant poles, closed-loop pole {-sigma:.3g}: " + _fmt_pid(cancel), cancel),
        D("Lead-lag by root locus", "3.8", "teles2019", "no design found",
          note="chapter 5's explorer shows the root locus"),
        D("Lead-lag by pole placement", "3.9, 4.4", "teles2019", "printed: " + _fmt_lead_lag(REPORT_LEAD_LAG),
          REPORT_LEAD_LAG),
        D("Lead-lag by pole placement", "3.9", "course",
          f"p1 = {REPORT_LEAD_LAG.poles[0]:g} kept, {spec}, {far:.3g}, {1.2 * far:.3g}: " + _fmt_lead_lag(ll), ll),
        D("State feedback", "3.10, 4.5", "teles2019",
          f"K = [{REPORT_STATE_GAIN[0]:g}, {REPORT_STATE_GAIN[1]:g}], u = r - K x", sf_report),
        D("State feedback", "3.10", "course", f"{spec}: K = [{K[0]:.4g}, {K[1]:.4g}], Nbar = {nbar:.4g}", sf),
        D("State feedback", "3.10", "course",
          f"with integral action, third pole {far:.3g}: K = [{Ki[0]:.4g}, {Ki[1]:.4g}], ki = {ki:.4g}", sfi),
    ]




@dataclass(frozen=True)
class RobustnessCase:
    """One of the course's designs (made for G(s) as printed) on the printed and the identified plant."""

    method: str
    design: str
    printed: LoopMetrics
    identified: LoopMetrics
    meets: bool


def robustness(requirement: Requirement = REQUIREMENT) -> list[RobustnessCase]:
    """The course's designs (made for G(s) as printed) run on the identified plant too.

    The identified plant (omega_n = 3.1621, zeta = 0.1137, K = 0.00651) differs
    from the printed G(s) in its damping (0.719 against 0.632) and slightly in
    gain; a design that relies on cancelling the plant's poles sees them move.
    ``meets`` is the identified loop's verdict against ``requirement``.
    """
    G_id = PROPELLER.transfer_function("identified")
    out = []
    for d in designs():
        if d.by != "course" or d.law is None:
            continue
        m, n = d.metrics(), closed_loop_metrics(closed_loop_for(d.law, G_id))
        assert m is not None
        out.append(RobustnessCase(d.method, d.controller.split(":")[0], m, n, n.meets(requirement)))
    return out


def disturbance_loop(controller: PID | LeadLag, plant: object) -> control.TransferFunction:
    """Response of the angle to a step *input* disturbance (a torque, in volts): ``G / (1 + C G)``."""
    C = controller.transfer_function()
    G = as_siso_tf("plant", plant)
    return control.feedback(G, C)


@dataclass(frozen=True)
class DampingVariant:
    """One value the report gives the damping coefficient ``a1`` of ``s^2 + a1 s + a0``."""

    where: str
    a1: float
    zeta: float
    pole: complex
    open_loop: LoopMetrics


def damping_variants() -> tuple[float, float, list[DampingVariant]]:
    """``(b0, a0, variants)``: the report's four values of ``a1`` in ``b0 / (s^2 + a1 s + a0)``.

    Eq. (9) (``2 zeta omega_n``), G(s) as printed, ``c/J`` from the printed c and J,
    and Section 3.10's ``p_a``; each with its damping ratio, its upper pole and the
    open-loop step response's metrics (against the final value).
    """
    P = TELES2019_PRINTED_PLANT
    p = PropellerPendulumParams()
    variants = [("Eq. (9), 2 zeta omega_n", 2 * p.zeta * p.omega_n),
                ("G(s) as printed (Section 3.1)", P.a1),
                (f"c/J with the printed c = {REPORT_C:g}, J = {REPORT_J:g}", REPORT_C / REPORT_J),
                ("p_a of Section 3.10", REPORT_S310_A1)]
    out = []
    for label, a1 in variants:
        G = control.tf([P.b0], [1.0, a1, P.a0])
        m = closed_loop_metrics(control.ss(G))
        zeta = a1 / (2 * math.sqrt(P.a0))
        pole = np.roots([1.0, a1, P.a0])[0]
        out.append(DampingVariant(label, a1, zeta, complex(pole), m))
    return P.b0, P.a0, out


# --------------------------------------------------------------------------------------
# how chapter 10 ends: the PID designs as discrete PIDs
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class DiscreteDesign:
    """One PID design run as the Section 5.4 discrete PID on the printed plant (chapter 6's loop).

    ``meets``: stable and within :data:`coursekit.studies.discrete_pid.PROPELLER_REQUIREMENTS`.
    """

    name: str
    gains: tuple[float, float, float]
    study: DiscreteLoopStudy
    meets: bool


def propeller_discrete_designs(sample_time: float | None = None,
                               t_final: float = 30.0) -> tuple[DiscreteDesign, ...]:
    """The report's PID and the course's pole-placement PID, run as discrete PIDs on the
    printed plant at ``sample_time`` (default: :func:`coursekit.studies.sample_time.propeller_rate_choice`)."""
    T = propeller_rate_choice().chosen if sample_time is None else validators.sample_time(sample_time)
    course = next(d for d in designs()
                  if d.by == "course" and d.method == "PID by pole placement" and "third pole" in d.controller)
    candidates = {"teles2019 PID (Sections 3.6, 4.3)": PROPELLER_PID,
                  "course PID by pole placement": (course.law.kp, course.law.ki, course.law.kd)}
    out = []
    for name, gains in candidates.items():
        st = discrete_pid_study(PROPELLER.transfer_function("printed"), gains, T, t_final, label=name)
        meets = st.stable and all(PROPELLER_REQUIREMENTS.met_by(st.metrics).values())
        out.append(DiscreteDesign(name, tuple(gains), st, bool(meets)))  # type: ignore[arg-type]
    return tuple(out)
