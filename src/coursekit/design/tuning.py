"""Tuning methods for a second-order plant: every method of teles2019, done by the book.

The plant is ``G(s) = b0 / (s^2 + a1 s + a0)`` (teles2019's pendulum, radians
per volt). All loops are unity negative feedback with the controller in series,
``e = r - y``, unless a function says otherwise.

=====================================  ==========================================
teles2019                              here
=====================================  ==========================================
Section 3.3, Ziegler-Nichols           :func:`routh_array`, :func:`ultimate_gain`,
                                       :func:`ziegler_nichols`
Section 3.5, frequency response        :func:`margins`, :func:`pid_frequency_response`
Section 3.6, PID by pole placement     :func:`pid_pole_placement` (SymPy)
Section 3.7, pole cancellation         :func:`pid_pole_cancellation`
Section 3.9, lead-lag by pole          :func:`lead_lag_pole_placement` (SymPy)
placement
Section 3.10, state feedback           :func:`controllability_matrix`, :func:`ackermann`,
                                       :func:`reference_gain`, :func:`state_feedback_integral`
Section 4, results                     :func:`closed_loop_metrics`, :func:`method_table`
=====================================  ==========================================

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
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from numbers import Real
from typing import Any, Literal

import control
import numpy as np
import sympy as sp

from coursekit.metrics import step_metrics

__all__ = [
    "LeadLag",
    "LoopMetrics",
    "Margins",
    "PID",
    "REQUIREMENT",
    "Requirement",
    "UltimateGain",
    "ZN_ULTIMATE_GAIN_TABLE",
    "ZieglerNicholsGains",
    "ackermann",
    "closed_loop_for",
    "closed_loop_metrics",
    "controllability_matrix",
    "damping_variants_table",
    "design_poles",
    "designs",
    "disturbance_loop",
    "lead_lag_pole_placement",
    "margins",
    "pid_frequency_response",
    "pid_pole_cancellation",
    "pid_pole_placement",
    "pid_pole_placement_equations",
    "polynomial_latex",
    "proportional_loop",
    "method_table",
    "reference_gain",
    "robustness_table",
    "routh_array",
    "second_order_coefficients",
    "step_samples",
    "state_feedback_integral",
    "state_feedback_loop",
    "ultimate_gain",
    "unity_feedback",
    "ziegler_nichols",
]

s = sp.Symbol("s")
Kp_s, Ki_s, Kd_s = sp.symbols("K_p K_i K_d", real=True)


# --------------------------------------------------------------------------------------
# validation
# --------------------------------------------------------------------------------------
def _finite(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        raise ValueError(f"{name} must be a real number, got {type(value).__name__} {value!r}")
    v = float(value)  # type: ignore[arg-type]
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v}")
    return v


def _positive(name: str, value: object) -> float:
    v = _finite(name, value)
    if v <= 0.0:
        raise ValueError(f"{name} must be positive, got {v}")
    return v


def _lti(name: str, sys: object) -> control.TransferFunction | control.StateSpace:
    """``sys`` unchanged if it is a continuous-time SISO LTI system; ValueError naming ``name`` otherwise."""
    if not isinstance(sys, (control.TransferFunction, control.StateSpace)):
        raise ValueError(f"{name} must be a control.TransferFunction or StateSpace, got {type(sys).__name__}")
    if sys.ninputs != 1 or sys.noutputs != 1:
        raise ValueError(f"{name} must be SISO")
    if not sys.isctime():
        raise ValueError(f"{name} must be continuous-time")
    return sys


def _siso(name: str, sys: object) -> control.TransferFunction:
    return control.tf(_lti(name, sys))


def _tf_polys(name: str, sys: object) -> tuple[np.ndarray, np.ndarray]:
    tf = _siso(name, sys)
    num = np.trim_zeros(np.atleast_1d(np.asarray(tf.num[0][0], dtype=float)), "f")
    den = np.trim_zeros(np.atleast_1d(np.asarray(tf.den[0][0], dtype=float)), "f")
    if num.size == 0:
        raise ValueError(f"{name} has a zero numerator")
    return num / den[0], den / den[0]


def second_order_coefficients(plant: object) -> tuple[float, float, float]:
    """``(b0, a1, a0)`` of a plant ``b0 / (s^2 + a1 s + a0)``; ValueError naming ``plant`` otherwise."""
    num, den = _tf_polys("plant", plant)
    if den.size != 3 or num.size != 1:
        raise ValueError(f"plant must be b0/(s^2 + a1 s + a0) (no zeros, two poles), got num {num}, den {den}")
    b0 = float(num[0])
    if b0 == 0.0:
        raise ValueError("plant must have a nonzero gain b0")
    return b0, float(den[1]), float(den[2])


def _poles(name: str, poles: object, count: int) -> np.ndarray:
    try:
        p = np.asarray(poles, dtype=complex).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a sequence of numbers: {exc}") from exc
    if p.size != count:
        raise ValueError(f"{name} must have {count} entries, got {p.size}")
    if not np.all(np.isfinite(p)):
        raise ValueError(f"{name} must be finite")
    poly = np.poly(p)
    if np.max(np.abs(poly.imag)) > 1e-9 * max(1.0, float(np.max(np.abs(poly.real)))):
        raise ValueError(f"{name} must be real or come in complex-conjugate pairs, got {p}")
    return p


def _target_coefficients(poles: np.ndarray) -> np.ndarray:
    return np.real(np.poly(poles))


# --------------------------------------------------------------------------------------
# the controllers
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class PID:
    """Parallel PID ``C(s) = kp + ki/s + kd s`` (teles2019's Section 3.6 form)."""

    kp: float
    ki: float
    kd: float

    def __post_init__(self) -> None:
        for name in ("kp", "ki", "kd"):
            object.__setattr__(self, name, _finite(name, getattr(self, name)))

    def transfer_function(self) -> control.TransferFunction:
        """``(kd s^2 + kp s + ki) / s`` (improper when ``kd != 0``; fine in series with the plant)."""
        if self.ki == 0.0:
            return control.tf([self.kd, self.kp], [1.0]) if self.kd else control.tf([self.kp], [1.0])
        return control.tf([self.kd, self.kp, self.ki], [1.0, 0.0])

    @property
    def zeros(self) -> np.ndarray:
        """The controller's zeros, roots of ``kd s^2 + kp s + ki``."""
        return np.roots(np.trim_zeros([self.kd, self.kp, self.ki], "f"))

    def as_tuple(self) -> tuple[float, float, float]:
        return (self.kp, self.ki, self.kd)


@dataclass(frozen=True)
class LeadLag:
    """``C(s) = K (s + z1)(s + z2) / ((s + p1)(s + p2))`` (teles2019 Section 2.3).

    ``zeros = (z1, z2)`` and ``poles = (p1, p2)`` are the numbers in the factors,
    as the report writes them: the controller's zeros are at ``-z1, -z2``.
    Complex ``z1, z2`` (a conjugate pair) are allowed.
    """

    gain: float
    zeros: tuple[complex, complex]
    poles: tuple[float, float]

    def transfer_function(self) -> control.TransferFunction:
        num = self.gain * np.real(np.poly([-z for z in self.zeros]))
        den = np.real(np.poly([-p for p in self.poles]))
        return control.tf(num, den)

    @property
    def static_gain(self) -> float:
        """``C(0) = K z1 z2 / (p1 p2)``."""
        return float(np.real(self.gain * self.zeros[0] * self.zeros[1] / (self.poles[0] * self.poles[1])))


def unity_feedback(controller: object, plant: object) -> control.TransferFunction:
    """Closed loop ``C G / (1 + C G)`` of a controller (PID, LeadLag or LTI) in series with ``plant``."""
    if isinstance(controller, (PID, LeadLag)):
        C = controller.transfer_function()
    else:
        C = _siso("controller", controller)
    G = _siso("plant", plant)
    return control.feedback(C * G, 1)


# --------------------------------------------------------------------------------------
# Ziegler-Nichols, Section 3.3
# --------------------------------------------------------------------------------------
def routh_array(coefficients: Sequence[object]) -> list[list[sp.Expr]]:
    """The Routh array of a polynomial (highest power first); entries may be symbolic.

    Returns the rows ``s^n, s^(n-1), ..., s^0``; the first column decides
    stability (no sign change: no root in the right half-plane). A zero in the
    first column is left as it is (the epsilon rule is not applied): the caller
    sees it, which is what a lesson on marginal stability needs.
    """
    coeffs = [sp.sympify(cf) for cf in coefficients]
    if len(coeffs) < 2:
        raise ValueError(f"coefficients must have at least two entries, got {len(coeffs)}")
    if coeffs[0] == 0:
        raise ValueError("coefficients must start with a nonzero leading coefficient")
    n = len(coeffs) - 1
    width = n // 2 + 1
    rows = [coeffs[0::2] + [sp.Integer(0)] * (width - len(coeffs[0::2])),
            coeffs[1::2] + [sp.Integer(0)] * (width - len(coeffs[1::2]))]
    for _ in range(n - 1):
        above, prev = rows[-2], rows[-1]
        if prev[0] == 0:
            rows.append([sp.Integer(0)] * width)
            continue
        new = [sp.simplify((prev[0] * above[j + 1] - above[0] * prev[j + 1]) / prev[0])
               for j in range(width - 1)] + [sp.Integer(0)]
        rows.append(new)
    return rows


@dataclass(frozen=True)
class UltimateGain:
    """The proportional gain ``k_cr`` that puts the loop on the stability boundary,
    with the oscillation's frequency ``omega`` (rad/s) and period ``p_cr = 2 pi / omega`` (s)."""

    k_cr: float
    omega: float

    @property
    def p_cr(self) -> float:
        return 2.0 * math.pi / self.omega


def proportional_characteristic_polynomial(plant: object) -> sp.Poly:
    """``den(s) + K num(s)``: the closed-loop characteristic polynomial under ``u = K e`` (symbol ``K``)."""
    num, den = _tf_polys("plant", plant)
    Ksym = sp.Symbol("K", real=True)
    d = sum(sp.Float(float(c)) * s**i for i, c in enumerate(den[::-1]))
    n = sum(sp.Float(float(c)) * s**i for i, c in enumerate(num[::-1]))
    return sp.Poly(sp.expand(d + Ksym * n), s)


def ultimate_gain(plant: object, tol: float = 1e-9) -> UltimateGain | None:
    """The smallest positive gain making ``den(s) + K num(s)`` have roots ``+/- j omega``, ``omega > 0``.

    ``None`` if no finite positive gain does: then Ziegler and Nichols's
    ultimate-gain method does not apply to the plant. Method: with
    ``s = j omega``, ``D(j omega) + K N(j omega) = 0`` needs ``K = -D/N`` real and
    positive; ``Im(D conj(N)) = 0`` is a polynomial in ``omega`` alone, whose
    positive roots are the only candidates. For ``b0/(s^2 + a1 s + a0)`` with
    ``a1 > 0`` it is ``-a1 b0 omega = 0``: only ``omega = 0``, so no ultimate
    gain (the Routh array's first column, ``1, a1, a0 + b0 K``, never changes
    sign for ``K > 0``).
    """
    num, den = _tf_polys("plant", plant)
    w = sp.Symbol("omega", real=True)
    D = sp.expand(sum(sp.Float(float(c)) * (sp.I * w) ** i for i, c in enumerate(den[::-1])))
    N = sp.expand(sum(sp.Float(float(c)) * (sp.I * w) ** i for i, c in enumerate(num[::-1])))
    cross = sp.expand(sp.im(D * sp.conjugate(N)))
    best: UltimateGain | None = None
    if cross == 0:
        candidates: list[float] = []
    else:
        coeffs = [complex(c) for c in sp.Poly(cross, w).all_coeffs()]
        candidates = [r.real for r in np.roots(np.real(coeffs))
                      if abs(r.imag) <= tol * max(1.0, abs(r)) and r.real > tol]
    for omega in sorted(candidates):
        Dv = complex(D.subs(w, omega))
        Nv = complex(N.subs(w, omega))
        if abs(Nv) == 0.0:
            continue
        k = -Dv / Nv
        if abs(k.imag) > 1e-6 * max(1.0, abs(k)) or k.real <= 0.0:
            continue
        if best is None or k.real < best.k_cr:
            best = UltimateGain(float(k.real), float(omega))
    return best


def proportional_loop(plant: object, gain: float) -> tuple[float, float]:
    """``(damping ratio, oscillation period)`` of ``b0/(s^2+a1 s+a0)`` under ``u = gain * e``.

    Closed loop ``s^2 + a1 s + (a0 + b0 gain)``. The period is ``inf`` when the
    loop does not oscillate.
    """
    b0, a1, a0 = second_order_coefficients(plant)
    k = _finite("gain", gain)
    w2 = a0 + b0 * k
    if w2 <= 0:
        raise ValueError(f"gain: the loop is unstable or non-oscillatory for gain = {k}")
    zeta = a1 / (2.0 * math.sqrt(w2))
    if zeta >= 1.0:
        return zeta, math.inf
    wd = math.sqrt(w2) * math.sqrt(1.0 - zeta**2)
    return zeta, 2.0 * math.pi / wd


#: Ziegler-Nichols ultimate-gain rules (Ogata, Table 8-2; teles2019 Table 2):
#: kind -> (Kp / Kcr, Ti / Pcr, Td / Pcr).
ZN_ULTIMATE_GAIN_TABLE: dict[str, tuple[float, float, float]] = {
    "P": (0.5, math.inf, 0.0),
    "PI": (0.45, 1.0 / 1.2, 0.0),
    "PID": (0.6, 0.5, 0.125),
}


@dataclass(frozen=True)
class ZieglerNicholsGains:
    """``Kp``, ``Ti``, ``Td`` of the standard (ISA) form ``Kp (1 + 1/(Ti s) + Td s)``."""

    kind: str
    kp: float
    ti: float
    td: float

    @property
    def pid(self) -> PID:
        """The same controller in parallel form: ``ki = Kp/Ti``, ``kd = Kp Td``."""
        ki = 0.0 if math.isinf(self.ti) else self.kp / self.ti
        return PID(self.kp, ki, self.kp * self.td)


def ziegler_nichols(k_cr: float, p_cr: float, kind: str = "PID") -> ZieglerNicholsGains:
    """Ziegler-Nichols ultimate-gain tuning from ``k_cr`` and ``p_cr`` (seconds)."""
    if kind not in ZN_ULTIMATE_GAIN_TABLE:
        raise ValueError(f"kind must be one of {tuple(ZN_ULTIMATE_GAIN_TABLE)}, got {kind!r}")
    k = _positive("k_cr", k_cr)
    p = _positive("p_cr", p_cr)
    a, b, c = ZN_ULTIMATE_GAIN_TABLE[kind]
    return ZieglerNicholsGains(kind, a * k, b * p, c * p)


# --------------------------------------------------------------------------------------
# pole placement PID, Section 3.6; pole cancellation, Section 3.7
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class PolePlacementEquations:
    """The symbolic steps of a PID pole placement, for a notebook to show."""

    characteristic: sp.Expr
    target: sp.Expr
    equations: tuple[sp.Eq, ...]
    solution: dict[sp.Symbol, sp.Expr]


def pid_pole_placement_equations(b0: object, a1: object, a0: object,
                                 target: Sequence[object]) -> PolePlacementEquations:
    """Match ``s(s^2 + a1 s + a0) + b0 (Kd s^2 + Kp s + Ki)`` with a monic cubic, in SymPy.

    ``b0, a1, a0`` and the target coefficients ``(q2, q1, q0)`` may be numbers
    or symbols; the equations are solved with :func:`sympy.solve`.
    """
    b0_, a1_, a0_ = (sp.nsimplify(x) if isinstance(x, (int, float)) else sp.sympify(x) for x in (b0, a1, a0))
    if len(target) != 3:
        raise ValueError(f"target must be (q2, q1, q0), got {len(target)} entries")
    q = [sp.sympify(x) for x in target]
    char = sp.expand(s * (s**2 + a1_ * s + a0_) + b0_ * (Kd_s * s**2 + Kp_s * s + Ki_s))
    tgt = s**3 + q[0] * s**2 + q[1] * s + q[2]
    cp = sp.Poly(char, s).all_coeffs()
    tp = sp.Poly(tgt, s).all_coeffs()
    eqs = tuple(sp.Eq(a, b) for a, b in zip(cp[1:], tp[1:]))
    sol = sp.solve(eqs, [Kp_s, Ki_s, Kd_s], dict=True)
    if not sol:
        raise ValueError("target: the pole-placement equations have no solution")
    return PolePlacementEquations(char, tgt, eqs, sol[0])


def polynomial_latex(expr: sp.Expr, var: sp.Symbol = s) -> str:
    """LaTeX of a polynomial in ``var`` with its terms in descending powers, coefficients grouped."""
    poly = sp.Poly(sp.expand(expr), var)
    parts = []
    for (k,), coef in sorted(poly.terms(), key=lambda t: -t[0][0]):
        c = sp.factor_terms(coef)
        ctex = sp.latex(c)
        if isinstance(c, sp.Add):
            ctex = rf"\left({ctex}\right)"
        power = "" if k == 0 else (sp.latex(var) if k == 1 else f"{sp.latex(var)}^{{{k}}}")
        if k and c.is_number and float(c) == 1.0:
            term = power
        elif not k:
            term = ctex
        else:
            term = f"{ctex}\\,{power}"
        parts.append(term)
    return " + ".join(parts).replace("+ -", "- ")


def pid_pole_placement(plant: object, poles: Sequence[complex]) -> PID:
    """The PID that gives the unity-feedback loop the three closed-loop ``poles``.

    The closed loop's characteristic polynomial
    ``s^3 + (a1 + b0 Kd) s^2 + (a0 + b0 Kp) s + b0 Ki`` is matched with
    ``prod(s - p)`` and solved symbolically (:func:`pid_pole_placement_equations`).
    """
    b0, a1, a0 = second_order_coefficients(plant)
    p = _poles("poles", poles, 3)
    q = _target_coefficients(p)
    vals = {sp.Symbol("b0"): b0, sp.Symbol("a1"): a1, sp.Symbol("a0"): a0,
            sp.Symbol("q2"): q[1], sp.Symbol("q1"): q[2], sp.Symbol("q0"): q[3]}
    g = {k: float(v.subs(vals)) for k, v in _generic_pid_solution().items()}
    return PID(g[Kp_s], g[Ki_s], g[Kd_s])


@lru_cache(maxsize=1)
def _generic_pid_solution() -> dict[sp.Symbol, sp.Expr]:
    """The pole-placement PID gains in terms of ``b0, a1, a0, q2, q1, q0`` (solved once)."""
    return pid_pole_placement_equations(sp.Symbol("b0"), sp.Symbol("a1"), sp.Symbol("a0"),
                                        sp.symbols("q2 q1 q0")).solution


def pid_pole_cancellation(plant: object, closed_loop_pole: float) -> PID:
    """The PID whose zeros cancel both plant poles, leaving a first-order loop.

    ``C(s) = Kd (s^2 + a1 s + a0)/s`` makes ``C G = b0 Kd / s`` and the closed
    loop ``lambda / (s + lambda)`` with ``lambda = b0 Kd``. ``closed_loop_pole``
    is ``lambda > 0`` (the closed-loop pole is at ``-lambda``).
    """
    b0, a1, a0 = second_order_coefficients(plant)
    lam = _positive("closed_loop_pole", closed_loop_pole)
    kd = lam / b0
    return PID(kd * a1, kd * a0, kd)


def design_poles(overshoot_pct: float, settling_time: float) -> tuple[complex, complex]:
    """The dominant pole pair for a percent overshoot and a 2 % settling time.

    ``zeta = -ln(OS) / sqrt(pi^2 + ln(OS)^2)``, ``sigma = 4 / t_s`` (the usual
    envelope estimate), ``omega_d = sigma sqrt(1 - zeta^2) / zeta``.
    """
    os_ = _positive("overshoot_pct", overshoot_pct)
    if os_ >= 100.0:
        raise ValueError(f"overshoot_pct must be below 100, got {os_}")
    ts = _positive("settling_time", settling_time)
    lnos = math.log(os_ / 100.0)
    zeta = -lnos / math.sqrt(math.pi**2 + lnos**2)
    sigma = 4.0 / ts
    wd = sigma * math.sqrt(1.0 - zeta**2) / zeta
    return complex(-sigma, wd), complex(-sigma, -wd)


# --------------------------------------------------------------------------------------
# frequency response, Section 3.5
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Margins:
    """Stability margins of a loop transfer function ``L(s)``.

    ``gain_margin`` (absolute, not dB) at the phase crossover ``phase_crossover``
    (rad/s; ``nan`` if the phase never reaches -180 degrees, then the gain margin
    is ``inf``); ``phase_margin`` (degrees) at the gain crossover
    ``gain_crossover`` (``nan`` if ``|L|`` never crosses 1, then the phase margin
    is ``inf``); ``peak_gain``: ``max |L(j omega)|`` on a fine grid.
    """

    gain_margin: float
    phase_margin: float
    phase_crossover: float
    gain_crossover: float
    peak_gain: float
    peak_frequency: float

    @property
    def has_gain_crossover(self) -> bool:
        return not math.isnan(self.gain_crossover)

    @property
    def has_phase_crossover(self) -> bool:
        return not math.isnan(self.phase_crossover)


def margins(loop: object) -> Margins:
    """:func:`control.margin` of ``loop`` and the peak of ``|L(j omega)|``."""
    L = _siso("loop", loop)
    gm, pm, wcg, wcp = control.margin(L)
    w = np.logspace(-3, 3, 20001)
    mag = np.abs(np.squeeze(L(1j * w)))
    i = int(np.argmax(mag))
    return Margins(float(gm), float(pm), float(wcg), float(wcp), float(mag[i]), float(w[i]))


def pid_frequency_response(plant: object, crossover: float, phase_margin: float,
                           ti_over_td: float = 4.0) -> PID:
    """A PID that makes ``|L(j wc)| = 1`` with the given phase margin (degrees) at ``wc``.

    With ``C(jw) = Kp (1 + j(w Td - 1/(w Ti)))`` and ``Ti = ti_over_td * Td``
    (4 is Ziegler and Nichols's ratio), the phase the controller must add at
    ``wc`` is ``theta = -180 + PM - angle(G(j wc))``; then ``Kp = cos(theta)/|G|``
    and ``x = wc Td`` solves ``x - 1/(alpha x) = tan(theta)``. Needs
    ``|theta| < 90`` degrees (a PID cannot add more): ValueError naming
    ``crossover`` otherwise.
    """
    wc = _positive("crossover", crossover)
    pm = _finite("phase_margin", phase_margin)
    if not 0.0 < pm < 90.0:
        raise ValueError(f"phase_margin must be between 0 and 90 degrees, got {pm}")
    alpha = _positive("ti_over_td", ti_over_td)
    G = _siso("plant", plant)
    gj = complex(np.squeeze(G(1j * wc)))
    theta = math.radians(-180.0 + pm) - np.angle(gj)
    theta = (theta + math.pi) % (2 * math.pi) - math.pi
    if abs(theta) >= math.pi / 2:
        raise ValueError(
            f"crossover: at {wc} rad/s the PID would have to add {math.degrees(theta):.1f} degrees "
            "of phase; choose another crossover")
    kp = math.cos(theta) / abs(gj)
    tan = math.tan(theta)
    x = (tan + math.sqrt(tan**2 + 4.0 / alpha)) / 2.0
    td = x / wc
    ti = alpha * td
    return PID(kp, kp / ti, kp * td)


# --------------------------------------------------------------------------------------
# lead-lag by pole placement, Section 3.9
# --------------------------------------------------------------------------------------
def lead_lag_pole_placement(plant: object, poles: Sequence[complex], lag_pole: float) -> LeadLag:
    """The lead-lag ``K (s+z1)(s+z2)/((s+p1)(s+p2))`` giving the closed loop four ``poles``.

    ``p1 = lag_pole`` is chosen (as teles2019 chose 0.6); the unknowns ``K``,
    ``n1 = K(z1+z2)``, ``n0 = K z1 z2`` and ``p2`` enter the characteristic
    polynomial ``(s^2+a1 s+a0)(s+p1)(s+p2) + b0 (K s^2 + n1 s + n0)`` linearly, so
    the four coefficient equations have one solution (SymPy). ``z1, z2`` are the
    roots' negatives, possibly a complex pair.
    """
    b0, a1, a0 = second_order_coefficients(plant)
    p = _poles("poles", poles, 4)
    p1 = _finite("lag_pole", lag_pole)
    q = _target_coefficients(p)
    Kk, n1, n0, p2 = sp.symbols("K n_1 n_0 p_2")
    char = sp.expand((s**2 + a1 * s + a0) * (s + p1) * (s + p2) + b0 * (Kk * s**2 + n1 * s + n0))
    coeffs = sp.Poly(char, s).all_coeffs()
    eqs = [sp.Eq(cf, float(qq)) for cf, qq in zip(coeffs[1:], q[1:])]
    sol = sp.linsolve(eqs, [Kk, n1, n0, p2])
    if not sol:
        raise ValueError("poles: no lead-lag of this form places these poles")
    (values,) = sol
    if any(val.free_symbols for val in values):
        raise ValueError("poles: the lead-lag equations do not determine the controller")
    v = {k: float(val) for k, val in zip((Kk, n1, n0, p2), values)}
    if v[Kk] == 0.0:
        raise ValueError("poles: the solution has K = 0")
    zr = np.roots([1.0, v[n1] / v[Kk], v[n0] / v[Kk]])
    zs = tuple(complex(-z) if abs(z.imag) > 1e-12 else complex(-z.real) for z in zr)
    return LeadLag(v[Kk], (zs[0], zs[1]), (p1, v[p2]))


# --------------------------------------------------------------------------------------
# state feedback, Section 3.10
# --------------------------------------------------------------------------------------
def _matrices(A: object, B: object) -> tuple[np.ndarray, np.ndarray]:
    try:
        An = np.atleast_2d(np.asarray(A, dtype=float))
        Bn = np.asarray(B, dtype=float).reshape(-1, 1)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"A and B must be numeric arrays: {exc}") from exc
    n = An.shape[0]
    if An.shape != (n, n):
        raise ValueError(f"A must be square, got shape {An.shape}")
    if Bn.shape[0] != n:
        raise ValueError(f"B must have {n} rows (one input), got shape {np.shape(B)}")
    if not (np.all(np.isfinite(An)) and np.all(np.isfinite(Bn))):
        raise ValueError("A and B must be finite")
    return An, Bn


