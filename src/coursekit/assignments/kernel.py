"""The environment otter's grading kernels run in: an IPython profile of their own.

Its startup file gives every cell an alarm of ``COURSEKIT_CELL_TIMEOUT`` seconds (none when 0 or
unset): a cell that loops is stopped with a TimeoutError, and the notebook goes on. A profile of
its own also keeps anyone's IPython configuration from changing a grade.

It also keeps jsonschema from importing rfc3987_syntax, which builds ~30 Earley parsers for IRI
formats when imported (about 3 s per process on a loaded machine, paid through nbformat by every
kernel that runs otter's cells, and by otter itself); grading validates no IRI.
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["STARTUP", "kernel_env", "skip_slow_imports"]

STARTUP = """\
import os as _coursekit_os, signal as _coursekit_signal, sys as _coursekit_sys
_coursekit_sys.modules.setdefault("rfc3987_syntax", None)
_coursekit_limit = float(_coursekit_os.environ.get("COURSEKIT_CELL_TIMEOUT", "0"))
def _coursekit_timeout(signum, frame):
    raise TimeoutError(f"coursekit grading: the cell ran past its time limit of {_coursekit_limit:g} s")
def _coursekit_alarm(*args, seconds=_coursekit_limit, setitimer=_coursekit_signal.setitimer,
                     which=_coursekit_signal.ITIMER_REAL):
    setitimer(which, seconds)
def _coursekit_no_alarm(*args, setitimer=_coursekit_signal.setitimer, which=_coursekit_signal.ITIMER_REAL):
    setitimer(which, 0)
if _coursekit_limit > 0:
    _coursekit_signal.signal(_coursekit_signal.SIGALRM, _coursekit_timeout)
    get_ipython().events.register("pre_run_cell", _coursekit_alarm)
    get_ipython().events.register("post_run_cell", _coursekit_no_alarm)
"""


def skip_slow_imports() -> None:
    """In this process: jsonschema goes without rfc3987_syntax (see the module)."""
    import sys

    sys.modules.setdefault("rfc3987_syntax", None)


def kernel_env(folder: Path, cell_timeout: float = 0.0) -> dict[str, str]:
    """The environment (``os.environ`` plus ``IPYTHONDIR``) whose kernels use the grading profile,
    written under ``folder``; ``cell_timeout`` seconds per cell (0: no limit)."""
    startup = Path(folder) / "ipython" / "profile_default" / "startup"
    startup.mkdir(parents=True, exist_ok=True)
    (startup / "00-coursekit-grading.py").write_text(STARTUP, encoding="utf-8")
    return dict(os.environ, IPYTHONDIR=str(startup.parents[1]), COURSEKIT_CELL_TIMEOUT=str(float(cell_timeout)))
