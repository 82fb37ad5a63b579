"""The loop and PID formulas of the theory chapter, derived with SymPy and checked as printed.

cintra2021 states the textbook forms its design rests on: the open loop
(Eq. (1)), the unity-feedback closed loop (Eq. (2)), the PID's transfer function
as a sum and as one fraction (Eq. (3)), the PID in the time domain (Eq. (4)),
and the PD compensator's factored form (Eq. (70)). This module derives each one
independently and compares it with a printed formula given as text:

* Eqs. (1) and (2): block algebra on symbolic blocks ``C(s)`` and ``G(s)``:
  the equations of the block diagram (``U = C E``, ``Y = G U``, and
  ``E = R`` open or ``E = R - Y`` closed) are solved for ``Y/R``
  (:func:`open_loop_by_blocks`, :func:`closed_loop_by_blocks`);
  :func:`loop_response` evaluates the same loops with python-control
  (``control.series``, ``control.feedback``) on numeric blocks, and
  :func:`formula_response` evaluates a printed formula on them;
* Eq. (3): ``together`` of ``K_p + K_i/s + K_d s``, and ``apart`` of the
  printed fraction back into the sum (:func:`check_pid_transfer_function`);
* Eq. (4): the Laplace transform with zero initial conditions, by rule
  (``int_0^t e -> E/s``, ``de/dt -> s E``; :func:`laplace_by_rule`), checked
  again with ``sympy.laplace_transform`` on a test error signal
  ``e(t) = t exp(-t)`` (which starts at rest, ``e(0) = 0``);
* Eq. (70): ``K_p + K_d s = K_d (s + K_p/K_d)``, so a PD written as
  ``K_PD (s + z_c)`` has ``K_PD = K_d`` and ``z_c = K_p/K_d``
  (:func:`pd_form_from_gains`; :func:`pd_form_from_tf` reads ``K_PD`` and
  ``z_c`` off a python-control PD).

Printed formulas are plain text, ``"lhs = rhs"`` (or a chain ``a = b = c``),
in the notation of the notebooks: ``K_p``, ``K_i``, ``K_d``, ``K_PD``, ``z_c``,
``s``, ``t``, the blocks ``C(s)``, ``G(s)``, ``Y(s)``, ``R(s)``, ``G_c(s)``,
``G_PD(s)``, the signals ``u(t)``, ``e(t)``; products may be written by
juxtaposition (``K_d s``), powers with ``^``, and Eq. (4)'s integral and
derivative as ``∫ e(t) dt`` and ``d/dt e(t)`` (the integral read as
``int_0^t``, the controller starting at rest). :func:`parse_formula` turns
such text into SymPy. A check *matches* when every difference simplifies to 0.

Sign convention (the package's): ``e = r - y`` and negative feedback unless
``sign=+1`` is asked for.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import control
import sympy as sp
from sympy.parsing.sympy_parser import (
    convert_xor,
    implicit_multiplication_application,
    parse_expr,
    standard_transformations,
)

from coursekit import validators

__all__ = [
    "FormulaCheck",
    "check_closed_loop",
    "check_open_loop",
    "check_pd_form",
    "check_pid_time_domain",
    "check_pid_transfer_function",
    "closed_loop_by_blocks",
    "dc_gain_after_cancellation",
    "dc_gain_latex",
    "formula_response",
    "laplace_by_rule",
    "loop_response",
    "open_loop_by_blocks",
    "parse_formula",
    "pd_factored",
    "pd_form_from_gains",
    "pd_form_from_tf",
    "pid_single_fraction",
    "pid_sum",
]

# ------------------------------------------------------------------ the notation
s, t, tau = sp.symbols("s t tau")
K_p, K_i, K_d, K_PD, z_c = sp.symbols("K_p K_i K_d K_PD z_c")
C, G, Y, R, U, E = (sp.Function(n) for n in ("C", "G", "Y", "R", "U", "E"))
G_c, G_PD = sp.Function("G_c"), sp.Function("G_PD")
u, e = sp.Function("u"), sp.Function("e")

_NAMES: dict[str, object] = {
    "s": s, "t": t, "tau": tau, "K_p": K_p, "K_i": K_i, "K_d": K_d, "K_PD": K_PD, "z_c": z_c,
    "C": C, "G": G, "Y": Y, "R": R, "U": U, "E": E, "G_c": G_c, "G_PD": G_PD, "u": u, "e": e,
    "Integral": sp.Integral, "Derivative": sp.Derivative,
}
_TRANSFORMS = standard_transformations + (implicit_multiplication_application, convert_xor)
#: ``∫ f(t) dt`` -> the integral from 0 to t; ``d/dt f(t)`` -> the derivative.
_INTEGRAL = re.compile(r"∫\s*([A-Za-z]\w*)\(t\)\s*dt\b")
_DERIVATIVE = re.compile(r"d/dt\s*([A-Za-z]\w*)\(t\)")
#: The test error signal of Eq. (4)'s second check: smooth, and at rest at t = 0.
_TEST_SIGNAL = t * sp.exp(-t)


def parse_formula(text: str) -> tuple[sp.Expr, ...]:
    """The sides of a printed formula ``"a = b"`` (or ``"a = b = c"``) as SymPy expressions."""
    if not isinstance(text, str) or "=" not in text:
        raise ValueError(f"text must be a formula 'lhs = rhs', got {text!r}")
    source = _DERIVATIVE.sub(r"Derivative(\1(t), t)", _INTEGRAL.sub(r"Integral(\1(tau), (tau, 0, t))", text))
    parts = []
    for side in source.split("="):
        if not side.strip():
            raise ValueError(f"text has an empty side: {text!r}")
        try:
            parts.append(sp.sympify(parse_expr(side, local_dict=dict(_NAMES), transformations=_TRANSFORMS)))
        except (SyntaxError, TypeError, ValueError, sp.SympifyError) as exc:
            raise ValueError(f"text could not be read as a formula ({side.strip()!r}): {exc}") from None
    return tuple(parts)


def _same(a: sp.Expr, b: sp.Expr) -> bool:
    return sp.simplify(sp.expand(a - b)) == 0


@dataclass(frozen=True)
class FormulaCheck:
    """A printed formula against its derivation: ``matches`` when every difference is 0."""

    printed: str
    derived: sp.Expr
    matches: bool
    detail: str

    @property
    def derived_text(self) -> str:
        """The derivation as text (SymPy's ``str``)."""
        return str(self.derived)


# ------------------------------------------------------------------ Eqs. (1) and (2): block algebra
def open_loop_by_blocks() -> sp.Expr:
    """``Y/R`` of ``R -> C -> G -> Y`` with no feedback: solve ``U = C R``, ``Y = G U``."""
    Ys, Us, Rs = sp.symbols("Y_s U_s R_s")
    sol = sp.solve([sp.Eq(Us, C(s) * Rs), sp.Eq(Ys, G(s) * Us)], [Ys, Us], dict=True)[0]
    return sp.simplify(sol[Ys] / Rs)


def closed_loop_by_blocks(sign: int = -1) -> sp.Expr:
    """``Y/R`` with unity feedback: solve ``E = R + sign Y``, ``U = C E``, ``Y = G U``.

    ``sign=-1`` (negative feedback, ``e = r - y``) gives ``C G / (1 + C G)``.
    """
    fb = validators.sign("sign", sign, "the feedback sign")
    Ys, Us, Es, Rs = sp.symbols("Y_s U_s E_s R_s")
    sol = sp.solve([sp.Eq(Es, Rs + fb * Ys), sp.Eq(Us, C(s) * Es), sp.Eq(Ys, G(s) * Us)],
                   [Ys, Us, Es], dict=True)[0]
    return sp.factor(sp.simplify(sol[Ys] / Rs))


def _check_ratio(text: str, derived: sp.Expr) -> FormulaCheck:
    parts = parse_formula(text)
    if len(parts) != 2:
        return FormulaCheck(text, derived, False, f"expected 'Y(s)/R(s) = ...', got {len(parts)} sides")
    lhs, rhs = parts
    if not _same(lhs, Y(s) / R(s)):
        return FormulaCheck(text, derived, False, f"the left side is {lhs}, not Y(s)/R(s)")
    ok = _same(rhs, derived)
    detail = "equals the block algebra" if ok else f"differs by {sp.simplify(rhs - derived)}"
    return FormulaCheck(text, derived, ok, detail)


@lru_cache(maxsize=None)
def check_open_loop(text: str) -> FormulaCheck:
    """A printed ``Y(s)/R(s) = ...`` against :func:`open_loop_by_blocks`."""
    return _check_ratio(text, open_loop_by_blocks())


@lru_cache(maxsize=None)
def check_closed_loop(text: str, sign: int = -1) -> FormulaCheck:
    """A printed ``Y(s)/R(s) = ...`` against :func:`closed_loop_by_blocks` (``sign``)."""
    return _check_ratio(text, closed_loop_by_blocks(sign))


def _tf(sys: object, name: str) -> control.TransferFunction:
    if not isinstance(sys, control.TransferFunction) or sys.ninputs != 1 or sys.noutputs != 1:
        raise ValueError(f"{name} must be a SISO control.TransferFunction, got {type(sys).__name__}")
    return sys


def _points(points: Sequence[complex]) -> tuple[complex, ...]:
    pts = tuple(validators.complex_point("points", p) for p in points)
    if not pts:
        raise ValueError("points must not be empty")
    return pts


def loop_response(controller: object, plant: object, points: Sequence[complex], loop: str = "closed",
                  sign: int = -1) -> list[complex]:
    """python-control's value of the loop at each point: ``control.series(C, G)`` (``loop="open"``)
    or ``control.feedback(control.series(C, G), 1, sign)`` (``loop="closed"``)."""
    Cn, Gn = _tf(controller, "controller"), _tf(plant, "plant")
    validators.choice("loop", loop, ("open", "closed"))
    L = control.series(Cn, Gn)
    sys = L if loop == "open" else control.feedback(L, 1, sign=validators.sign("sign", sign))
    return [complex(sys(p)) for p in _points(points)]


def formula_response(text: str, controller: object, plant: object, points: Sequence[complex]) -> list[complex]:
    """The right side of a printed ``Y(s)/R(s) = f(C(s), G(s))`` at each point, with the given blocks."""
    Cn, Gn = _tf(controller, "controller"), _tf(plant, "plant")
    rhs = parse_formula(text)[-1]
    out = []
    for p in _points(points):
        value = rhs.subs({C(s): complex(Cn(p)), G(s): complex(Gn(p))}).subs(s, p)
        out.append(complex(sp.N(value)))
    return out


# ------------------------------------------------------------------ Eqs. (3) and (4): the PID
def pid_sum() -> sp.Expr:
    """The parallel PID ``K_p + K_i/s + K_d s``."""
    return K_p + K_i / s + K_d * s


def pid_single_fraction() -> sp.Expr:
    """``together`` of :func:`pid_sum`: ``(K_d s^2 + K_p s + K_i)/s``."""
    return sp.together(pid_sum())


@lru_cache(maxsize=None)
def check_pid_transfer_function(text: str) -> FormulaCheck:
    """A printed ``G_c(s) = sum = fraction`` chain against :func:`pid_sum`.

    Every side after the label must equal the sum, and ``apart`` of the last
    side (the single fraction) must give the sum back term by term.
    """
    derived = pid_single_fraction()
    parts = parse_formula(text)
    if len(parts) < 2 or parts[0] != G_c(s):
        return FormulaCheck(text, derived, False, "expected 'G_c(s) = ...'")
    bad = [str(p) for p in parts[1:] if not _same(p, pid_sum())]
    if bad:
        return FormulaCheck(text, derived, False, f"not equal to K_p + K_i/s + K_d s: {', '.join(bad)}")
    if sp.expand(sp.apart(parts[-1], s) - pid_sum()) != 0:
        return FormulaCheck(text, derived, False, "apart of the fraction does not give the sum")
    return FormulaCheck(text, derived, True, "together(K_p + K_i/s + K_d s) and apart of the fraction agree")


def laplace_by_rule(expr: sp.Expr) -> sp.Expr:
    """Laplace transform of a linear expression in ``f(t)``, ``int_0^t f`` and ``df/dt``, at rest.

    Zero initial conditions: ``f(t) -> F(s)``, ``int_0^t f(tau) dtau -> F(s)/s``,
    ``df/dt -> s F(s)`` (``f(0) = 0``); ``F`` is ``f``'s name in upper case.
    """
    def big(f: sp.FunctionClass) -> sp.FunctionClass:
        return sp.Function(str(f).upper())

    out = expr
    for d in out.atoms(sp.Derivative):
        f = d.expr.func
        if d.variables != (t,) or d.expr != f(t):
            raise ValueError(f"expr: only first derivatives d/dt f(t) are handled, got {d}")
        out = out.xreplace({d: s * big(f)(s)})
    for i in out.atoms(sp.Integral):
        (var, lo, hi), = i.limits
        f = i.function.func
        if i.function != f(var) or (lo, hi) != (0, t):
            raise ValueError(f"expr: only integrals int_0^t f(tau) dtau are handled, got {i}")
        out = out.xreplace({i: big(f)(s) / s})
    for a in out.atoms(sp.core.function.AppliedUndef):
        if a.args == (t,):
            out = out.xreplace({a: big(a.func)(s)})
    if out.has(t):
        raise ValueError(f"expr: terms left in t after the transform: {out}")
    return out


@lru_cache(maxsize=None)
def check_pid_time_domain(text: str) -> FormulaCheck:
    """A printed ``u(t) = ...`` against :func:`pid_sum`: its transform must be ``pid_sum() E(s)``.

    Checked twice: by rule (:func:`laplace_by_rule`), and with
    ``sympy.laplace_transform`` of the formula with ``e(t) = t exp(-t)``,
    which must equal ``pid_sum()`` times the transform of that signal.
    """
    derived = sp.expand(pid_sum() * E(s))
    parts = parse_formula(text)
    if len(parts) != 2 or parts[0] != u(t):
        return FormulaCheck(text, derived, False, "expected 'u(t) = ...'")
    rhs = parts[1]
    try:
        by_rule = laplace_by_rule(rhs)
    except ValueError as exc:
        return FormulaCheck(text, derived, False, str(exc))
    if not _same(by_rule, derived):
        return FormulaCheck(text, derived, False, f"U(s) = {by_rule} by rule, not (K_p + K_i/s + K_d s) E(s)")
    explicit = rhs.replace(e, sp.Lambda(t, _TEST_SIGNAL)).doit()
    lhs_s = sp.laplace_transform(explicit, t, s, noconds=True)
    rhs_s = pid_sum() * sp.laplace_transform(_TEST_SIGNAL, t, s, noconds=True)
    if not _same(lhs_s, rhs_s):
        return FormulaCheck(text, derived, False, "sympy.laplace_transform on e(t) = t exp(-t) disagrees")
    return FormulaCheck(text, derived, True,
                        "U(s) = (K_p + K_i/s + K_d s) E(s) by rule and by sympy.laplace_transform")


# ------------------------------------------------------------------ Eq. (70): the PD's factored form
def pd_factored() -> sp.Expr:
    """``K_p + K_d s`` written as ``K_d (s + K_p/K_d)`` (unevaluated product)."""
    return sp.Mul(K_d, s + K_p / K_d, evaluate=False)


@lru_cache(maxsize=None)
def check_pd_form(text: str) -> FormulaCheck:
    """A printed ``G_PD(s) = ...`` in ``K_PD`` and ``z_c``: with ``K_PD = K_d``, ``z_c = K_p/K_d``
    it must equal ``K_p + K_d s`` (so the zero is at ``s = -z_c``)."""
    derived = pd_factored()
    parts = parse_formula(text)
    if len(parts) != 2 or parts[0] != G_PD(s):
        return FormulaCheck(text, derived, False, "expected 'G_PD(s) = ...'")
    if not _same(sp.expand(derived), K_p + K_d * s):
        raise AssertionError("K_d (s + K_p/K_d) must expand to K_p + K_d s")
    mapped = parts[1].subs({K_PD: K_d, z_c: K_p / K_d})
    ok = _same(mapped, K_p + K_d * s)
    return FormulaCheck(text, derived, ok, "with K_PD = K_d and z_c = K_p/K_d it is K_p + K_d s" if ok
                        else f"with K_PD = K_d and z_c = K_p/K_d it is {sp.expand(mapped)}, not K_p + K_d s")


def pd_form_from_gains(kp: float, kd: float) -> tuple[float, float]:
    """``(K_PD, z_c)`` of the PD ``kp + kd s = K_PD (s + z_c)``: ``(kd, kp/kd)``."""
    p, d = validators.gain(kp, "kp"), validators.gain(kd, "kd")
    if d == 0.0:
        raise ValueError("kd must be nonzero: a PD without derivative gain has no zero")
    return d, p / d


def pd_form_from_tf(controller: object) -> tuple[float, float]:
    """``(K_PD, z_c)`` read off a PD transfer function ``K_PD (s + z_c)`` (numerator of degree 1,
    constant denominator): the leading coefficient and minus the zero."""
    sys = _tf(controller, "controller")
    nums, dens = control.tfdata(sys)
    num = [float(c) for c in nums[0][0]]
    den = [float(c) for c in dens[0][0]]
    while len(num) > 1 and num[0] == 0.0:
        num = num[1:]
    while len(den) > 1 and den[0] == 0.0:
        den = den[1:]
    if len(den) != 1 or len(num) != 2:
        raise ValueError(f"controller must be a PD K (s + z) with a constant denominator, got {sys}")
    k = num[0] / den[0]
    return k, num[1] / num[0]


# ------------------------------------------------------------------ the DC gain after a cancellation
#: Chapter 5's symbols for a PID in zero form on the robot's plant: K (s + z_PD)(s + z_PI)/s and -b s/(s^2 - a).
K_pid, b_plant, a_plant = sp.symbols("K b a", real=True)
z_PD, z_PI = sp.symbols("z_PD z_PI", real=True)


def dc_gain_after_cancellation() -> sp.Expr:
    """``T(0)`` of the unity-feedback loop of ``K (s + z_PD)(s + z_PI)/s`` and ``-b s/(s^2 - a)``.

    Derived from the whole loop, ``T = C G / (1 + C G)``, by the limit ``s -> 0``: SymPy does the
    cancellation of the controller's integrator against the plant's zero at ``s = 0`` itself.
    Chapter 5's exercise on the DC gain prints this expression (glued, not typed)."""
    controller = K_pid * (s + z_PD) * (s + z_PI) / s
    plant = -b_plant * s / (s**2 - a_plant)
    loop = sp.cancel(controller * plant)
    return sp.factor(sp.limit(sp.cancel(loop / (1 + loop)), s, 0))


def dc_gain_latex() -> str:
    """``T(0) = ...`` of :func:`dc_gain_after_cancellation` as LaTeX, in chapter 5's notation."""
    names = {z_PD: "z_{PD}", z_PI: "z_{PI}"}
    return "T(0) = " + sp.latex(dc_gain_after_cancellation(), symbol_names=names)