def controllability_matrix(A: object, B: object) -> np.ndarray:
    """``[B, AB, ..., A^(n-1) B]`` (single input)."""
    An, Bn = _matrices(A, B)
    cols = [Bn]
    for _ in range(An.shape[0] - 1):
        cols.append(An @ cols[-1])
    return np.hstack(cols)


def ackermann(A: object, B: object, poles: Sequence[complex]) -> np.ndarray:
    """State-feedback gain ``K`` (``u = -K x``) by Ackermann's formula, written out.

    ``K = [0 ... 0 1] Mc^-1 phi(A)`` with ``Mc`` the controllability matrix and
    ``phi`` the desired characteristic polynomial evaluated at the matrix ``A``
    (Horner's scheme). Raises ValueError naming ``A`` if ``(A, B)`` is not
    controllable. Returns a 1-D array of length ``n``.
    """
    An, Bn = _matrices(A, B)
    n = An.shape[0]
    p = _poles("poles", poles, n)
    Mc = controllability_matrix(An, Bn)
    if abs(np.linalg.det(Mc)) <= 1e-12 * max(1.0, np.linalg.norm(Mc) ** n):
        raise ValueError("A, B: the pair is not controllable (det of the controllability matrix is 0)")
    coeffs = _target_coefficients(p)
    phi = np.zeros((n, n))
    for cf in coeffs:
        phi = phi @ An + cf * np.eye(n)
    last = np.zeros((1, n))
    last[0, -1] = 1.0
    return (last @ np.linalg.solve(Mc, phi)).reshape(-1)


