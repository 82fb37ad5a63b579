"""Claims of the propeller chapters: teles2019 Sections 3.1-3.10 and 4.1-4.5.

The Section 3.1 parameter values (m, L, g, omega_n, zeta, J, c, K and the
coefficients of G(s)) are claimed in :mod:`coursekit.claimsets.parameters`
(``prop.s31.*`` and ``prop.eq9.*`` there); this module adds the equations of
Sections 3.1-3.2 and every number of Sections 3.3-4.5.

How the numbers are checked:

* **Procedures** (a gain computed from a formula, a polynomial multiplied out)
  are recomputed with the report's own inputs, so an arithmetic slip is not
  mistaken for a modelling choice.
* **Results** (overshoot, settling time, steady-state error of Section 4) are
  recomputed on the report's plant *as printed*, G(s) = 1.3088/(s^2 + 0.632 s +
  9.998), with the report's controller *as printed*, in the loop the text
  describes (unity negative feedback; for state feedback ``u = r - K x``), and
  measured as MATLAB's step-plot characteristics measure them (against the
  final value, 2 % band; :mod:`coursekit.propeller_tuning_study`). A simulated number is
  allowed 5 % (``SIMULATED``): MATLAB and an exact computation agree far better
  than that for the same loop, so a larger gap means a different loop.
* **Statements** ("the Bode plot gives no information", "the method is not
  needed") become booleans or short strings computed from the model.

Claims are cheap to build: every computation runs when a claim is evaluated.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import lru_cache
from typing import Any

import numpy as np
import sympy as sp

from coursekit.claims import Claim, Tolerance
from coursekit.design.frequency import margins
from coursekit.design.loops import second_order_coefficients, unity_feedback
from coursekit.design.pid import PID
from coursekit.design.pole_placement import pid_pole_placement
from coursekit.design.stability import proportional_loop, ultimate_gain
from coursekit.design.state_feedback import ackermann, companion_form, controllability_matrix, state_feedback_loop
from coursekit.design.ziegler_nichols import ZN_ULTIMATE_GAIN_TABLE, ziegler_nichols
from coursekit.propeller_tuning_study import (
    REPORT_LEAD_LAG,
    REPORT_PP_PID,
    REPORT_STATE_GAIN,
    REPORT_ZN_PI,
    REQUIREMENT,
    closed_loop_metrics,
    designs,
)

SRC = "teles2019"
#: allowance for a number the report read off a simulation (see the module doc)
SIMULATED = Tolerance(rel=0.05)

# the report's Section 3.10 data (its own, not G(s)'s): a1 = 0.7 and b = 1.309
S310_A1, S310_A0, S310_B = 0.7, 9.998, 1.309


# --------------------------------------------------------------------------------------
# cached computations (run only when a claim is evaluated)
# --------------------------------------------------------------------------------------
@lru_cache(maxsize=None)
def _G():  # type: ignore[no-untyped-def]
    from coursekit.plants import PROPELLER

    return PROPELLER.transfer_function("printed")


@lru_cache(maxsize=None)
def _abc() -> tuple[float, float, float]:
    return second_order_coefficients(_G())


@lru_cache(maxsize=None)
def _pm():  # type: ignore[no-untyped-def]
    from coursekit.models import propeller

    return propeller


@lru_cache(maxsize=None)
def _checks() -> dict[str, Any]:
    return _pm().check_printed_equations()


def _static_gain() -> float:
    from coursekit.params import PropellerPendulumParams

    return PropellerPendulumParams().static_gain


def _check(key: str) -> Callable[[object, object], bool]:
    return lambda _p, _r: bool(_checks()[key].agrees)


def _derived_text(key: str) -> Callable[[], str]:
    return lambda: sp.sstr(_checks()[key].derived)


@lru_cache(maxsize=None)
def _report_loop_metrics(name: str):  # type: ignore[no-untyped-def]
    G = _G()
    if name == "open-loop":
        import control

        # the open loop's step response, measured against its final value
        return closed_loop_metrics(control.ss(G))
    if name == "unity":
        return closed_loop_metrics(unity_feedback(PID(1.0, 0.0, 0.0), G))
    if name == "zn":
        return closed_loop_metrics(unity_feedback(REPORT_ZN_PI, G))
    if name == "pp":
        return closed_loop_metrics(unity_feedback(REPORT_PP_PID, G))
    if name == "ll":
        return closed_loop_metrics(unity_feedback(REPORT_LEAD_LAG, G))
    if name == "sf":
        A, B, C = companion_form(G)
        return closed_loop_metrics(state_feedback_loop(A, B, C, REPORT_STATE_GAIN, 1.0))
    raise ValueError(f"name: unknown loop {name!r}")


def _overshoot(name: str) -> Callable[[], float]:
    def run() -> float:
        m = _report_loop_metrics(name)
        return m.overshoot_pct if m.stable else math.nan
    return run


def _settling(name: str) -> Callable[[], float]:
    def run() -> float:
        m = _report_loop_metrics(name)
        return m.settling_time if m.stable else math.nan
    return run


def _meets(name: str) -> Callable[[], bool]:
    return lambda: bool(_report_loop_metrics(name).meets(REQUIREMENT))


@lru_cache(maxsize=None)
def _course_designs() -> dict[str, Any]:
    """The course's designs of :func:`coursekit.propeller_tuning_study.designs`, by method."""
    out: dict[str, Any] = {}
    for d in designs():
        if d.by == "course" and d.closed_loop is not None:
            out.setdefault(d.method, d)
    return out


def _course_meets(method: str) -> Callable[[], bool]:
    return lambda: bool(_course_designs()[method].metrics().meets(REQUIREMENT))


def _pp_correct() -> tuple[float, float, float]:
    """Section 3.6's gains with the report's target and the correct polynomial: (Kd, Kp, Ki)."""
    b0, a1, a0 = _abc()
    pid = pid_pole_placement(_G(), [-3.3, *np.roots([1.0, a1, a0])])
    return pid.kd, pid.kp, pid.ki


def _q_coefficients() -> list[float]:
    _, a1, a0 = _abc()
    return [float(c) for c in np.polymul([1.0, a1, a0], [1.0, 3.3])[1:]]


def _s310_open_loop_poles() -> np.ndarray:
    return np.roots([1.0, S310_A1, S310_A0])


def _s310_new_poles() -> np.ndarray:
    return 5.0 * _s310_open_loop_poles()


def _sorted_poles(p: np.ndarray) -> list[complex]:
    return [complex(x) for x in sorted(p, key=lambda z: (z.real, -z.imag))]


