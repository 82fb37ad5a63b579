"""Displayed formulas of chapter 7's saturation, anti-windup and quantization.

Same contract as :mod:`coursekit.models.formulas` (which merges this module's tables into its own):

* ``FORMULAS``: name -> (displayed, derived), two functions returning SymPy objects; ``displayed``
  is what the page shows, ``derived`` an independent derivation it must equal symbolically;
* ``LATEX``: name -> function of the displayed object returning its LaTeX (optional; SymPy's
  ``latex`` otherwise);
* ``PAGES``: name -> (where it is shown, what the derivation is), for the claim
  ``course.formula.<name>`` (:mod:`coursekit.claimsets.course`).

This module must not import :mod:`coursekit.models.formulas`.

``velocity_form_integrator``
    The integrator the listing's velocity-form PID holds, ``I_k = u_k - K_p e_k - K_d (e_k - e_{k-1})``
    (``u_k`` the *clamped* output); derived as the back-calculation update
    ``I_k = I_{k-1} + Delta I_k + k_t (u_k - v_k)`` with ``k_t = 1`` and
    ``v_k = K_p e_k + I_{k-1} + Delta I_k + K_d (e_k - e_{k-1})`` the unclamped output.
``accel_lsb_tilt``
    The tilt one accelerometer LSB makes at upright, ``Delta theta = atan(1/S)`` for ``S`` LSB per g;
    derived from ``atan2(a_y, a_z)`` with ``a_y = 1``, ``a_z = S``.
"""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

I_k, I_k1, u_k, v_k, e_k, e_k1, dI = sp.symbols(r"I_k I_{k-1} u_k v_k e_k e_{k-1} \Delta{}I_k", real=True)
K_p, K_d, k_t = sp.symbols("K_p K_d k_t", real=True)
S = sp.Symbol("S", positive=True)
dtheta = sp.Symbol(r"\Delta\theta", positive=True)


def _displayed_velocity_form_integrator() -> sp.Eq:
    return sp.Eq(I_k, u_k - K_p * e_k - K_d * (e_k - e_k1))


def _derived_velocity_form_integrator() -> sp.Eq:
    unclamped = K_p * e_k + I_k1 + dI + K_d * (e_k - e_k1)
    back_calculation = I_k1 + dI + k_t * (u_k - v_k)
    return sp.Eq(I_k, sp.expand(back_calculation.subs({v_k: unclamped, k_t: 1})))


def _displayed_accel_lsb_tilt() -> sp.Eq:
    return sp.Eq(dtheta, sp.atan(1 / S))


def _derived_accel_lsb_tilt() -> sp.Eq:
    ay, az = sp.symbols("a_y a_z", positive=True)
    return sp.Eq(dtheta, sp.atan2(ay, az).subs({ay: 1, az: S}))


def _latex_velocity_form_integrator(f: object) -> str:
    return r"I_k = u_k - K_p\,e_k - K_d\,(e_k - e_{k-1})"


FORMULAS: dict[str, tuple[Callable[[], object], Callable[[], object]]] = {
    "velocity_form_integrator": (_displayed_velocity_form_integrator, _derived_velocity_form_integrator),
    "accel_lsb_tilt": (_displayed_accel_lsb_tilt, _derived_accel_lsb_tilt),
}
LATEX: dict[str, Callable[[object], str]] = {"velocity_form_integrator": _latex_velocity_form_integrator}
PAGES: dict[str, tuple[str, str]] = {
    "velocity_form_integrator": ("Chapter 7, eq-twin-velocity-integrator",
                                 "the back-calculation update with tracking gain 1"),
    "accel_lsb_tilt": ("Chapter 7, eq-twin-accel-lsb", "atan2(a_y, a_z) for one LSB of a_y at upright"),
}
