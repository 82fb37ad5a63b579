"""The numerics kernel: polynomials of SISO systems, batched roots, branch sorting, step responses.

This is the layer just above :mod:`coursekit.validators`: it imports nothing else of
the package, so every other module (plants, design, sim, studies, views) can use it.
One implementation of each thing:

* :func:`siso_polynomials`: ``(num, den)`` of a SISO continuous-time system, read
  with ``control.tfdata`` and validated (the one place coefficients are extracted);
* :func:`batched_roots`: the roots of many polynomials at once (eigenvalues of a
  stack of companion matrices, one LAPACK call), with roots at infinity where a
  leading coefficient vanishes; :func:`locus_roots` and
  :func:`closed_loop_characteristic` apply it to a root locus, and
  :func:`coursekit.sim.poles` to the sampled-data loop;
* :func:`sort_branches` (with :func:`match_consecutive_rows`): roots of
  consecutive polynomials ordered into continuous branches;
* :func:`poly_from_roots`, :func:`conv_rows`, :func:`deflate_rows`: row-wise
  polynomial arithmetic for stacks of polynomials;
* :func:`cancel_common_roots`: the roots a numerator and a denominator share;
* :func:`zoh_batch`: the exact zero-order-hold map ``(e^{AT}, \\int_0^T e^{A\\tau}
  d\\tau B)`` for many sample times at once, and :func:`step_response`, the exact
  unit-step response built on it.

Why :func:`zoh_batch` is hand-written when ``control.sample_system(sys, T,
"zoh")`` exists (and is what :mod:`coursekit.sim` uses for one sample time):
two callers need it faster than one ``sample_system`` call per sample time can
be. The root-locus explorer computes a step response on every slider move
(about 2 ms in all; ``scipy.linalg.expm`` on a 4x4 matrix alone can cost
milliseconds of BLAS thread start-up on a loaded machine), and the sample-time
scans of chapter 6 discretize the plant at hundreds to thousands of sample
times. It is one scaling-and-squaring Taylor series over a stack of matrices,
in numpy's own loops; the tests check it equal to ``control.sample_system`` and
:func:`step_response` equal to ``control.step_response``.
"""

from __future__ import annotations

import itertools
import math
from functools import lru_cache

import control
import numpy as np
import scipy.linalg

__all__ = [
    "CANCEL_TOL",
    "batched_roots",
    "cancel_common_roots",
    "closed_loop_characteristic",
    "conv_rows",
    "deflate_rows",
    "locus_roots",
    "match_consecutive_rows",
    "poly_from_roots",
    "siso_polynomials",
    "sort_branches",
    "step_response",
    "zoh_batch",
]

#: Relative distance under which a zero and a pole are taken to cancel exactly.
CANCEL_TOL = 1e-7


# ------------------------------------------------------------------ coefficients of a system