def _printed_gmf_gain_only() -> bool:
    """Whether Section 3.9's Gmf(s) is right apart from the 11.31 (it is not: K is missing too).

    Compared exactly by cross-multiplying: ``num_p den_c - num_c den_p`` must expand to 0.
    """
    K, z1, z2, p1, p2 = sp.symbols("K z1 z2 p1 p2", positive=True)
    s = sp.Symbol("s")
    b0, a1, a0 = (sp.nsimplify(x) for x in _abc())
    plant_den = s**2 + a1 * s + a0
    zeros = (s + z1) * (s + z2)
    poles = (s + p1) * (s + p2)
    # C G / (1 + C G) = b0 K zeros / (b0 K zeros + plant_den poles)
    num_c, den_c = b0 * K * zeros, b0 * K * zeros + plant_den * poles
    num_p, den_p = b0 * K * zeros, b0 * zeros + plant_den * poles
    return sp.expand(num_p * den_c - num_c * den_p) == 0


def _pnf_matches() -> bool:
    """Section 3.10's pn_f(s) against det(sI - (A - B K)) for x = [theta, theta'], u = -K x."""
    s, k1, k2 = sp.symbols("s k1 k2")
    a1, a0, b = (sp.nsimplify(x) for x in (S310_A1, S310_A0, S310_B))
    A = sp.Matrix([[0, 1], [-a0, -a1]])
    B = sp.Matrix([[0], [b]])
    correct = sp.expand((s * sp.eye(2) - (A - B * sp.Matrix([[k1, k2]]))).det())
    printed = s**2 + (a1 + b * k1) * s + a0 + b * k2
    return sp.expand(correct - printed) == 0


def _pi_formula_matches() -> bool:
    """Section 3.3's "PID = Kp + 1/(Ti s)" against the standard PI, Kp (1 + 1/(Ti s))."""
    s, Kp, Ti = sp.symbols("s K_p T_i", positive=True)
    return sp.simplify(Kp + 1 / (Ti * s) - Kp * (1 + 1 / (Ti * s))) == 0


def _closed_loop_order(controller: Any) -> int:
    import control

    return len(control.poles(unity_feedback(controller, _G())))


def _plant_description() -> str:
    import control

    G = _G()
    zeros = control.zeros(G)
    poles = control.poles(G)
    stable = bool(np.all(poles.real < 0))
    complex_pair = bool(len(poles) == 2 and abs(poles[0].imag) > 0)
    return (f"{'stable' if stable else 'unstable'}, {len(zeros)} zeros, "
            f"{'two complex poles' if complex_pair else f'{len(poles)} poles'}")


def _margins_text() -> str:
    m = margins(_G())
    if not m.has_gain_crossover and not m.has_phase_crossover:
        return "no gain crossover and no phase crossover"
    return f"gain crossover {m.gain_crossover:.3g} rad/s, phase crossover {m.phase_crossover:.3g} rad/s"


def _printed_plant_with(a1: float) -> Any:
    import control

    b0, _, a0 = _abc()
    return control.tf([b0], [1.0, a1, a0])


# --------------------------------------------------------------------------------------
# the claims
# --------------------------------------------------------------------------------------
def _claim(id: str, where: str, quantity: str, published: Any, unit: str, verdict: str, note: str,
           recompute: Callable[[], Any] | None = None, tolerance: Tolerance | None = None,
           cause: str | None = None, compare: Callable[[Any, Any], bool] | None = None) -> Claim:
    return Claim(id=id, source=SRC, where=where, quantity=quantity, published=published, unit=unit,
                 verdict=verdict, note=note, recompute=recompute, tolerance=tolerance, cause=cause,
                 compare=compare)


