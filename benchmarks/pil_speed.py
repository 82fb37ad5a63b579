"""Benchmark: how fast processor in the loop runs, as a ratio to real time.

Run from the repository root: ``.venv/bin/python benchmarks/pil_speed.py`` (needs simavr,
libsimavr-dev and the AVR toolchain).

The recommended design's image is released from 5 degrees for 5 s of robot time, three times;
the best wall time gives the ratio of simulated seconds per wall-clock second (issue 23's aim:
at least 1, real time). As a baseline measured in the same run, the harness runs the same
image for the same 5 s with no body and no IMU model (the driver only asks for the next sample,
the sensor answering a constant reading): simavr's speed plus the pipe, on this machine. The
ratio of the two is what the closed loop's Python (the body, the IMU model) costs.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "src"))

from coursekit.sim.twin import Hardware, Scenario  # noqa: E402
from coursekit.studies import balancing as bl  # noqa: E402
from coursekit.views import firmware_build as fb  # noqa: E402
from coursekit.views import firmware_pil as pil  # noqa: E402
from coursekit.views.firmware_source import render_firmware  # noqa: E402

SECONDS = 5.0


def main() -> int:
    missing = pil.simavr_missing() or fb.toolchain_missing()
    if missing:
        print(f"cannot run: {missing}")
        return 1
    work = Path(tempfile.mkdtemp(prefix="pil-speed-"))
    exe = pil.build_harness(work / "harness")
    report = fb.build_for_board(render_firmware(*bl.recommended()), work / "image", cache_dir=work / "objects")
    hardware = Hardware(microstep=bl.RECOMMENDED[1])
    loop = []
    for _ in range(3):
        start = time.perf_counter()
        r = pil.run(report.elf, Scenario(SECONDS, 5.0), hardware, exe=exe, eeprom=pil.calibrated_eeprom(hardware))
        loop.append(time.perf_counter() - start)
        assert r.upright, r.reason
    alone = []
    for _ in range(3):
        with pil.Harness(report.elf, exe) as h:
            h.set_imu((0, 0, 16384, 0, 0, 0, 0))
            start = time.perf_counter()
            while h.tick(int(SECONDS * pil.CLOCK_HZ)).cycle < SECONDS * pil.CLOCK_HZ:
                pass                                              # from sample to sample
            alone.append(time.perf_counter() - start)
    closed, bare = SECONDS / min(loop), SECONDS / min(alone)
    print(f"closed loop: {SECONDS:g} s of robot time in {min(loop):.2f} s (best of 3): {closed:.2f}x real time")
    print(f"harness alone (baseline): {SECONDS:g} s in {min(alone):.2f} s: {bare:.2f}x real time")
    print(f"PIL speed / real time = {closed:.2f} (aim >= 1); closed loop / harness alone = {closed / bare:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
