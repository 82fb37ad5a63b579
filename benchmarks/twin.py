"""Benchmark: the robot's digital twin, one run and 1,000 gain sets at once, against a solve_ivp baseline.

Run from the repository root: ``.venv/bin/python benchmarks/twin.py``.

Scenario: cintra2021's robot released at rest from 3 deg, 20 s, on
``Hardware(microstep=4)`` (no noise, no bias) with the firmware's angle loop only
(``FirmwareOptions(speed_status=False)``), as :mod:`coursekit.sim.twin` models it.

(a) :func:`coursekit.sim.twin.run`: real-time factor (simulated seconds per
    wall-clock second), best of 3, after one warm-up run (the warm-up builds the
    body's coefficients from SymPy once; they are cached).
(b) The baseline, written here (it is the reference, not package code): the same
    firmware mirror (:class:`~coursekit.sim.firmware.Firmware`) and IMU model
    (:class:`~coursekit.sim.imu.ImuModel`), tick for tick as ``twin.run``, but the
    body integrated over each 5 ms tick by ``scipy.integrate.solve_ivp`` (RK45,
    rtol 1e-8, atol 1e-10) with the wheel acceleration and the push held, on
    :meth:`~coursekit.sim.body.Body.tilt_acceleration`. If the 20 s would take
    longer than ``BASELINE_BUDGET_S``, it is timed on fewer seconds and reported per
    simulated second. Its final tilt is checked against ``twin.run``'s (the two
    integrators differ by ~1e-9 rad per tick; the quantized loop turns that into a
    different, equally valid, sequence of IMU readings and timer periods, so the
    check is to ``FINAL_TILT_TOL`` deg, the size of the loop's own quantization wobble).
(c) :func:`coursekit.sim.twin_batch.run_batch` on the same scenario with 1,000
    stability gain sets: the firmware's own (cintra2021 Apêndice XI) and 999 spread
    around it by seeded log-uniform factors in [1/4, 4] (some of them fall). Wall time per run, and the speed-up
    per run against the baseline. Member 0 is checked against ``twin.run``.

The aims: one scenario >= 300x real time; the batch >= 50x faster per run than the
baseline. The last line is ``batch speed-up per run / baseline = X (aim >= 50)``.
"""

from __future__ import annotations

import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

from coursekit.sim import twin
from coursekit.sim.body import Body, body_for
from coursekit.sim.firmware import Firmware, FirmwareOptions
from coursekit.sim.imu import ImuModel, specific_force
from coursekit.sim.twin_batch import run_batch
from coursekit.sources import cintra2021

DURATION = 20.0
N_SETS = 1000
SCENARIO = twin.Scenario(DURATION, initial_tilt=3.0, name="release from 3 deg")
HARDWARE = twin.Hardware(microstep=4)
OPTIONS = FirmwareOptions(speed_status=False)
BASELINE_BUDGET_S = 40.0
FINAL_TILT_TOL = 0.1           # deg
AIM_REAL_TIME, AIM_SPEEDUP = 300.0, 50.0


def baseline_run(scenario: twin.Scenario, hardware: twin.Hardware, options: FirmwareOptions, body: Body,
                 seconds: float) -> np.ndarray:
    """``twin.run``'s tick with the body integrated by solve_ivp; the tilt at the start of each tick, deg."""
    p = body.params
    T = hardware.loop_period
    n = int(round(seconds / T))
    imu = ImuModel(p.l if hardware.imu_height is None else hardware.imu_height, T, p.g,
                   hardware.noise, hardware.bias, hardware.seed)
    theta, omega = math.radians(scenario.initial_tilt), math.radians(scenario.initial_rate)
    imu.reset(*specific_force(theta, 0.0, 0.0, 0.0, imu.height, p.g), 0.0)
    fw = Firmware(options)
    r0 = imu.read()
    fw.setup(r0.ay, r0.az)
    commands = list(scenario.commands)
    rpp = hardware.rad_per_pulse * hardware.wiring_sign
    wheel_rate = 0.0
    tilt = []

    def rhs(_t: float, y: np.ndarray, u: float, force: float) -> tuple[float, float]:
        return y[1], body.tilt_acceleration(y[0], y[1], u, force)

    for k in range(n):
        t = k * T
        while commands and commands[0][0] <= t + 1e-12:
            fw.serial_command(commands.pop(0)[1])
        reading = imu.read()
        fw.loop(reading.ay, reading.az, reading.gx, T)
        f1, f2 = fw.step_rates()
        new_rate = 0.5 * (f1 + f2) * rpp
        u = (new_rate - wheel_rate) / T
        force = scenario.push.mean_force(t, t + T) if scenario.push is not None else 0.0
        tilt.append(math.degrees(theta))
        sol = solve_ivp(rhs, (0.0, T), (theta, omega), method="RK45", rtol=1e-8, atol=1e-10, args=(u, force))
        theta, omega = float(sol.y[0, -1]), float(sol.y[1, -1])
        thpp = body.tilt_acceleration(theta, omega, u, force)
        wheel_rate = new_rate
        imu.advance(*specific_force(theta, omega, thpp, p.R * (u + thpp), imu.height, p.g), omega)
        if abs(math.degrees(theta)) > twin.FALLEN:
            break
    return np.asarray(tilt)


