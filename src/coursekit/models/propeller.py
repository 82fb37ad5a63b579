"""The propeller-driven pendulum of teles2019, derived in SymPy (Sections 3.1 and 3.2).

The arm (mass ``m``, length ``L``) hangs from a pivot; a propeller at its tip
pushes it with a torque proportional to the motor voltage. The angle ``theta``
is measured from the hanging (rest) position. Three torques act about the pivot
(teles2019 Eqs. (2)-(4)):

* gravity, restoring: ``-m g L sin(theta)`` (the report writes ``T_g = m g L sin(theta)``
  and subtracts it in Eq. (5));
* viscous friction: ``-c theta'`` (Eq. (4));
* thrust: ``K V`` (Eq. (3)).

Euler's law about the pivot, ``J theta'' = sum of torques`` (Eqs. (1) and (5)),
gives the nonlinear equation of motion :func:`equation_of_motion`. Everything
else is *derived* from it by the computer, never typed in:

* :func:`linearize`: the first-order Taylor expansion about an equilibrium
  ``(theta0, V0)`` (``theta0 = 0`` is the report's Eq. (2));
* :func:`transfer_function`: the Laplace transform with zero initial
  conditions, ``theta(s)/V(s) = K / (J s^2 + c s + m g L)`` (Eqs. (6)-(7));
* :func:`state_space`: ``A, B, C, D`` as Jacobians of the first-order system
  with ``x = [theta, theta']`` (Section 3.2);
* :func:`standard_form_matching`: ``J``, ``c`` and ``K_m`` solved from the
  coefficient match with ``K_m omega_n^2 / (s^2 + 2 zeta omega_n s + omega_n^2)``
  (Eq. (8)).

:data:`PUBLISHED` holds the report's equations transcribed into SymPy, so the
claims compare them with the derivation exactly (``simplify(a - b) == 0``).

Symbols: ``K`` is the torque per volt of Eq. (3). The report's Section 3.2 calls
the same constant ``K_m``, while its Eq. (8) uses ``K_m`` for the static gain
(angle per volt, ``K / (m g L)``); here ``K`` is the torque constant and
``K_m`` the static gain, always.

:func:`check_step` compares one step of a derivation that a student types in chapter 11's
visible SymPy cells with the same step here. This module is over 500 lines because it holds the
whole derivation, the report's equations as printed and that step checker, which belong together.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from coursekit.models.diskcache import disk_cached
from coursekit.models.symbolic import equivalent, laplace_of_equation
from coursekit.params import PropellerPendulumParams, validate_positive

__all__ = [
    "LinearModel",
    "PUBLISHED",
    "StepCheck",
    "check_step",
    "equation_of_motion",
    "equilibrium_voltage",
    "linear_model",
    "linear_vs_nonlinear",
    "linearize",
    "numeric_values",
    "simulate_nonlinear",
    "small_angle_error",
    "small_angle_limit",
    "standard_form_matching",
    "state_space",
    "transfer_function",
]

# --------------------------------------------------------------------------------------
# symbols
# --------------------------------------------------------------------------------------
t = sp.Symbol("t", real=True)
s = sp.Symbol("s")
m, g, L, J, c, K = sp.symbols("m g L J c K", positive=True)
omega_n, zeta, K_m = sp.symbols("omega_n zeta K_m", positive=True)
PARAMETERS = (m, g, L, J, c, K)

theta = sp.Function("theta", real=True)(t)
V = sp.Function("V", real=True)(t)
Theta, V_s = sp.symbols("Theta V_s")  # Laplace transforms of theta(t) and V(t)

# deviation variables and the operating point
theta0, V0 = sp.symbols("theta_0 V_0", real=True)
x1, x2, u = sp.symbols("x_1 x_2 u", real=True)  # state (theta, theta') and input for Jacobians
dtheta = sp.Function("delta_theta", real=True)(t)
dV = sp.Function("delta_V", real=True)(t)


# --------------------------------------------------------------------------------------
# the torques and the equation of motion
# --------------------------------------------------------------------------------------
def gravity_torque(angle: sp.Expr = theta) -> sp.Expr:
    """Gravity's torque about the pivot, *magnitude* ``m g L sin(theta)`` (restoring).

    The arm's centre of mass is taken at the tip, as the report does (its
    ``T_g = m g L sin(theta)``): the motor is most of the mass.
    """
    return m * g * L * sp.sin(angle)


def thrust_torque(voltage: sp.Expr = V) -> sp.Expr:
    """Propeller torque ``K V``, Eq. (3)."""
    return K * voltage


def friction_torque(angle: sp.Expr = theta) -> sp.Expr:
    """Viscous friction ``-c theta'``, Eq. (4)."""
    return -c * sp.diff(angle, t)


