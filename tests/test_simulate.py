"""Tests of coursekit.sim: exact sampled-data loops, the sweep, Tustin, stability."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from coursekit.design.pid import PID
from coursekit.sim.loops import gain_rows, sampled_data_loop, sweep, tustin_loop, tustin_pid
from coursekit.sim.poles import loop_poles, max_stable_sample_time, refine_edge
from coursekit.sim.zoh import zoh_matrices, zoh_plant_polynomials

#: cintra2021 Eq. (64) and the PID of Eqs. (86)-(88)
THESIS_PLANT = control.tf([-0.8401, 0.0], [1.0, 0.0, -91.4209])
THESIS_GAINS = (9.7289, 0.9549, 1.7924)

#: a stable plant and a PID that stabilizes it at T = 0.05 s (checked in a test below)
STABLE_PLANT = control.tf([4.0], [1.0, 2.0, 4.0])
STABLE_GAINS = (1.0, 2.0, 0.05)
T_STABLE = 0.05


def _ode_loop(plant, gains, T, n_samples, r=1.0, d=0.0):
    """The same loop integrated with solve_ivp: held input, tight tolerances, small max_step."""
    ss = control.ss(plant)
    A, B, C = np.asarray(ss.A), np.asarray(ss.B).reshape(-1), np.asarray(ss.C).reshape(-1)
    pid = PID(*gains, sample_time=T)
    x = np.zeros(A.shape[0])
    ys, us = [], []
    for _k in range(n_samples):
        y = float(C @ x)
        u = pid.update(r, y)
        ys.append(y)
        us.append(u)
        w = u + d
        sol = solve_ivp(lambda _t, xx: A @ xx + B * w, (0.0, T), x, method="DOP853",
                        rtol=1e-12, atol=1e-14, max_step=T / 20)
        x = sol.y[:, -1]
    return np.array(ys), np.array(us)


def test_stable_example_is_stable():
    lp = loop_poles(STABLE_PLANT, STABLE_GAINS, T_STABLE)
    assert lp.stable[0] and lp.internally_stable[0]


def test_zoh_map_matches_sample_system():
    A = np.array([[0.0, 1.0], [-4.0, -2.0]])
    B = np.array([0.0, 4.0])
    Ad, Bd = zoh_matrices(A, B, 0.05)
    ref = control.sample_system(control.ss(A, B.reshape(-1, 1), [[1.0, 0.0]], 0.0), 0.05, "zoh")
    assert np.allclose(Ad, ref.A, atol=1e-14) and np.allclose(Bd, np.asarray(ref.B).reshape(-1), atol=1e-14)
    num, den = zoh_plant_polynomials(THESIS_PLANT, 0.005)
    ref_tf = control.sample_system(THESIS_PLANT, 0.005, "zoh")
    for zval in (0.5 + 0.5j, 2.0, -0.3):
        assert np.polyval(num, zval) / np.polyval(den, zval) == pytest.approx(complex(ref_tf(zval)), rel=1e-9)


def test_sampled_data_loop_agrees_with_ode_integration():
    n = 81  # 4 s
    res = sampled_data_loop(STABLE_PLANT, STABLE_GAINS, T_STABLE, (n - 1) * T_STABLE, 1.0,
                            input_disturbance=0.3)
    y_ode, u_ode = _ode_loop(STABLE_PLANT, STABLE_GAINS, T_STABLE, n, d=0.3)
    assert res.t.size == n
    assert np.max(np.abs(res.y - y_ode)) < 1e-6
    assert np.max(np.abs(res.u - u_ode)) < 1e-6 * max(1.0, np.max(np.abs(u_ode)))
    assert np.allclose(res.e, res.r - res.y)


def test_fine_output_is_the_continuous_response_between_samples():
    m = 10
    res = sampled_data_loop(STABLE_PLANT, STABLE_GAINS, T_STABLE, 1.0, 1.0, fine_steps=m)
    assert res.t_fine is not None and res.y_fine is not None
    assert res.t_fine.size == (res.t.size - 1) * m + 1
    assert np.allclose(res.t_fine[::m], res.t) and np.allclose(res.y_fine[::m], res.y, atol=1e-13)
    # between samples: integrate the held input with solve_ivp on a dense grid
    ss = control.ss(STABLE_PLANT)
    A, B, C = np.asarray(ss.A), np.asarray(ss.B).reshape(-1), np.asarray(ss.C).reshape(-1)
    x = np.zeros(2)
    y_ode = []
    for k in range(res.t.size - 1):
        sol = solve_ivp(lambda _t, xx: A @ xx + B * res.u[k], (0.0, T_STABLE), x, method="DOP853",
                        rtol=1e-12, atol=1e-14, t_eval=np.arange(m) * T_STABLE / m)
        y_ode.extend(C @ sol.y)
        x = solve_ivp(lambda _t, xx: A @ xx + B * res.u[k], (0.0, T_STABLE), x, method="DOP853",
                      rtol=1e-12, atol=1e-14).y[:, -1]
    assert np.max(np.abs(res.y_fine[:-1] - np.array(y_ode))) < 1e-6


def test_open_loop_constant_disturbance_is_the_exact_step_response():
    res = sampled_data_loop(STABLE_PLANT, (0.0, 0.0, 0.0), 0.1, 3.0, 0.0, input_disturbance=2.0)
    step = control.step_response(STABLE_PLANT, T=res.t).outputs
    assert np.max(np.abs(res.y - 2.0 * step)) < 1e-7


def test_noise_enters_the_error_and_not_the_output():
    rng = np.random.default_rng(0)
    t_final = 2.0
    n = int(round(t_final / T_STABLE)) + 1
    noise = rng.normal(scale=0.01, size=n)
    res = sampled_data_loop(STABLE_PLANT, STABLE_GAINS, T_STABLE, t_final, 1.0, measurement_noise=noise)
    assert np.allclose(res.e, res.r - (res.y + noise))
    clean = sampled_data_loop(STABLE_PLANT, STABLE_GAINS, T_STABLE, t_final, 1.0)
    assert not np.allclose(res.y, clean.y)


def test_signal_forms_are_equivalent():
    t_final = 1.0
    base = sampled_data_loop(STABLE_PLANT, STABLE_GAINS, T_STABLE, t_final, 0.7)
    arr = sampled_data_loop(STABLE_PLANT, STABLE_GAINS, T_STABLE, t_final, np.full(base.t.size, 0.7))
    fun = sampled_data_loop(STABLE_PLANT, STABLE_GAINS, T_STABLE, t_final, lambda t: 0.7 + 0 * t)
    scalar_fun = sampled_data_loop(STABLE_PLANT, STABLE_GAINS, T_STABLE, t_final, lambda t: 0.7)
    for other in (arr, fun, scalar_fun):
        assert np.array_equal(base.y, other.y)


def test_controller_forms_are_equivalent():
    args = (STABLE_PLANT,)
    by_gains = sampled_data_loop(*args, STABLE_GAINS, T_STABLE, 1.0, 1.0, u_limits=(-0.8, 0.8))
    pid = PID(*STABLE_GAINS, sample_time=T_STABLE, u_min=-0.8, u_max=0.8)
    pid.update(5.0, 0.0)  # dirty state: the loop must copy and reset it
    by_instance = sampled_data_loop(*args, pid, T_STABLE, 1.0, 1.0)
    by_factory = sampled_data_loop(*args, lambda: PID(*STABLE_GAINS, sample_time=T_STABLE, u_min=-0.8, u_max=0.8),
                                   T_STABLE, 1.0, 1.0)
    assert np.array_equal(by_gains.y, by_instance.y) and np.array_equal(by_gains.y, by_factory.y)
    assert pid.state != (0.0, 0.0, 0.0)  # the caller's controller is untouched
    assert np.max(by_gains.u) <= 0.8 and np.min(by_gains.u) >= -0.8
    assert np.max(by_gains.u) == 0.8  # the limit is active in this run


def test_sweep_equals_separate_runs():
    rng = np.random.default_rng(2)
    gains = np.array(STABLE_GAINS) * rng.uniform(0.5, 1.5, size=(6, 3))
    res = sweep(STABLE_PLANT, gains, T_STABLE, 2.0, reference=1.0)
    assert res.y.shape == (6, res.t.size)
    for i, g in enumerate(gains):
        one = sampled_data_loop(STABLE_PLANT, g, T_STABLE, 2.0, 1.0)
        assert np.allclose(res.y[i], one.y, rtol=1e-12, atol=1e-12)
        assert np.allclose(res.u[i], one.u, rtol=1e-12, atol=1e-12)
        assert np.allclose(res.e[i], one.e, rtol=1e-12, atol=1e-12)


def test_sweep_equals_forced_response_of_the_discrete_closed_loop():
    T = 0.005
    gains = np.array([[-12.0, -200.0, -0.01], [-10.0, -180.0, -0.012]])
    res = sweep(THESIS_PLANT, gains, T, 1.0)
    Gd = control.sample_system(THESIS_PLANT, T, "zoh")
    for i, g in enumerate(gains):
        cl = control.feedback(PID(*g, sample_time=T).discrete_transfer_function() * Gd, 1)
        y = control.forced_response(cl, T=res.t, U=np.ones_like(res.t)).outputs
        assert np.max(np.abs(res.y[i] - y)) < 1e-9 * max(1.0, np.max(np.abs(y)))


# -- the thesis's loop -----------------------------------------------------
def test_thesis_continuous_loop_is_stable_but_sampled_loop_is_not():
    # continuous: Eq. (89)'s poles, stable (the pole at s = 0 cancels exactly)
    C = control.tf([THESIS_GAINS[2], THESIS_GAINS[0], THESIS_GAINS[1]], [1.0, 0.0])
    cont = control.feedback(C * THESIS_PLANT, 1).poles()
    nonzero = cont[np.abs(cont) > 1e-9]
    assert np.all(nonzero.real < 0)
    # sampled at 5 ms with a ZOH and the Section 5.4 controller: a real pole outside |z| = 1
    lp = loop_poles(THESIS_PLANT, THESIS_GAINS, 0.005)
    assert not lp.stable[0]
    assert lp.radius[0] == pytest.approx(1.628, abs=1e-3)
    # the fixed pole: PID integrator (z = 1) on the ZOH plant's zero at z = 1
    assert lp.poles[lp.fixed] == pytest.approx([1.0])
    # loop_poles agrees with control.feedback on the same discrete loop
    Gd = control.sample_system(THESIS_PLANT, 0.005, "zoh")
    ref = control.feedback(PID(*THESIS_GAINS, sample_time=0.005).discrete_transfer_function() * Gd, 1).poles()
    assert np.sort_complex(ref) == pytest.approx(np.sort_complex(lp.poles), abs=1e-6)


def test_thesis_loop_is_unstable_for_every_sample_time_and_why():
    lim = max_stable_sample_time(THESIS_PLANT, THESIS_GAINS, 1e-3, 0.1, n_grid=100)
    assert lim.limit is None and lim.stable_intervals == ()
    assert np.all(lim.radius > 1.5)
    # as T -> 0 the unstable pole tends to -b0 * Kd, b0 = -0.8401 the plant's high-frequency gain:
    # the one-sample delay of the ZOH meets a loop whose high-frequency gain exceeds 1
    assert loop_poles(THESIS_PLANT, THESIS_GAINS, 1e-6).radius[0] == pytest.approx(0.8401 * 1.7924, rel=1e-4)
    # a simulation shows it: the output grows by about that factor per sample
    res = sampled_data_loop(THESIS_PLANT, THESIS_GAINS, 0.005, 0.2, 1.0)
    growth = res.y[-1] / res.y[-2]
    assert growth == pytest.approx(loop_poles(THESIS_PLANT, THESIS_GAINS, 0.005).radius[0], rel=1e-3)


def test_max_stable_sample_time_known_answers():
    # integrator with P control: pole 1 - kp T, stable for T < 2/kp
    lim = max_stable_sample_time(control.tf([1.0], [1.0, 0.0]), (40.0, 0.0, 0.0), 1e-3, 0.1, n_grid=50)
    assert lim.limit == pytest.approx(2.0 / 40.0, abs=1e-8)
    # first-order lag b/(s+a) with P control: T < ln((K+1)/(K-1))/a, K = kp b / a
    a, b, kp = 3.0, 2.0, 5.0
    K = kp * b / a
    lim = max_stable_sample_time(control.tf([b], [1.0, a]), (kp, 0.0, 0.0), 1e-3, 0.5, n_grid=50)
    assert lim.limit == pytest.approx(math.log((K + 1) / (K - 1)) / a, abs=1e-8)
    assert lim.stable_intervals[0][0] == pytest.approx(1e-3)


def test_refine_edge_absolute_and_relative_brackets():
    """One bisection for both scans: ``atol`` (linear grid) or ``rtol`` (log grid), stable side returned."""
    edge = 0.3
    below = lambda T: T < edge  # noqa: E731  stable below the edge
    above = lambda T: T > edge  # noqa: E731  stable above it
    lo = refine_edge(below, 0.25, 0.35, atol=1e-9)
    assert lo <= edge < lo + 1e-9
    hi = refine_edge(above, 0.25, 0.35, rtol=1e-9)
    assert hi - 1e-9 * hi <= edge < hi
    calls: list[float] = []
    refine_edge(lambda T: calls.append(T) or T < edge, 0.25, 0.35, atol=0.1)
    assert calls == [0.25]  # bracket already narrow enough: no bisection
    for kwargs in ({}, {"atol": 1e-9, "rtol": 1e-9}):
        with pytest.raises(ValueError, match="atol and rtol"):
            refine_edge(below, 0.25, 0.35, **kwargs)


def test_gain_rows_shapes():
    assert gain_rows((1.0, 2.0, 3.0)).shape == (1, 3)
    assert gain_rows(np.ones((4, 3))).shape == (4, 3)
    for bad, match in (([1.0, 2.0], "shape"), (np.ones((0, 3)), "shape"), (np.ones((1, 1, 3)), "shape"),
                       ([1.0, math.nan, 0.0], "NaN"), ([1.0, math.inf, 0.0], "finite")):
        with pytest.raises(ValueError, match=f"gains.*{match}"):
            gain_rows(bad)


def test_tustin_loop_hides_what_the_zoh_loop_shows():
    """Appendix IX's all-Tustin simulation: stable-looking y, alternating u."""
    res = tustin_loop(THESIS_PLANT, THESIS_GAINS, 0.005, 1.0)
    assert np.all(np.isfinite(res.y)) and np.max(np.abs(res.y)) < 3.0
    # it follows the continuous closed loop (to about one sample of time shift)
    C = control.tf([THESIS_GAINS[2], THESIS_GAINS[0], THESIS_GAINS[1]], [1.0, 0.0])
    cont = control.minreal(control.feedback(C * THESIS_PLANT, 1), verbose=False)
    y_cont = control.step_response(cont, T=res.t).outputs
    assert np.max(np.abs(res.y - y_cont)) < 0.1
    # and settles near the continuous final value, far from the reference 1
    assert res.y[-1] == pytest.approx(float(cont.dcgain()), rel=0.05)
    # u alternates in sign every sample: the Tustin derivative's pole at z = -1,
    # cancelled in y by the Tustin plant's zero at z = -1
    assert np.all(np.sign(res.u[1:]) != np.sign(res.u[:-1]))
    assert np.min(np.abs(res.u)) > 1000.0
    assert np.sort(np.abs(tustin_pid(THESIS_GAINS, 0.005).poles())) == pytest.approx([1.0, 1.0])
    # with the Section 5.4 controller on the Tustin plant the loop diverges
    mixed = tustin_loop(THESIS_PLANT, THESIS_GAINS, 0.005, 1.0, controller="difference-equation")
    assert abs(mixed.y[-1]) > 1e10


