"""CPU load beside a measurement: busy processes that stop by themselves.

:func:`cpu_load` starts ``n`` processes that each spin one core (a pure-Python busy loop,
no I/O, no network) for at most ``seconds`` and then exit on their own; the context
manager also stops them when its block ends, however it ends. It is what
``benchmarks/under_load.py`` and ``benchmarks/build_time.py --load N`` run beside
``make test``: a student's or an instructor's laptop busy with other work.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
from collections.abc import Iterator

#: The busy loop: spins until its own deadline, then exits 0.
_SPIN = ("import time\n"
         "end = time.monotonic() + float({seconds!r})\n"
         "x = 0\n"
         "while time.monotonic() < end:\n"
         "    for _ in range(100000):\n"
         "        x = (x * 1103515245 + 12345) & 0x7fffffff\n")


@contextlib.contextmanager
def cpu_load(n: int, seconds: float) -> Iterator[list[subprocess.Popen[bytes]]]:
    """``n`` CPU-bound processes, each ending by itself after ``seconds``; stopped on exit."""
    if not isinstance(n, int) or n < 0:
        raise ValueError(f"n must be a whole number >= 0, got {n!r}")
    if not seconds > 0:
        raise ValueError(f"seconds must be > 0, got {seconds!r}")
    procs: list[subprocess.Popen[bytes]] = []
    try:
        for _ in range(n):
            procs.append(subprocess.Popen([sys.executable, "-c", _SPIN.format(seconds=seconds)],
                                          stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                          stderr=subprocess.DEVNULL, start_new_session=True))
        yield procs
    finally:
        for p in procs:
            if p.poll() is None:
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(p.pid, signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(p.pid, signal.SIGKILL)
                p.wait()


def busy(procs: list[subprocess.Popen[bytes]]) -> int:
    """How many of ``procs`` are still spinning."""
    return sum(p.poll() is None for p in procs)
