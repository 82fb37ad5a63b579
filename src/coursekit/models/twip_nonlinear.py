"""The robot's nonlinear tilt dynamics under a kinematic wheel input, and how far
the linear model can be trusted.

A stepper motor imposes the wheel's motion, so the input is kinematic: the
wheel's angular acceleration ``u`` (relative to the ground, as the thesis
assumes, or relative to the chassis, as the hardware imposes). With ``u`` given,
Eqs. (43)-(44) determine the tilt acceleration and the torque the motors must
supply. :func:`tilt_acceleration` solves them symbolically; :func:`simulate_fall`
integrates the result; :func:`linear_validity` compares it with the linear model
from the same initial tilt.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp

from coursekit.models import twip
from coursekit.models.diskcache import disk_cached
from coursekit.params import TwoWheeledPendulumParams

__all__ = [
    "FallComparison",
    "ValidityStudy",
    "linear_tilt_coefficients",
    "linear_validity",
    "pushed_dynamics",
    "simulate_fall",
    "tilt_acceleration",
]

_th, _w, _u = sp.symbols("theta omega u", real=True)


@lru_cache(maxsize=None)
@disk_cached
def tilt_acceleration(form: twip.Form = "corrected",
                      input_reference: twip.InputReference = "chassis") -> sp.Expr:
    """``theta_p''`` as a function of ``theta``, ``omega = theta_p'`` and the wheel
    angular acceleration ``u`` (symbols ``theta, omega, u``), from Eqs. (43)-(44)."""
    if input_reference not in ("ground", "chassis"):
        raise ValueError(f"input_reference must be 'ground' or 'chassis', got {input_reference!r}")
    eq43, eq44 = twip.equations_of_motion(form)
    thpp, torque = sp.symbols("theta_pp T", real=True)
    x_pp = twip.R * _u if input_reference == "ground" else twip.R * (_u + thpp)
    plain = {twip.theta.diff(twip.t, 2): thpp, twip.x.diff(twip.t, 2): x_pp}
    plain2 = {twip.theta.diff(twip.t): _w, twip.T_r: torque}
    plain3 = {twip.theta: _th}

    def to_plain(eq: sp.Eq) -> sp.Expr:
        r = eq.lhs - eq.rhs
        return r.subs(plain).subs(plain2).subs(plain3)

    sol = sp.solve([to_plain(eq43), to_plain(eq44)], [thpp, torque], dict=True)
    if len(sol) != 1:
        raise ValueError("Eqs. (43)-(44) do not determine the tilt acceleration uniquely")
    return sp.simplify(sol[0][thpp])


@lru_cache(maxsize=None)
@disk_cached
def pushed_dynamics() -> dict[str, sp.Expr]:
    """The corrected Eqs. (43)-(44) with a push, solved for the tilt acceleration and the torque.

    A horizontal force ``F`` (symbol ``F``, positive along +x) acts at the chassis's
    centre of mass: it adds ``F`` to the horizontal balance (44) and its moment
    ``F l cos(theta)`` about the axle to (43). The input is the wheel's angular
    acceleration relative to the chassis ``u`` (a stepper imposes it), so
    ``x'' = R (u + theta'')``. Returns ``theta_pp`` and ``T_r`` (the torque of one
    motor) as functions of ``theta, omega, u, F``; with ``F = 0`` ``theta_pp`` is
    :func:`tilt_acceleration` ``("corrected", "chassis")``.
    """
    eq43, eq44 = twip.equations_of_motion("corrected")
    force = sp.Symbol("F", real=True)
    thpp, torque = sp.symbols("theta_pp T", real=True)
    x_pp = twip.R * (_u + thpp)
    pushed = (sp.Eq(eq43.lhs, eq43.rhs + force * twip.l * sp.cos(twip.theta)),
              sp.Eq(eq44.lhs, eq44.rhs + force))
    plain = {twip.theta.diff(twip.t, 2): thpp, twip.x.diff(twip.t, 2): x_pp}
    plain2 = {twip.theta.diff(twip.t): _w, twip.T_r: torque}
    residuals = [(e.lhs - e.rhs).subs(plain).subs(plain2).subs({twip.theta: _th}) for e in pushed]
    sol = sp.solve(residuals, [thpp, torque], dict=True)
    if len(sol) != 1:
        raise ValueError("the pushed Eqs. (43)-(44) do not determine the accelerations uniquely")
    return {"theta_pp": sp.simplify(sol[0][thpp]), "T_r": sp.simplify(sol[0][torque])}


def linear_tilt_coefficients(params: TwoWheeledPendulumParams, form: twip.Form = "corrected",
                             input_reference: twip.InputReference = "chassis") -> tuple[float, float]:
    """``(a, b)`` of the linearized model ``theta'' = a theta + b u`` (Taylor, first order)."""
    f = tilt_acceleration(form, input_reference)
    values = twip.numeric_values(params)
    at0 = {_th: 0, _w: 0, _u: 0}
    a = float(f.diff(_th).subs(at0).subs(values))
    b = float(f.diff(_u).subs(at0).subs(values))
    if abs(float(f.diff(_w).subs(at0).subs(values))) > 1e-12:
        raise AssertionError("the linearized tilt dynamics should not depend on the tilt rate")
    return a, b


def _validate_tilts(name: str, values: Sequence[float]) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D sequence of angles in degrees")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0) or np.any(arr >= 90):
        raise ValueError(f"{name} must be finite angles strictly between 0 and 90 degrees")
    return arr


@lru_cache(maxsize=32)
def _free_fall_model(params: TwoWheeledPendulumParams, form: twip.Form,
                     input_reference: twip.InputReference):  # type: ignore[no-untyped-def]
    """The compiled nonlinear ``theta''(theta, omega)`` at zero input, and the
    linear coefficient ``a``."""
    values = twip.numeric_values(params)
    expr = tilt_acceleration(form, input_reference).subs(values).subs(_u, 0)
    f = sp.lambdify((_th, _w), expr, "math")
    a, _ = linear_tilt_coefficients(params, form, input_reference)
    return f, a


@dataclass(frozen=True)
class FallComparison:
    """Nonlinear and linear falls from one initial tilt, with zero input."""

    initial_tilt_deg: float
    t: np.ndarray
    nonlinear: np.ndarray   # tilt, rad
    linear: np.ndarray      # tilt, rad

    @property
    def relative_error(self) -> np.ndarray:
        """``|linear - nonlinear| / |nonlinear|`` at each instant."""
        return np.abs(self.linear - self.nonlinear) / np.abs(self.nonlinear)

    @property
    def max_relative_error(self) -> float:
        return float(np.max(self.relative_error))


def simulate_fall(initial_tilt_deg: float, duration: float = 0.3,
                  params: TwoWheeledPendulumParams | None = None,
                  form: twip.Form = "corrected",
                  input_reference: twip.InputReference = "chassis",
                  samples: int = 301) -> FallComparison:
    """Release the robot at rest from a tilt with the wheels' input held at zero.

    The nonlinear model is integrated with ``solve_ivp`` (RK45, rtol 1e-10); the
    linear one, ``theta'' = a theta``, has the closed form ``theta0 cosh(sqrt(a) t)``.
    """
    _validate_tilts("initial_tilt_deg", [initial_tilt_deg])
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be a positive finite number of seconds, got {duration!r}")
    if isinstance(samples, bool) or not isinstance(samples, numbers.Integral) or samples < 2:
        raise ValueError(f"samples must be an integer >= 2, got {samples!r}")
    p = params or TwoWheeledPendulumParams()
    f, a = _free_fall_model(p, form, input_reference)
    if a <= 0:
        raise ValueError("the linear model is not unstable upright; a fall study makes no sense")
    theta0 = math.radians(initial_tilt_deg)
    t = np.linspace(0.0, duration, samples)
    sol = solve_ivp(lambda _t, y: (y[1], f(y[0], y[1])), (0.0, duration), (theta0, 0.0),
                    t_eval=t, rtol=1e-10, atol=1e-12)
    if not sol.success:
        raise RuntimeError(f"integration failed: {sol.message}")
    linear = theta0 * np.cosh(math.sqrt(a) * t)
    return FallComparison(float(initial_tilt_deg), t, sol.y[0], linear)


@dataclass(frozen=True)
class ValidityStudy:
    """The largest initial tilt for which the linear model stays within ``tolerance``."""

    tilts_deg: np.ndarray
    max_relative_error: np.ndarray
    tolerance: float
    duration: float
    largest_valid_tilt_deg: float   # nan if even the smallest tilt fails


def linear_validity(tilts_deg: Sequence[float] = tuple(np.arange(1.0, 30.01, 0.25)),
                    tolerance: float = 0.05, duration: float = 0.3,
                    params: TwoWheeledPendulumParams | None = None,
                    form: twip.Form = "corrected",
                    input_reference: twip.InputReference = "chassis") -> ValidityStudy:
    """For each initial tilt, the worst relative gap between linear and nonlinear
    falls over ``duration``; and the largest tilt below which every tilt is within
    ``tolerance`` (the first failure ends the valid range)."""
    tilts = np.sort(_validate_tilts("tilts_deg", tilts_deg))
    if not (isinstance(tolerance, (int, float)) and math.isfinite(tolerance) and 0 < tolerance < 1):
        raise ValueError(f"tolerance must be a fraction between 0 and 1, got {tolerance!r}")
    errors = np.array([simulate_fall(th, duration, params, form, input_reference).max_relative_error
                       for th in tilts])
    ok = errors <= tolerance
    if not ok[0]:
        largest = math.nan
    elif ok.all():
        largest = float(tilts[-1])
    else:
        largest = float(tilts[np.argmin(ok) - 1])
    return ValidityStudy(tilts, errors, float(tolerance), float(duration), largest)