# -- bad input ---------------------------------------------------------------
@pytest.mark.parametrize("bad", [0.0, -0.01, math.nan, math.inf])
def test_bad_sample_time(bad):
    with pytest.raises(ValueError, match="sample_time"):
        sampled_data_loop(STABLE_PLANT, STABLE_GAINS, bad, 1.0)
    with pytest.raises(ValueError, match="sample_time"):
        sweep(STABLE_PLANT, [STABLE_GAINS], bad, 1.0)
    with pytest.raises(ValueError, match="sample_time"):
        tustin_loop(STABLE_PLANT, STABLE_GAINS, bad, 1.0)


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_bad_t_final(bad):
    with pytest.raises(ValueError, match="t_final"):
        sampled_data_loop(STABLE_PLANT, STABLE_GAINS, 0.05, bad)
    with pytest.raises(ValueError, match="t_final"):
        sweep(STABLE_PLANT, [STABLE_GAINS], 0.05, bad)


def test_t_final_shorter_than_one_sample():
    with pytest.raises(ValueError, match="t_final"):
        sampled_data_loop(STABLE_PLANT, STABLE_GAINS, 0.05, 0.01)


@pytest.mark.parametrize("name", ["kp", "ki", "kd"])
def test_nan_gains(name):
    gains = list(STABLE_GAINS)
    gains["kp ki kd".split().index(name)] = math.nan
    with pytest.raises(ValueError, match=name):
        sampled_data_loop(STABLE_PLANT, gains, 0.05, 1.0)
    with pytest.raises(ValueError, match="gains"):
        sweep(STABLE_PLANT, [gains], 0.05, 1.0)
    with pytest.raises(ValueError, match=name):
        tustin_loop(STABLE_PLANT, gains, 0.05, 1.0)


