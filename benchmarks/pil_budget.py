"""Benchmark: the firmware's cycle budget per balance law, measured on each law's image in PIL.

Run from the repository root: ``.venv/bin/python benchmarks/pil_budget.py`` (needs simavr,
libsimavr-dev and the AVR toolchain).

For each design of :data:`coursekit.studies.balancing.DESIGNS` at the recommended micro-step mode,
the image is built for the board and run in PIL, profiled (:mod:`coursekit.views.firmware_pil.budget`
says what is counted and how the sensor read's bus time is modelled), and the shares of the 5 ms
period are printed: the control computation, the sensor read, the step interrupts at the highest
step rate, the other interrupts, and the total. The cycles are the simulator's, deterministic for a
given image; the baseline each share is a ratio to is the loop period itself, 80,000 cycles at
16 MHz. The aim (``tests/test_firmware_pil.py`` enforces it): every total under 50 %.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "src"))

from coursekit.sim.twin import Hardware  # noqa: E402
from coursekit.studies import balancing as bl  # noqa: E402
from coursekit.views import firmware_build as fb  # noqa: E402
from coursekit.views import firmware_pil as pil  # noqa: E402
from coursekit.views.firmware_pil import budget  # noqa: E402
from coursekit.views.firmware_source import render_firmware  # noqa: E402


def main() -> int:
    missing = pil.simavr_missing() or fb.toolchain_missing()
    if missing:
        print(f"cannot run: {missing}")
        return 1
    microstep = bl.RECOMMENDED[1]
    hardware = Hardware(microstep=microstep)
    work = Path(tempfile.mkdtemp(prefix="pil-budget-"))
    exe = pil.build_harness(work / "harness")
    print(f"loop period {hardware.loop_period * 1e3:g} ms = {hardware.loop_period * pil.CLOCK_HZ:,.0f} cycles; "
          f"sensor read modelled as {budget.READ_BITS} bit periods; step interrupts at "
          f"{budget.max_step_rate():,.0f} pulses/s per motor (MAX_SPEED)")
    print(f"{'design':22s} {'control':>8s} {'read':>8s} {'steps':>8s} {'other':>8s} {'total':>8s}   cycles: control, read (sim/bus), step ISR")
    worst = 0.0
    for design in bl.DESIGNS:
        source = render_firmware(bl.law_for(design, microstep), bl.options_for(design))
        report = fb.build_for_board(source, work / design.replace(" ", "_"), cache_dir=work / "objects")
        if not report.ok:
            print(f"{design}: the build failed\n{report.log[-2000:]}")
            return 1
        b = budget.budget(report.elf, exe, hardware)
        s = b.shares
        worst = max(worst, s["total"])
        print(f"{design:22s} {100 * s['control']:7.1f}% {100 * s['sensor read']:7.1f}% {100 * s['step interrupts']:7.1f}% "
              f"{100 * s['other interrupts']:7.1f}% {100 * s['total']:7.1f}%   {b.control}, {b.read_simulated}/{b.read_bus:.0f}, "
              f"{b.step_isr}")
    print(f"worst total share of the period = {worst:.3f} (aim < 0.5)")
    return 0 if worst < 0.5 else 1


if __name__ == "__main__":
    raise SystemExit(main())