@lru_cache(maxsize=None)
def equation_of_motion() -> sp.Eq:
    """``J theta'' = K V - c theta' - m g L sin(theta)``: Euler's law about the pivot."""
    return sp.Eq(J * theta.diff(t, 2), thrust_torque() + friction_torque() - gravity_torque())


@lru_cache(maxsize=None)
def nonlinear_acceleration() -> sp.Expr:
    """``theta''`` solved from :func:`equation_of_motion` (it is linear in ``theta''``)."""
    acc = theta.diff(t, 2)
    (sol,) = sp.linsolve([equation_of_motion().lhs - equation_of_motion().rhs], [acc])
    return sp.expand(sol[0])


def equilibrium_voltage(angle: sp.Expr | float = theta0) -> sp.Expr:
    """The constant voltage that holds the arm at ``angle``: ``m g L sin(angle) / K``.

    Solved from the equation of motion with ``theta' = theta'' = 0``.
    """
    Vq = sp.Symbol("V_q", real=True)
    rest = equation_of_motion().subs({theta.diff(t, 2): 0, theta.diff(t): 0}).subs(theta, angle).subs(V, Vq)
    return sp.solve(rest, Vq)[0]


def _first_order_system() -> tuple[sp.Expr, sp.Expr]:
    """``(x1', x2')`` with ``x1 = theta``, ``x2 = theta'``, ``u = V``."""
    acc = nonlinear_acceleration().subs(theta.diff(t), x2).subs(theta, x1).subs(V, u)
    return x2, acc


@lru_cache(maxsize=None)
@disk_cached
def linearize(operating_angle: sp.Expr | float = 0) -> sp.Eq:
    """First-order Taylor expansion of the equation of motion about an equilibrium.

    The equilibrium is ``theta = operating_angle`` held by ``V0 = m g L sin(theta0)/K``;
    the result is an equation in the deviations ``delta_theta(t)`` and
    ``delta_V(t)``: ``J dtheta'' + c dtheta' + m g L cos(theta0) dtheta = K dV``.
    The expansion is computed (one Taylor term in each of ``theta``,
    ``theta'``, ``theta''`` and ``V``), not written by hand. With
    ``operating_angle = 0`` it is the report's linear model (Eq. (2) in Eq. (5)).
    """
    a0 = sp.sympify(operating_angle)
    v_eq = equilibrium_voltage(a0)
    eq = equation_of_motion()
    residual = eq.lhs - eq.rhs
    # generic point: theta = a0 + e*dtheta, V = v_eq + e*dV; first-order term in e
    e = sp.Symbol("epsilon")
    shifted = residual.subs({theta: a0 + e * dtheta, V: v_eq + e * dV}).doit()
    first = sp.diff(shifted, e).subs(e, 0)
    zeroth = sp.simplify(shifted.subs(e, 0))
    if zeroth != 0:
        raise ValueError(f"operating_angle: {a0} with V0 = {v_eq} is not an equilibrium")
    lhs = sp.expand(first + K * dV)  # the input term goes to the right-hand side
    return sp.Eq(sp.collect(lhs, [dtheta.diff(t, 2), dtheta.diff(t), dtheta]), K * dV)