def _model_claims() -> list[Claim]:
    """Sections 3.1-3.2: the equations, checked exactly against the SymPy derivation."""
    def eq(id_: str, where: str, quantity: str, printed: str, key: str, note: str,
           verdict: str = "reproduced", cause: str | None = None) -> Claim:
        return _claim(id_, where, quantity, printed, "", verdict, note,
                      recompute=_derived_text(key), compare=_check(key), cause=cause)

    out = [
        _claim("prop.eq1", "Eq. (1)", "Euler's law of rotation about the pivot", "M = J theta''", "",
               "reproduced", "A first principle: the left side of the course's equation of motion is J theta''.",
               recompute=lambda: "J*theta''",
               compare=lambda _p, _r: _checks()["Eq. (5)"].agrees),
        eq("prop.eq2", "Eq. (2)", "gravity torque, linearized", "T_g = m g L theta", "Eq. (2)",
           "The first-order Taylor term of m g L sin(theta) about theta = 0 (computed with sympy.series)."),
        eq("prop.eq2.taylor_step", "Eq. (2)", "the Taylor step printed before Eq. (2)",
           "T_g - T_0 = m g L d/dt sin(theta)|_0 (theta - 0)", "Eq. (2) step",
           "The derivative must be taken with respect to theta, d/dtheta sin(theta) = cos(theta); "
           "d/dt sin(theta) = cos(theta) theta' would put theta' theta in the torque. The next line, "
           "m g L theta cos 0, is what d/dtheta gives, so only the symbol is wrong.",
           verdict="differs", cause="typo"),
        _claim("prop.eq3", "Eq. (3)", "propeller torque proportional to voltage", "T_v = K V", "",
               "reproduced", "A modelling assumption (thrust torque proportional to voltage); the course "
               "uses the same, so the check is that the equation of motion contains K V.",
               recompute=lambda: "K*V", compare=lambda _p, _r: _checks()["Eq. (5)"].agrees),
        eq("prop.eq3_1", "Eq. (3.1)", "torque constant from a static test", "K = m g L theta / V",
           "Eq. (3.1)",
           "The linear model at rest (theta' = theta'' = 0) gives K V = m g L theta. The nonlinear balance "
           "is K V = m g L sin(theta); at the 45 degree test angle the linear form overestimates K by "
           "pi/4 / sin(45 deg) - 1 = 11 %, a source of model error if K was measured there."),
        _claim("prop.eq4", "Eq. (4)", "viscous friction torque", "tau = -c theta'", "", "reproduced",
               "A modelling assumption (linear viscous friction); the course uses the same.",
               recompute=lambda: "-c*theta'", compare=lambda _p, _r: _checks()["Eq. (5)"].agrees),
        eq("prop.eq5", "Eq. (5)", "linearized torque balance", "J theta'' + c theta' + m g L theta = T_v",
           "Eq. (5)", "Equivalent to the first-order Taylor expansion of J theta'' = K V - c theta' - "
           "m g L sin(theta) about the hanging position."),
        eq("prop.eq6", "Eq. (6)", "transfer function angle over torque", "1/(J s^2 + c s + m g L)",
           "Eq. (6)", "The Laplace transform of Eq. (5) with zero initial conditions."),
        eq("prop.eq7", "Eq. (7)", "transfer function angle over voltage",
           "(K/J)/(s^2 + (c/J) s + m g L/J)", "Eq. (7)", "Eq. (6) times K, made monic."),
        eq("prop.eq8", "Eq. (8)", "standard second-order form", "K_m omega_n^2/(s^2 + 2 zeta omega_n s + "
           "omega_n^2)", "Eq. (8)", "Matches Eq. (7) with omega_n^2 = m g L/J, 2 zeta omega_n = c/J and "
           "K_m = K/(m g L) (static gain, rad/V)."),
        eq("prop.eq8.j_formula", "Section 3.1", "inertia from the matching", "J = m g L/omega_n^2", "J",
           "Solved by SymPy from the coefficient match of Eqs. (7) and (8); the number is claim prop.s31.j."),
        eq("prop.eq8.c_formula", "Section 3.1", "friction from the matching", "c = 2 zeta omega_n J", "c",
           "Solved by SymPy from the coefficient match; the number is claim prop.s31.c."),
        _claim("prop.gs.roots", "Section 3.1", "roots of the denominator of G(s)",
               [complex(-0.316, 3.14), complex(-0.316, -3.14)], "1/s", "reproduced",
               "Roots of s^2 + 0.632 s + 9.998: -0.316 +/- j3.1461; the report truncates the imaginary part "
               "(rounding gives 3.15), hence a tolerance of 0.01.",
               recompute=lambda: _sorted_poles(np.roots([1.0, _abc()[1], _abc()[2]])),
               tolerance=Tolerance(abs=0.01)),
        _claim("prop.gs.stable", "Section 3.1", "the open loop is stable (both roots in the left half-plane)",
               True, "", "reproduced", "Both real parts are -0.316 < 0.",
               recompute=lambda: bool(np.all(np.roots([1.0, _abc()[1], _abc()[2]]).real < 0))),
        # Section 3.2
        eq("prop.s32.eq2_1", "Eq. (2.1)", "equation of motion divided by J",
           "theta'' + (c/J) theta' + (m g L/J) theta = K_m V/J", "Eq. (2.1)",
           "Right when the K_m of Section 3.2 is read as Eq. (3)'s torque constant K (see prop.s32.k_m)."),
        _claim("prop.s32.k_m", "Section 3.2", "the constant written K_m in T_v(s) = K_m V(s)", 0.00651, "N m/V",
               "differs", "Section 3.2 writes K_m for the torque per volt (Eq. (3)'s K = 0.00651 N m/V, which "
               "B = K_m/J = 1.3088 needs), but Eq. (8) defines K_m as the static gain K/(m g L) = 0.1307 rad/V. "
               "Read K for K_m throughout Section 3.2.",
               recompute=_static_gain,
               tolerance=Tolerance(rel=0.01), cause="typo"),
        _claim("prop.s32.mixed_domain", "Eq. (2.1)", "the input term of a time-domain equation", "K_m V(s)/J", "",
               "differs", "Eq. (2.1) is an equation in time (theta'', theta'), so its input is V(t); V(s) "
               "belongs to the Laplace-transformed line that follows it.",
               recompute=lambda: "K V(t)/J", cause="typo"),
        _claim("prop.s32.state_text", "Section 3.2", "the second state variable named in the text",
               "resultant torque T = T_v - C - T", "", "differs",
               "The text names the resultant torque as a state, but the matrices use x = [theta, theta'], and "
               "they are right. The resultant torque J theta'' is not a state: it depends on the input V "
               "directly.", recompute=lambda: "theta'", cause="typo"),
        _claim("prop.s32.x2_dot", "Section 3.2", "definition of the second state's derivative", "x_2 = theta''",
               "", "differs", "With x_2 = theta', it is the derivative x_2' that equals theta''; the next lines "
               "use x_2' correctly.", recompute=lambda: "x_2' = theta''", cause="typo"),
        eq("prop.s32.a", "Section 3.2", "state matrix A, x = [theta, theta']", "[[0, 1], [-m g L/J, -c/J]]", "A",
           "The Jacobian of (theta', theta'') with respect to (theta, theta') at rest."),
        eq("prop.s32.b", "Section 3.2", "input matrix B", "[[0], [K_m/J]]", "B",
           "The Jacobian with respect to V, with K_m read as K (prop.s32.k_m)."),
        eq("prop.s32.c", "Section 3.2", "output matrix C", "[1, 0]", "C", "The output is the angle."),
        eq("prop.s32.d", "Section 3.2", "feedthrough D", "0", "D", "No direct feedthrough."),
        _claim("prop.s32.tf", "Section 3.2", "transfer function of the state-space model",
               "(K_m/J)/(s^2 + (c/J) s + m g L/J)", "", "reproduced",
               "C (sI - A)^-1 B + D of the derived matrices equals Eq. (7).",
               recompute=lambda: sp.sstr(_pm().state_space_transfer_function()),
               compare=lambda _p, _r: bool(sp.simplify(
                   _pm().state_space_transfer_function() - _checks()["Eq. (7)"].derived) == 0)),
    ]
    return out


