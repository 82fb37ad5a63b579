"""From SymPy rational functions to python-control systems.

:func:`to_transfer_function` turns a rational function of ``s`` with numeric
values for its symbols into a :class:`control.TransferFunction`, with the
denominator made monic so that printed coefficients compare directly with the
sources' normalised forms.

:func:`twip_plant` is what later chapters ask for: the robot's tilt-over-wheel-
rate transfer function in one of the named versions of :data:`TWIP_VERSIONS`, or
with every modelling choice given explicitly.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import control
import numpy as np
import sympy as sp

from coursekit.models import twip
from coursekit.params import ChassisInertiaFormula, TwoWheeledPendulumParams

__all__ = [
    "TWIP_VERSIONS",
    "TwipVersion",
    "coefficients",
    "propeller_plant",
    "to_transfer_function",
    "twip_plant",
]


def coefficients(expr: sp.Expr, s: sp.Symbol, values: Mapping[sp.Symbol, float] | None = None,
                 monic: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator coefficients (highest power first)."""
    expr = sp.together(sp.sympify(expr).subs(values or {}))
    num, den = sp.fraction(expr)
    free = (num.free_symbols | den.free_symbols) - {s}
    if free:
        raise ValueError(f"values must give a number for every symbol; missing {sorted(map(str, free))}")
    num_c = np.array([float(c) for c in sp.Poly(sp.expand(num), s).all_coeffs()], dtype=float)
    den_c = np.array([float(c) for c in sp.Poly(sp.expand(den), s).all_coeffs()], dtype=float)
    if not np.all(np.isfinite(num_c)) or not np.all(np.isfinite(den_c)):
        raise ValueError("transfer function coefficients are not finite")
    if den_c[0] == 0:
        raise ValueError("denominator's leading coefficient is zero")
    if monic:
        lead = den_c[0]
        num_c, den_c = num_c / lead, den_c / lead
    return num_c, den_c


def to_transfer_function(expr: sp.Expr, s: sp.Symbol,
                         values: Mapping[sp.Symbol, float] | None = None,
                         monic: bool = True) -> control.TransferFunction:
    """A :class:`control.TransferFunction` from a SymPy rational function of ``s``."""
    num, den = coefficients(expr, s, values, monic=monic)
    return control.tf(num, den)


TwipVersion = Literal["published", "sign-corrected", "hardware-input", "corrected"]


@dataclass(frozen=True)
class _TwipChoice:
    form: twip.Form
    input_reference: twip.InputReference
    chassis_inertia: ChassisInertiaFormula
    description: str


#: The named versions of the robot's plant. Each changes one more thing than the one before.
TWIP_VERSIONS: dict[str, _TwipChoice] = {
    "published": _TwipChoice(
        "published", "ground", "eq62-as-printed",
        "Eq. (64) as printed: the sign of Eq. (58) as printed, the wheel rate relative to the "
        "ground, J_p from Eq. (62)"),
    "sign-corrected": _TwipChoice(
        "corrected", "ground", "eq62-as-printed",
        "Eq. (58)'s sign corrected; otherwise as the thesis"),
    "hardware-input": _TwipChoice(
        "corrected", "chassis", "eq62-as-printed",
        "sign corrected, and the input is the wheel rate relative to the chassis (what the "
        "stepper imposes)"),
    "corrected": _TwipChoice(
        "corrected", "chassis", "uniform-rectangle",
        "sign corrected, chassis-relative input, and J_p of a uniform rectangle"),
}


def twip_plant(version: str | None = "published", *,
               form: twip.Form | None = None,
               input_reference: twip.InputReference | None = None,
               chassis_inertia: ChassisInertiaFormula | None = None,
               params: TwoWheeledPendulumParams | None = None) -> control.TransferFunction:
    """The robot's plant ``Theta_p(s) / (s Theta_r(s))`` (input: a wheel angular rate).

    ``version`` names a row of :data:`TWIP_VERSIONS`; any keyword given overrides
    that row's choice. ``params`` supplies the physical parameters (its own
    ``chassis_inertia`` is replaced by the chosen one).
    """
    if version is not None and version not in TWIP_VERSIONS:
        raise ValueError(f"version must be one of {tuple(TWIP_VERSIONS)} or None, got {version!r}")
    base = TWIP_VERSIONS[version] if version is not None else None
    if base is None and None in (form, input_reference, chassis_inertia):
        raise ValueError("with version=None, give form, input_reference and chassis_inertia")
    form = form or base.form  # type: ignore[union-attr]
    input_reference = input_reference or base.input_reference  # type: ignore[union-attr]
    chassis_inertia = chassis_inertia or base.chassis_inertia  # type: ignore[union-attr]
    p = params or TwoWheeledPendulumParams()
    fields = {k: getattr(p, k) for k in ("g", "m_p", "R", "m_r", "H", "L", "l")}
    p = TwoWheeledPendulumParams(**fields, chassis_inertia=chassis_inertia)
    num, den = _twip_coefficients(form, input_reference, p)
    return control.tf(list(num), list(den))


@lru_cache(maxsize=64)
def _twip_coefficients(form: str, input_reference: str,
                       params: TwoWheeledPendulumParams) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Numeric coefficients of the robot's plant (cached: SymPy is slow)."""
    expr = twip.transfer_function(form=form, input_reference=input_reference, input_quantity="wheel-rate")
    num, den = coefficients(expr, twip.s, twip.numeric_values(params))
    return tuple(num.tolist()), tuple(den.tolist())


def unstable_pole(sys: control.TransferFunction) -> float:
    """The largest real part among the poles (positive: unstable)."""
    poles = control.poles(sys)
    if len(poles) == 0:
        raise ValueError("sys has no poles")
    return float(max(p.real for p in poles))


def time_constant(sys: control.TransferFunction) -> float:
    """``1 / (largest pole real part)``: how fast the unstable mode grows (s)."""
    sigma = unstable_pole(sys)
    return math.inf if sigma <= 0 else 1.0 / sigma


PropellerVersion = Literal["printed", "identified"]


def propeller_plant(version: str = "printed",
                    params: "PropellerPendulumParams | None" = None) -> control.TransferFunction:
    """teles2019's plant ``theta(s) / V(s)`` (rad per volt).

    ``"printed"``: G(s) = 1.3088 / (s^2 + 0.632 s + 9.998), exactly as Section 3.1
    prints it and as the report's designs use it. ``"identified"``: the same form
    computed from the identified omega_n, zeta and the report's K
    (``K/J / (s^2 + 2 zeta omega_n s + omega_n^2)``).
    """
    from coursekit.params import TELES2019_PRINTED_PLANT, PropellerPendulumParams

    if version == "printed":
        p = TELES2019_PRINTED_PLANT
        return control.tf([p.b0], [1.0, p.a1, p.a0])
    if version == "identified":
        q = params or PropellerPendulumParams()
        return control.tf([q.numerator], list(q.denominator))
    raise ValueError(f"version must be 'printed' or 'identified', got {version!r}")