@lru_cache(maxsize=None)
@disk_cached
def transfer_function(operating_angle: sp.Expr | float = 0) -> sp.Expr:
    """``Theta(s)/V(s)`` of the linearized model (zero initial conditions), Eq. (7).

    About the hanging position: ``K / (J s^2 + c s + m g L)``; about
    ``theta0`` the stiffness is ``m g L cos(theta0)``.
    """
    lin = linearize(operating_angle)
    lap = laplace_of_equation(lin, t, s, {dtheta: Theta, dV: V_s})
    return sp.factor(sp.solve(lap, Theta)[0] / V_s)


def state_space(operating_angle: sp.Expr | float = 0) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix, sp.Matrix]:
    """See :func:`_state_space` (this returns fresh copies of the cached matrices)."""
    return tuple(sp.Matrix(M) for M in _state_space(sp.sympify(operating_angle)))  # type: ignore[return-value]


@lru_cache(maxsize=None)
@disk_cached
def _state_space(operating_angle: sp.Expr) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix, sp.Matrix]:
    """``(A, B, C, D)`` with ``x = [theta, theta']``, ``u = V``, ``y = theta`` (Section 3.2).

    Computed as the Jacobians of ``(x1', x2') = f(x, u)`` at the equilibrium
    (``theta0``, 0, ``V0``): the same first-order Taylor expansion as
    :func:`linearize`, in matrix form.
    """
    a0 = sp.sympify(operating_angle)
    f = sp.Matrix(_first_order_system())
    x = sp.Matrix([x1, x2])
    point = {x1: a0, x2: 0, u: equilibrium_voltage(a0)}
    A = sp.simplify(f.jacobian(x).subs(point))
    B = sp.simplify(f.jacobian(sp.Matrix([u])).subs(point))
    h = sp.Matrix([x1])
    C = h.jacobian(x)
    D = h.jacobian(sp.Matrix([u]))
    return A, B, C, D


@lru_cache(maxsize=None)
def state_space_transfer_function(operating_angle: sp.Expr | float = 0) -> sp.Expr:
    """``C (sI - A)^-1 B + D`` of :func:`state_space`, simplified."""
    A, B, C, D = state_space(operating_angle)
    return sp.factor(sp.simplify((C * (s * sp.eye(2) - A).inv() * B + D)[0, 0]))


def standard_form_matching() -> dict[sp.Symbol, sp.Expr]:
    """See :func:`_standard_form_matching` (returns a fresh dict)."""
    return dict(_standard_form_matching())


@lru_cache(maxsize=1)
@disk_cached
def _standard_form_matching() -> dict[sp.Symbol, sp.Expr]:
    """Solve Eq. (7) = Eq. (8) coefficient by coefficient for ``J``, ``c`` and ``K_m``.

    Eq. (7): ``(K/J) / (s^2 + (c/J) s + m g L/J)``; Eq. (8):
    ``K_m omega_n^2 / (s^2 + 2 zeta omega_n s + omega_n^2)``. Both monic, so the
    three coefficients must agree: ``J = m g L / omega_n^2``,
    ``c = 2 zeta omega_n J`` and ``K_m = K/(m g L)``.
    """
    num7, den7 = sp.fraction(sp.cancel(transfer_function()))
    lead = sp.Poly(den7, s).LC()
    n7 = sp.Poly(sp.expand(den7 / lead), s).all_coeffs()
    eq8_den = [1, 2 * zeta * omega_n, omega_n**2]
    equations = [sp.Eq(n7[1], eq8_den[1]), sp.Eq(n7[2], eq8_den[2]),
                 sp.Eq(sp.cancel(num7 / lead), K_m * omega_n**2)]
    sol = sp.solve(equations, [J, c, K_m], dict=True)[0]
    # express c through J as the report does: c = 2 zeta omega_n J
    return {J: sp.simplify(sol[J]), c: sp.simplify(sol[c]), K_m: sp.simplify(sol[K_m])}


