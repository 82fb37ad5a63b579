"""The robot's body for the digital twin: the corrected nonlinear model with a kinematic wheel input.

The equations are the course's corrected Eqs. (43)-(44) with a push, solved in
SymPy by :func:`coursekit.models.twip_nonlinear.pushed_dynamics`. With the wheel's
angular acceleration relative to the chassis ``u`` imposed (a stepper motor turns
the wheel relative to the chassis it is bolted to) and a horizontal push ``F`` at
the chassis's centre of mass, the tilt acceleration has the shape

    theta'' = (c_F(theta) F - c_u(theta) u + k_w omega^2 sin(theta) + k_g sin(theta)) / d(theta),

``c_F = R + l cos``, ``c_u = c_u0 + c_u1 cos``, ``d = d_0 + d_1 cos``. :class:`Body`
reads the constants off the SymPy expression (and checks that the expression
has this shape), so that one tick costs a few floating-point operations; the
torque of each motor and the friction each tyre needs are evaluated afterwards,
on whole runs, with the SymPy expressions compiled for NumPy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
import sympy as sp

from coursekit.models import twip, twip_nonlinear
from coursekit.params import TwoWheeledPendulumParams

__all__ = ["Body", "body_for"]

_th, _w, _u = sp.symbols("theta omega u", real=True)
_F = sp.Symbol("F", real=True)
_c = sp.Symbol("c")


def _coefficients(values: dict[Any, float]) -> dict[str, float]:
    """Constants of the tilt acceleration's shape (see the module docstring), checked against SymPy."""
    expr = twip_nonlinear.pushed_dynamics()["theta_pp"].subs(values)
    num, den = sp.fraction(sp.together(expr))
    den = sp.expand(den.subs(sp.cos(_th), _c))
    num = sp.expand(num.subs(sp.cos(_th), _c))
    d0, d1 = float(den.coeff(_c, 0)), float(den.coeff(_c, 1))
    cu = -num.coeff(_u)
    out = {"d0": d0, "d1": d1, "cu0": float(cu.coeff(_c, 0)), "cu1": float(cu.coeff(_c, 1)),
           "cF0": float(num.coeff(_F).coeff(_c, 0)), "cF1": float(num.coeff(_F).coeff(_c, 1)),
           "kw": float(num.coeff(_w, 2).coeff(sp.sin(_th))),
           "kg": float(num.subs({_u: 0, _F: 0, _w: 0}).coeff(sp.sin(_th)))}
    rebuilt = ((out["cF0"] + out["cF1"] * _c) * _F - (out["cu0"] + out["cu1"] * _c) * _u
               + (out["kw"] * _w**2 + out["kg"]) * sp.sin(_th))
    residual = sp.expand(num - rebuilt)
    if any(abs(float(v)) > 1e-9 * max(1.0, abs(d0)) for v in sp.Poly(residual, _F, _u, _w, _c,
                                                                       sp.sin(_th)).coeffs()):
        raise AssertionError("the tilt acceleration does not have the expected shape")
    return out


@dataclass(frozen=True)
class Body:
    """The robot's tilt dynamics with ``u`` (wheel acceleration relative to the chassis) and ``F`` imposed."""

    params: TwoWheeledPendulumParams
    d0: float
    d1: float
    cu0: float
    cu1: float
    cF0: float
    cF1: float
    kw: float
    kg: float

    def tilt_acceleration(self, theta: float, omega: float, u: float, force: float) -> float:
        """``theta''``, rad/s^2."""
        s, c = math.sin(theta), math.cos(theta)
        return (((self.cF0 + self.cF1 * c) * force - (self.cu0 + self.cu1 * c) * u
                 + (self.kw * omega * omega + self.kg) * s) / (self.d0 + self.d1 * c))

    def step(self, theta: float, omega: float, u: float, force: float, h: float) -> tuple[float, float, float]:
        """One classical Runge-Kutta step of length ``h`` with ``u`` and ``F`` held: ``(theta, omega, theta'')``.

        The third value is the tilt acceleration at the end of the step (with the
        same ``u`` and ``F``), which the IMU model needs.
        """
        f = self.tilt_acceleration
        k1 = f(theta, omega, u, force)
        k2 = f(theta + 0.5 * h * omega, omega + 0.5 * h * k1, u, force)
        k3 = f(theta + 0.5 * h * (omega + 0.5 * h * k1), omega + 0.5 * h * k2, u, force)
        k4 = f(theta + h * (omega + 0.5 * h * k2), omega + h * k3, u, force)
        theta_new = theta + h * (omega + h * (k1 + k2 + k3) / 6.0)
        omega_new = omega + h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0
        return theta_new, omega_new, f(theta_new, omega_new, u, force)

    def loads(self, theta: np.ndarray, omega: np.ndarray, u: np.ndarray, force: np.ndarray,
              theta_pp: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(torque, friction, normal)`` per wheel along a run: N m, N, N.

        ``torque``: what one motor must apply (:func:`~coursekit.models.twip_nonlinear.pushed_dynamics`'s
        ``T_r``); ``friction``: the horizontal force the ground must give one tyre,
        ``(T_r - J_r x''/R) / R`` (the wheel's Eq. (22)); ``normal``: the ground's
        vertical force on one tyre, ``(m_r + m_p/2) g - (m_p/2) l (theta'' sin + omega^2 cos)``
        (Eq. (37) plus the wheel's weight).
        """
        p = self.params
        torque = _compiled_torque(p)(theta, omega, u, force)
        x_pp = p.R * (u + theta_pp)
        friction = (torque - p.J_r * x_pp / p.R) / p.R
        normal = ((p.m_r + p.m_p / 2.0) * p.g
                  - p.m_p / 2.0 * p.l * (theta_pp * np.sin(theta) + omega**2 * np.cos(theta)))
        return np.asarray(torque, dtype=float), friction, normal


@lru_cache(maxsize=8)
def _compiled_torque(params: TwoWheeledPendulumParams) -> Any:
    expr = twip_nonlinear.pushed_dynamics()["T_r"].subs(twip.numeric_values(params))
    return sp.lambdify((_th, _w, _u, _F), expr, "numpy")


@lru_cache(maxsize=8)
def body_for(params: TwoWheeledPendulumParams) -> Body:
    """The :class:`Body` of ``params`` (normally the corrected robot: ``chassis_inertia="uniform-rectangle"``)."""
    return Body(params, **_coefficients(twip.numeric_values(params)))