def siso_polynomials(system: object, name: str = "plant", *, strictly_proper: bool = False,
                     allow_zero_numerator: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """``(num, den)`` of a SISO continuous-time system, highest power first, leading zeros trimmed.

    ``system`` is a python-control LTI system (its coefficients are read with
    ``control.tfdata``; a state-space system is converted) or a ``(num, den)``
    pair of coefficient sequences. It must be SISO, continuous-time, with finite
    coefficients, a non-zero denominator and a numerator of degree at most the
    denominator's (``strictly_proper``: below it). The numerator must not be zero
    unless ``allow_zero_numerator``. Anything else raises :class:`ValueError`
    naming ``name``. The arrays returned are new (changing them does not change
    ``system``).
    """
    if isinstance(system, tuple) and len(system) == 2:
        try:
            num, den = (np.atleast_1d(np.array(c, dtype=float)) for c in system)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{name}: (num, den) must be two sequences of numbers: {exc}") from exc
    else:
        if not isinstance(system, control.LTI):
            raise ValueError(f"{name} must be a python-control LTI system or a (num, den) pair, "
                             f"got {type(system).__name__}")
        if not system.issiso():
            raise ValueError(f"{name} must be SISO (one input, one output), got "
                             f"{system.ninputs} inputs and {system.noutputs} outputs")
        if getattr(system, "dt", 0) not in (0, None):
            raise ValueError(f"{name} must be continuous-time, got dt={system.dt}")
        num_list, den_list = control.tfdata(system)
        num = np.array(num_list[0][0], dtype=float).ravel()
        den = np.array(den_list[0][0], dtype=float).ravel()
    if num.ndim != 1 or den.ndim != 1 or num.size == 0 or den.size == 0:
        raise ValueError(f"{name} must have one-dimensional numerator and denominator coefficients")
    if not (np.all(np.isfinite(num)) and np.all(np.isfinite(den))):
        raise ValueError(f"{name} coefficients must be finite (no NaN or inf)")
    num, den = np.trim_zeros(num, "f"), np.trim_zeros(den, "f")
    if den.size == 0:
        raise ValueError(f"{name} denominator must not be zero")
    if num.size == 0:
        if not allow_zero_numerator:
            raise ValueError(f"{name} numerator must not be zero (the output would be identically zero)")
        num = np.zeros(1)
    if num.size > den.size:
        raise ValueError(f"{name} must be proper (numerator degree at most the denominator's)")
    if strictly_proper and num.size == den.size and np.any(num != 0.0):
        raise ValueError(f"{name} must be strictly proper (numerator degree below the "
                         f"denominator's: no direct feedthrough)")
    return num, den


# ------------------------------------------------------------------ roots of many polynomials


def _finite_array(name: str, value: object, ndim: int) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be an array of real numbers: {exc}") from exc
    if arr.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-dimensional, got shape {arr.shape}")
    if np.isnan(arr).any():
        raise ValueError(f"{name} contains NaN")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} must be finite")
    return arr


def batched_roots(coeffs: np.ndarray) -> np.ndarray:
    """Roots of every row of ``coeffs`` (``(N, m + 1)``, highest power first), shape ``(N, m)``.

    The eigenvalues of the ``N`` companion matrices, stacked for one LAPACK call
    (what :func:`numpy.roots` does for one polynomial). A row whose leading
    coefficient is exactly zero has fewer than ``m`` finite roots: those come
    from :func:`numpy.roots` of the row, and the missing ones are ``inf`` (roots
    at infinity, as ``control.root_locus_map`` reports them); a row of zeros
    gives ``inf`` throughout. ``m = 0`` gives an ``(N, 0)`` array, ``N = 0`` a
    ``(0, m)`` one. NaN or infinite coefficients raise :class:`ValueError`.
    """
    coeffs = _finite_array("coeffs", coeffs, 2)
    order = coeffs.shape[1] - 1
    if order < 0:
        raise ValueError("coeffs must have at least one column")
    roots = np.full((coeffs.shape[0], order), np.inf, dtype=complex)
    if order == 0:
        return roots
    lead = coeffs[:, 0]
    scale = np.max(np.abs(coeffs), axis=1) if coeffs.shape[0] else np.zeros(0)
    regular = np.abs(lead) > 0.0
    if np.any(regular):
        c = coeffs[regular]
        comp = np.zeros((c.shape[0], order, order))
        comp[:, 0, :] = -c[:, 1:] / c[:, :1]
        if order > 1:
            idx = np.arange(order - 1)
            comp[:, idx + 1, idx] = 1.0
        roots[regular] = np.linalg.eigvals(comp)
    for i in np.flatnonzero(~regular):
        if scale[i] == 0.0:
            continue
        r = np.roots(coeffs[i])
        roots[i, : r.size] = r
    return roots


def poly_from_roots(roots: np.ndarray) -> np.ndarray:
    """Monic coefficients (highest power first) of each row of ``roots`` (``(N, n)``), shape ``(N, n + 1)``, complex."""
    roots = np.asarray(roots, dtype=complex)
    N, n = roots.shape
    coef = np.zeros((N, n + 1), dtype=complex)
    coef[:, 0] = 1.0
    for j in range(n):
        coef[:, 1:j + 2] = coef[:, 1:j + 2] - roots[:, j:j + 1] * coef[:, 0:j + 1]
    return coef


