"""Claims of chapter 6, the discrete PID's difference equation: cintra2021 Eqs. (90)-(102).

Does each printed step follow from the ones before it
(:func:`coursekit.design.discretization.check_thesis_equations`, exact SymPy), and
do the printed coefficients of Eq. (102) follow from the printed gains?
Eq. (102)'s tolerances come from the printed precision: half a unit of the
coefficient's last printed digit, plus what rounding the gains to four
decimals (Eqs. (86)-(88)) can move it.

The rest of chapter 6 (what the discretization does in the sampled-data loop,
what the firmware runs, the thesis's Chapter 7 figures and teles2019's PID as
a discrete controller) is claimed in :mod:`coursekit.claimsets.discrete_loop`.
The printed numbers are read from :mod:`coursekit.sources.cintra2021` (through
:mod:`coursekit.design.discretization`); the recomputations come from
:mod:`coursekit.studies.discrete_pid`.
"""

from __future__ import annotations

from functools import lru_cache

from coursekit.claims import Claim, Tolerance
from coursekit.design.discretization import THESIS_EQ102, THESIS_SAMPLE_TIME, EquationCheck, check_thesis_equations
from coursekit.design.pid import pid_coefficients
from coursekit.studies.discrete_pid import THESIS_PID, thesis_design_unrounded

SOURCE = "cintra2021"

#: The gains are printed to 4 decimals (Eqs. (86)-(88)): each may be off by 5e-5.
GAIN_ROUNDING = 5e-5


def _half_unit(printed: float) -> float:
    text = repr(float(printed))
    decimals = len(text.split(".")[1]) if "." in text else 0
    return 0.5 * 10.0 ** (-decimals)


def eq102_tolerance(name: str, sample_time: float = THESIS_SAMPLE_TIME) -> float:
    """Allowed ``|printed - recomputed|`` for Eq. (102)'s coefficient ``name``.

    Half a unit of the coefficient's last printed digit, plus the largest change
    of the coefficient when each gain moves by :data:`GAIN_ROUNDING`:
    ``|da/dK_p| + |da/dK_i| + |da/dK_d| = 1 + T/2 + 1/T`` for ``a``,
    ``1 + T/2 + 2/T`` for ``b``, ``1/T`` for ``c``.
    """
    T = sample_time
    sensitivity = {"a": 1.0 + T / 2.0 + 1.0 / T, "b": 1.0 + T / 2.0 + 2.0 / T, "c": 1.0 / T}
    if name not in sensitivity:
        raise ValueError(f"name must be 'a', 'b' or 'c', got {name!r}")
    return _half_unit(THESIS_EQ102[name]) + GAIN_ROUNDING * sensitivity[name]


@lru_cache(maxsize=1)
def _equation_checks() -> dict[str, EquationCheck]:
    out: dict[str, EquationCheck] = {}
    for c in check_thesis_equations():
        if c.where == "Eq. (102)":
            continue
        out[c.where] = c
    return out


def _check(where: str) -> EquationCheck:
    key = "Eqs. (99)-(100)" if where in ("Eq. (99)", "Eq. (100)") else where
    return _equation_checks()[key]


