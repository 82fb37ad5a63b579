"""Tests of coursekit.numerics (and of the stacked zero-order hold coursekit.sim builds on it).

Every kernel is checked against an independent computation: numpy.roots / numpy.poly /
numpy.polymul / numpy.polydiv one polynomial at a time, control.tfdata,
control.root_locus_map, control.sample_system, control.step_response and
scipy.signal.step.
"""

from __future__ import annotations

import itertools
import math

import control
import numpy as np
import pytest
import scipy.signal

from coursekit import numerics as nu
from coursekit.sim.poles import loop_poles, loop_poles_radius_over_sample_times
from coursekit.sim.zoh import zoh_plant_polynomials, zoh_polynomials_over_sample_times

#: cintra2021 Eq. (64) and the PID of Eqs. (86)-(88); teles2019's plant as printed
THESIS_PLANT = control.tf([-0.8401, 0.0], [1.0, 0.0, -91.4209])
THESIS_GAINS = (9.7289, 0.9549, 1.7924)
PROPELLER = control.tf([2.0], [1.0, 0.632, 9.998])

PLANTS = [
    THESIS_PLANT,
    PROPELLER,
    control.tf([4.0], [1.0, 2.0, 4.0]),
    control.tf([1.0], [1.0, 0.0]),              # integrator: singular A
    control.tf([1.0], [1.0, 0.0, 0.0]),         # double integrator: defective A
    control.tf([1.0, 2.0], [1.0, 3.0, 5.0, 7.0]),
    control.ss([[0.0, 1.0], [-2.0, -3.0]], [[0.0], [1.0]], [[1.0, 0.5]], 0.0),
]