# --------------------------------------------------------------------------------------
# the report's equations, as printed (transcribed into SymPy)
# --------------------------------------------------------------------------------------
def _published() -> dict[str, object]:
    th = theta
    Tv = sp.Function("T_v", real=True)(t)
    Tv_s = sp.Symbol("T_v_s")
    return {
        # Eq. (1)-(5): M = J theta'', T_g = m g L theta, T_v = K V, tau = -c theta', M = T_v + tau - T_g
        "Eq. (2)": m * g * L * th,
        "Eq. (2) Taylor step as printed": m * g * L * sp.diff(sp.sin(th), t).subs(th, 0) * (th - 0),
        "Eq. (3.1)": m * g * L * th / V,
        "Eq. (5)": sp.Eq(J * th.diff(t, 2), K * V - c * th.diff(t) - m * g * L * th),
        "Eq. (6)": 1 / (J * s**2 + c * s + m * g * L),
        "Eq. (6) symbols": (Theta, Tv_s),
        "Eq. (7)": (K / J) / (s**2 + c / J * s + m * g * L / J),
        "Eq. (8)": K_m * omega_n**2 / (s**2 + 2 * zeta * omega_n * s + omega_n**2),
        "J": m * g * L / omega_n**2,
        "c": 2 * zeta * omega_n * J,
        # Section 3.2 (the report's K_m there is Eq. (3)'s K)
        "Eq. (2.1)": sp.Eq(th.diff(t, 2) + c / J * th.diff(t) + m * g * L / J * th, K * V / J),
        "A": sp.Matrix([[0, 1], [-m * g * L / J, -c / J]]),
        "B": sp.Matrix([[0], [K / J]]),
        "C": sp.Matrix([[1, 0]]),
        "D": sp.Matrix([[0]]),
        "Tv": Tv,
    }


PUBLISHED: dict[str, object] = _published()


@dataclass(frozen=True)
class EquationCheck:
    """A printed equation, the derived one, and whether they agree exactly."""

    where: str
    printed: object
    derived: object
    agrees: bool
    note: str = ""


def _same(a: sp.Expr, b: sp.Expr) -> bool:
    return sp.simplify(sp.expand(a - b)) == 0


@lru_cache(maxsize=None)
@disk_cached
def check_printed_equations() -> dict[str, EquationCheck]:
    """Every printed equation of Sections 3.1-3.2 against the derivation (exact)."""
    P = PUBLISHED
    out: dict[str, EquationCheck] = {}
    # Eq. (2): first-order Taylor term of the gravity torque about theta = 0
    eps = sp.Symbol("epsilon")
    taylor = sp.series(gravity_torque(eps), eps, 0, 2).removeO().subs(eps, theta)
    out["Eq. (2)"] = EquationCheck("Eq. (2)", P["Eq. (2)"], taylor, _same(P["Eq. (2)"], taylor))
    printed_step = P["Eq. (2) Taylor step as printed"]
    out["Eq. (2) step"] = EquationCheck(
        "Eq. (2)", printed_step, taylor, _same(printed_step, taylor),
        "the printed step differentiates with respect to t, not theta")
    # Eq. (3.1): static balance K V = m g L theta (linear), solved for K
    Kq = sp.Symbol("K_q", positive=True)
    static = linearize(0).subs({dtheta.diff(t, 2): 0, dtheta.diff(t): 0}).subs({dtheta: theta, dV: V})
    k_static = sp.solve(static.subs(K, Kq), Kq)[0]
    out["Eq. (3.1)"] = EquationCheck("Eq. (3.1)", P["Eq. (3.1)"], k_static, _same(P["Eq. (3.1)"], k_static))
    # Eq. (5) linearized (with Eq. (2) substituted)
    lin = linearize(0).subs({dtheta: theta, dV: V}).doit()
    out["Eq. (5)"] = EquationCheck("Eq. (5)", P["Eq. (5)"], lin,
                                   equivalent(P["Eq. (5)"], lin, (t, theta, V)))
    # Eq. (6): theta / T_v with T_v = K V
    tf = transfer_function(0)
    out["Eq. (6)"] = EquationCheck("Eq. (6)", P["Eq. (6)"], sp.factor(tf / K), _same(P["Eq. (6)"], tf / K))
    out["Eq. (7)"] = EquationCheck("Eq. (7)", P["Eq. (7)"], tf, _same(P["Eq. (7)"], tf))
    match = standard_form_matching()
    eq8 = P["Eq. (8)"].subs({K_m: match[K_m], omega_n: sp.sqrt(m * g * L / J),
                              zeta: c / (2 * sp.sqrt(m * g * L * J))})
    out["Eq. (8)"] = EquationCheck("Eq. (8)", P["Eq. (8)"], tf, _same(eq8, tf),
                                   "with omega_n^2 = m g L/J, 2 zeta omega_n = c/J, K_m = K/(m g L)")
    out["J"] = EquationCheck("Section 3.1", P["J"], match[J], _same(P["J"], match[J]))
    c_printed = P["c"].subs(J, match[J])
    out["c"] = EquationCheck("Section 3.1", P["c"], match[c], _same(c_printed, match[c]))
    # Section 3.2
    A, B, C, D = state_space(0)
    out["Eq. (2.1)"] = EquationCheck("Eq. (2.1)", P["Eq. (2.1)"], lin,
                                     equivalent(P["Eq. (2.1)"], lin, (t, theta, V)))
    for name, mat in (("A", A), ("B", B), ("C", C), ("D", D)):
        printed = P[name]
        out[name] = EquationCheck("Section 3.2", printed, mat, sp.simplify(printed - mat) == sp.zeros(*mat.shape))
    return out