def _zn_claims() -> list[Claim]:
    """Section 3.3: Ziegler-Nichols."""
    return [
        _claim("prop.s33.table2", "Table 2", "Ziegler-Nichols ultimate-gain rules: Kp/Kcr (P, PI, PID), "
               "Ti/Pcr (PI, PID), Td/Pcr (PID)", [0.5, 0.45, 0.6, 1 / 1.2, 0.5, 0.125], "", "reproduced",
               "Ogata's table (Modern Control Engineering, Table 8-1 of the 5th ed.), as printed.",
               recompute=lambda: [ZN_ULTIMATE_GAIN_TABLE[k][0] for k in ("P", "PI", "PID")]
               + [ZN_ULTIMATE_GAIN_TABLE["PI"][1], *ZN_ULTIMATE_GAIN_TABLE["PID"][1:]],
               tolerance=Tolerance(abs=1e-12)),
        _claim("prop.s33.kcr", "Section 3.3", "critical (ultimate) gain", 17.0, "V/rad", "differs",
               "On G(s) no finite gain gives sustained oscillation: with u = K e the closed loop is "
               "s^2 + 0.632 s + (9.998 + 1.3088 K), whose Routh column 1, 0.632, 9.998 + 1.3088 K never "
               "changes sign for K > 0 (ultimate_gain returns None, shown as inf). At K = 17 the loop "
               "oscillates with zeta = 0.056, which decays slowly enough to look sustained on a short plot. "
               "If 17 was measured on the rig, it reveals dynamics (motor, sampling) that G(s) lacks, and "
               "the tuned PI cannot be judged on G(s).",
               recompute=lambda: (lambda u: math.inf if u is None else u.k_cr)(ultimate_gain(_G())),
               tolerance=Tolerance(abs=0.5), cause="method"),
        _claim("prop.s33.pcr", "Section 3.3", "critical period", 9.0, "s", "differs",
               "The proportional loop at K = 17 oscillates with period 2 pi/omega_d = 1.11 s; for any K > 0 "
               "the period is below the open loop's 2.00 s. A 9 s period cannot come from G(s) under "
               "proportional control.",
               recompute=lambda: proportional_loop(_G(), 17.0)[1], tolerance=Tolerance(rel=0.05),
               cause="inconsistent-data"),
        _claim("prop.s33.kp", "Section 3.3", "PI proportional gain 0.45 Kcr", 7.65, "V/rad", "reproduced",
               "0.45 x 17 = 7.65.",
               recompute=lambda: ziegler_nichols(17.0, 9.0, "PI").kp, tolerance=Tolerance(abs=0.005)),
        _claim("prop.s33.ti", "Section 3.3", "PI integral time Pcr/1.2", 7.47, "s", "differs",
               "9/1.2 = 7.5 s. The printed 7.47 is 0.83 x 9: 1/1.2 = 0.8333 was rounded to 0.83 first.",
               recompute=lambda: ziegler_nichols(17.0, 9.0, "PI").ti, tolerance=Tolerance(abs=0.005),
               cause="arithmetic"),
        _claim("prop.s33.pi_formula", "Section 3.3", "PI controller built from Kp and Ti", "Kp + 1/(Ti s)", "",
               "differs", "Ziegler and Nichols's Ti belongs to the standard form Kp (1 + 1/(Ti s)) = "
               "Kp + (Kp/Ti)/s; the printed Kp + 1/(Ti s) drops Kp from the integral term.",
               recompute=lambda: "Kp (1 + 1/(Ti s))", compare=lambda _p, _r: _pi_formula_matches(),
               cause="method"),
        _claim("prop.s33.pi_kp_printed", "Section 3.3", "proportional coefficient of the printed PI, "
               "7.47 + 0.14/s", 7.47, "V/rad", "differs",
               "The proportional term must be Kp = 7.65; 7.47 is the value of Ti, copied into Kp's place.",
               recompute=lambda: ziegler_nichols(17.0, 9.0, "PI").kp, tolerance=Tolerance(abs=0.005),
               cause="typo"),
        _claim("prop.s33.pi_ki_printed", "Section 3.3", "integral coefficient of the printed PI, 7.47 + 0.14/s",
               0.14, "V/(rad s)", "differs",
               "The standard PI's integral gain is Kp/Ti = 7.65/7.5 = 1.02. Even the report's own formula "
               "gives 1/Ti = 1/7.47 = 0.134, which rounds to 0.13, not 0.14.",
               recompute=lambda: ziegler_nichols(17.0, 9.0, "PI").pid.ki, tolerance=Tolerance(abs=0.005),
               cause="method"),
        _claim("prop.s33.linear_range", "Section 3.3", "largest angle for which the linear model holds", 60.0,
               "deg", "differs",
               "Criterion: the gravity torque of the linear model, m g L theta, within 10 % of m g L sin(theta). "
               "That holds up to 42.9 degrees; at 60 degrees the linear torque is 21 % too large, and the local "
               "stiffness m g L cos(theta) is half the model's. The report's 45 degree set point is already at "
               "the edge.",
               recompute=lambda: math.degrees(_pm().small_angle_limit(0.10)),
               tolerance=Tolerance(abs=2.0), cause="model"),
        _claim("prop.s33.rad_to_degree", "Section 3.3", "the radToDegree conversion gain", 180 / math.pi,
               "deg/rad", "reproduced", "180/pi, printed as a formula.",
               recompute=lambda: math.degrees(1.0), tolerance=Tolerance(rel=1e-12)),
        _claim("prop.s33.degree_to_volt", "Section 3.3", "the degreeToVolt conversion gain",
               "(load voltage / desired angle) + load voltage", "V/deg", "not-checkable",
               "No value is printed, and the formula adds a voltage per degree to a voltage, so its units do "
               "not agree. The Simulink loop of Figure 6 is therefore not fully specified; the course "
               "simulates the loop the text describes (controller, plant, unity feedback, radians)."),
    ]


def _frequency_and_rl_claims() -> list[Claim]:
    """Sections 3.4-3.5: root locus (rltool) and frequency response."""
    return [
        _claim("prop.s34.gains", "Section 3.4", "PID gains tuned with rltool (Figure 7)", "not printed", "",
               "not-checkable", "Neither Section 3.4 nor Section 4.1 prints Kp, Ki, Kd; Figure 7 only shows the "
               "locus. Chapter 5's explorer designs a root-locus PID for this plant."),
        _claim("prop.s35.no_crossover", "Section 3.5", "what the plant's Bode diagram shows",
               "no gain crossover and no phase crossover", "", "reproduced",
               "|G(j omega)| peaks at 0.658 (-3.6 dB) near 3.13 rad/s, so it never reaches 0 dB (no phase "
               "margin), and the phase tends to -180 degrees only as omega -> infinity (no gain margin): "
               "control.margin gives inf, inf. That is the report's 'no information', correctly observed.",
               recompute=_margins_text),
        _claim("prop.s35.tunable", "Section 3.5", "a controller can be tuned from the frequency response", False,
               "", "differs",
               "Infinite margins mean the loop is far from instability, not that the diagram is useless. Any "
               "gain above 1/0.658 = 1.52 creates a gain crossover (K = 10: phase margin 13 degrees at 4.8 "
               "rad/s, which predicts strong ringing), and a PID that puts the crossover at 8 rad/s with 60 "
               "degrees of phase margin meets the requirement (overshoot 9.6 %, settling 2.5 s).",
               recompute=_course_meets("Frequency response"), cause="method"),
        _claim("prop.s35.figures", "Figures 8-9", "Bode diagrams of the PID and of the lead-lag",
               "figures only", "", "not-checkable",
               "The text does not say which PID and which lead-lag were plotted, and gives no margins."),
    ]