def _same_roots(a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    """The two root sets agree: every root of one has a distinct root of the other within tol (relative)."""
    a, b = np.asarray(a, complex), np.asarray(b, complex)
    if a.size != b.size:
        return False
    if a.size == 0:
        return True
    cost = np.abs(a[:, None] - b[None, :])
    best = min(sum(cost[i, p[i]] / max(1.0, abs(a[i])) for i in range(a.size))
               for p in itertools.permutations(range(a.size)))
    return best <= tol * a.size


# ------------------------------------------------------------------ siso_polynomials


def test_siso_polynomials_reads_tfdata_and_trims():
    num, den = nu.siso_polynomials(THESIS_PLANT)
    ref_num, ref_den = control.tfdata(THESIS_PLANT)
    assert np.array_equal(num, np.trim_zeros(np.asarray(ref_num[0][0]), "f"))
    assert np.array_equal(den, ref_den[0][0])
    num, den = nu.siso_polynomials(control.tf([0.0, 0.0, 3.0], [0.0, 2.0, 1.0]))
    assert num.tolist() == [3.0] and den.tolist() == [2.0, 1.0]
    ss = PLANTS[-1]
    num, den = nu.siso_polynomials(ss)
    tf = control.ss2tf(ss)
    assert np.allclose(num, np.trim_zeros(tf.num[0][0], "f")) and np.allclose(den, tf.den[0][0])
    num, den = nu.siso_polynomials(([0.0, 1.0, 2.0], [1.0, 3.0]))  # a (num, den) pair
    assert num.tolist() == [1.0, 2.0] and den.tolist() == [1.0, 3.0]


def test_siso_polynomials_returns_copies():
    G = control.tf([1.0, 2.0], [1.0, 3.0, 5.0])
    num, den = nu.siso_polynomials(G)
    num[:] = 0.0
    den[:] = 0.0
    assert np.array_equal(control.tfdata(G)[0][0][0], [1.0, 2.0])
    assert np.array_equal(control.tfdata(G)[1][0][0], [1.0, 3.0, 5.0])


def test_siso_polynomials_refuses_what_it_cannot_use():
    mimo = control.ss(np.eye(2), np.eye(2), np.eye(2), np.zeros((2, 2)))
    with pytest.raises(ValueError, match="plant must be SISO"):
        nu.siso_polynomials(mimo)
    with pytest.raises(ValueError, match="G must be continuous-time"):
        nu.siso_polynomials(control.tf([1.0], [1.0, 0.5], 0.1), "G")
    with pytest.raises(ValueError, match="plant must be a python-control"):
        nu.siso_polynomials("G")
    with pytest.raises(ValueError, match="plant must be proper"):
        nu.siso_polynomials(([1.0, 0.0, 0.0], [1.0, 1.0]))
    with pytest.raises(ValueError, match="plant must be strictly proper"):
        nu.siso_polynomials(control.tf([1.0, 1.0], [1.0, 2.0]), strictly_proper=True)
    with pytest.raises(ValueError, match="G coefficients must be finite"):
        nu.siso_polynomials(([1.0, math.nan], [1.0, 1.0]), "G")
    with pytest.raises(ValueError, match="plant coefficients must be finite"):
        nu.siso_polynomials(([1.0], [1.0, math.inf]))
    with pytest.raises(ValueError, match="plant denominator must not be zero"):
        nu.siso_polynomials(([1.0], [0.0, 0.0]))
    with pytest.raises(ValueError, match="plant numerator must not be zero"):
        nu.siso_polynomials(([0.0], [1.0, 1.0]))
    num, den = nu.siso_polynomials(([0.0], [1.0, 1.0]), allow_zero_numerator=True)
    assert num.tolist() == [0.0] and den.tolist() == [1.0, 1.0]
    with pytest.raises(ValueError, match="plant"):
        nu.siso_polynomials((["a"], [1.0]))


# ------------------------------------------------------------------ batched roots


def test_batched_roots_equal_numpy_roots_row_by_row():
    rng = np.random.default_rng(3)
    for degree in range(1, 8):
        coeffs = rng.normal(size=(30, degree + 1))
        roots = nu.batched_roots(coeffs)
        assert roots.shape == (30, degree)
        for row, r in zip(coeffs, roots):
            assert _same_roots(r, np.roots(row), 1e-9) if degree <= 6 else \
                np.allclose(np.sort_complex(r), np.sort_complex(np.roots(row)), rtol=1e-8, atol=1e-9)


def test_batched_roots_leading_coefficient_zero_gives_roots_at_infinity():
    coeffs = np.array([[1.0, -3.0, 2.0],     # (s - 1)(s - 2)
                       [0.0, 2.0, -4.0],     # lost one degree: root 2 and one at infinity
                       [0.0, 0.0, 5.0],      # a constant: both roots at infinity
                       [0.0, 0.0, 0.0],      # the zero polynomial
                       [1.0, 0.0, 0.0]])     # a double root at 0 (numpy.roots strips it exactly)
    roots = nu.batched_roots(coeffs)
    assert _same_roots(roots[0], [1.0, 2.0], 1e-12)
    assert roots[1, 0] == pytest.approx(2.0) and np.isinf(roots[1, 1])
    assert np.all(np.isinf(roots[2])) and np.all(np.isinf(roots[3]))
    assert np.allclose(roots[4], 0.0, atol=1e-7)


def test_batched_roots_shapes_at_the_edges():
    assert nu.batched_roots(np.ones((4, 1))).shape == (4, 0)      # degree 0
    assert nu.batched_roots(np.zeros((0, 3))).shape == (0, 2)     # no polynomials
    with pytest.raises(ValueError, match="coeffs contains NaN"):
        nu.batched_roots(np.array([[1.0, math.nan]]))
    with pytest.raises(ValueError, match="coeffs must be finite"):
        nu.batched_roots(np.array([[1.0, math.inf]]))
    with pytest.raises(ValueError, match="coeffs must be 2-dimensional"):
        nu.batched_roots(np.array([1.0, 2.0]))
    with pytest.raises(ValueError, match="coeffs must have at least one column"):
        nu.batched_roots(np.zeros((2, 0)))


def test_row_polynomial_arithmetic_equals_numpy():
    rng = np.random.default_rng(4)
    roots = rng.normal(size=(6, 4)) + 1j * rng.normal(size=(6, 4))
    coef = nu.poly_from_roots(roots)
    for r, c in zip(roots, coef):
        assert np.allclose(c, np.poly(r), rtol=1e-13, atol=1e-13)
    p, q = rng.normal(size=(5, 3)), rng.normal(size=(5, 4))
    prod = nu.conv_rows(p, q)
    for a, b, c in zip(p, q, prod):
        assert np.allclose(c, np.polymul(a, b), rtol=1e-14, atol=1e-14)
    for root in (0.0, 1.0, -0.7):
        quotient = nu.deflate_rows(q, root)
        for a, b in zip(q, quotient):
            assert np.allclose(b, np.polydiv(a, [1.0, -root])[0], rtol=1e-14, atol=1e-14)


# ------------------------------------------------------------------ the root locus


def test_closed_loop_characteristic_pads_the_shorter_polynomial():
    char = nu.closed_loop_characteristic(np.array([1.0, 2.0]), np.array([1.0, 0.0, -4.0]),
                                         np.array([0.0, 3.0]))
    assert char.tolist() == [[1.0, 0.0, -4.0], [1.0, 3.0, 2.0]]


@pytest.mark.parametrize("k_sign", [1, -1])
def test_locus_roots_equal_root_locus_map(k_sign):
    loop_num = np.polymul([1.0, 5.3277], np.polymul([1.0, 0.1], [-0.8401, 0.0]))
    loop_den = np.polymul([1.0, 0.0], [1.0, 0.0, -91.4209])
    gains = k_sign * np.concatenate([[0.0], np.logspace(-2, 2, 60)])
    mine = nu.locus_roots(loop_num, loop_den, gains)
    ref = control.root_locus_map(control.tf(loop_num, loop_den), gains).loci
    assert mine.shape == ref.shape
    for a, b in zip(mine, ref):
        fa, fb = a[np.isfinite(a)], b[np.isfinite(b)]
        assert _same_roots(fa, fb, 1e-7)


def test_locus_roots_where_the_leading_coefficient_vanishes():
    # loop_den + k loop_num = (1 - k) s^2 + ... : at k = 1 one root goes to infinity
    loop_num = np.array([-1.0, 1.0, 0.0])
    loop_den = np.array([1.0, 3.0, 2.0])
    roots = nu.locus_roots(loop_num, loop_den, np.array([0.5, 1.0, 2.0]), sort=False)
    assert np.sum(np.isinf(roots[1])) == 1
    assert roots[1][np.isfinite(roots[1])] == pytest.approx(np.roots([4.0, 2.0]))
    for k, row in zip((0.5, 2.0), roots[[0, 2]]):
        assert _same_roots(row, np.roots(loop_den + k * loop_num), 1e-12)


def test_locus_roots_edge_cases():
    num, den = np.array([1.0]), np.array([1.0, 2.0])
    assert nu.locus_roots(num, den, np.array([])).shape == (0, 1)    # empty gain array
    assert nu.locus_roots(num, np.array([3.0]), np.array([1.0, 2.0])).shape == (2, 0)  # degree 0
    with pytest.raises(ValueError, match="gains contains NaN"):
        nu.locus_roots(num, den, np.array([1.0, math.nan]))
    with pytest.raises(ValueError, match="proper"):
        nu.locus_roots(np.array([1.0, 0.0, 0.0]), den, np.array([1.0]))


def test_sort_branches_recovers_continuous_branches():
    rng = np.random.default_rng(7)
    t = np.linspace(0.0, 1.0, 50)[:, None]
    for order in (2, 4, 8):  # 8: the greedy path beyond six roots
        centres = np.arange(order) * 3.0
        branches = centres[None, :] + np.exp(2j * np.pi * t) * 0.5  # far apart circles
        shuffled = np.array([row[rng.permutation(order)] for row in branches])
        shuffled[0] = branches[0]
        assert np.array_equal(nu.sort_branches(shuffled), branches)
    best, cost = nu.match_consecutive_rows(np.array([[0.0, 10.0], [10.1, 0.1]], dtype=complex))
    assert best.tolist() == [1] and cost[0] == pytest.approx(0.2)  # permutation (1, 0)


def test_cancel_common_roots():
    num = np.polymul([1.0, 1.0], [1.0, 2.0])       # (s + 1)(s + 2)
    den = np.polymul([1.0, 1.0], [1.0, 0.0, 9.0])  # (s + 1)(s^2 + 9)
    num_r, den_r, common = nu.cancel_common_roots(num, den)
    assert common == pytest.approx([-1.0])
    assert np.allclose(num_r, [1.0, 2.0]) and np.allclose(den_r, [1.0, 0.0, 9.0])
    num_r, den_r, common = nu.cancel_common_roots(np.array([1.0, 5.0]), den)
    assert common.size == 0 and num_r is not None and np.array_equal(den_r, den)


# ------------------------------------------------------------------ zero-order hold, step response


@pytest.mark.parametrize("plant", PLANTS)
def test_zoh_batch_equals_sample_system(plant):
    ss = control.ss(plant)
    A, B = np.asarray(ss.A), np.asarray(ss.B).reshape(-1)
    Ts = np.array([1e-4, 0.005, 0.05, 0.37, 2.0])
    Ad, Bd = nu.zoh_batch(A, B, Ts)
    for T, a, b in zip(Ts, Ad, Bd):
        ref = control.sample_system(ss, T, method="zoh")
        scale = max(1.0, float(np.max(np.abs(ref.A))))
        assert np.max(np.abs(a - ref.A)) <= 1e-12 * scale
        assert np.allclose(b, np.asarray(ref.B).reshape(-1), rtol=1e-12, atol=1e-14 * scale)
    Ad0, Bd0 = nu.zoh_batch(A, B, [0.0])
    assert np.array_equal(Ad0[0], np.eye(A.shape[0])) and np.array_equal(Bd0[0], np.zeros(A.shape[0]))


def test_zoh_batch_closed_form_and_bad_input():
    # double integrator: A_d = [[1, T], [0, 1]], B_d = [T^2/2, T]
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([0.0, 1.0])
    Ts = np.array([0.01, 1.0, 30.0])
    Ad, Bd = nu.zoh_batch(A, B, Ts)
    for T, a, b in zip(Ts, Ad, Bd):
        assert np.allclose(a, [[1.0, T], [0.0, 1.0]], rtol=1e-14)
        assert np.allclose(b, [T * T / 2.0, T], rtol=1e-14)
    for bad in ([math.nan], [-0.1], [math.inf]):
        with pytest.raises(ValueError, match="sample_times"):
            nu.zoh_batch(A, B, bad)
    with pytest.raises(ValueError, match="A must be square"):
        nu.zoh_batch(np.ones((2, 3)), B, [0.1])


@pytest.mark.parametrize("plant", PLANTS[:3] + PLANTS[5:6])
def test_stacked_zoh_polynomials_equal_sample_system(plant):
    Ts = np.array([1e-3, 0.005, 0.02, 0.1])
    num, den = zoh_polynomials_over_sample_times(plant, Ts)
    for T, n_row, d_row in zip(Ts, num, den):
        n_ref, d_ref = (np.asarray(x[0][0]) for x in control.tfdata(control.sample_system(plant, T, "zoh")))
        assert np.allclose(d_row, d_ref, rtol=1e-12, atol=1e-14)
        # the numerator is det(zI - A_d + B_d C) - det(zI - A_d), on either route: it is known
        # to rounding relative to the denominator's coefficients, not to its own
        atol = 1e-14 * np.max(np.abs(d_ref))
        assert np.allclose(n_row[-n_ref.size:], n_ref, rtol=1e-9, atol=atol)
        n1, d1 = zoh_plant_polynomials(plant, T)
        assert np.allclose(n_row, n1, rtol=1e-9, atol=atol) and np.allclose(d_row, d1, rtol=1e-12)


@pytest.mark.parametrize("plant, gains", [(THESIS_PLANT, THESIS_GAINS), (THESIS_PLANT, (-12.0, -200.0, -0.01)),
                                          (PROPELLER, (0.591, 25.208, 2.521)),
                                          (control.tf([1.0], [1.0, 0.0]), (40.0, 0.0, 0.0))])
def test_radius_over_sample_times_equals_loop_poles(plant, gains):
    Ts = np.geomspace(1e-3, 0.1, 30)
    fast = loop_poles_radius_over_sample_times(plant, gains, Ts)
    slow = np.array([loop_poles(plant, gains, T).radius[0] for T in Ts])
    np.testing.assert_allclose(fast, slow, rtol=1e-9)


@pytest.mark.parametrize("num, den", [([1.0], [1.0, 2.0]), ([4.0], [1.0, 2.0, 4.0]),
                                      ([1.0, 2.0], [1.0, 3.0, 5.0, 7.0]),
                                      ([2.0, 1.0, 3.0], [1.0, 0.5, 9.0]),    # proper, feedthrough 2
                                      ([-0.8401, 0.0], [1.0, 0.0, -91.4209]),  # unstable
                                      ([1.0], [1.0, 0.0, 0.0])])              # double integrator
def test_step_response_equals_control_and_scipy(num, den):
    t = np.linspace(0.0, 2.0, 401)
    y = nu.step_response(np.array(num), np.array(den), t)
    ref = np.squeeze(control.step_response(control.tf(num, den), t).outputs)
    scale = max(1.0, float(np.max(np.abs(ref))))
    assert np.max(np.abs(y - ref)) <= 1e-9 * scale
    _t, ref2 = scipy.signal.step((num, den), T=t)
    assert np.max(np.abs(y - ref2)) <= 1e-7 * scale


def test_step_response_edge_cases():
    t = np.linspace(0.0, 3.0, 301)
    assert np.allclose(nu.step_response(np.array([2.0]), np.array([1.0, 2.0]), t),
                       1.0 - np.exp(-2.0 * t), atol=1e-13)
    assert np.array_equal(nu.step_response(np.array([3.0]), np.array([1.5]), t), np.full(t.size, 2.0))
    assert np.array_equal(nu.step_response(np.array([0.0]), np.array([1.0, 1.0]), t), np.zeros(t.size))
    assert nu.step_response(np.array([1.0]), np.array([1.0, 1.0]), np.array([0.0])).tolist() == [0.0]
    with np.errstate(all="ignore"):
        y = nu.step_response(np.array([1.0]), np.array([1.0, -400.0]), t)  # overflows, no exception
    assert not np.all(np.isfinite(y))
    with pytest.raises(ValueError, match="den"):
        nu.step_response(np.array([1.0]), np.array([0.0]), t)
    with pytest.raises(ValueError, match="proper"):
        nu.step_response(np.array([1.0, 0.0, 0.0]), np.array([1.0, 1.0]), t)