# --------------------------------------------------------------------------------------
# numbers
# --------------------------------------------------------------------------------------
def numeric_values(params: PropellerPendulumParams | None = None) -> dict[sp.Symbol, float]:
    """Values for the model's symbols from a :class:`PropellerPendulumParams`."""
    p = params or PropellerPendulumParams()
    return {m: p.m, g: p.g, L: p.L, J: p.J, c: p.c, K: p.K,
            omega_n: p.omega_n, zeta: p.zeta, K_m: p.static_gain}


@dataclass(frozen=True)
class LinearModel:
    """The numeric linear model about an operating angle (radians, volts).

    ``A, B, C, D``: state space with ``x = [dtheta, dtheta']``;
    ``b0 / (s^2 + a1 s + a0)``: the transfer function; ``V0``: the trim voltage.
    """

    operating_angle: float
    V0: float
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    b0: float
    a1: float
    a0: float

    @property
    def natural_frequency(self) -> float:
        return math.sqrt(self.a0)

    @property
    def damping_ratio(self) -> float:
        return self.a1 / (2.0 * math.sqrt(self.a0))

    @property
    def poles(self) -> np.ndarray:
        return np.roots([1.0, self.a1, self.a0])


def linear_model(operating_angle: float = 0.0, params: PropellerPendulumParams | None = None) -> LinearModel:
    """:func:`state_space` and :func:`transfer_function` evaluated for ``params``.

    ``operating_angle`` in radians, ``0 <= angle < pi/2`` (above the horizontal
    the gravity torque no longer restores and the linear model is unstable; a
    propeller that only pushes one way cannot hold the arm there anyway).
    """
    a = float(operating_angle)
    if not (0.0 <= a < math.pi / 2) or math.isnan(a):
        raise ValueError(f"operating_angle must be in [0, pi/2) rad, got {operating_angle!r}")
    vals = numeric_values(params)
    A, B, C, D = state_space(sp.Symbol("a0"))
    sub = {**vals, sp.Symbol("a0"): a}
    An = np.array(A.subs(sub).evalf(), dtype=float)
    Bn = np.array(B.subs(sub).evalf(), dtype=float)
    Cn = np.array(C, dtype=float)
    Dn = np.array(D, dtype=float)
    v0 = float(equilibrium_voltage(a).subs(vals))
    return LinearModel(a, v0, An, Bn, Cn, Dn, b0=float(Bn[1, 0]), a1=float(-An[1, 1]), a0=float(-An[1, 0]))


