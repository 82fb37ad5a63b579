"""Benchmark: one slider event of the root-locus explorer, explorer.update vs python-control.

Run from the repository root: ``.venv/bin/python benchmarks/widget_update.py``.

One slider event at cintra2021's design (Section 5.3: PD zero 5.3277, PI zero 0.1,
K = 1.7924, 10 % overshoot, 0.5 s, on the plant of Eq. (64)) computes: the root locus
over the explorer's gain grid, the closed-loop poles at the current gain, and the
closed-loop unit-step response (401 samples over 2 s) with its overshoot, settling
time and steady-state error.

* ``explorer.update``: batched companion-matrix eigenvalues for the locus (with its
  adaptive grid refinement), one exact matrix-exponential step response, coursekit.metrics.
* the python-control baseline, the same work done the usual way: ``control.root_locus_map``
  on the same gains, ``control.feedback`` + ``control.minreal`` for the closed loop,
  ``control.poles``, ``control.step_response`` and ``control.step_info``.

Each is timed as the median of REPEATS runs with ``time.perf_counter`` (after one warm-up
run), in the same process. The last line is the speed ratio.
"""

from __future__ import annotations

import statistics
import sys
import time
import warnings

import control
import numpy as np

from coursekit.design import explorer, specs
from coursekit.design import rootlocus as rl
from coursekit.plants import ROBOT

REPEATS = 60
BUDGET_MS = 16.0  # one frame at 60 Hz

ARGS = {"pd_zero": 5.3277, "pi_zero": 0.1, "gain": 1.7924, "overshoot_pct": 10.0,
        "settling_time": 0.5, "t_final": 2.0}


def baseline(G: control.TransferFunction, gains: np.ndarray, t: np.ndarray) -> dict[str, object]:
    """The same slider event with python-control's own functions."""
    C = rl.pid_from_zeros(ARGS["pd_zero"], ARGS["pi_zero"], 1.0)
    L = C * G
    locus = control.root_locus_map(L, gains).loci
    pole = complex(specs.design_pole(ARGS["overshoot_pct"], ARGS["settling_time"]))
    deficiency = rl.angle_deficiency(L, pole, rl.rule_sign(L))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        T = control.minreal(control.feedback(ARGS["gain"] * L, 1), verbose=False)
        poles = control.poles(T)
        y = np.squeeze(control.step_response(T, t).outputs)
        info = control.step_info(y, T=t)
    return {"locus": locus, "poles": poles, "y": y, "info": info, "deficiency": deficiency}


def median_ms(fn, repeats: int = REPEATS) -> float:
    fn()  # warm-up
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times)


def main() -> int:
    G = ROBOT.transfer_function("published")
    state = explorer.update(G, **ARGS)
    gains, t = state.locus_gains, state.t
    ref = baseline(G, gains, t)
    # same work, same answers: the loci agree as sets, the responses sample by sample
    assert ref["locus"].shape == state.locus.shape
    worst = 0.0
    for mine, theirs in zip(state.locus, ref["locus"]):
        a, b = mine[np.isfinite(mine)], theirs[np.isfinite(theirs)]
        worst = max([worst] + [float(np.min(np.abs(b - r)) / max(1.0, abs(r))) for r in a])
    y_gap = float(np.max(np.abs(ref["y"] - state.y)))
    print(f"plant: cintra2021 Eq. (64); one slider event = locus over {gains.size} gains, "
          f"closed-loop poles, {t.size}-sample step response and its metrics")
    print(f"agreement: locus within {worst:.1e} (relative), step response within {y_gap:.1e}")

    ours = median_ms(lambda: explorer.update(G, **ARGS))
    theirs = median_ms(lambda: baseline(G, gains, t))
    print(f"explorer.update:                      {ours:8.3f} ms per update (median of {REPEATS})")
    print(f"python-control (root_locus_map + step_info): {theirs:8.3f} ms per update (median of {REPEATS})")
    print(f"budget {BUDGET_MS:.0f} ms per update: {'met' if ours < BUDGET_MS else 'NOT met'}")
    print(f"speed ratio (python-control baseline / explorer.update): {theirs / ours:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
