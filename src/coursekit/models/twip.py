"""The two-wheeled inverted pendulum of cintra2021, derived step by step in SymPy.

Chapter 4 of the thesis derives the model by hand. This module redoes every
step by computer and keeps, for each numbered equation ``N`` of Chapter 4:

* ``PUBLISHED[N]``: the equation exactly as printed, transcribed into SymPy;
* ``STEPS[N]``: how equation ``N`` is obtained from the equations before it
  (a Python function taking a mapping ``number -> equation``), or, for a first
  principle (a free-body diagram, a definition), built from the physics.

Running every step on *our* results gives the course's derivation
(:func:`derivation`); running step ``N`` on the *printed* predecessors tells
whether the printed ``N`` follows from what the thesis wrote before it
(:func:`follows_from_printed`). Both checks are exact: an equation is compared
with :func:`coursekit.models.symbolic.equivalent`, never by eye.

Conventions (those of the thesis, inferred from its Eqs. (28)-(33)): ``x`` to
the right; the tilt ``theta_p`` from the upward vertical, positive when the
chassis leans towards ``+x`` (clockwise in the thesis's figure); the wheel angle
``theta_r`` positive clockwise, so rolling without slip is ``x = R theta_r``.
Torques are clockwise-positive. ``H_D``, ``H_E`` (``P_D``, ``P_E``) are the
horizontal (vertical) forces that each wheel's axle exerts on the chassis; by
Newton's third law the chassis pushes each wheel with the opposite force.

The input question (issue: what does a stepper impose?): a stepper motor turns
its rotor by a fixed angle per pulse *relative to its stator*, and the stator is
bolted to the chassis. So the hardware imposes the wheel's rotation relative to
the chassis, ``phi = theta_r - theta_p``. The thesis's transfer function (61)
takes the absolute wheel rate ``theta_r'`` as the input. Both are available:
``input_reference="ground"`` (the thesis's assumption) or ``"chassis"`` (what
the hardware imposes).

This module is over 500 lines because the printed transcriptions
(:data:`PUBLISHED`), the derivation steps (:data:`STEPS`) and the models built
from them (:func:`transfer_function`, :func:`equations_of_motion`) are written
in one SymPy vocabulary (the symbols defined at the top) for Chapter 4's
Eqs. (5)-(61), and chapters 2-4 read them as one module; splitting it
would separate each printed equation from the symbols and the step it is
checked against.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import sympy as sp

from coursekit.models.diskcache import disk_cached
from coursekit.models.symbolic import equivalent, laplace_of_equation, residual
from coursekit.params import TwoWheeledPendulumParams
from coursekit.sources import cintra2021

__all__ = [
    "CHAPTER4_NUMBERS",
    "Form",
    "InputQuantity",
    "InputReference",
    "PUBLISHED",
    "STEPS",
    "StepCheck",
    "check_all",
    "derivation",
    "follows_from_printed",
    "nonlinear_accelerations",
    "numeric_values",
    "transfer_function",
]

Form = Literal["published", "corrected"]
InputReference = Literal["ground", "chassis"]
InputQuantity = Literal["wheel-rate", "displacement-rate"]

# --------------------------------------------------------------------------------------
# Symbols
# --------------------------------------------------------------------------------------
t = sp.Symbol("t", real=True)
s = sp.Symbol("s")

g, m_p, m_r, R, l, J_p, J_r = sp.symbols("g m_p m_r R l J_p J_r", positive=True)
PARAMETERS = (g, m_p, m_r, R, l, J_p, J_r)

x = sp.Function("x", real=True)(t)
theta = sp.Function("theta_p", real=True)(t)
theta_r = sp.Function("theta_r", real=True)(t)
phi = sp.Function("phi", real=True)(t)  # wheel angle relative to the chassis
T_r = sp.Function("T_r", real=True)(t)

H_D, H_E, P_D, P_E, H_fD, H_fE, C_D, C_E = sp.symbols("H_D H_E P_D P_E H_fD H_fE C_D C_E", real=True)
FORCES = (H_D, H_E, P_D, P_E, H_fD, H_fE, C_D, C_E)

# pendulum centre of mass
x_g = sp.Function("x_g", real=True)(t)
y_g = sp.Function("y_g", real=True)(t)

# compact constants of Eqs. (50)-(54)
A_, B_, C_, D_, E_ = sp.symbols("A_c B_c C_c D_c E_c", positive=True)
COMPACT_LATEX = {A_: r"\mathbb{A}", B_: r"\mathbb{B}", C_: r"\mathbb{C}", D_: r"\mathbb{D}", E_: r"\mathbb{E}"}
COMPACT_DEFINITIONS: dict[sp.Symbol, sp.Expr] = {
    A_: J_p + m_p * l**2,
    B_: m_p * g * l,
    C_: m_p * l,
    D_: m_p * R + 2 * m_r * R + 2 * J_r / R,
    E_: m_p * l * R,
}

# Laplace transforms
Theta, X, Theta_r, Phi, T_s = sp.symbols("Theta_p X Theta_r Phi T_rs")

# DC-motor symbols (Section 4.1)
T_m, k_t, I_a, V_b, k_b, V_a, R_a, L_a, N_g, N_rpm = sp.symbols(
    "T_m k_t I_a V_b k_b V_a R_a L_a N_g N", real=True)
theta_m = sp.Function("theta_m", real=True)(t)
I_a_t = sp.Function("I_a", real=True)(t)
T_stall, I_stall, I_noload = sp.symbols("T_r_bloq I_a_bloq I_a_vazio", real=True)
theta_step, f_con, PPR = sp.symbols("theta_passo f_con PPR", real=True)
#: Eq. (18)'s step angle of the stepper, 1.8 degrees, as an exact rational (9/5).
_STEP_ANGLE_DEG = sp.Rational(cintra2021.EQ18_STEP_ANGLE.text)

UNKNOWNS: tuple[sp.Basic, ...] = (
    t, x, theta, theta_r, phi, T_r, x_g, y_g, *FORCES, Theta, X, Theta_r, Phi, T_s, s,
    T_m, I_a, V_b, V_a, theta_m, I_a_t, T_stall, I_stall, I_noload, f_con, N_rpm, PPR,
)

def D1(f: sp.Expr) -> sp.Expr:
    return f.diff(t)


def D2(f: sp.Expr) -> sp.Expr:
    return f.diff(t, 2)


def _cw_torque(r: tuple[sp.Expr, sp.Expr], force: tuple[sp.Expr, sp.Expr]) -> sp.Expr:
    """Clockwise torque of a planar force applied at offset ``r`` (x right, y up)."""
    counter_clockwise = r[0] * force[1] - r[1] * force[0]
    return -counter_clockwise


def _solve_for(eq: sp.Eq, target: sp.Expr) -> sp.Eq:
    sol = sp.solve(eq, target, dict=True)
    if len(sol) != 1:
        raise ValueError(f"cannot solve {eq} uniquely for {target}")
    return sp.Eq(target, sp.cancel(sol[0][target]))


def _eq(lhs: sp.Expr, rhs: sp.Expr) -> sp.Eq:
    return sp.Eq(lhs, rhs, evaluate=False)


# --------------------------------------------------------------------------------------
# The printed equations of Chapter 4 (cintra2021), transcribed without correction.
# Primes in the thesis are time derivatives. The transcription keeps each printed
# form: signs, factors and groupings as printed.
# --------------------------------------------------------------------------------------
_SUM_H = H_D + H_E
_SUM_P = P_D + P_E
_SUM_C = C_D + C_E
_WHEEL_MASS = m_r + J_r / R**2
_TOTAL_MASS = m_p + 2 * m_r + 2 * J_r / R**2

PUBLISHED: dict[int, sp.Eq] = {
    5: _eq(T_m, k_t * I_a),
    6: _eq(V_b, k_b * D1(theta_m)),
    7: _eq(V_a, R_a * I_a_t + L_a * D1(I_a_t) + k_b * D1(theta_m)),
    8: _eq(V_a, R_a * I_a + k_b * D1(theta_m)),
    9: _eq(T_m, k_t / R_a * V_a - k_t * k_b / R_a * D1(theta_m)),
    10: _eq(sp.Symbol("T_r_motor"), N_g * T_m),
    11: _eq(sp.Symbol("T_r_motor"), N_g * k_t / R_a * V_a - N_g * k_t * k_b / R_a * D1(theta_m)),
    12: _eq(k_t, T_stall / (N_g * I_stall)),
    13: _eq(V_b, N_rpm * 60 / (2 * sp.pi) * k_b),
    14: _eq(k_b, (V_a - R_a * I_noload) * 60 / (2 * sp.pi * N_g * N_rpm)),
    15: _eq(D1(x), N_g * D1(theta_m) * R),
    16: _eq(D1(theta_m), D1(x) / (R * N_g)),
    17: _eq(sp.Symbol("T_r_motor"), N_g * k_t / R_a * V_a - k_t * k_b / (R_a * R) * D1(x)),
    18: _eq(PPR, sp.Integer(360) / _STEP_ANGLE_DEG),
    19: _eq(D1(theta_r), theta_step * f_con),
    20: _eq(m_r * D2(x), H_fD - H_D),
    21: _eq(J_r * D2(theta_r), C_D - H_fD * R),
    22: _eq(H_fD, C_D / R - J_r / R * D2(theta_r)),
    23: _eq(m_r * D2(x), C_D / R - J_r / R * D2(theta_r) - H_D),
    24: _eq(D2(theta_r), D2(x) / R),
    25: _eq(_WHEEL_MASS * D2(x), C_D / R - H_D),
    26: _eq(_WHEEL_MASS * D2(x), C_E / R - H_E),
    27: _eq(2 * _WHEEL_MASS * D2(x), _SUM_C / R - _SUM_H),
    28: _eq(x_g, x + l * sp.sin(theta)),
    29: _eq(y_g, l * sp.cos(theta)),
    30: _eq(D1(x_g), D1(x) + l * D1(theta) * sp.cos(theta)),
    31: _eq(D1(y_g), -l * D1(theta) * sp.sin(theta)),
    32: _eq(D2(x_g), D2(x) + l * D2(theta) * sp.cos(theta) - l * D1(theta) ** 2 * sp.sin(theta)),
    33: _eq(D2(y_g), -l * D2(theta) * sp.sin(theta) - l * D1(theta) ** 2 * sp.cos(theta)),
    34: _eq(_SUM_H, m_p * D2(x_g)),
    35: _eq(_SUM_H, m_p * D2(x) + m_p * l * D2(theta) * sp.cos(theta)
            - m_p * l * D1(theta) ** 2 * sp.sin(theta)),
    36: _eq(m_p * D2(y_g), _SUM_P - m_p * g),
    37: _eq(_SUM_P, m_p * g - m_p * l * D2(theta) * sp.sin(theta) - m_p * l * D1(theta) ** 2 * sp.cos(theta)),
    39: _eq(J_p * D2(theta), _SUM_P * l * sp.sin(theta) - _SUM_H * l * sp.cos(theta) - _SUM_C),
    40: _eq((J_p + m_p * l**2) * D2(theta),
            m_p * g * l * sp.sin(theta) - m_p * l * sp.cos(theta) * D2(x) - _SUM_C),
    41: _eq(_TOTAL_MASS * D2(x),
            -m_p * l * sp.cos(theta) * D2(theta) - m_p * l * sp.sin(theta) * D1(theta) ** 2 + _SUM_C / R),
    42: _eq(_SUM_C, 2 * T_r),
    43: _eq((J_p + m_p * l**2) * D2(theta),
            m_p * l * g * sp.sin(theta) - m_p * l * sp.cos(theta) * D2(x) - 2 * T_r),
    44: _eq(_TOTAL_MASS * D2(x),
            -m_p * l * sp.cos(theta) * D2(theta) - m_p * l * sp.sin(theta) * D1(theta) ** 2 + 2 / R * T_r),
    48: _eq((J_p + m_p * l**2) * D2(theta), m_p * l * g * theta - m_p * l * D2(x) - 2 * T_r),
    49: _eq(_TOTAL_MASS * D2(x), -m_p * l * D2(theta) + 2 / R * T_r),
    55: _eq(A_ * D2(theta), B_ * theta - C_ * D2(x) - 2 * T_r),
    56: _eq(D_ * D2(x), -E_ * D2(theta) + 2 * T_r),
    57: _eq(A_ * s**2 * Theta, B_ * Theta - C_ * s**2 * X - 2 * T_s),
    58: _eq(D_ * s**2 * X, E_ * s**2 * Theta + 2 * T_s),
    59: _eq(s * R * Theta_r, s * X),
    60: _eq(Theta / (s * X), -(C_ + D_) * s / ((A_ - E_) * s**2 - B_)),
    61: _eq(Theta / (s * Theta_r), -(C_ + D_) * R * s / ((A_ - E_) * s**2 - B_)),
}

#: Equations (45)-(47): the small-angle rules, as substitutions.
PUBLISHED_LINEARIZATION_RULES = {"cos": 1, "sin": "theta", "theta_dot_squared": 0}

#: Equation (38) states Euler's law for rotation about the centre of mass and
#: (50)-(54) define constants; they are checked as definitions in :func:`check_all`.
DEFINITIONS = {38: "sum of torques about the centre of mass = J_p theta_p''",
               50: "A", 51: "B", 52: "C", 53: "D", 54: "E"}

CHAPTER4_NUMBERS: tuple[int, ...] = tuple(range(5, 62))

# --------------------------------------------------------------------------------------
# The steps: how each equation follows from those before it, or from first principles.
# --------------------------------------------------------------------------------------
Eqs = Mapping[int, sp.Eq]
Step = Callable[[Eqs], sp.Eq]


def _linearize_expr(expr: sp.Expr) -> sp.Expr:
    """First-order Taylor expansion about the upright rest state.

    Every deviation (``theta``, ``x`` and their derivatives, the torque) is
    scaled by ``eps``; the result is the term of order ``eps`` (plus the order-0
    term, which vanishes at an equilibrium).
    """
    eps = sp.Symbol("epsilon")
    deviations = [D2(theta), D1(theta), theta, D2(x), D1(x), T_r]
    subs = {dev: eps * sp.Symbol(f"_dev{i}") for i, dev in enumerate(deviations)}
    back = {sp.Symbol(f"_dev{i}"): dev for i, dev in enumerate(deviations)}
    scaled = expr.subs(subs)
    lin = sp.series(scaled, eps, 0, 2).removeO()
    return sp.expand(lin.subs(eps, 1).subs(back))


def _principle(builder: Callable[[], sp.Eq]) -> Step:
    def step(_: Eqs) -> sp.Eq:
        return builder()

    step.principle = True  # type: ignore[attr-defined]
    return step


def _time_transfer(eq: sp.Eq) -> sp.Eq:
    return laplace_of_equation(eq, t, s, {theta: Theta, x: X, T_r: T_s, theta_r: Theta_r})


def _ideal_gear_speed() -> sp.Eq:
    # An ideal gearbox transmits power: T_r theta_r' = T_m theta_m'. With T_r = N_g T_m
    # (Eq. (10)) the output turns N_g times slower: theta_m' = N_g theta_r'.
    out_rate = sp.Symbol("omega_out")
    sol = sp.solve(sp.Eq(N_g * T_m * out_rate, T_m * D1(theta_m)), out_rate)[0]
    return sp.Eq(D1(x), R * sol)  # x' = R theta_r' (rolling without slip)


def _stall_kt() -> sp.Eq:
    return _solve_for(sp.Eq(T_stall, N_g * k_t * I_stall), k_t)


def _rpm_to_rad_s(n: sp.Expr) -> sp.Expr:
    return 2 * sp.pi * n / 60


STEPS: dict[int, Step] = {
    # --- DC motor (Section 4.1) ---
    5: _principle(lambda: sp.Eq(T_m, k_t * I_a)),
    6: _principle(lambda: sp.Eq(V_b, k_b * D1(theta_m))),
    7: lambda e: sp.Eq(V_a, R_a * I_a_t + L_a * D1(I_a_t) + e[6].rhs),   # Kirchhoff's voltage law
    8: lambda e: sp.Eq(e[7].lhs, e[7].rhs.subs(L_a, 0).subs(I_a_t, I_a)),
    9: lambda e: sp.Eq(T_m, e[5].rhs.subs(I_a, _solve_for(e[8], I_a).rhs)),
    10: _principle(lambda: sp.Eq(sp.Symbol("T_r_motor"), N_g * T_m)),
    11: lambda e: sp.Eq(e[10].lhs, sp.expand(e[10].rhs.subs(T_m, e[9].rhs))),
    12: _principle(_stall_kt),
    # back-EMF with the speed N in revolutions per minute: theta_m' = 2 pi N / 60
    13: lambda e: sp.Eq(V_b, e[6].rhs.subs(D1(theta_m), _rpm_to_rad_s(N_rpm))),
    # no-load test: Eq. (8) in steady state, N the no-load speed of the output shaft in rpm,
    # so that the motor turns at N_g times that (ideal gearbox)
    14: lambda e: _solve_for(e[8].subs(D1(theta_m), N_g * _rpm_to_rad_s(N_rpm)).subs(I_a, I_noload), k_b),
    15: _principle(_ideal_gear_speed),
    16: lambda e: _solve_for(e[15], D1(theta_m)),
    17: lambda e: sp.Eq(e[11].lhs, sp.expand(e[11].rhs.subs(D1(theta_m), _solve_for(e[15], D1(theta_m)).rhs))),
    18: _principle(lambda: sp.Eq(PPR, sp.Integer(360) / _STEP_ANGLE_DEG)),
    # a stepper advances theta_step per pulse, f_con pulses per second: the rotor's rate
    # *relative to its stator* (see twip.eq19.frame for which body that is)
    19: _principle(lambda: sp.Eq(D1(theta_r), theta_step * f_con)),
    # --- right wheel (Section 4.2.1): free-body diagram ---
    20: _principle(lambda: sp.Eq(m_r * D2(x), H_fD + (-H_D))),  # ground friction +H_fD, chassis -H_D
    21: _principle(lambda: sp.Eq(J_r * D2(theta_r),
                                 C_D + _cw_torque((0, -R), (H_fD, 0)))),  # motor torque, friction at contact
    22: lambda e: _solve_for(e[21], H_fD),
    23: lambda e: sp.Eq(e[20].lhs, e[20].rhs.subs(H_fD, e[22].rhs)),
    24: _principle(lambda: _solve_for(sp.Eq(D2(x), D2(R * theta_r)), D2(theta_r))),  # no slip x = R theta_r
    25: lambda e: _collect_x(e[23].subs(e[24].lhs, e[24].rhs)),
    26: lambda e: e[25].subs({C_D: C_E, H_D: H_E}, simultaneous=True),
    27: lambda e: sp.Eq(e[25].lhs + e[26].lhs, e[25].rhs + e[26].rhs),
    # --- pendulum (Section 4.3) ---
    28: _principle(lambda: sp.Eq(x_g, x + l * sp.sin(theta))),
    29: _principle(lambda: sp.Eq(y_g, l * sp.cos(theta))),
    30: lambda e: sp.Eq(D1(e[28].lhs), D1(e[28].rhs)),
    31: lambda e: sp.Eq(D1(e[29].lhs), D1(e[29].rhs)),
    32: lambda e: sp.Eq(D1(e[30].lhs), D1(e[30].rhs)),
    33: lambda e: sp.Eq(D1(e[31].lhs), D1(e[31].rhs)),
    34: _principle(lambda: sp.Eq(_SUM_H, m_p * D2(x_g))),  # the axles push the chassis with +H
    35: lambda e: sp.Eq(e[34].lhs, sp.expand(e[34].rhs.subs(e[32].lhs, e[32].rhs))),
    36: _principle(lambda: sp.Eq(m_p * D2(y_g), _SUM_P - m_p * g)),
    37: lambda e: sp.Eq(_SUM_P, sp.expand(_solve_for(e[36].subs(e[33].lhs, e[33].rhs), P_D).rhs + P_E)),
    # moments about the centre of mass: the axle forces act at (x, 0), i.e. at
    # (-l sin theta, -l cos theta) from the centre of mass; the motors' stators
    # take the reaction of the wheel torques, -(C_D + C_E)
    39: _principle(lambda: sp.Eq(J_p * D2(theta),
                                 _cw_torque((-l * sp.sin(theta), -l * sp.cos(theta)), (_SUM_H, _SUM_P)) - _SUM_C)),
    # --- combining (Section 4.4) ---
    40: lambda e: _collect_theta(_eliminate(e[39], {_SUM_P: e[37].rhs, _SUM_H: e[35].rhs})),
    41: lambda e: _collect_x(_eliminate(e[27], {_SUM_H: e[35].rhs})),
    42: _principle(lambda: sp.Eq(_SUM_C, 2 * T_r)),
    43: lambda e: _substitute_sum(e[40], e[42]),
    44: lambda e: _substitute_sum(e[41], e[42]),
    # --- linearization (Section 4.5): a first-order Taylor expansion ---
    48: lambda e: sp.Eq(_linearize_expr(e[43].lhs), _linearize_expr(e[43].rhs)),
    49: lambda e: sp.Eq(_linearize_expr(e[44].lhs), _linearize_expr(e[44].rhs)),
    # --- compact form: Eq. (48) as is; Eq. (49) multiplied by R ---
    55: lambda e: _compact(e[48], 1),
    56: lambda e: _compact(e[49], R),
    # --- Laplace transform with zero initial conditions (Section 4.6) ---
    57: lambda e: _time_transfer(e[55]),
    58: lambda e: _time_transfer(e[56]),
    59: lambda e: _time_transfer(sp.Eq(R * D1(theta_r), D1(x))),
    # --- transfer functions (Section 4.7) ---
    # input U = s X: substitute X = U / s, eliminate the torque, solve for Theta / U
    60: lambda e: sp.Eq(Theta / (s * X), _tf_from(e[57], e[58], _U / s)),
    # input U = s Theta_r: X from Eq. (59), then Theta_r = U / s
    61: lambda e: sp.Eq(Theta / (s * Theta_r),
                        _tf_from(e[57], e[58], _solve_for(e[59], X).rhs.subs(Theta_r, _U / s))),
}


def _eliminate(eq: sp.Eq, subs: Mapping[sp.Expr, sp.Expr]) -> sp.Eq:
    """Substitute sums of internal forces (e.g. ``H_D + H_E``) by their expressions."""
    # replace one member of each sum so that SymPy's substitution is exact
    out = eq
    for total, value in subs.items():
        first = total.args[0] if isinstance(total, sp.Add) else total
        rest = total - first
        out = sp.Eq(sp.expand(out.lhs.subs(first, value - rest)), sp.expand(out.rhs.subs(first, value - rest)))
    # sin^2 + cos^2 = 1, applied exactly (trigsimp is slow and not needed here)
    pythagoras = {sp.sin(theta) ** 2: 1 - sp.cos(theta) ** 2}
    return sp.Eq(sp.expand(out.lhs.subs(pythagoras)), sp.expand(out.rhs.subs(pythagoras)))


def _substitute_sum(eq: sp.Eq, definition: sp.Eq) -> sp.Eq:
    """Replace a sum such as ``C_D + C_E`` wherever it occurs, even expanded."""
    total, value = definition.lhs, definition.rhs
    first = total.args[0] if isinstance(total, sp.Add) else total
    rest = total - first
    return sp.Eq(sp.expand(eq.lhs.subs(first, value - rest)), sp.expand(eq.rhs.subs(first, value - rest)))


def _collect_theta(eq: sp.Eq) -> sp.Eq:
    """Put an equation in the form ``(coefficient) theta'' = rest`` as the thesis does."""
    r = sp.expand(eq.lhs - eq.rhs)
    coeff = sp.simplify(r.coeff(D2(theta)))
    rest = sp.expand(-(r - coeff * D2(theta)))
    return sp.Eq(sp.factor(coeff) * D2(theta), rest)


def _collect_x(eq: sp.Eq) -> sp.Eq:
    r = sp.expand(eq.lhs - eq.rhs)
    coeff = sp.simplify(r.coeff(D2(x)))
    rest = sp.expand(-(r - coeff * D2(x)))
    return sp.Eq(sp.expand(coeff) * D2(x), rest)


def _compact(eq: sp.Eq, factor: sp.Expr) -> sp.Eq:
    """Rewrite with the constants of Eqs. (50)-(54), after multiplying by ``factor``."""
    r = sp.expand(factor * residual(eq))
    # express the residual as a combination of the state terms with compact constants
    terms = [D2(theta), theta, D2(x), T_r]
    coeffs = {term: sp.simplify(r.coeff(term)) for term in terms}
    back = {sp.simplify(v): k for k, v in COMPACT_DEFINITIONS.items()}
    back.update({sp.simplify(-v): -k for k, v in COMPACT_DEFINITIONS.items()})
    compact = {term: back.get(c, c) for term, c in coeffs.items()}
    leftover = sp.simplify(r - sum(coeffs[term] * term for term in terms))
    if leftover != 0:
        raise ValueError(f"unexpected terms in linear equation: {leftover}")
    lhs_term = D2(theta) if factor == 1 else D2(x)
    lhs = compact[lhs_term] * lhs_term
    rhs = -sum(compact[term] * term for term in terms if term != lhs_term)
    return sp.Eq(lhs, sp.expand(rhs))


_U = sp.Symbol("U")


def _tf_from(eq57: sp.Eq, eq58: sp.Eq, x_of_u: sp.Expr) -> sp.Expr:
    """Eliminate the torque between the two Laplace equations; return Theta / U."""
    torque = _solve_for(eq58.subs(X, x_of_u), T_s).rhs
    sol = sp.solve(eq57.subs(X, x_of_u).subs(T_s, torque), Theta, dict=True)
    if len(sol) != 1:
        raise ValueError("the Laplace equations do not determine Theta uniquely")
    return sp.factor(sp.simplify(sol[0][Theta] / _U))


# --------------------------------------------------------------------------------------
# Running the derivation
# --------------------------------------------------------------------------------------
@lru_cache(maxsize=1)
@disk_cached
def derivation() -> dict[int, sp.Eq]:
    """Every equation of Chapter 4 as the course derives it, from first principles."""
    out: dict[int, sp.Eq] = {}
    for number in sorted(STEPS):
        out[number] = STEPS[number](out)
    return out


def follows_from_printed(number: int) -> sp.Eq:
    """Step ``number`` applied to the *printed* earlier equations."""
    if number not in STEPS:
        raise ValueError(f"number must be an equation of Chapter 4 with a derivation step, got {number!r}")
    return STEPS[number](PUBLISHED)


@dataclass(frozen=True)
class StepCheck:
    """The two exact checks of one printed equation."""

    number: int
    printed: sp.Eq | None
    from_printed: sp.Eq | None    # step applied to the printed predecessors
    derived: sp.Eq | None         # the course's derivation
    principle: bool               # built from physics/definitions, not from earlier equations
    follows: bool                 # printed == step(printed predecessors)
    correct: bool                 # printed == course derivation

    @property
    def label(self) -> str:
        return f"Eq. ({self.number})"


@lru_cache(maxsize=None)
@disk_cached
def check(number: int) -> StepCheck:
    """Check one printed equation of Chapter 4."""
    if number in DEFINITIONS:
        return StepCheck(number, None, None, None, True, True, True)
    if number in (45, 46, 47):
        # small-angle rules: each is the first-order Taylor term at theta = 0
        return StepCheck(number, None, None, None, True, True, _small_angle_rule_holds(number))
    printed = PUBLISHED[number]
    step = STEPS[number]
    ours = derivation()[number]
    from_printed = step(PUBLISHED)
    principle = getattr(step, "principle", False)
    return StepCheck(
        number=number,
        printed=printed,
        from_printed=from_printed,
        derived=ours,
        principle=principle,
        follows=equivalent(printed, from_printed, UNKNOWNS),
        correct=equivalent(printed, ours, UNKNOWNS),
    )


def _small_angle_rule_holds(number: int) -> bool:
    th = sp.Symbol("vartheta")
    if number == 45:
        return sp.series(sp.cos(th), th, 0, 2).removeO() == 1
    if number == 46:
        return sp.series(sp.sin(th), th, 0, 2).removeO() == th
    # (47): theta'^2 is second order in the deviation, so its linear part is 0
    eps, w = sp.symbols("epsilon w")
    return sp.series((eps * w) ** 2, eps, 0, 2).removeO() == 0


def check_all() -> dict[int, StepCheck]:
    """The checks of every numbered equation (5)-(61) of Chapter 4."""
    return {n: check(n) for n in CHAPTER4_NUMBERS}


# --------------------------------------------------------------------------------------
# Nonlinear and linear models, transfer functions
# --------------------------------------------------------------------------------------
def _pair(form: str, first: int, second: int) -> tuple[sp.Eq, sp.Eq]:
    """Two equations of Chapter 4, as printed or as the course derives them."""
    _check_form(form)
    source = PUBLISHED if form == "published" else derivation()
    return source[first], source[second]


def equations_of_motion(form: Form = "corrected") -> tuple[sp.Eq, sp.Eq]:
    """The nonlinear equations (43), (44): printed or derived."""
    return _pair(form, 43, 44)


@disk_cached
def nonlinear_accelerations(form: Form = "corrected",
                            input_: Literal["torque", "wheel-acceleration"] = "wheel-acceleration"
                            ) -> dict[str, sp.Expr]:
    """Solve Eqs. (43)-(44) for the accelerations.

    With ``input_="wheel-acceleration"`` the cart acceleration ``x''`` is imposed
    (the symbol ``a_x``) and the returned ``theta_pp`` is the tilt acceleration;
    the torque needed is ``T_r``. With ``"torque"`` the torque ``T_r`` is the
    input and both ``x_pp`` and ``theta_pp`` are returned.
    """
    eq43, eq44 = equations_of_motion(form)
    th, w, a_x, torque = sp.symbols("theta omega a_x T")
    plain = {D2(theta): sp.Symbol("theta_pp"), D2(x): sp.Symbol("x_pp"),
             D1(theta): w, theta: th, T_r: torque}

    def to_plain(eq: sp.Eq) -> sp.Eq:
        return sp.Eq(eq.lhs.subs(plain), eq.rhs.subs(plain))

    e1, e2 = to_plain(eq43), to_plain(eq44)
    thpp, xpp = sp.Symbol("theta_pp"), sp.Symbol("x_pp")
    if input_ == "torque":
        sol = sp.solve([e1, e2], [thpp, xpp], dict=True)[0]
        return {"theta_pp": sp.simplify(sol[thpp]), "x_pp": sp.simplify(sol[xpp])}
    if input_ != "wheel-acceleration":
        raise ValueError(f"input_ must be 'torque' or 'wheel-acceleration', got {input_!r}")
    sol = sp.solve([e1.subs(xpp, a_x), e2.subs(xpp, a_x)], [thpp, torque], dict=True)[0]
    return {"theta_pp": sp.simplify(sol[thpp]), "T_r": sp.simplify(sol[torque])}


def _check_form(form: str) -> None:
    if form not in ("published", "corrected"):
        raise ValueError(f"form must be 'published' or 'corrected', got {form!r}")


def laplace_equations(form: Form = "corrected") -> tuple[sp.Eq, sp.Eq]:
    """Eqs. (57), (58): printed or derived (compact constants)."""
    return _pair(form, 57, 58)


@lru_cache(maxsize=None)
@disk_cached
def transfer_function(form: Form = "corrected",
                      input_reference: InputReference = "ground",
                      input_quantity: InputQuantity = "wheel-rate",
                      compact: bool = True) -> sp.Expr:
    """Tilt angle over the input, as a rational function of ``s``.

    ``form``: ``"published"`` eliminates the torque from the printed Eqs. (57)-(58)
    (giving Eqs. (60)-(61)); ``"corrected"`` from the course's derivation.

    ``input_reference``: ``"ground"``, the wheel's rotation rate relative to the
    ground (the thesis's assumption, Eq. (59)); ``"chassis"``, relative to the
    chassis, ``phi' = theta_r' - theta_p'`` (what a stepper bolted to the chassis
    imposes).

    ``input_quantity``: ``"wheel-rate"`` (the transform of the wheel's angular
    rate, ``s Theta_r`` or ``s Phi``; Eq. (61)) or ``"displacement-rate"`` (``s X``;
    Eq. (60)). A chassis-relative displacement rate is ``R phi'``.

    With ``compact=True`` the result is in the constants A..E of Eqs. (50)-(54);
    otherwise in the physical parameters.
    """
    _check_form(form)
    if input_reference not in ("ground", "chassis"):
        raise ValueError(f"input_reference must be 'ground' or 'chassis', got {input_reference!r}")
    if input_quantity not in ("wheel-rate", "displacement-rate"):
        raise ValueError(
            f"input_quantity must be 'wheel-rate' or 'displacement-rate', got {input_quantity!r}")
    eq57, eq58 = laplace_equations(form)
    u = _U  # the input's transform, e.g. U = s Theta_r
    if input_reference == "ground":
        x_of_u = R * u / s if input_quantity == "wheel-rate" else u / s
    else:
        # x = R theta_r = R (phi + theta_p)
        phi_of_u = u / s if input_quantity == "wheel-rate" else u / (R * s)
        x_of_u = R * (phi_of_u + Theta)
    tf = _tf_from(eq57, eq58, x_of_u)
    if not compact:
        tf = sp.factor(sp.simplify(tf.subs(COMPACT_DEFINITIONS)))
    return tf


def numeric_values(params: TwoWheeledPendulumParams | None = None) -> dict[sp.Symbol, float]:
    """Numbers for every symbol: the physical parameters and A..E."""
    p = params or TwoWheeledPendulumParams()
    values: dict[sp.Symbol, float] = {
        g: p.g, m_p: p.m_p, m_r: p.m_r, R: p.R, l: p.l, J_p: p.J_p, J_r: p.J_r,
    }
    for k, expr in COMPACT_DEFINITIONS.items():
        values[k] = float(expr.subs(values))
    return values


def _plain(expr: sp.Basic) -> sp.Basic:
    """Time functions as plain symbols and derivatives as primes: x(t)'' -> x''."""
    reps: dict[sp.Basic, sp.Basic] = {}
    for der in expr.atoms(sp.Derivative):
        f = der.expr
        order = sum(n for _, n in der.variable_count)
        reps[der] = sp.Symbol(f"{f.func.__name__}{chr(39) * order}")
    expr = expr.xreplace(reps)
    reps = {f: sp.Symbol(f.func.__name__) for f in expr.atoms(sp.core.function.AppliedUndef)}
    return expr.xreplace(reps)


def text(eq: sp.Basic) -> str:
    """A compact one-line form for tables: ``m_r*x'' = H_fD - H_D``."""
    plain = _plain(eq)
    names = {A_: "A", B_: "B", C_: "C", D_: "D", E_: "E", T_s: "T_r(s)", Theta: "Theta_p(s)",
             X: "X(s)", Theta_r: "Theta_r(s)"}
    plain = plain.xreplace({k: sp.Symbol(v) for k, v in names.items()})
    if isinstance(plain, sp.Equality):
        return f"{sp.sstr(plain.lhs)} = {sp.sstr(plain.rhs)}"
    return sp.sstr(plain)


_LATEX_NAMES = {"theta_p": r"\theta_p", "theta_r": r"\theta_r", "theta_m": r"\theta_m",
                "x_g": "x_g", "y_g": "y_g", "x": "x", "phi": r"\varphi", "T_r": "T_r", "I_a": "I_a"}


def latex(expr: sp.Basic) -> str:
    """LaTeX with the thesis's blackboard letters, and dots for time derivatives."""
    reps: dict[sp.Basic, sp.Basic] = {}
    for der in expr.atoms(sp.Derivative):
        order = sum(n for _, n in der.variable_count)
        base = _LATEX_NAMES.get(der.expr.func.__name__, der.expr.func.__name__)
        accent = {1: r"\dot", 2: r"\ddot", 3: r"\dddot"}.get(order)
        reps[der] = sp.Symbol(f"{accent}{{{base}}}" if accent else f"{base}^{{({order})}}")
    expr = expr.xreplace(reps)
    reps = {f: sp.Symbol(_LATEX_NAMES.get(f.func.__name__, f.func.__name__))
            for f in expr.atoms(sp.core.function.AppliedUndef)}
    expr = expr.xreplace(reps)
    names = dict(COMPACT_LATEX)
    names.update({T_s: r"T_r(s)", Theta: r"\Theta_p(s)", X: "X(s)", Theta_r: r"\Theta_r(s)"})
    return sp.latex(expr, symbol_names=names)