def simulate_nonlinear(voltage: float, t_final: float = 20.0, params: PropellerPendulumParams | None = None,
                       initial_angle: float = 0.0, n: int = 2001) -> tuple[np.ndarray, np.ndarray]:
    """The nonlinear equation of motion under a constant voltage from rest.

    Returns ``(t, theta)`` (s, rad). Integrated with SciPy's ``solve_ivp``
    (tolerances 1e-9).
    """
    from scipy.integrate import solve_ivp

    tf = validate_positive("t_final", t_final)
    if isinstance(n, bool) or not isinstance(n, int) or n < 2:
        raise ValueError(f"n must be an integer >= 2, got {n!r}")
    for name, v in (("voltage", voltage), ("initial_angle", initial_angle)):
        if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
            raise ValueError(f"{name} must be a finite number, got {v!r}")
    p = params or PropellerPendulumParams()
    k_j, c_j, w2 = p.K / p.J, p.c / p.J, p.gravity_stiffness / p.J

    def rhs(_t: float, x: np.ndarray) -> list[float]:
        return [x[1], k_j * voltage - c_j * x[1] - w2 * math.sin(x[0])]

    tt = np.linspace(0.0, tf, n)
    sol = solve_ivp(rhs, (0.0, tf), [float(initial_angle), 0.0], t_eval=tt, rtol=1e-9, atol=1e-12)
    return sol.t, sol.y[0]


@dataclass(frozen=True)
class StepComparison:
    """The linear and the nonlinear model under the same constant voltage, from rest."""

    t: np.ndarray
    theta_linear: np.ndarray
    theta_nonlinear: np.ndarray
    voltage: float

    @property
    def final_linear(self) -> float:
        return float(self.theta_linear[-1])

    @property
    def final_nonlinear(self) -> float:
        return float(self.theta_nonlinear[-1])


def linear_vs_nonlinear(target_angle: float, t_final: float = 40.0,
                        params: PropellerPendulumParams | None = None, n: int = 2001) -> StepComparison:
    """Apply the voltage that the *linear* model says holds ``target_angle`` (rad) to both models.

    The linear model settles at ``target_angle``; the nonlinear one at
    ``arcsin(target_angle)`` (the restoring torque grows only like ``sin``).
    """
    a = float(target_angle)
    if not (0.0 < a < 1.0):
        raise ValueError(f"target_angle must be in (0, 1) rad so that arcsin exists, got {target_angle!r}")
    p = params or PropellerPendulumParams()
    voltage = p.gravity_stiffness * a / p.K
    t, th_nl = simulate_nonlinear(voltage, t_final, p, n=n)
    from scipy.integrate import solve_ivp

    k_j, c_j, w2 = p.K / p.J, p.c / p.J, p.gravity_stiffness / p.J
    sol = solve_ivp(lambda _t, x: [x[1], k_j * voltage - c_j * x[1] - w2 * x[0]], (0.0, float(t_final)),
                    [0.0, 0.0], t_eval=t, rtol=1e-9, atol=1e-12)
    return StepComparison(t, sol.y[0], th_nl, voltage)


def small_angle_error(angle: float) -> float:
    """Relative error of the gravity torque when ``sin(theta)`` is replaced by ``theta``.

    ``(theta - sin(theta)) / sin(theta)``: how much too large the linear model's
    restoring torque is at ``angle`` (radians, ``0 < angle < pi``).
    """
    a = float(angle)
    if not (0.0 < a < math.pi):
        raise ValueError(f"angle must be in (0, pi) rad, got {angle!r}")
    return (a - math.sin(a)) / math.sin(a)


def small_angle_limit(tolerance: float = 0.10) -> float:
    """The angle (rad) at which :func:`small_angle_error` reaches ``tolerance``."""
    from scipy.optimize import brentq

    tol = validate_positive("tolerance", tolerance)
    return float(brentq(lambda a: small_angle_error(a) - tol, 1e-6, math.pi - 1e-6))


def latex(expr: sp.Basic) -> str:
    """LaTeX with the report's symbol names (``\\theta``, ``\\dot\\theta``)."""
    rep = {theta.diff(t, 2): sp.Symbol(r"\ddot{\theta}"), theta.diff(t): sp.Symbol(r"\dot{\theta}"),
           theta: sp.Symbol(r"\theta"), V: sp.Symbol("V"),
           dtheta.diff(t, 2): sp.Symbol(r"\delta\ddot{\theta}"), dtheta.diff(t): sp.Symbol(r"\delta\dot{\theta}"),
           dtheta: sp.Symbol(r"\delta\theta"), dV: sp.Symbol(r"\delta V"),
           Theta: sp.Symbol(r"\Theta(s)"), V_s: sp.Symbol("V(s)")}
    if isinstance(expr, sp.MatrixBase):
        text = sp.latex(expr.subs(rep))
    else:
        text = sp.latex(expr.subs(rep) if hasattr(expr, "subs") else expr)
    # SymPy orders factors alphabetically; put them in the order the physics is read
    for old, new in _LATEX_ORDER:
        text = text.replace(old, new)
    return text