def reference_gain(A: object, B: object, C: object, K: object) -> float:
    """``Nbar`` with ``u = Nbar r - K x`` giving zero steady-state error to a step:
    ``Nbar = -1 / (C (A - B K)^-1 B)``."""
    An, Bn = _matrices(A, B)
    Cn = np.asarray(C, dtype=float).reshape(1, -1)
    Kn = np.asarray(K, dtype=float).reshape(1, -1)
    if Cn.shape[1] != An.shape[0] or Kn.shape[1] != An.shape[0]:
        raise ValueError(f"C and K must have {An.shape[0]} entries")
    dc = float((Cn @ np.linalg.solve(An - Bn @ Kn, Bn))[0, 0])
    if dc == 0.0:
        raise ValueError("K: the closed loop has zero DC gain; no reference gain can fix that")
    return -1.0 / dc


def state_feedback_loop(A: object, B: object, C: object, K: object,
                        nbar: float = 1.0) -> control.StateSpace:
    """Closed loop ``r -> y`` with ``u = nbar r - K x``."""
    An, Bn = _matrices(A, B)
    Cn = np.asarray(C, dtype=float).reshape(1, -1)
    Kn = np.asarray(K, dtype=float).reshape(1, -1)
    nb = _finite("nbar", nbar)
    return control.ss(An - Bn @ Kn, Bn * nb, Cn, np.zeros((1, 1)))