def _pole_placement_claims() -> list[Claim]:
    """Sections 3.6-3.9: PID and lead-lag by pole placement, pole cancellation."""
    return [
        _claim("prop.s36.s_coefficient", "Section 3.6", "s coefficient of s G(s)'s denominator, s(s^2 + 0.632 s + "
               "a0)", 11.31, "1/s^2", "differs",
               "Multiplying the denominator by s gives s^3 + 0.632 s^2 + 9.998 s. 11.31 = 9.998 + 1.3088 is "
               "the denominator of the unity-feedback loop G/(1 + G) (Figure 12): the feedback is counted "
               "twice. Every later step inherits it through P(s) = s^3 + (1.3088 Kd + 0.632) s^2 + "
               "(1.3088 Kp + 11.31) s + 1.3088 Ki.",
               recompute=lambda: _abc()[2], tolerance=Tolerance(abs=0.005), cause="arithmetic"),
        _claim("prop.s36.order", "Section 3.6", "closed-loop order with a PID (number of poles to place)", 3, "",
               "reproduced", "The plant's two poles and the PID's integrator: one pole must be chosen in "
               "addition to two.",
               recompute=lambda: _closed_loop_order(REPORT_PP_PID), tolerance=Tolerance(abs=0)),
        _claim("prop.s36.third_pole_ratio", "Section 3.6", "the added pole -3.3 is 'about 10 times' the existing "
               "ones", 10.0, "", "reproduced",
               "Read as decay rates (real parts): 3.3/0.316 = 10.4. By distance from the origin it is 1.04 "
               "times: -3.3 is as far out as -0.316 +/- j3.146. The target also keeps the plant's own poles "
               "(zeta = 0.1) as closed-loop poles, which only works because the PID's zeros then cancel them "
               "(see prop.s36.kp and Section 3.7).",
               recompute=lambda: 3.3 / abs(np.roots([1.0, _abc()[1], _abc()[2]])[0].real),
               tolerance=Tolerance(rel=0.1)),
        _claim("prop.s36.q2", "Section 3.6", "q2 of (s^2 + 0.632 s + 9.998)(s + 3.3)", 3.932, "1/s",
               "reproduced", "0.632 + 3.3.", recompute=lambda: _q_coefficients()[0],
               tolerance=Tolerance(abs=0.0005)),
        _claim("prop.s36.q1", "Section 3.6", "q1 of (s^2 + 0.632 s + 9.998)(s + 3.3)", 12.0836, "1/s^2",
               "reproduced", "9.998 + 0.632 x 3.3.", recompute=lambda: _q_coefficients()[1],
               tolerance=Tolerance(abs=0.00005)),
        _claim("prop.s36.q0", "Section 3.6", "q0 of (s^2 + 0.632 s + 9.998)(s + 3.3)", 32.993, "1/s^3",
               "reproduced", "9.998 x 3.3 = 32.9934.", recompute=lambda: _q_coefficients()[2],
               tolerance=Tolerance(abs=0.0005)),
        _claim("prop.s36.kd", "Section 3.6", "derivative gain Kd", 2.521, "V s/rad", "reproduced",
               "(3.932 - 0.632)/1.3088 = 2.5214; the s^2 coefficient is not affected by the 11.31.",
               recompute=lambda: _pp_correct()[0], tolerance=Tolerance(abs=0.0005)),
        _claim("prop.s36.kp_own_equation", "Section 3.6", "Kp from the report's own equation "
               "12.0836 = 1.3088 Kp + 11.31", 0.591, "V/rad", "reproduced",
               "(12.0836 - 11.31)/1.3088 = 0.5911: the last step is right, given its equation.",
               recompute=lambda: (12.0836 - 11.31) / _abc()[0], tolerance=Tolerance(abs=0.0005)),
        _claim("prop.s36.kp", "Section 3.6", "proportional gain Kp", 0.591, "V/rad", "differs",
               "With the correct s coefficient, 12.0836 = 1.3088 Kp + 9.998 gives Kp = 1.5935. Then "
               "Kd s^2 + Kp s + Ki = 2.5214 (s^2 + 0.632 s + 9.998): the PID's zeros cancel the plant's poles, "
               "the loop is 3.3/s and the closed loop 3.3/(s + 3.3), without overshoot, settling in 1.19 s.",
               recompute=lambda: _pp_correct()[1], tolerance=Tolerance(abs=0.0005), cause="arithmetic"),
        _claim("prop.s36.ki", "Section 3.6", "integral gain Ki", 25.208, "V/(rad s)", "reproduced",
               "32.9934/1.3088 = 25.2089; the report truncates (rounding gives 25.209).",
               recompute=lambda: _pp_correct()[2], tolerance=Tolerance(abs=0.001)),
        _claim("prop.s37.plant", "Section 3.7", "the plant's poles and zeros", "stable, 0 zeros, two complex poles",
               "", "reproduced", "G(s) has no finite zeros and the poles -0.316 +/- j3.146.",
               recompute=_plant_description),
        _claim("prop.s37.cancellation_useless", "Section 3.7", "pole cancellation is of no use for this plant",
               False, "", "differs",
               "A PID with zeros on the plant's poles, C(s) = Kd (s^2 + 0.632 s + 9.998)/s, leaves the loop "
               "1.3088 Kd/s: a first-order closed loop whose speed Kd sets. With the closed-loop pole at -2 it "
               "settles in 1.96 s without overshoot; the corrected Section 3.6 design is exactly this with the "
               "pole at -3.3. Caveat: the cancelled poles (zeta = 0.1) still ring in the response to a torque "
               "disturbance.", recompute=_course_meets("Pole cancellation"), cause="method"),
        _claim("prop.s37.lead_lag_order", "Section 3.7", "closed-loop order with the lead-lag", 4, "",
               "reproduced", "Two plant poles and two controller poles.",
               recompute=lambda: _closed_loop_order(REPORT_LEAD_LAG), tolerance=Tolerance(abs=0)),
        _claim("prop.s38.unattainable", "Section 3.8", "a lead-lag can meet the requirement", False, "",
               "differs",
               "The lead-lag K (s+z1)(s+z2)/((s+0.6)(s+p2)) placed by pole placement on the requirement's "
               "dominant poles meets it (overshoot 14 %, settling 1.6 s, steady-state error 0.11: no "
               "integrator). The report's own Section 4.4 also reports a lead-lag that meets it.",
               recompute=_course_meets("Lead-lag by pole placement"), cause="method"),
        _claim("prop.s38.overshoot_above_50", "Section 3.8", "overshoot and error of the rltool lead-lag attempts",
               "> 50 %", "%", "not-checkable", "The attempted controllers are not printed."),
        _claim("prop.s39.s_coefficient", "Section 3.9", "constant term of the plant polynomial in Gmf(s)", 11.31,
               "1/s^2", "differs", "The same slip as in Section 3.6: the plant's denominator is "
               "s^2 + 0.632 s + 9.998; 11.31 is that of G/(1 + G).",
               recompute=lambda: _abc()[2], tolerance=Tolerance(abs=0.005), cause="arithmetic"),
        _claim("prop.s39.gmf", "Section 3.9", "closed loop with the lead-lag, Gmf(s)",
               "1.3088 K (s+z1)(s+z2) / (1.3088 (s+z1)(s+z2) + (s^2 + 0.632 s + 11.31)(s+p1)(s+p2))", "",
               "differs", "C G/(1 + C G) has 1.3088 K (s+z1)(s+z2) in the denominator too: the gain K is "
               "missing there (besides the 11.31). With K = 10 that changes the characteristic polynomial "
               "completely.",
               recompute=lambda: "1.3088 K (s+z1)(s+z2) / (1.3088 K (s+z1)(s+z2) + (s^2 + 0.632 s + 9.998)"
                                 "(s+p1)(s+p2))",
               compare=lambda _p, _r: _printed_gmf_gain_only(), cause="typo"),
        _claim("prop.s39.design", "Section 3.9", "lead-lag chosen by trial: K, z1, z2, p1, p2",
               [10.0, 9.0, 4.0, 0.6, 10.0], "", "not-checkable",
               "Design choices found by trial in MATLAB, not solved from equations; there is nothing to "
               "recompute. What they do on G(s) is checked in prop.s44.*."),
    ]


