"""Moments of inertia by integration, to check the formulas the sources use."""

from __future__ import annotations

import sympy as sp

__all__ = ["disc_inertia", "rectangle_inertia"]

m, L, H, R = sp.symbols("m L H R", positive=True)


def rectangle_inertia() -> sp.Expr:
    """Uniform plate ``L x H`` of mass ``m`` about the axis through its centroid,
    perpendicular to the plate: the integral of ``(u^2 + v^2) dm``."""
    u, v = sp.symbols("u v", real=True)
    density = m / (L * H)
    return sp.simplify(sp.integrate(density * (u**2 + v**2), (u, -L / 2, L / 2), (v, -H / 2, H / 2)))


def disc_inertia() -> sp.Expr:
    """Uniform disc of radius ``R`` and mass ``m`` about its axis (polar coordinates)."""
    r, a = sp.symbols("r alpha", positive=True)
    density = m / (sp.pi * R**2)
    return sp.simplify(sp.integrate(density * r**2 * r, (r, 0, R), (a, 0, 2 * sp.pi)))
