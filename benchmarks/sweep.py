"""Benchmark: 1,000 PID gain sets on cintra2021's plant, vectorised sweep vs a forced_response loop.

Run from the repository root: ``.venv/bin/python benchmarks/sweep.py``.

Plant: cintra2021 Eq. (64), G(s) = -0.8401 s / (s^2 - 91.4209); T = 5 ms; 2 s.

Gain sets. The thesis's own PID (Eqs. (86)-(88)) does not stabilize the
sampled-data loop (zero-order hold, Section 5.4 controller) at any sample time,
and neither does any gain set scaled around it by factors in [0.8, 1.2]; this
script counts them to show it. Unstable responses grow by ~1.6 per sample, so
comparing them over 2 s is comparing overflow. The timed sweep therefore uses
gain sets scaled by factors in [0.8, 1.2] around a PID that does stabilize the
loop: (Kp, Ki, Kd) = -(12, 200, 0.01). That is the sign-reversed
continuous-time equivalent of the gains the firmware runs (Appendix XI:
Kp = 12, Ki = 1, Kd = 2, used by Appendix XIII with the sample time forced to
1.0, i.e. Ki/T and Kd*T at T = 5 ms).

The reference: for every gain set, control.feedback of the ZOH plant
(control.sample_system(plant, T, 'zoh')) with the controller's z-domain
transfer function, driven by control.forced_response, in a Python loop.
"""

from __future__ import annotations

import sys
import time

import control
import numpy as np

from coursekit.design.pid import PID
from coursekit.sim.loops import sweep
from coursekit.sim.poles import loop_poles

N_SETS = 1000
SAMPLE_TIME = 0.005
T_FINAL = 2.0
LOOP_BUDGET_S = 60.0  # beyond this, time a subset of the forced_response loop and extrapolate
THESIS_PLANT = control.tf([-0.8401, 0.0], [1.0, 0.0, -91.4209])  # cintra2021 Eq. (64)
THESIS_GAINS = np.array([9.7289, 0.9549, 1.7924])  # cintra2021 Eqs. (86)-(88)
STABLE_BASE = -np.array([12.0, 200.0, 0.01])  # see the module docstring


def forced_response_loop(gains: np.ndarray, t: np.ndarray, Gd: control.TransferFunction) -> np.ndarray:
    """One control.feedback + control.forced_response per gain set."""
    out = np.empty((gains.shape[0], t.size))
    step = np.ones_like(t)
    for i, g in enumerate(gains):
        C = PID(*g, sample_time=SAMPLE_TIME).discrete_transfer_function()
        closed = control.feedback(C * Gd, 1)
        out[i] = np.asarray(control.forced_response(closed, T=t, U=step).outputs).reshape(-1)
    return out


def main() -> int:
    rng = np.random.default_rng(20210312)
    factors = rng.uniform(0.8, 1.2, size=(N_SETS, 3))

    thesis_sets = THESIS_GAINS * factors
    thesis_stable = loop_poles(THESIS_PLANT, thesis_sets, SAMPLE_TIME).stable
    print(f"thesis PID {THESIS_GAINS.tolist()} x factors in [0.8, 1.2]: "
          f"{int(thesis_stable.sum())} of {N_SETS} sampled-data loops stable at {SAMPLE_TIME * 1e3:g} ms")

    gains = STABLE_BASE * factors
    lp = loop_poles(THESIS_PLANT, gains, SAMPLE_TIME)
    stable = lp.stable
    print(f"benchmark gain sets: {STABLE_BASE.tolist()} x factors in [0.8, 1.2]: "
          f"{int(stable.sum())} of {N_SETS} stable (largest |pole| {lp.radius.max():.4f}; "
          f"the fixed pole z = 1 of the integrator, cancelled by the plant's zero, left out)")

    # vectorised sweep: best of 5
    times = []
    for _ in range(5):
        t0 = time.perf_counter()
        res = sweep(THESIS_PLANT, gains, SAMPLE_TIME, T_FINAL, reference=1.0)
        times.append(time.perf_counter() - t0)
    t_sweep = min(times)
    t = res.t
    print(f"vectorised sweep: {N_SETS} gain sets x {t.size} samples in {t_sweep * 1e3:.1f} ms (best of 5)")

    # the forced_response loop: time a probe, then all of it or a subset
    Gd = control.sample_system(THESIS_PLANT, SAMPLE_TIME, "zoh")
    probe = 20
    t0 = time.perf_counter()
    y_probe = forced_response_loop(gains[:probe], t, Gd)
    per_set = (time.perf_counter() - t0) / probe
    if per_set * N_SETS <= LOOP_BUDGET_S:
        t0 = time.perf_counter()
        y_loop = forced_response_loop(gains, t, Gd)
        t_loop = time.perf_counter() - t0
        n_done = N_SETS
        print(f"forced_response loop: {N_SETS} gain sets in {t_loop:.2f} s")
    else:
        n_done = max(probe, int(LOOP_BUDGET_S / 2 / per_set))
        t0 = time.perf_counter()
        y_loop = forced_response_loop(gains[:n_done], t, Gd)
        t_sub = time.perf_counter() - t0
        t_loop = t_sub * N_SETS / n_done
        print(f"forced_response loop: timed {n_done} of {N_SETS} gain sets ({t_sub:.2f} s), "
              f"extrapolated to {N_SETS}: {t_loop:.2f} s")
    assert np.array_equal(y_probe, y_loop[:probe])

    # same responses, for the stable gain sets that were run
    idx = np.flatnonzero(stable[:n_done])
    scale = np.max(np.abs(y_loop[idx]), axis=1)
    rel = np.max(np.abs(res.y[idx] - y_loop[idx]), axis=1) / scale
    print(f"max |sweep - forced_response| / max |y| over {idx.size} stable gain sets: {rel.max():.2e}")
    assert idx.size > 0 and rel.max() < 1e-6, rel.max()

    print(f"speed ratio (forced_response loop / vectorised sweep): {t_loop / t_sweep:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