def conv_rows(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Row-wise polynomial product of ``(N, a)`` and ``(N, b)`` coefficient arrays, shape ``(N, a + b - 1)``."""
    out = np.zeros((p.shape[0], p.shape[1] + q.shape[1] - 1))
    for k in range(p.shape[1]):
        out[:, k:k + q.shape[1]] += p[:, k:k + 1] * q
    return out


def deflate_rows(p: np.ndarray, root: float) -> np.ndarray:
    """Row-wise synthetic division of ``(N, a)`` coefficients by ``(z - root)``, remainder dropped."""
    q = np.zeros((p.shape[0], p.shape[1] - 1))
    acc = np.zeros(p.shape[0])
    for k in range(p.shape[1] - 1):
        acc = p[:, k] + root * acc
        q[:, k] = acc
    return q


# ------------------------------------------------------------------ the root locus


def closed_loop_characteristic(loop_num: np.ndarray, loop_den: np.ndarray,
                               gains: np.ndarray) -> np.ndarray:
    """Coefficients of ``loop_den + k loop_num`` for each gain, shape ``(len(gains), order + 1)``."""
    n = max(loop_num.size, loop_den.size)
    a = np.zeros(n)
    b = np.zeros(n)
    a[n - loop_den.size:] = loop_den
    b[n - loop_num.size:] = loop_num
    return a[None, :] + np.asarray(gains, dtype=float)[:, None] * b[None, :]


def locus_roots(loop_num: np.ndarray, loop_den: np.ndarray, gains: np.ndarray,
                sort: bool = True) -> np.ndarray:
    """Closed-loop poles for many gains at once, shape ``(len(gains), deg loop_den)``.

    Roots of ``loop_den + k loop_num`` for every ``k`` (:func:`batched_roots`).
    Where the leading coefficient vanishes exactly, that root is at infinity
    (``inf``, as ``control.root_locus_map``). With ``sort`` the roots are
    ordered into continuous branches (:func:`sort_branches`).
    """
    gains = np.atleast_1d(np.asarray(gains, dtype=float))
    if np.isnan(gains).any():
        raise ValueError("gains contains NaN")
    order = loop_den.size - 1
    coeffs = closed_loop_characteristic(loop_num, loop_den, gains)
    if coeffs.shape[1] - 1 > order:
        raise ValueError("the loop must be proper (numerator degree at most the denominator's)")
    roots = batched_roots(coeffs)
    if sort and gains.size > 1:
        roots = sort_branches(roots)
    return roots


@lru_cache(maxsize=8)
def _permutations(n: int) -> np.ndarray:
    return np.array(list(itertools.permutations(range(n))), dtype=int)


@lru_cache(maxsize=8)
def _composition_table(n: int) -> list[list[int]]:
    """``table[a][b]``: index of the permutation ``perms[a][perms[b]]``."""
    perms = _permutations(n)
    index = {tuple(p): i for i, p in enumerate(perms.tolist())}
    return [[index[tuple(pa[pb].tolist())] for pb in perms] for pa in perms]


def match_consecutive_rows(finite_roots: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For consecutive rows: the permutation index matching row ``k+1`` to row ``k`` best, and its total distance.

    Indices into ``itertools.permutations(range(order))`` (index 0 is the
    identity); rows must hold finite numbers (replace ``inf`` by a large one).
    """
    order = finite_roots.shape[1]
    perms = _permutations(order)
    nxt = finite_roots[1:, :][:, perms]  # (n-1, n_perm, order)
    with np.errstate(invalid="ignore", over="ignore"):
        cost = np.abs(nxt - finite_roots[:-1, None, :]).sum(axis=2)
    cost = np.nan_to_num(cost, nan=np.inf, posinf=np.inf)
    best = cost.argmin(axis=1)
    return best, cost[np.arange(best.size), best]


def sort_branches(roots: np.ndarray) -> np.ndarray:
    """Permute each row so that it continues the previous row's branches.

    Up to six roots per row the permutation of least total distance is chosen
    (every permutation is tried); beyond that each root greedily takes the
    nearest free place.
    """
    n_rows, order = roots.shape
    if order < 2 or n_rows < 2:
        return roots
    finite = np.where(np.isfinite(roots), roots, 1e300)
    if order <= 6:
        perms = _permutations(order)
        best, _cost = match_consecutive_rows(finite)
        # Compose the permutations along the rows (index arithmetic only): sorted row k
        # = unsorted row k [perms[idx[k]]], and perms[idx[k]] = perms[best[k-1]][perms[idx[k-1]]].
        table = _composition_table(order)
        idx = np.zeros(n_rows, dtype=int)  # permutation 0 is the identity
        b = best.tolist()
        cur = 0
        for k in range(1, n_rows):
            cur = table[b[k - 1]][cur]
            idx[k] = cur
        return np.take_along_axis(roots, perms[idx], axis=1)
    out = roots.copy()
    for k in range(1, n_rows):
        prev = np.where(np.isfinite(out[k - 1]), out[k - 1], 1e300)
        available = list(range(order))
        row = np.empty(order, dtype=complex)
        for elem in roots[k]:
            e = elem if np.isfinite(elem) else 1e300
            j = int(np.argmin(np.abs(e - prev[available])))
            row[available.pop(j)] = elem
        out[k] = row
    return out


def cancel_common_roots(num: np.ndarray, den: np.ndarray,
                        tol: float = CANCEL_TOL) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Divide out the roots ``num`` and ``den`` share; ``(num_r, den_r, common_roots)``.

    A zero and a pole cancel when they are closer than ``tol (1 + |zero|)``.
    """
    zeros = np.roots(num) if num.size > 1 else np.array([], dtype=complex)
    poles = list(np.roots(den)) if den.size > 1 else []
    common: list[complex] = []
    for z in zeros:
        if not poles:
            break
        dist = [abs(z - p) for p in poles]
        j = int(np.argmin(dist))
        if dist[j] <= tol * (1.0 + abs(z)):
            common.append(complex(poles.pop(j)))
    if not common:
        return num, den, np.array([], dtype=complex)
    common_arr = np.array(common, dtype=complex)
    # conjugate pairs cancel together, so the factor is real up to rounding
    factor = np.real_if_close(np.poly(common_arr), tol=1e6).real
    num_r, _ = np.polydiv(num, factor)
    den_r, _ = np.polydiv(den, factor)
    return np.atleast_1d(num_r), np.atleast_1d(den_r), common_arr


# ------------------------------------------------------------------ zero-order hold, step response


def _expm_batch(M: np.ndarray) -> np.ndarray:
    """Matrix exponentials of a stack ``(N, m, m)`` of small matrices: scaling and squaring, 18-term Taylor.

    ``scipy.linalg.expm`` calls BLAS, which for 4x4 matrices costs more in thread
    start-up than in arithmetic (milliseconds on a loaded machine); this stays in
    numpy's own loops. With each scaled matrix's norm at most 1/2 the truncation
    error is below ``0.5**19 / 19!``, far under double precision. Each matrix
    gets its own number of squarings; a matrix with non-finite entries or a huge
    norm goes to scipy.
    """
    N, m, _ = M.shape
    E = np.empty_like(M)
    norms = np.max(np.sum(np.abs(M), axis=1), axis=1)
    to_scipy = ~np.isfinite(norms) | (norms > 1e6)
    for i in np.flatnonzero(to_scipy):
        E[i] = scipy.linalg.expm(M[i])
    rows = np.flatnonzero(~to_scipy)
    if rows.size == 0:
        return E
    squarings = np.array([max(0, int(math.ceil(math.log2(nm / 0.5)))) if nm > 0.5 else 0
                          for nm in norms[rows].tolist()], dtype=int)
    X = M[rows] / (2.0 ** squarings)[:, None, None]
    S = np.broadcast_to(np.eye(m), X.shape).copy()
    term = S.copy()
    # einsum, not @: tiny products, where a threaded BLAS only adds overhead
    for k in range(1, 19):
        term = np.einsum("nij,njk->nik", term, X) / k
        S = S + term
    for j in range(int(squarings.max())):
        sq = np.flatnonzero(squarings > j)
        S[sq] = np.einsum("nij,njk->nik", S[sq], S[sq])
    E[rows] = S
    return E


def zoh_batch(A: np.ndarray, B: np.ndarray, sample_times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold maps of ``x' = A x + B u`` for many sample times at once.

    ``(A_d, B_d)`` with shapes ``(N, n, n)`` and ``(N, n)``: ``A_d[i] = e^{A T_i}``,
    ``B_d[i] = \\int_0^{T_i} e^{A\\tau} d\\tau B``, the top blocks of the exponential
    of ``[[A, B], [0, 0]] T_i`` (the computation of ``control.sample_system(sys,
    T, "zoh")``, done here for a stack of sample times; see the module docstring
    for why). ``B`` has shape ``(n,)``; a sample time of 0 gives ``(I, 0)``.
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float).reshape(-1)
    Ts = np.atleast_1d(np.asarray(sample_times, dtype=float))
    n = A.shape[0]
    if A.shape != (n, n) or B.shape != (n,):
        raise ValueError(f"A must be square and B a vector of its size, got {A.shape} and {B.shape}")
    if Ts.ndim != 1 or np.isnan(Ts).any() or not np.isfinite(Ts).all() or np.any(Ts < 0.0):
        raise ValueError("sample_times must be finite and >= 0")
    M = np.zeros((Ts.size, n + 1, n + 1))
    M[:, :n, :n] = A[None, :, :] * Ts[:, None, None]
    M[:, :n, n] = B[None, :] * Ts[:, None]
    E = _expm_batch(M)
    return E[:, :n, :n], E[:, :n, n].copy()


def step_response(num: np.ndarray, den: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Unit-step response of ``num/den`` (proper) on the uniform grid ``t`` (from 0), exact.

    Controllable canonical realization, its zero-order-hold map over one sample
    (:func:`zoh_batch`: a constant input is held exactly), and the samples by
    repeated squaring (``log2(len(t))`` matrix products). Overflow gives
    ``inf``/``nan`` samples, not an exception.
    """
    num = np.trim_zeros(np.asarray(num, dtype=float), "f")
    den = np.trim_zeros(np.asarray(den, dtype=float), "f")
    t = np.asarray(t, dtype=float)
    if den.size == 0:
        raise ValueError("den must not be zero")
    if num.size == 0:
        return np.zeros_like(t)
    if num.size > den.size:
        raise ValueError("num/den must be proper")
    n = den.size - 1
    num = np.concatenate([np.zeros(den.size - num.size), num]) / den[0]
    den = den / den[0]
    d = num[0]
    if n == 0:
        return np.full_like(t, d)
    c = num[1:] - d * den[1:]  # strictly proper part, numerator coefficients
    # controllable canonical form: x' = A x + B u, y = C x + D u
    A = np.zeros((n, n))
    A[0, :] = -den[1:]
    if n > 1:
        A[np.arange(1, n), np.arange(n - 1)] = 1.0
    B = np.zeros(n)
    B[0] = 1.0
    C = c
    dt = float(t[1] - t[0]) if t.size > 1 else 0.0
    with np.errstate(all="ignore"):
        Ad, Bd = zoh_batch(A, B, np.array([dt]))
        # the augmented map [[A_d, B_d], [0, 1]] acting on (x, u) with u = 1 held
        E = np.zeros((n + 1, n + 1))
        E[:n, :n] = Ad[0]
        E[:n, n] = Bd[0]
        E[n, n] = 1.0
        z = np.zeros((n + 1, 1))
        z[n, 0] = 1.0
        Z = z
        P = E
        # einsum, not @: tiny products, where a threaded BLAS only adds overhead
        while Z.shape[1] < t.size:
            Z = np.concatenate([Z, np.einsum("ij,jk->ik", P, Z)], axis=1)
            P = np.einsum("ij,jk->ik", P, P)
        Z = Z[:, : t.size]
        y = np.einsum("j,jk->k", C, Z[:n, :]) + d
    return np.asarray(y, dtype=float)