def _state_feedback_claims() -> list[Claim]:
    """Section 3.10: state-feedback regulator."""
    def mc_printed_plant() -> list[list[float]]:
        A, B, _ = companion_form(_G())
        return controllability_matrix(A, B).tolist()

    def a_printed_plant() -> list[list[float]]:
        A, _, _ = companion_form(_G())
        return A.tolist()

    def k_s310() -> np.ndarray:
        A = np.array([[0.0, 1.0], [-S310_A0, -S310_A1]])
        B = np.array([[0.0], [S310_B]])
        return ackermann(A, B, _s310_new_poles())

    def k_printed_plant() -> list[float]:
        A, B, _ = companion_form(_G())
        return ackermann(A, B, np.roots([1.0, 3.5, 249.9])).tolist()

    return [
        _claim("prop.s310.open_loop_poles", "Section 3.10", "open-loop poles", [complex(-0.35, 3.14),
               complex(-0.35, -3.14)], "1/s", "differs",
               "G(s)'s poles are -0.316 +/- j3.146. -0.35 +/- j3.14 are the roots of s^2 + 0.7 s + 9.998, "
               "i.e. of c/J = 0.00349/0.00498 = 0.701 from the printed c and J (prop.s31.c), a third value "
               "besides Eq. (9)'s 0.719 and G(s)'s 0.632.",
               recompute=lambda: _sorted_poles(np.roots([1.0, _abc()[1], _abc()[2]])),
               tolerance=Tolerance(abs=0.01), cause="inconsistent-data"),
        _claim("prop.s310.pa_a1", "Section 3.10", "a1 of the open-loop polynomial p_a = s^2 + 0.7 s + 9.998", 0.7,
               "1/s", "differs", "G(s) has 0.632. The rest of Section 3.10 uses 0.7 (and b = 1.309), so its "
               "gains are computed for a slightly different plant; prop.s310.k_on_printed_plant shows what "
               "that changes.", recompute=lambda: _abc()[1], tolerance=Tolerance(abs=0.005),
               cause="inconsistent-data"),
        _claim("prop.s310.a", "Section 3.10", "state matrix A", [[0.0, -9.998], [1.0, -0.7]], "", "differs",
               "Section 3.2's A for x = [theta, theta'] is [[0, 1], [-9.998, -0.632]]. The printed matrix is "
               "its transpose (the observable canonical form), with 0.7. The controllability matrix printed "
               "next is computed with Section 3.2's form, not with this A.",
               recompute=a_printed_plant, tolerance=Tolerance(abs=0.005), cause="inconsistent-data"),
        _claim("prop.s310.mc_formula", "Section 3.10", "definition of the controllability matrix", "[A; AB]", "",
               "differs", "The controllability matrix is [B, AB] (columns B and AB); the printed numbers are "
               "those of [B, AB].", recompute=lambda: "[B, AB]", cause="typo"),
        _claim("prop.s310.mc", "Section 3.10", "controllability matrix", [[0.0, 1.309], [1.309, -0.91]], "",
               "differs", "[B, AB] for G(s) is [[0, 1.3088], [1.3088, -0.8272]]. The printed -0.91 is "
               "-0.7 x 1.309 = -0.916 (truncated): Section 3.2's form with Section 3.10's a1 = 0.7.",
               recompute=mc_printed_plant, tolerance=Tolerance(abs=0.01), cause="inconsistent-data"),
        _claim("prop.s310.det_mc", "Section 3.10", "determinant of the controllability matrix", -1.71, "",
               "reproduced", "det [B, AB] = -b^2 = -1.3088^2 = -1.713, whatever a1 is.",
               recompute=lambda: float(np.linalg.det(np.array(mc_printed_plant()))),
               tolerance=Tolerance(abs=0.005)),
        _claim("prop.s310.controllable", "Section 3.10", "the system is controllable", True, "", "reproduced",
               "det Mc != 0.", recompute=lambda: bool(abs(np.linalg.det(np.array(mc_printed_plant()))) > 1e-9)),
        _claim("prop.s310.factor_five", "Section 3.10", "new poles five times farther from the origin", 5.0, "",
               "reproduced", "|-1.58 + j15.7| / |-0.35 + j3.14| = 4.99. Scaling poles radially keeps their "
               "damping ratio (zeta = 0.11): the design makes the loop faster, not better damped.",
               recompute=lambda: abs(complex(-1.58, 15.7)) / abs(_s310_open_loop_poles()[0]),
               tolerance=Tolerance(rel=0.01)),
        _claim("prop.s310.new_poles", "Section 3.10", "new closed-loop poles", [complex(-1.58, 15.7),
               complex(-1.58, -15.7)], "1/s", "differs",
               "Five times -0.35 +/- j3.1425 is -1.75 +/- j15.71, which is what the next lines use (b1 = 3.5, "
               "and 249.86 = 1.75^2 + 15.71^2). -1.58 is five times G(s)'s -0.316.",
               recompute=lambda: _sorted_poles(_s310_new_poles()), tolerance=Tolerance(abs=0.05),
               cause="inconsistent-data"),
        _claim("prop.s310.b1", "Section 3.10", "b1 of the desired polynomial p_f", 3.5, "1/s", "reproduced",
               "2 x 1.75 = 3.5 (with the printed -1.58 it would be 3.16; see prop.s310.new_poles).",
               recompute=lambda: float(np.real(np.poly(_s310_new_poles()))[1]), tolerance=Tolerance(abs=0.005)),
        _claim("prop.s310.b0", "Section 3.10", "b0 of the desired polynomial p_f", 249.9, "1/s^2", "reproduced",
               "|5 p|^2 = 25 x 9.998 = 249.95; printed truncated.",
               recompute=lambda: float(np.real(np.poly(_s310_new_poles()))[2]), tolerance=Tolerance(abs=0.1)),
        _claim("prop.s310.pnf", "Section 3.10", "closed-loop polynomial with u = -K x",
               "s^2 + (0.7 + 1.309 k1) s + 9.998 + 1.309 k2", "", "differs",
               "For x = [theta, theta'], det(sI - A + B K) = s^2 + (0.7 + 1.309 k2) s + 9.998 + 1.309 k1: k1 "
               "(on the angle) sets the constant term, k2 (on the rate) the s term. The printed polynomial "
               "swaps them, but the gains below are computed the right way round.",
               recompute=lambda: "s^2 + (0.7 + 1.309 k2) s + 9.998 + 1.309 k1",
               compare=lambda _p, _r: _pnf_matches(), cause="typo"),
        _claim("prop.s310.k1", "Section 3.10", "state-feedback gain k1 (on the angle)", 183.24, "V/rad",
               "reproduced", "(249.95 - 9.998)/1.309 = 183.31 (Ackermann, equal to control.acker); the printed "
               "249.86 = 1.75^2 + 15.71^2 uses the rounded pole, a 0.04 % difference.",
               recompute=lambda: float(k_s310()[0]), tolerance=Tolerance(rel=0.001)),
        _claim("prop.s310.k2", "Section 3.10", "state-feedback gain k2 (on the rate)", 2.14, "V s/rad",
               "reproduced", "(3.5 - 0.7)/1.309 = 2.139.",
               recompute=lambda: float(k_s310()[1]), tolerance=Tolerance(abs=0.005)),
        _claim("prop.s310.k_on_printed_plant", "Section 3.10", "the gains for p_f = s^2 + 3.5 s + 249.9 on G(s)",
               [183.24, 2.14], "", "differs",
               "On G(s) (0.632, 1.3088) the same target needs K = [183.30, 2.191]: k2 is 2.4 % low because "
               "0.7 was used for 0.632. The loop with the printed gains has s^2 + 3.433 s + 249.82, "
               "damping 0.109 instead of 0.111: a small effect.",
               recompute=k_printed_plant, tolerance=Tolerance(rel=0.005), cause="inconsistent-data"),
    ]