_LATEX_ORDER = (
    (r"J s^{2} + L g m \cos{\left(\theta_{0} \right)} + c s", r"J s^{2} + c s + m g L \cos{\left(\theta_{0} \right)}"),
    (r"J s^{2} + L g m + c s", r"J s^{2} + c s + m g L"),
    (r"L \delta\theta g m", r"m g L \delta\theta"),
    (r"\delta\dot{\theta} c", r"c \delta\dot{\theta}"),
    (r"\dot{\theta} c", r"c \dot{\theta}"),
    (r"L g m", r"m g L"),
    (r"J \ddot{\theta} + L \theta g m + c \dot{\theta}", r"J \ddot{\theta} + c \dot{\theta} + m g L \theta"),
)


# --------------------------------------------------------------------------------------
# checking a derivation step typed in a notebook
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class StepCheck:
    """Whether a step typed in a notebook agrees with the package's; its repr is one line."""

    step: str
    agrees: bool
    against: str

    def __bool__(self) -> bool:
        return self.agrees

    def __repr__(self) -> str:
        return f"{self.step}: {'agrees with' if self.agrees else 'DOES NOT agree with'} {self.against}"


def _residual(eq: sp.Eq) -> sp.Expr:
    return eq.lhs - eq.rhs if isinstance(eq, sp.Eq) else sp.sympify(eq)


def check_step(step: str, derived: object) -> StepCheck:
    """Compare a step of chapter 11's derivation with this module's, exactly (``simplify(a - b) == 0``).

    ``step`` is the report's label: ``"Eqs. (2)-(4)"`` (the torques ``(T_g, T_v, tau)``, gravity's
    before linearizing), ``"Eq. (5)"`` (the nonlinear balance, an ``Eq``), ``"Eq. (5) linear"``
    (the balance with Eq. (2) substituted), ``"Eq. (7)"`` (``Theta(s)/V(s)``) or ``"Eq. (8)"``
    (the dict ``{J, c, K_m}`` solved from the coefficient match). An equation may be written
    with its sides swapped. The student's symbols must carry this module's names and assumptions.
    """
    if step == "Eqs. (2)-(4)":
        ref: object = (gravity_torque(), thrust_torque(), friction_torque())
        ok = isinstance(derived, tuple) and len(derived) == 3 and all(_same(a, b) for a, b in zip(derived, ref))
        return StepCheck(step, ok, "gravity_torque(), thrust_torque(), friction_torque()")
    if step in ("Eq. (5)", "Eq. (5) linear"):
        ref_eq = equation_of_motion() if step == "Eq. (5)" else linearize(0).subs({dtheta: theta, dV: V}).doit()
        r, d = _residual(ref_eq), _residual(derived)  # type: ignore[arg-type]
        ok = _same(r, d) or _same(r, -d)
        return StepCheck(step, ok, "equation_of_motion()" if step == "Eq. (5)" else "linearize(0)")
    if step == "Eq. (7)":
        return StepCheck(step, _same(transfer_function(0), derived), "transfer_function()")  # type: ignore[arg-type]
    if step == "Eq. (8)":
        ref_match = standard_form_matching()
        ok = isinstance(derived, dict) and set(derived) == set(ref_match) and all(
            _same(derived[k], v) for k, v in ref_match.items())
        return StepCheck(step, ok, "standard_form_matching()")
    raise ValueError(f"step must be one of 'Eqs. (2)-(4)', 'Eq. (5)', 'Eq. (5) linear', 'Eq. (7)', "
                     f"'Eq. (8)', got {step!r}")