def state_feedback_integral(A: object, B: object, C: object,
                            poles: Sequence[complex]) -> tuple[np.ndarray, float]:
    """Gains ``(K, ki)`` of ``u = -K x + ki xi``, ``xi' = r - y`` (integral action).

    The augmented system ``[x; xi]`` has ``A_a = [[A, 0], [-C, 0]]``,
    ``B_a = [B; 0]``; its ``n + 1`` closed-loop ``poles`` are placed with
    :func:`ackermann`, and ``K_a = [K, -ki]``.
    """
    An, Bn = _matrices(A, B)
    n = An.shape[0]
    Cn = np.asarray(C, dtype=float).reshape(1, -1)
    if Cn.shape[1] != n:
        raise ValueError(f"C must have {n} entries")
    Aa = np.block([[An, np.zeros((n, 1))], [-Cn, np.zeros((1, 1))]])
    Ba = np.vstack([Bn, np.zeros((1, 1))])
    Ka = ackermann(Aa, Ba, poles)
    return Ka[:n], float(-Ka[n])


def integral_loop(A: object, B: object, C: object, K: object, ki: float) -> control.StateSpace:
    """Closed loop ``r -> y`` of :func:`state_feedback_integral`'s controller."""
    An, Bn = _matrices(A, B)
    n = An.shape[0]
    Cn = np.asarray(C, dtype=float).reshape(1, -1)
    Kn = np.asarray(K, dtype=float).reshape(1, -1)
    k_i = _finite("ki", ki)
    Acl = np.block([[An - Bn @ Kn, Bn * k_i], [-Cn, np.zeros((1, 1))]])
    Bcl = np.vstack([np.zeros((n, 1)), np.ones((1, 1))])
    Ccl = np.hstack([Cn, np.zeros((1, 1))])
    return control.ss(Acl, Bcl, Ccl, np.zeros((1, 1)))


