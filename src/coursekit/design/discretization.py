"""The discrete PID's difference equation, derived with SymPy and checked against cintra2021.

The continuous PID (parallel form, cintra2021 Eq. (3))

.. math:: C(s) = K_p + \\frac{K_i}{s} + K_d s

is discretized term by term, as in cintra2021 Section 5.4:

* the integral with Tustin's (trapezoidal, bilinear) rule,
  :math:`1/s \\approx \\frac{T}{2}\\frac{z+1}{z-1}` (Eq. (90)), i.e.
  :math:`s \\approx \\frac{2}{T}\\frac{z-1}{z+1}`;
* the derivative with the backward-Euler difference,
  :math:`s \\approx \\frac{z-1}{T z}` (Eq. (91)).

The result is

.. math:: C(z) = \\frac{a z^2 + b z + c}{z^2 - z}
          = \\frac{a + b z^{-1} + c z^{-2}}{1 - z^{-1}},

that is the *velocity* (incremental) form of the difference equation

.. math:: u[k] = u[k-1] + a\\,e[k] + b\\,e[k-1] + c\\,e[k-2],

with :math:`a = K_p + K_i T/2 + K_d/T`, :math:`b = -K_p + K_i T/2 - 2K_d/T`,
:math:`c = K_d/T`. Deriving this is the lesson, so it is done here with SymPy
step by step (:func:`derive_difference_equation`; nothing is typed in), and
:func:`check_thesis_equations` compares the derivation with the equations the
thesis prints. The numbers are evaluated by
:func:`coursekit.design.pid.pid_coefficients` and run by
:class:`coursekit.design.pid.PID` (the tests check both against this derivation).

Sign convention (the same everywhere in the package): the error is
:math:`e = r - y` (reference minus measurement) and the controller output is
:math:`u = C(z)\\,e`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import sympy as sp

from coursekit.design.pid import pid_coefficients
from coursekit.sources import cintra2021 as cintra

__all__ = [
    "DifferenceEquationDerivation",
    "EquationCheck",
    "THESIS_EQ102",
    "THESIS_GAINS",
    "THESIS_SAMPLE_TIME",
    "check_thesis_equations",
    "derive_difference_equation",
    "thesis_equations",
]


# --------------------------------------------------------------------------
# the symbolic derivation
# --------------------------------------------------------------------------
Kp, Ki, Kd = sp.symbols("K_p K_i K_d", real=True)
T = sp.Symbol("T", positive=True)
s, z = sp.symbols("s z")
#: The backward-shift operator :math:`z^{-1}`, as one symbol so that SymPy keeps
#: expressions in negative powers of ``z`` the way they are written by hand.
z_inv = sp.Symbol("z^{-1}")
k = sp.Symbol("k", integer=True)
u_seq = sp.Function("u")
e_seq = sp.Function("e")
U, E = sp.symbols("U E")


@dataclass(frozen=True)
class DifferenceEquationDerivation:
    """Every intermediate expression of the derivation, for a notebook to show.

    Symbols: ``K_p, K_i, K_d`` (gains), ``T`` (sample time), ``s``, ``z``,
    ``z^{-1}`` (one symbol for the backward shift), ``k`` (sample index),
    ``u(k)``, ``e(k)`` (controller output and error sequences).
    """

    continuous: sp.Expr
    """:math:`C(s) = K_p + K_i/s + K_d s`."""
    integral_approximation: sp.Expr
    """Tustin: the operator that replaces :math:`1/s`, :math:`\\frac{T(z+1)}{2(z-1)}`."""
    derivative_approximation: sp.Expr
    """Backward Euler: the operator that replaces :math:`s` in the D term, :math:`\\frac{z-1}{Tz}`."""
    controller_z: sp.Expr
    """:math:`C(z)` as the sum of the three discretized terms (thesis Eq. (92))."""
    numerator: sp.Expr
    """Numerator of :math:`C(z)` over the common denominator, collected in powers of ``z``."""
    denominator: sp.Expr
    """Common denominator of :math:`C(z)`, :math:`z^2 - z`."""
    controller_z_rational: sp.Expr
    """``numerator / denominator`` kept unevaluated (thesis Eq. (93))."""
    controller_z_inverse: sp.Expr
    """:math:`C` in powers of :math:`z^{-1}` (numerator and denominator divided by :math:`z^2`; Eq. (97))."""
    a: sp.Expr
    """Coefficient of :math:`e[k]`."""
    b: sp.Expr
    """Coefficient of :math:`e[k-1]`."""
    c: sp.Expr
    """Coefficient of :math:`e[k-2]`."""
    cross_multiplied: sp.Eq
    """:math:`U(1 - z^{-1}) = E(a + b z^{-1} + c z^{-2})` with the coefficients substituted (Eq. (98))."""
    difference_equation: sp.Eq
    """:math:`u(k) = u(k-1) + a e(k) + b e(k-1) + c e(k-2)` (Eq. (101)), coefficients substituted."""
    steps: tuple[tuple[str, Any], ...] = field(default=())
    """``(caption, expression)`` pairs in the order a reader should see them."""

    @property
    def symbols(self) -> dict[str, sp.Basic]:
        """The symbols used, by name."""
        return {"K_p": Kp, "K_i": Ki, "K_d": Kd, "T": T, "s": s, "z": z,
                "z_inv": z_inv, "k": k, "u": u_seq, "e": e_seq}

    def coefficients(self) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
        """``(a, b, c)`` as SymPy expressions in ``K_p, K_i, K_d, T``."""
        return self.a, self.b, self.c


def _shift_to_sequence(poly_in_zinv: sp.Expr, seq: sp.Function) -> sp.Expr:
    """Map :math:`\\sum_n c_n z^{-n}` acting on a signal to :math:`\\sum_n c_n x(k-n)`.

    This is the time-shift property :math:`\\mathcal{Z}\\{x[k-n]\\} = z^{-n}X(z)`
    (cintra2021 Eqs. (99)-(100)) applied term by term.
    """
    p = sp.Poly(sp.expand(poly_in_zinv), z_inv)
    return sp.Add(*[coef * seq(k - n) for (n,), coef in p.terms()])


def derive_difference_equation() -> DifferenceEquationDerivation:
    """Derive the discrete PID's z-domain form and difference equation with SymPy.

    Steps (each kept in the returned object):

    1. :math:`C(s) = K_p + K_i/s + K_d s`;
    2. replace :math:`1/s` in the integral term by Tustin's
       :math:`T(z+1)/(2(z-1))` and :math:`s` in the derivative term by the
       backward difference :math:`(z-1)/(Tz)`;
    3. bring to one fraction and collect the numerator in powers of ``z``;
    4. divide numerator and denominator by the highest power :math:`z^2` to get
       a causal form in :math:`z^{-1}`, normalised so the denominator starts with 1;
    5. cross-multiply, :math:`U(z)\\,\\mathrm{den}(z^{-1}) = E(z)\\,\\mathrm{num}(z^{-1})`;
    6. map :math:`z^{-n}X(z) \\to x(k-n)` and solve for :math:`u(k)`.

    The coefficients ``a, b, c`` are *read off* step 4 (coefficients of
    :math:`z^0, z^{-1}, z^{-2}` in the numerator), not typed in.
    """
    continuous = Kp + Ki / s + Kd * s
    integral_op = T * (z + 1) / (2 * (z - 1))
    derivative_op = (z - 1) / (T * z)
    controller = Kp + Ki * integral_op + Kd * derivative_op

    num, den = sp.fraction(sp.together(controller))
    num = sp.expand(num)
    den = sp.expand(den)
    # normalise so the denominator is monic in z (SymPy may put factors of 2, T in it)
    den_poly = sp.Poly(den, z)
    lead = den_poly.LC()
    num_poly = sp.Poly(sp.expand(num / lead), z)
    den_poly = sp.Poly(sp.expand(den / lead), z)
    numerator = sp.Add(*[sp.simplify(cf) * z**n for (n,), cf in num_poly.terms()])
    denominator = den_poly.as_expr()
    rational = sp.Mul(numerator, sp.Pow(denominator, -1, evaluate=False), evaluate=False)

    degree = max(num_poly.degree(), den_poly.degree())
    # divide by z**degree: z**n -> z_inv**(degree - n)
    num_inv = sp.Add(*[sp.simplify(cf) * z_inv ** (degree - n) for (n,), cf in num_poly.terms()])
    den_inv = sp.Add(*[cf * z_inv ** (degree - n) for (n,), cf in den_poly.terms()])
    d0 = sp.Poly(den_inv, z_inv).coeff_monomial(1)
    num_inv = sp.Add(*[sp.simplify(cf) * z_inv**n
                       for (n,), cf in sorted(sp.Poly(sp.expand(num_inv / d0), z_inv).terms())],
                     evaluate=False)
    den_inv = sp.expand(den_inv / d0)
    inverse_form = sp.Mul(num_inv, sp.Pow(den_inv, -1, evaluate=False), evaluate=False)

    num_inv_poly = sp.Poly(num_inv, z_inv)
    a = sp.simplify(num_inv_poly.coeff_monomial(1))
    b = sp.simplify(num_inv_poly.coeff_monomial(z_inv))
    c = sp.simplify(num_inv_poly.coeff_monomial(z_inv**2))

    cross = sp.Eq(U * den_inv, E * num_inv)
    # u-side: den_inv acting on u; e-side: num_inv acting on e
    lhs_seq = _shift_to_sequence(den_inv, u_seq)
    rhs_seq = _shift_to_sequence(num_inv, e_seq)
    u_k = sp.solve(sp.Eq(lhs_seq, rhs_seq), u_seq(k))[0]
    difference = sp.Eq(u_seq(k), sp.collect(sp.expand(u_k), [u_seq(k - 1)] + [e_seq(k - n) for n in range(3)]))

    steps: tuple[tuple[str, Any], ...] = (
        ("continuous PID, C(s)", continuous),
        ("Tustin integral: 1/s is replaced by", integral_op),
        ("backward-Euler derivative: s is replaced by", derivative_op),
        ("C(z), term by term", controller),
        ("C(z) over the common denominator", rational),
        ("C in powers of z^{-1}", inverse_form),
        ("a (coefficient of e[k])", a),
        ("b (coefficient of e[k-1])", b),
        ("c (coefficient of e[k-2])", c),
        ("cross-multiplied", cross),
        ("difference equation", difference),
    )
    return DifferenceEquationDerivation(
        continuous=continuous,
        integral_approximation=integral_op,
        derivative_approximation=derivative_op,
        controller_z=controller,
        numerator=numerator,
        denominator=denominator,
        controller_z_rational=rational,
        controller_z_inverse=inverse_form,
        a=a,
        b=b,
        c=c,
        cross_multiplied=cross,
        difference_equation=difference,
        steps=steps,
    )


# --------------------------------------------------------------------------
# the thesis's printed equations, and the comparison
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class EquationCheck:
    """One printed equation of the source set against the derivation.

    ``difference`` is ``simplify(published - derived)`` (for equations, of the
    two sides' difference); ``matches`` is ``difference == 0`` for symbolic
    checks, or agreement to the printed precision for numbers.
    """

    where: str
    quantity: str
    published: Any
    derived: Any
    difference: Any
    matches: bool
    note: str = ""


def thesis_equations() -> dict[str, Any]:
    """cintra2021 Eqs. (90)-(101) as printed, transcribed into SymPy.

    Transcription choices (the only judgement involved):

    * Eq. (90) is printed as :math:`\\int e\\,dt = \\frac{(z+1)T_a}{(z-1)2}E(z)`;
      the operator is stored. ``T_a`` is our ``T``.
    * Eq. (93) prints the factor :math:`z^{-2}/z^{-2}` on the *last numerator
      term only*; it is transcribed where it is printed, as an unevaluated
      product (it equals 1).
    * Eq. (98) is stored as an equation in ``U``, ``E`` and ``z^{-1}``.
    * Eq. (99) is stored as the pair (left: the z-transform of a shifted
      sequence, right: :math:`z^{-n}X(z)`) for a finite symbolic sequence, so it
      can be checked; Eq. (100) is the ``n = 0`` case.
    """
    a_sym, b_sym, c_sym = sp.symbols("a b c")
    eq93_num = ((Kp + Ki * T / 2 + Kd / T) * z**2
                + (-Kp + Ki * T / 2 - 2 * Kd / T) * z
                + Kd / T * sp.Mul(z**-2, sp.Pow(z**-2, -1, evaluate=False), evaluate=False))
    return {
        "Eq. (90)": (z + 1) * T / ((z - 1) * 2),
        "Eq. (91)": (z - 1) / (z * T),
        "Eq. (92)": Kp + Ki * T * (z + 1) / (2 * (z - 1)) + Kd * (z - 1) / (T * z),
        "Eq. (93)": sp.Mul(eq93_num, sp.Pow(z**2 - z, -1, evaluate=False), evaluate=False),
        "Eq. (94)": Kp + Ki * T / 2 + Kd / T,
        "Eq. (95)": -Kp + Ki * T / 2 - 2 * Kd / T,
        "Eq. (96)": Kd / T,
        "Eq. (97)": (a_sym + b_sym * z_inv + c_sym * z_inv**2) / (1 - z_inv),
        "Eq. (98)": sp.Eq(U - U * z_inv, a_sym * E + b_sym * E * z_inv + c_sym * E * z_inv**2),
        "Eq. (101)": sp.Eq(u_seq(k), u_seq(k - 1) + a_sym * e_seq(k) + b_sym * e_seq(k - 1)
                           + c_sym * e_seq(k - 2)),
        "symbols a, b, c": (a_sym, b_sym, c_sym),
    }


#: cintra2021 Eq. (102): the printed coefficients for T = 5 ms.
THESIS_EQ102: dict[str, float] = dict(zip("abc", cintra.EQ102_COEFFICIENTS.value))
#: cintra2021 Eqs. (86)-(88): the printed PID gains.
THESIS_GAINS: dict[str, float] = dict(zip(("kp", "ki", "kd"), cintra.EQS86_88_PID_GAINS.value))
#: The sample time cintra2021 uses in Eq. (102) and in the firmware, s (Section 5.4).
THESIS_SAMPLE_TIME: float = cintra.SECTION_5_4_SAMPLE_TIME.value


def _decimals(x: float) -> int:
    text = repr(float(x))
    return len(text.split(".")[1]) if "." in text else 0


def check_thesis_equations() -> list[EquationCheck]:
    """Compare cintra2021 Eqs. (90)-(102) with :func:`derive_difference_equation`.

    Symbolic equations match when ``simplify(published - derived) == 0``. For
    Eq. (102) the coefficients recomputed from the thesis's printed gains
    (Eqs. (86)-(88)) at ``T = 5 ms`` are rounded to the number of decimals the
    thesis prints and compared; the difference is reported unrounded.
    """
    d = derive_difference_equation()
    pub = thesis_equations()
    a_sym, b_sym, c_sym = pub["symbols a, b, c"]
    abc = {a_sym: d.a, b_sym: d.b, c_sym: d.c}
    checks: list[EquationCheck] = []

    def sym(where: str, quantity: str, published: Any, derived: Any, note: str = "") -> None:
        diff = sp.simplify(sp.expand(published - derived))
        checks.append(EquationCheck(where, quantity, published, derived, diff, diff == 0, note))

    sym("Eq. (90)", "Tustin operator replacing 1/s", pub["Eq. (90)"], d.integral_approximation)
    sym("Eq. (91)", "backward-Euler operator replacing d/dt", pub["Eq. (91)"], d.derivative_approximation)
    sym("Eq. (92)", "C(z) term by term", pub["Eq. (92)"], d.controller_z)
    sym("Eq. (93)", "C(z) over the common denominator z^2 - z", pub["Eq. (93)"],
        d.controller_z_rational,
        note="as printed, the factor z^{-2}/z^{-2} multiplies only the last numerator term K_d/T_a; "
             "it equals 1, so the equation is still right, but the text means it to multiply the "
             "whole fraction (that is what turns Eq. (93) into Eq. (97))")
    sym("Eq. (94)", "a", pub["Eq. (94)"], d.a)
    sym("Eq. (95)", "b", pub["Eq. (95)"], d.b)
    sym("Eq. (96)", "c", pub["Eq. (96)"], d.c)
    sym("Eq. (97)", "C in powers of z^{-1}", pub["Eq. (97)"].subs(abc), d.controller_z_inverse)

    # Eq. (98): solve the printed equation for U/E and compare with the derived C.
    u_over_e = sp.solve(pub["Eq. (98)"].subs(abc).subs(U, sp.Symbol("H") * E), sp.Symbol("H"))[0]
    sym("Eq. (98)", "U(1 - z^{-1}) = E(a + b z^{-1} + c z^{-2})", u_over_e, d.controller_z_inverse,
        note="compared through the U/E it implies")

    # Eqs. (99)-(100): shift property on a finite causal sequence x0..x4, n = 0..3.
    xs = sp.symbols("x0:5")
    ok = True
    for n in range(4):
        shifted = sum(xs[j - n] * z**-j for j in range(n, n + 5))
        original = sum(xs[j] * z**-j for j in range(5))
        ok &= sp.simplify(shifted - z**-n * original) == 0
    checks.append(EquationCheck(
        "Eqs. (99)-(100)", "time-shift property Z{x[k-n]} = z^{-n} X(z) (causal x)",
        "Z{x[k-n]} = z^{-n} X(z)", "checked on x0..x4 for n = 0..3",
        sp.Integer(0) if ok else sp.nan, bool(ok),
        note="holds for causal sequences (x[k] = 0 for k < 0), which the thesis does not state"))

    pub101 = pub["Eq. (101)"]
    sym("Eq. (101)", "difference equation", pub101.rhs.subs(abc), d.difference_equation.rhs)

    # Eq. (102): numbers.
    a_num, b_num, c_num = pid_coefficients(THESIS_GAINS["kp"], THESIS_GAINS["ki"],
                                           THESIS_GAINS["kd"], THESIS_SAMPLE_TIME)
    for name, value in zip("abc", (a_num, b_num, c_num)):
        printed = THESIS_EQ102[name]
        dec = _decimals(printed)
        same = round(value, dec) == round(printed, dec)
        checks.append(EquationCheck(
            "Eq. (102)", f"{name} for the gains of Eqs. (86)-(88) and T = 5 ms",
            printed, value, printed - value, bool(same),
            note=f"printed to {dec} decimals; recomputed {value:.6f}"))
    return checks
