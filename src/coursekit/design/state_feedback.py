"""State feedback on ``x = [theta, theta']`` (teles2019 Section 3.10).

Controllability, Ackermann's formula written out, the reference gain ``Nbar``,
integral action on the augmented state, and the closed loops of these laws.
:class:`StateFeedbackLaw` bundles a law so that it can be closed around any
second-order plant.

Bad input raises :class:`ValueError` naming the parameter.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import control
import numpy as np

from coursekit import validators
from coursekit.design.loops import second_order_coefficients, target_coefficients, target_poles

__all__ = [
    "StateFeedbackLaw",
    "ackermann",
    "companion_form",
    "controllability_matrix",
    "integral_loop",
    "reference_gain",
    "state_feedback_integral",
    "state_feedback_loop",
]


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
    p = target_poles("poles", poles, n)
    Mc = controllability_matrix(An, Bn)
    if abs(np.linalg.det(Mc)) <= 1e-12 * max(1.0, np.linalg.norm(Mc) ** n):
        raise ValueError("A, B: the pair is not controllable (det of the controllability matrix is 0)")
    coeffs = target_coefficients(p)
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
    nb = validators.real("nbar", nbar)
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
    k_i = validators.real("ki", ki)
    Acl = np.block([[An - Bn @ Kn, Bn * k_i], [-Cn, np.zeros((1, 1))]])
    Bcl = np.vstack([np.zeros((n, 1)), np.ones((1, 1))])
    Ccl = np.hstack([Cn, np.zeros((1, 1))])
    return control.ss(Acl, Bcl, Ccl, np.zeros((1, 1)))


def companion_form(plant: object) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(A, B, C)`` of ``b0/(s^2+a1 s+a0)`` with ``x = [theta, theta']`` (teles2019 Section 3.2)."""
    b0, a1, a0 = second_order_coefficients(plant)
    return np.array([[0.0, 1.0], [-a0, -a1]]), np.array([[0.0], [b0]]), np.array([[1.0, 0.0]])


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