def companion_form(plant: object) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(A, B, C)`` of ``b0/(s^2+a1 s+a0)`` with ``x = [theta, theta']`` (teles2019 Section 3.2)."""
    b0, a1, a0 = second_order_coefficients(plant)
    return np.array([[0.0, 1.0], [-a0, -a1]]), np.array([[0.0], [b0]]), np.array([[1.0, 0.0]])


# --------------------------------------------------------------------------------------
# step metrics of a closed loop (Section 4)
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Requirement:
    """teles2019's requirement (Abstract): overshoot below 40 %, settling within 4 s."""

    max_overshoot_pct: float = 40.0
    max_settling_time: float = 4.0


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
    T = _lti("system", system)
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
    The response is computed exactly at the samples (``control.step_response``).
    """
    T = _lti("closed_loop", closed_loop)
    poles = control.poles(T)
    pol = tuple(complex(p) for p in poles)
    if np.any(poles.real >= 0):
        return LoopMetrics(False, math.nan, math.inf, math.nan, math.nan, pol)
    final = float(np.real(control.dcgain(T)))
    if t_final is None:
        slow = float(np.min(-poles.real))
        tf = min(max(12.0 / slow, 10.0), 5000.0)
    else:
        tf = _positive("t_final", t_final)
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

#: teles2019's controllers exactly as printed.
REPORT_ZN_PI = PID(kp=7.47, ki=0.14, kd=0.0)             # Section 3.3, "7.47 + 0.14/s"
REPORT_ZN_KCR, REPORT_ZN_PCR = 17.0, 9.0                  # Section 3.3
REPORT_PP_PID = PID(kp=0.591, ki=25.208, kd=2.521)       # Section 3.6 / 4.3
REPORT_PP_THIRD_POLE = -3.3                               # Section 3.6
REPORT_LEAD_LAG = LeadLag(10.0, (9.0, 4.0), (0.6, 10.0))  # Section 3.9 / 4.4
REPORT_STATE_GAIN = (183.24, 2.14)                        # Section 3.10
REPORT_REFERENCE_DEG = 45.0                               # Sections 3.3, 4.1, 4.3: the set point, degrees
REPORT_C, REPORT_J = 0.00349, 0.00498                     # Section 3.1: c and J as printed
REPORT_S310_A1 = 0.7                                      # Section 3.10: a1 of p_a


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


@dataclass(frozen=True)
class StateFeedbackLaw:
    """``u = nbar r - K x`` on ``x = [theta, theta']``, plus ``ki * integral(r - y)`` if ``ki`` is given."""

    K: tuple[float, float]
    nbar: float = 1.0
    ki: float | None = None

    def closed_loop(self, plant: object) -> control.StateSpace:
        A, B, C = companion_form(plant)
        if self.ki is None:
            return state_feedback_loop(A, B, C, self.K, self.nbar)
        return integral_loop(A, B, C, self.K, self.ki)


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
    from coursekit.lti import propeller_plant

    G = propeller_plant("printed") if plant is None else _siso("plant", plant)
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


def method_table(plant: object = None, requirement: Requirement = REQUIREMENT,
                 plant_label: str = "G(s) as printed") -> Any:
    """:func:`designs` with their step metrics, as a :class:`coursekit.display.Table`."""
    from coursekit.display import Table

    def num(v: float) -> str:
        return "0" if abs(v) < 1e-9 else f"{v:.3g}"

    rows = []
    for d in designs(plant):
        m = d.metrics()
        text = d.controller + (f" ({d.note})" if d.note else "")
        who = f"{d.where} ({'report' if d.by == 'teles2019' else 'course'})"
        if m is None:
            rows.append([d.method, who, text, "—", "—", "—", "—"])
            continue
        if not m.stable:
            rows.append([d.method, who, text, "unstable", "—", "—", "no"])
            continue
        rows.append([d.method, who, text, num(m.overshoot_pct), num(m.settling_time),
                     num(m.steady_state_error), "yes" if m.meets(requirement) else "no"])
    return Table(["method", "section (by)", "controller", "OS %", "t_s (s)", "e_ss", "meets"], rows,
                 caption=(f"Every method on {plant_label}; requirement: overshoot < "
                          f"{requirement.max_overshoot_pct:g} %, settling (2 %) within "
                          f"{requirement.max_settling_time:g} s; metrics as MATLAB measures them "
                          "(against the final value)"))


def robustness_table(requirement: Requirement = REQUIREMENT) -> Any:
    """The course's designs (made for G(s) as printed) run on the identified plant too.

    The identified plant (omega_n = 3.1621, zeta = 0.1137, K = 0.00651) differs
    from the printed G(s) in its damping (0.719 against 0.632) and slightly in
    gain; a design that relies on cancelling the plant's poles sees them move.
    """
    from coursekit.display import Table
    from coursekit.lti import propeller_plant

    G_id = propeller_plant("identified")
    rows = []
    for d in designs():
        if d.by != "course" or d.law is None:
            continue
        m, n = d.metrics(), closed_loop_metrics(closed_loop_for(d.law, G_id))
        rows.append([d.method, d.controller.split(":")[0], f"{m.overshoot_pct:.3g}", f"{m.settling_time:.3g}",
                     f"{n.overshoot_pct:.3g}", f"{n.settling_time:.3g}", "yes" if n.meets(requirement) else "no"])
    return Table(["method", "design", "OS % printed", "t_s printed", "OS % identified",
                  "t_s identified", "meets"], rows,
                 caption="The course's controllers, designed for G(s) as printed, on the identified plant")


def disturbance_loop(controller: PID | LeadLag, plant: object) -> control.TransferFunction:
    """Response of the angle to a step *input* disturbance (a torque, in volts): ``G / (1 + C G)``."""
    C = controller.transfer_function()
    G = _siso("plant", plant)
    return control.feedback(G, C)


def damping_variants_table() -> Any:
    """The report's four values of the damping coefficient ``a1`` of ``s^2 + a1 s + 9.998``.

    Eq. (9) (``2 zeta omega_n``), G(s) as printed, ``c/J`` from the printed c and J,
    and Section 3.10's ``p_a``; each with its damping ratio and the open-loop
    step response's overshoot (against the final value) and settling time.
    """
    from coursekit.display import Table
    from coursekit.params import TELES2019_PRINTED_PLANT as P
    from coursekit.params import PropellerPendulumParams

    p = PropellerPendulumParams()
    variants = [("Eq. (9), 2 zeta omega_n", 2 * p.zeta * p.omega_n),
                ("G(s) as printed (Section 3.1)", P.a1),
                (f"c/J with the printed c = {REPORT_C:g}, J = {REPORT_J:g}", REPORT_C / REPORT_J),
                ("p_a of Section 3.10", REPORT_S310_A1)]
    rows = []
    for label, a1 in variants:
        G = control.tf([P.b0], [1.0, a1, P.a0])
        m = closed_loop_metrics(control.ss(G))
        zeta = a1 / (2 * math.sqrt(P.a0))
        pole = np.roots([1.0, a1, P.a0])[0]
        rows.append([label, f"{a1:.4g}", f"{zeta:.4g}", f"{pole.real:.4g} ± j{abs(pole.imag):.4g}",
                     f"{m.overshoot_pct:.3g}", f"{m.settling_time:.3g}"])
    return Table(["where", "a1 (1/s)", "zeta", "poles", "open-loop overshoot %", "settling time s"], rows,
                 caption=f"One plant, four damping coefficients: b0 = {P.b0:g}, a0 = {P.a0:g} throughout")


# --------------------------------------------------------------------------------------
# figures (matplotlib is imported only when a figure is drawn)
# --------------------------------------------------------------------------------------
def step_figure(loops: Mapping[str, object], t_final: float = 8.0, requirement: Requirement | None = REQUIREMENT,
                ylim: tuple[float, float] | None = None, ylabel: str = r"$\theta / \theta_{ref}$",
                reference: float | None = 1.0) -> Any:
    """Unit-step responses of LTI systems (closed loops by default), with the requirement's limits.

    ``requirement=None`` and ``reference=None`` leave out the limit lines and the
    reference line (for open-loop or disturbance responses).
    """
    import logging

    import matplotlib.pyplot as plt

    logging.getLogger("matplotlib").setLevel(logging.ERROR)
    tf = _positive("t_final", t_final)
    if not loops:
        raise ValueError("loops must not be empty")
    t = np.linspace(0.0, tf, 4001)
    fig, ax = plt.subplots(figsize=(7.0, 3.6), layout="constrained")
    for name, T in loops.items():
        ax.plot(t, step_samples(_lti(name, T), t), label=name)
    if reference is not None:
        ax.axhline(reference, color="k", lw=0.8)
    if requirement is not None:
        ax.axhline(1.0 + requirement.max_overshoot_pct / 100.0, color="tab:red", ls=":", lw=1,
                   label=f"overshoot limit ({requirement.max_overshoot_pct:g} %)")
        ax.axvline(requirement.max_settling_time, color="tab:red", ls="--", lw=1,
                   label=f"settling deadline ({requirement.max_settling_time:g} s)")
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    if ylim is not None:
        ax.set_ylim(*ylim)
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small", loc="best")
    return fig


def bode_figure(systems: Mapping[str, object], w_min: float = 0.1, w_max: float = 100.0) -> Any:
    """Bode magnitude (dB) and phase (degrees) of loop transfer functions, with 0 dB and -180 deg lines."""
    import logging

    import matplotlib.pyplot as plt

    logging.getLogger("matplotlib").setLevel(logging.ERROR)
    lo, hi = _positive("w_min", w_min), _positive("w_max", w_max)
    if not lo < hi:
        raise ValueError(f"w_min must be below w_max, got {lo} and {hi}")
    if not systems:
        raise ValueError("systems must not be empty")
    w = np.logspace(math.log10(lo), math.log10(hi), 2000)
    fig, (ax_m, ax_p) = plt.subplots(2, 1, figsize=(7.0, 5.0), sharex=True, layout="constrained")
    for name, L in systems.items():
        resp = np.squeeze(_siso(name, L)(1j * w))
        ax_m.semilogx(w, 20 * np.log10(np.abs(resp)), label=name)
        ax_p.semilogx(w, np.degrees(np.unwrap(np.angle(resp))), label=name)
    ax_m.axhline(0.0, color="k", lw=0.8)
    ax_p.axhline(-180.0, color="k", lw=0.8)
    ax_m.set_ylabel("magnitude (dB)")
    ax_p.set_ylabel("phase (deg)")
    ax_p.set_xlabel(r"$\omega$ (rad/s)")
    for ax in (ax_m, ax_p):
        ax.grid(alpha=0.3, which="both")
    ax_m.legend(fontsize="small")
    return fig


def proportional_sweep_figure(plant: object, gains: Sequence[float] | np.ndarray,
                              report_gain: float | None = None, report_period: float | None = None) -> Any:
    """Damping ratio and oscillation period of the proportional loop against the gain."""
    import logging

    import matplotlib.pyplot as plt

    logging.getLogger("matplotlib").setLevel(logging.ERROR)
    ks = np.asarray(gains, dtype=float).reshape(-1)
    if ks.size < 2:
        raise ValueError("gains must have at least two values")
    vals = np.array([proportional_loop(plant, float(k)) for k in ks])
    fig, (ax_z, ax_p) = plt.subplots(1, 2, figsize=(8.0, 3.2), layout="constrained")
    ax_z.plot(ks, vals[:, 0])
    ax_z.axhline(0.0, color="k", lw=0.8)
    ax_z.set_xlabel("proportional gain K")
    ax_z.set_ylabel(r"closed-loop damping ratio $\zeta$")
    ax_p.plot(ks, vals[:, 1])
    ax_p.set_xlabel("proportional gain K")
    ax_p.set_ylabel("oscillation period (s)")
    if report_gain is not None:
        for ax in (ax_z, ax_p):
            ax.axvline(report_gain, color="tab:red", ls="--", lw=1, label=f"report's $K_{{cr}}$ = {report_gain:g}")
    if report_period is not None:
        ax_p.axhline(report_period, color="tab:purple", ls=":", lw=1, label=f"report's $P_{{cr}}$ = {report_period:g} s")
    for ax in (ax_z, ax_p):
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small")
    ax_z.set_ylim(bottom=0.0)
    ax_p.set_ylim(bottom=0.0)
    return fig
