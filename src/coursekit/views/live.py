"""Whether a live kernel runs: widgets show only when a Jupyter server started this kernel.

In the rendered book there is no kernel and a widget would show as a blank box;
batch executors (nbconvert, nbval, Jupyter Book) run a kernel but no frontend. The
views that offer a live widget (:func:`coursekit.views.explorer_widget.explorer`, the
root-locus explorer; :mod:`coursekit.views.twin_widget`, the digital twin) ask
:func:`live_kernel` which to show. Set the environment variable
``COURSEKIT_LIVE_WIDGETS=1`` (or ``0``) to force either.
"""

from __future__ import annotations

import os

__all__ = ["BATCH_EXECUTORS", "LIVE_ENV", "live_kernel"]

LIVE_ENV = "COURSEKIT_LIVE_WIDGETS"

#: Programs that execute notebooks without a browser (their kernels get no widget frontend).
BATCH_EXECUTORS = ("nbconvert", "nbclient", "papermill", "pytest", "jupyter-book", "jupyter_book",
                   "jcache", "sphinx")


def _parent_command() -> str:
    """The command line of the process that launched this kernel ("" if unknown)."""
    pid = os.environ.get("JPY_PARENT_PID") or str(os.getppid())
    try:
        with open(f"/proc/{int(pid)}/cmdline", "rb") as fh:
            return fh.read().replace(b"\0", b" ").decode("utf-8", "replace")
    except (OSError, ValueError):
        return ""


def live_kernel() -> bool:
    """Whether widgets can be shown: a Jupyter server (Lab, Notebook) launched this kernel.

    True when ``JPY_SESSION_NAME`` is set (jupyter-server sets it for the kernels it
    starts) and the launching process is not a batch executor (``nbconvert``, which sets
    it too, ``jupyter-book``, ``pytest``/nbval ...). The environment variable
    :data:`LIVE_ENV` (``1``/``0``) overrides the guess.
    """
    forced = os.environ.get(LIVE_ENV)
    if forced is not None:
        return forced.strip().lower() not in ("", "0", "false", "no")
    if not os.environ.get("JPY_SESSION_NAME"):
        return False
    parent = _parent_command()
    return not any(tool in parent for tool in BATCH_EXECUTORS)