def _results_claims() -> list[Claim]:
    """Section 4: each reported result, recomputed on G(s) with the printed controller."""
    def unstable_note(what: str) -> str:
        return (f"With K = 10, z = (9, 4), p = (0.6, 10) the closed loop on G(s) is unstable (poles "
                f"+0.43 +/- j4.95, also on the 0.7 and 0.719 variants of the plant; the loop is stable only "
                f"for K below 2.19). {what}")

    return [
        _claim("prop.s41.overshoot", "Section 4.1", "overshoot of the rltool PID (Figure 10)", 5.7, "%",
               "not-checkable", "The controller is not printed (prop.s34.gains)."),
        _claim("prop.s41.settling", "Section 4.1", "settling time of the rltool PID (Figure 10)", 2.98, "s",
               "not-checkable", "The controller is not printed (prop.s34.gains)."),
        _claim("prop.s41.meets", "Section 4.1", "the rltool PID meets the requirement", True, "", "reproduced",
               "5.7 % < 40 % and 2.98 s <= 4 s: the report's numbers are consistent with its conclusion.",
               recompute=lambda: bool(5.7 < REQUIREMENT.max_overshoot_pct
                                      and 2.98 <= REQUIREMENT.max_settling_time)),
        _claim("prop.s42.open_loop_overshoot", "Section 4.2", "overshoot of the open-loop step response "
               "(Figure 11)", 70.4, "%", "differs",
               "G(s) as printed (zeta = 0.632/(2 x 3.162) = 0.0999) overshoots its final value by 72.9 %. "
               "70.4 % is what c/J = 0.701 from the printed c and J gives (zeta = 0.1108; the same a1 as "
               "Section 3.10's 0.7): Figure 11 was drawn for a plant other than G(s).",
               recompute=_overshoot("open-loop"), tolerance=Tolerance(abs=0.05), cause="inconsistent-data"),
        _claim("prop.s42.unity_feedback", "Section 4.2", "unity feedback without a controller is "
               "unsatisfactory (Figure 12)", False, "", "reproduced",
               "G/(1 + G) overshoots its final value 0.116 by 74 % and settles in 12 s.",
               recompute=_meets("unity")),
        _claim("prop.s42.pi_overshoot", "Section 4.2", "overshoot with the ZN PI (Figure 13)", 30.0, "%",
               "differs",
               "With 7.47 + 0.14/s the closed loop has poles -0.31 +/- j4.44 and -0.0093: the response rings "
               "around 0.49, then creeps up to 1 without ever passing it (0 % overshoot). The report's number "
               "must come from a different loop (Figure 6 contains conversion gains whose values are not "
               "given, prop.s33.degree_to_volt).",
               recompute=_overshoot("zn"), tolerance=Tolerance(abs=5.0), cause="inconsistent-data"),
        _claim("prop.s42.pi_settling", "Section 4.2", "settling time with the ZN PI (Figure 13)", 0.14, "s",
               "differs",
               "The slow pole at -0.0093 (from Ki = 0.14) makes the 2 % settling time about 350 s. Even the "
               "fast oscillation (decay rate 0.31 1/s) needs about 13 s; 0.14 s is impossible for this loop "
               "and happens to equal the printed integral coefficient.",
               recompute=_settling("zn"), tolerance=SIMULATED, cause="inconsistent-data"),
        _claim("prop.s42.pi_zero_error", "Section 4.2", "with the PI the output reaches the reference", True, "",
               "reproduced", "The integrator makes the final value exactly 1 (after several minutes).",
               recompute=lambda: bool(abs(_report_loop_metrics("zn").steady_state_error) < 1e-9)),
        _claim("prop.s42.meets", "Section 4.2", "the ZN PI meets the requirement", True, "", "differs",
               "Settling takes about 350 s, not within 4 s (prop.s42.pi_settling).",
               recompute=_meets("zn"), cause="inconsistent-data"),
        _claim("prop.s43.gains", "Section 4.3", "pole-placement gains Kd, Kp, Ki (repeated from Section 3.6)",
               [2.521, 0.591, 25.208], "", "differs", "Kp inherits Section 3.6's 11.31 (prop.s36.kp): it "
               "should be 1.5935.", recompute=lambda: list(_pp_correct()), tolerance=Tolerance(abs=0.001),
               cause="arithmetic"),
        _claim("prop.s43.overshoot", "Section 4.3", "overshoot with the pole-placement PID (Figure 14)", 4.84, "%",
               "differs",
               "With the printed gains (Kp = 0.591) the zeros no longer cancel the plant's poles; the closed "
               "loop has -3.53 and -0.20 +/- j3.05, and overshoots by 4.46 %, 8 % less than printed. The "
               "reference of 45 changes nothing (linear loop). No variant of the report's plant (0.632, 0.7, "
               "0.719, 11.31) gives 4.84 %.",
               recompute=_overshoot("pp"), tolerance=SIMULATED, cause="inconsistent-data"),
        _claim("prop.s43.settling", "Section 4.3", "settling time with the pole-placement PID (Figure 14)", 3.97,
               "s", "differs",
               "The lightly damped pair -0.20 +/- j3.05 keeps the response outside the 2 % band until 5.73 s.",
               recompute=_settling("pp"), tolerance=SIMULATED, cause="inconsistent-data"),
        _claim("prop.s43.meets", "Section 4.3", "the pole-placement PID meets the requirement", True, "",
               "differs", "5.73 s > 4 s. With the correct Kp = 1.5935 it settles in 1.19 s without overshoot.",
               recompute=_meets("pp"), cause="inconsistent-data"),
        _claim("prop.s44.section_reference", "Section 4.4", "section where the lead-lag design is described",
               "3.10", "", "differs", "The lead-lag by pole placement is Section 3.9; 3.10 is state feedback.",
               recompute=lambda: "3.9", cause="typo"),
        _claim("prop.s44.design", "Section 4.4", "lead-lag zeros and poles z1, z2, p1, p2", [9.0, 4.0, 0.6, 10.0],
               "", "reproduced", "The same as Section 3.9.",
               recompute=lambda: [*REPORT_LEAD_LAG.zeros, *REPORT_LEAD_LAG.poles],
               tolerance=Tolerance(abs=0.0)),
        _claim("prop.s44.overshoot", "Section 4.4", "overshoot with the lead-lag (Figure 15)", 1.04, "%",
               "differs", unstable_note("An unstable loop has no overshoot to measure (recomputed: nan)."),
               recompute=_overshoot("ll"), tolerance=SIMULATED, cause="inconsistent-data"),
        _claim("prop.s44.settling", "Section 4.4", "settling time with the lead-lag (Figure 15)", 0.87, "s",
               "differs", unstable_note("It never settles (recomputed: nan)."),
               recompute=_settling("ll"), tolerance=SIMULATED, cause="inconsistent-data"),
        _claim("prop.s44.steady_state_error", "Section 4.4", "steady-state error with the lead-lag", 0.1, "",
               "differs", unstable_note("1/(1 + L(0)) = 1/(1 + 7.854) = 0.113 would be the error if the "
               "loop were stable, which suggests the 0.1 was read off a stable loop with the same DC gain."),
               recompute=lambda: (lambda m: m.steady_state_error if m.stable else math.nan)(
                   _report_loop_metrics("ll")),
               tolerance=Tolerance(abs=0.05), cause="inconsistent-data"),
        _claim("prop.s44.meets", "Section 4.4", "the lead-lag meets the requirement", True, "", "differs",
               unstable_note(""), recompute=_meets("ll"), cause="inconsistent-data"),
        _claim("prop.s45.overshoot", "Section 4.5", "overshoot with the state-feedback regulator (Figure 17)",
               37.5, "%", "differs",
               "u = r - K x with K = [183.24, 2.14] gives the closed loop 1.3088/(s^2 + 3.433 s + 249.82): two "
               "poles, no zero, zeta = 0.109, so the overshoot is exp(-pi zeta/sqrt(1 - zeta^2)) = 71 % "
               "whatever the amplitude. 37.5 % would need zeta = 0.30.",
               recompute=_overshoot("sf"), tolerance=SIMULATED, cause="inconsistent-data"),
        _claim("prop.s45.settling", "Section 4.5", "settling time with the state-feedback regulator (Figure 17)",
               1.57, "s", "differs", "The decay rate 1.72 1/s gives 2.23 s to enter the 2 % band.",
               recompute=_settling("sf"), tolerance=SIMULATED, cause="inconsistent-data"),
        _claim("prop.s45.tracks", "Section 4.5", "the regulator's output follows the reference", False, "",
               "reproduced", "Without a reference gain or integrator the final value is 1.3088/249.82 = 0.0052 "
               "of the reference. A gain Nbar = 190.9 in front of r, or an integrator, fixes it.",
               recompute=lambda: bool(_report_loop_metrics("sf").tracks_reference)),
        _claim("prop.s45.meets", "Section 4.5", "the regulator meets the requirement", False, "", "reproduced",
               "It does not: 71 % overshoot (the report's own 37.5 % would have passed the 40 % limit).",
               recompute=_meets("sf")),
    ]


def claims() -> list[Claim]:
    """Every claim of teles2019 Sections 3.1-4.5 not already in :mod:`coursekit.claimsets.parameters`."""
    return (_model_claims() + _zn_claims() + _frequency_and_rl_claims() + _pole_placement_claims()
            + _state_feedback_claims() + _results_claims())