@pytest.mark.parametrize("limits", [(1.0, 1.0), (1.0, -1.0), (math.nan, 1.0)])
def test_bad_limits(limits):
    with pytest.raises(ValueError, match="u_limits"):
        sampled_data_loop(STABLE_PLANT, STABLE_GAINS, 0.05, 1.0, u_limits=limits)


@pytest.mark.parametrize("name", ["reference", "input_disturbance", "measurement_noise"])
def test_bad_signals(name):
    for bad, what in (([], "empty"), (np.ones(3), "one value per sample"), ([1.0, math.nan] * 11, "NaN")):
        kwargs = {name: bad}
        if name != "reference":
            kwargs["reference"] = 1.0
        with pytest.raises(ValueError, match=name):
            sampled_data_loop(STABLE_PLANT, STABLE_GAINS, 0.05, 1.0, **kwargs)
    with pytest.raises(ValueError, match="reference"):
        sweep(STABLE_PLANT, [STABLE_GAINS], 0.05, 1.0, reference=[])


def test_bad_plants_and_gain_arrays():
    with pytest.raises(ValueError, match="plant"):
        sampled_data_loop(control.tf([1.0], [1.0, 1.0], 0.1), STABLE_GAINS, 0.05, 1.0)  # discrete
    with pytest.raises(ValueError, match="plant"):
        sampled_data_loop(control.tf([1.0, 1.0], [1.0, 2.0]), STABLE_GAINS, 0.05, 1.0)  # feedthrough
    with pytest.raises(ValueError, match="plant"):
        sampled_data_loop("not a plant", STABLE_GAINS, 0.05, 1.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="gains"):
        sweep(STABLE_PLANT, np.ones((4, 2)), 0.05, 1.0)
    with pytest.raises(ValueError, match="gains"):
        sweep(STABLE_PLANT, np.ones((0, 3)), 0.05, 1.0)
    with pytest.raises(ValueError, match="controller"):
        sampled_data_loop(STABLE_PLANT, PID(*STABLE_GAINS, sample_time=0.01), 0.05, 1.0)  # other T
