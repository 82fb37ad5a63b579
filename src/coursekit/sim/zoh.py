"""The zero-order hold of a continuous plant: the one discretization path of the package.

With the input held over ``[t_k, t_{k+1})``, the state of ``x' = A x + B u``,
``y = C x`` obeys exactly ``x[k+1] = A_d x[k] + B_d u[k]``, with ``A_d = e^{AT}``
and ``B_d = \\int_0^T e^{A\\tau} d\\tau\\, B``. Here that map is always
``control.sample_system(sys, T, method="zoh")`` (python-control computes it as
the exponential of the block matrix ``[[A, B], [0, 0]] T``), for one sample
time at a time:

* :func:`zoh_matrices`: ``(A_d, B_d)`` of a realization;
* :func:`zoh_plant_polynomials`: numerator and denominator of the sampled
  plant, read with ``control.tfdata``.

Scans over hundreds of sample times use :func:`zoh_polynomials_over_sample_times`,
the same quantity from :func:`coursekit.numerics.zoh_batch` (one stacked
computation instead of one ``sample_system`` call per sample time; the tests
check the two agree).

The plants: SISO, continuous-time, strictly proper ``control.TransferFunction``
or ``control.StateSpace`` (:func:`as_siso_state_space`). A direct feedthrough
would make ``y(t_k)`` depend on the ``u[k]`` being computed from it.
"""

from __future__ import annotations

from collections.abc import Sequence

import control
import numpy as np

from coursekit import validators
from coursekit.numerics import poly_from_roots, siso_polynomials, zoh_batch

__all__ = [
    "as_siso_state_space",
    "zoh_matrices",
    "zoh_plant_polynomials",
    "zoh_polynomials_over_sample_times",
]

Plant = control.TransferFunction | control.StateSpace
"""The plants the loops take (see :func:`as_siso_state_space`)."""


def as_siso_state_space(plant: Plant, name: str = "plant") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(A, B, C)`` of ``control.ss(plant)`` for a SISO, continuous-time, strictly proper plant.

    ``B`` has shape ``(n,)`` and ``C`` shape ``(n,)``. Anything else raises
    :class:`ValueError` naming ``name`` (the checks are those of
    :func:`coursekit.numerics.siso_polynomials`, plus at least one state).
    """
    if not isinstance(plant, (control.TransferFunction, control.StateSpace)):
        raise ValueError(f"{name} must be a control.TransferFunction or control.StateSpace, "
                         f"got {type(plant).__name__}")
    if isinstance(plant, control.StateSpace) and not all(
            np.all(np.isfinite(np.asarray(m, dtype=float))) for m in (plant.A, plant.B, plant.C, plant.D)):
        raise ValueError(f"{name} must have finite coefficients")
    siso_polynomials(plant, name, strictly_proper=True, allow_zero_numerator=True)
    ss = control.ss(plant)
    A = np.asarray(ss.A, dtype=float)
    B = np.asarray(ss.B, dtype=float).reshape(-1)
    C = np.asarray(ss.C, dtype=float).reshape(-1)
    if A.shape[0] == 0:
        raise ValueError(f"{name} must have at least one state")
    return A, B, C


def _state_space(A: np.ndarray, B: np.ndarray, C: np.ndarray | None = None) -> control.StateSpace:
    n = A.shape[0]
    C = np.zeros(n) if C is None else C
    return control.ss(A, np.reshape(B, (n, 1)), np.reshape(C, (1, n)), np.zeros((1, 1)))


def zoh_matrices(A: np.ndarray, B: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold map over ``h``: ``(A_d, B_d) = (e^{Ah}, \\int_0^h e^{A\\tau}d\\tau B)``.

    ``control.sample_system(control.ss(A, B, C, 0), h, method="zoh")`` (``C``
    plays no part); ``h = 0`` gives ``(I, 0)``. ``B`` has shape ``(n,)``.
    """
    h = validators.nonnegative("h", h)
    n = A.shape[0]
    if h == 0.0:
        return np.eye(n), np.zeros(n)
    sampled = control.sample_system(_state_space(A, B), h, method="zoh")
    return np.asarray(sampled.A, dtype=float), np.asarray(sampled.B, dtype=float).reshape(-1)


def zoh_plant_polynomials(plant: Plant, sample_time: float) -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator (descending powers of ``z``) of the ZOH-sampled plant.

    ``control.sample_system(control.ss(plant), T, method="zoh")``, read with
    ``control.tfdata``: ``den = det(zI - A_d)`` and
    ``num = det(zI - A_d + B_d C) - det(zI - A_d)`` (for a SISO plant without
    feedthrough, ``det(zI - A_d + B_d C) = det(zI - A_d)(1 + C(zI - A_d)^{-1}B_d)``).
    Both have length ``n + 1``; ``num[0]`` is zero.
    """
    T = validators.sample_time(sample_time)
    return _zoh_polynomials(*as_siso_state_space(plant), T)


def _zoh_polynomials(A: np.ndarray, B: np.ndarray, C: np.ndarray, T: float) -> tuple[np.ndarray, np.ndarray]:
    sampled = control.sample_system(_state_space(A, B, C), T, method="zoh")
    num_list, den_list = control.tfdata(sampled)
    den = np.array(den_list[0][0], dtype=float).ravel()
    num = np.array(num_list[0][0], dtype=float).ravel()
    padded = np.zeros(A.shape[0] + 1)
    padded[padded.size - num.size:] = num
    padded[0] = 0.0
    return padded, den


def zoh_polynomials_over_sample_times(plant: Plant, sample_times: Sequence[float] | np.ndarray,
                                      ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`zoh_plant_polynomials` at many sample times at once: ``(num, den)``, each ``(N, n + 1)``.

    ``A_d`` and ``B_d`` for every sample time from :func:`coursekit.numerics.zoh_batch`,
    then ``den`` and ``num`` from the eigenvalues of ``A_d`` and ``A_d - B_d C``
    (what ``numpy.poly``, and hence ``control.tfdata``, computes), all stacked.
    Agrees with :func:`zoh_plant_polynomials` to rounding.
    """
    Ts = np.array(validators.sample_times(sample_times))
    A, B, C = as_siso_state_space(plant)
    Ad, Bd = zoh_batch(A, B, Ts)
    den = poly_from_roots(np.linalg.eigvals(Ad)).real
    closed = Ad - Bd[:, :, None] * C[None, None, :]
    num = poly_from_roots(np.linalg.eigvals(closed)).real - den
    num[:, 0] = 0.0
    return num, den
