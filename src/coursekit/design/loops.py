"""What every tuning method of teles2019 shares: the plant's form, the loop, the target poles.

The plant is ``G(s) = b0 / (s^2 + a1 s + a0)`` (teles2019's pendulum, radians
per volt; :func:`second_order_coefficients` reads ``b0, a1, a0`` off any LTI
system of that form). All loops are unity negative feedback with the controller
in series, ``e = r - y`` (:func:`unity_feedback`), unless a function says
otherwise.

=====================================  ==========================================
teles2019                              where
=====================================  ==========================================
Section 3.3, Ziegler-Nichols           :mod:`coursekit.design.stability` (Routh array,
                                       ultimate gain), :mod:`coursekit.design.ziegler_nichols`
Section 3.5, frequency response        :mod:`coursekit.design.frequency`
Section 3.6, PID by pole placement;    :mod:`coursekit.design.pole_placement`
Section 3.7, pole cancellation
Section 3.9, lead-lag by pole          :mod:`coursekit.design.leadlag`
placement
Section 3.10, state feedback           :mod:`coursekit.design.state_feedback`
Section 4, results                     :mod:`coursekit.studies.propeller_tuning` (the step
                                       metrics, the report's designs and the course's)
=====================================  ==========================================

Bad input raises :class:`ValueError` naming the parameter.
"""

from __future__ import annotations

from typing import Any

import control
import numpy as np
import sympy as sp

__all__ = [
    "as_lti",
    "as_siso_tf",
    "s",
    "second_order_coefficients",
    "target_coefficients",
    "target_poles",
    "tf_polynomials",
    "unity_feedback",
]

#: The Laplace variable of the symbolic steps (Routh array, pole placement, lead-lag).
s = sp.Symbol("s")


def as_lti(name: str, sys: object) -> control.TransferFunction | control.StateSpace:
    """``sys`` unchanged if it is a continuous-time SISO LTI system; ValueError naming ``name`` otherwise."""
    if not isinstance(sys, (control.TransferFunction, control.StateSpace)):
        raise ValueError(f"{name} must be a control.TransferFunction or StateSpace, got {type(sys).__name__}")
    if sys.ninputs != 1 or sys.noutputs != 1:
        raise ValueError(f"{name} must be SISO")
    if not sys.isctime():
        raise ValueError(f"{name} must be continuous-time")
    return sys


def as_siso_tf(name: str, sys: object) -> control.TransferFunction:
    """:func:`as_lti`, as a transfer function."""
    return control.tf(as_lti(name, sys))


def tf_polynomials(name: str, sys: object) -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator of a SISO system (highest power first), divided by the
    denominator's leading coefficient; ValueError naming ``name`` for a zero numerator."""
    nums, dens = control.tfdata(as_siso_tf(name, sys))
    num = np.trim_zeros(np.atleast_1d(np.asarray(nums[0][0], dtype=float)), "f")
    den = np.trim_zeros(np.atleast_1d(np.asarray(dens[0][0], dtype=float)), "f")
    if num.size == 0:
        raise ValueError(f"{name} has a zero numerator")
    return num / den[0], den / den[0]


def second_order_coefficients(plant: object) -> tuple[float, float, float]:
    """``(b0, a1, a0)`` of a plant ``b0 / (s^2 + a1 s + a0)``; ValueError naming ``plant`` otherwise."""
    num, den = tf_polynomials("plant", plant)
    if den.size != 3 or num.size != 1:
        raise ValueError(f"plant must be b0/(s^2 + a1 s + a0) (no zeros, two poles), got num {num}, den {den}")
    b0 = float(num[0])
    if b0 == 0.0:
        raise ValueError("plant must have a nonzero gain b0")
    return b0, float(den[1]), float(den[2])


def target_poles(name: str, poles: object, count: int) -> np.ndarray:
    """``count`` finite poles, real or in complex-conjugate pairs, as a complex array."""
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


def target_coefficients(poles: np.ndarray) -> np.ndarray:
    """The monic polynomial with roots ``poles`` (highest power first), real."""
    return np.real(np.poly(poles))


def unity_feedback(controller: Any, plant: object) -> control.TransferFunction:
    """Closed loop ``C G / (1 + C G)`` of a controller in series with ``plant``.

    ``controller`` is anything with a continuous ``transfer_function()`` (a
    :class:`coursekit.design.pid.PID`, a :class:`coursekit.design.leadlag.LeadLag`)
    or a continuous-time SISO LTI system.
    """
    if isinstance(controller, (control.TransferFunction, control.StateSpace)):
        C = as_siso_tf("controller", controller)
    elif callable(getattr(controller, "transfer_function", None)):
        C = controller.transfer_function()
    else:
        C = as_siso_tf("controller", controller)
    G = as_siso_tf("plant", plant)
    return control.feedback(C * G, 1)