# number -> (quantity, printed form, note)
_EQUATIONS: dict[int, tuple[str, str, str]] = {
    90: ("Tustin (trapezoidal) approximation of the integral",
         "int e(t) dt = (z + 1) T_a / ((z - 1) 2) E(z)",
         "Tustin's rule 1/s -> (T/2)(z + 1)/(z - 1). The thesis writes a time-domain integral equal "
         "to a z-domain expression; read it as the operator that replaces 1/s."),
    91: ("backward-Euler approximation of the derivative",
         "d/dt e(t) = (z - 1) / (z T_a) E(z)",
         "The backward difference (e[k] - e[k-1])/T, i.e. s -> (z - 1)/(T z); the same mixed "
         "notation as Eq. (90)."),
    92: ("C(z) term by term", "U(z)/E(z) = K_p + K_i T_a (z + 1)/(2(z - 1)) + K_d (z - 1)/(T_a z)",
         "Eq. (4) with Eqs. (90) and (91) substituted."),
    93: ("C(z) over the common denominator z^2 - z",
         "U(z)/E(z) = [(K_p + K_i T_a/2 + K_d/T_a) z^2 + (-K_p + K_i T_a/2 - 2K_d/T_a) z "
         "+ K_d/T_a . z^-2/z^-2] / (z^2 - z)",
         "Right, but the factor z^-2/z^-2 is printed on the last numerator term only; it equals 1 "
         "there. The text means it to multiply the whole fraction, which is what gives Eq. (97)."),
    94: ("coefficient a", "a = K_p + K_i T_a/2 + K_d/T_a", "Read off Eq. (93)'s z^2 term."),
    95: ("coefficient b", "b = -K_p + K_i T_a/2 - 2 K_d/T_a", "Read off Eq. (93)'s z term."),
    96: ("coefficient c", "c = K_d/T_a", "Read off Eq. (93)'s constant term."),
    97: ("C in powers of z^-1", "U(z)/E(z) = (a + b z^-1 + c z^-2) / (1 - z^-1)",
         "Eq. (93) with numerator and denominator divided by z^2."),
    98: ("cross-multiplied", "U(z) - U(z) z^-1 = a E(z) + b E(z) z^-1 + c E(z) z^-2",
         "Eq. (97) cross-multiplied (compared through the U/E it implies)."),
    99: ("time-shift property of the z-transform", "Z{x[k - n]} = z^-n X[z]",
         "Holds for causal sequences (x[k] = 0 for k < 0), which a controller started at rest is; "
         "the thesis does not state the condition."),
    100: ("z-transform of the unshifted sequence", "Z{x[k]} = X[z]",
          "The definition of X; the n = 0 case of Eq. (99)."),
    101: ("the difference equation", "u(k) = u(k - 1) + a e(k) + b e(k - 1) + c e(k - 2)",
          "Eq. (98) with Eqs. (99)-(100): the velocity (incremental) form of the PID."),
}


def _equation_claim(number: int) -> Claim:
    quantity, printed, note = _EQUATIONS[number]
    where = f"Eq. ({number})"
    return Claim(
        id=f"twip.eq{number}",
        source=SOURCE,
        where=where,
        quantity=quantity,
        published=printed,
        unit="",
        recompute=lambda: _derived_text(where),
        compare=lambda _p, _r: bool(_check(where).matches),
        verdict="reproduced",
        note=note,
    )


def _derived_text(where: str) -> str:
    c = _check(where)
    d = c.derived
    return d if isinstance(d, str) else str(d)


# ---------------------------------------------------------------- Eq. (102)
def _coefficient(name: str) -> float:
    a, b, c = pid_coefficients(*THESIS_PID, THESIS_SAMPLE_TIME)
    return {"a": a, "b": b, "c": c}[name]


def _unrounded_coefficients() -> list[float]:
    return list(pid_coefficients(*thesis_design_unrounded().gains, THESIS_SAMPLE_TIME))


def _eq102_claims() -> list[Claim]:
    what = {"a": "coefficient of e(k)", "b": "coefficient of e(k - 1)", "c": "coefficient of e(k - 2)"}
    out = []
    for name in "abc":
        tol = eq102_tolerance(name)
        out.append(Claim(
            id=f"twip.eq102.{name}",
            source=SOURCE,
            where="Eq. (102)",
            quantity=f"{name}, the {what[name]}, from Eqs. (94)-(96) with the gains of Eqs. (86)-(88), T_a = 5 ms",
            published=THESIS_EQ102[name],
            unit="",
            recompute=lambda name=name: _coefficient(name),
            tolerance=Tolerance(abs=tol),
            verdict="reproduced",
            note=(f"Allowed ±{tol:.4g}: half a unit of the printed last digit plus what rounding the "
                  "gains to four decimals can move it. a and c come out one unit lower in the last "
                  "digit from the printed gains; twip.eq102.unrounded shows why."),
        ))
    out.append(Claim(
        id="twip.eq102.unrounded",
        source=SOURCE,
        where="Eq. (102)",
        quantity="a, b, c from the Section 5.3 design computed without rounding (K = 1.79244...)",
        published=[THESIS_EQ102["a"], THESIS_EQ102["b"], THESIS_EQ102["c"]],
        unit="",
        recompute=_unrounded_coefficients,
        tolerance=Tolerance(abs=0.005),
        verdict="reproduced",
        note="With the unrounded gain K = K_d of the MATLAB design (Apêndice X) every printed digit of "
             "Eq. (102) is reproduced: the thesis computed Eq. (102) before rounding the gains it prints.",
    ))
    return out


def claims() -> list[Claim]:
    out: list[Claim] = [_equation_claim(n) for n in _EQUATIONS]
    out += _eq102_claims()
    return out