def main() -> int:
    body = body_for(twin.corrected_params())
    print(f"scenario: {SCENARIO.name}, {DURATION:g} s, microstep {HARDWARE.microstep}, "
          f"speed loop {'on' if OPTIONS.speed_status else 'off'}, loop period {HARDWARE.loop_period * 1e3:g} ms")

    # (a) one scenario with twin.run
    reference = twin.run(SCENARIO, HARDWARE, OPTIONS)               # warm-up (SymPy, cached)
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        reference = twin.run(SCENARIO, HARDWARE, OPTIONS)
        times.append(time.perf_counter() - t0)
    t_run = min(times)
    real_time = DURATION / t_run
    print(f"(a) twin.run: {DURATION:g} s simulated in {t_run * 1e3:.1f} ms (best of 3): "
          f"{real_time:.0f}x real time (aim >= {AIM_REAL_TIME:g}x); upright {reference.upright}, "
          f"final tilt {reference.tilt[-1]:+.4f} deg")

    # (b) the solve_ivp baseline
    probe = 1.0
    t0 = time.perf_counter()
    baseline_run(SCENARIO, HARDWARE, OPTIONS, body, probe)
    per_second = (time.perf_counter() - t0) / probe
    seconds = DURATION if per_second * DURATION <= BASELINE_BUDGET_S else max(probe, BASELINE_BUDGET_S / per_second)
    t0 = time.perf_counter()
    base_tilt = baseline_run(SCENARIO, HARDWARE, OPTIONS, body, seconds)
    t_base_sim = time.perf_counter() - t0
    t_base = t_base_sim / seconds * DURATION
    print(f"(b) baseline (Firmware + ImuModel, solve_ivp RK45 rtol 1e-8 per tick): {seconds:g} s simulated in "
          f"{t_base_sim:.2f} s = {t_base_sim / seconds * 1e3:.1f} ms per simulated second, "
          f"{t_base:.2f} s per {DURATION:g} s run ({DURATION / t_base:.1f}x real time)")
    m = min(len(base_tilt), len(reference.tilt))
    gaps = np.abs(base_tilt[:m] - reference.tilt[:m])
    tilt_gap = float(np.max(gaps))
    apart = np.flatnonzero(gaps > 1e-6)
    together = (apart[0] if apart.size else m) * HARDWARE.loop_period
    last = reference.t >= reference.t[-1] - 1.0
    wobble = float(np.ptp(reference.tilt[last]))
    final_gap = abs(float(base_tilt[m - 1] - reference.tilt[m - 1]))
    ok = final_gap <= FINAL_TILT_TOL and len(base_tilt) == len(reference.tilt)
    print(f"    check: final tilt baseline {base_tilt[m - 1]:+.4f} deg, twin.run {reference.tilt[m - 1]:+.4f} deg, "
          f"|difference| {final_gap:.2e} deg (tolerance {FINAL_TILT_TOL:g} deg): {'ok' if ok else 'FAILED'}; "
          f"largest |difference| over the run {tilt_gap:.2e} deg, within 1e-6 deg for the first {together:.2f} s; "
          f"twin.run's own wobble (peak to peak, last second) {wobble:.2e} deg")

    # (c) the batch
    base = np.asarray(cintra2021.APPENDIX_XI_STABILITY_GAINS.value, dtype=float)
    gains = base * 4.0 ** np.random.default_rng(20210312).uniform(-1.0, 1.0, size=(N_SETS, 3))
    gains[0] = base
    t0 = time.perf_counter()
    batch = run_batch(SCENARIO, HARDWARE, gains, options=OPTIONS)
    t_batch = time.perf_counter() - t0
    per_run = t_batch / N_SETS
    exact = batch.final_tilt[0] == reference.tilt[-1] and bool(batch.upright[0]) == reference.upright
    print(f"(c) run_batch: {N_SETS} gain sets (Apêndice XI's x factors in [1/4, 4]) x {DURATION:g} s in "
          f"{t_batch:.2f} s = {per_run * 1e3:.2f} ms per run ({DURATION / per_run:.0f}x real time per run); "
          f"fell {int(batch.fell.sum())}, upright {int(batch.upright.sum())}, balanced {int(batch.balanced.sum())}; "
          f"member 0 = twin.run: {'yes' if exact else 'NO'}")
    speedup_run = t_base / t_run
    speedup = t_base / per_run
    print(f"twin.run speed-up / baseline = {speedup_run:.1f}")
    print(f"aims: one scenario {real_time:.0f}x real time (aim >= {AIM_REAL_TIME:g}x): "
          f"{'met' if real_time >= AIM_REAL_TIME else 'NOT met'}; batch per run {speedup:.0f}x faster than the "
          f"baseline (aim >= {AIM_SPEEDUP:g}x): {'met' if speedup >= AIM_SPEEDUP else 'NOT met'}")
    print(f"batch speed-up per run / baseline = {speedup:.1f} (aim >= {AIM_SPEEDUP:g})")
    return 0 if ok and exact else 1


if __name__ == "__main__":
    sys.exit(main())
