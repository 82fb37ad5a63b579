"""``make lab`` starts JupyterLab for any user, root included, and prints the URL to open with its
token (issue 25, item 5). Run as root (as CI and containers do), it needs ``--allow-root``, which
the Makefile adds; the test starts it exactly as an instructor would, waits for the URL line in its
output (a condition, not a time), and asks the server for its status with that token."""

from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
#: How long JupyterLab may take to print its URL on a busy machine.
START_DEADLINE_S = 180


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _status(port: int, token: str, proc: subprocess.Popen) -> int:
    """The server's answer to ``/api/status`` with the token, once it answers (it prints its URL as
    it starts listening): polled until it answers, the process ends, or the deadline passes."""
    deadline = time.monotonic() + START_DEADLINE_S
    while True:
        try:
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/status?token={token}", timeout=30) as r:
                return r.status
        except urllib.error.URLError as exc:
            if isinstance(exc, urllib.error.HTTPError) or proc.poll() is not None or time.monotonic() > deadline:
                raise
            time.sleep(0.2)


def test_make_lab_starts_and_prints_its_url_with_a_token(tmp_path: Path) -> None:
    if not (ROOT / ".venv" / "bin" / "jupyter").exists():
        pytest.fail("no .venv: make test creates it before the tests run")
    port = _free_port()
    env = {**os.environ, "JUPYTER_CONFIG_DIR": str(tmp_path / "config"),
           "JUPYTER_RUNTIME_DIR": str(tmp_path / "runtime"), "JUPYTERLAB_WORKSPACES_DIR": str(tmp_path / "ws"),
           "BROWSER": "true"}
    # -o: the venv is made (make test made it); without it, a copy of the repository whose
    # pyproject.toml is newer than the venv's stamp (benchmarks/build_time.py links the repository's
    # .venv into a fresh clone) has make reinstall coursekit editable from the copy, and the
    # repository's venv then imports coursekit from a folder that is deleted afterwards
    proc = subprocess.Popen(["make", "--no-print-directory", "-o", ".venv/.installed", "lab", f"LAB_PORT={port}",
                             "LAB_ARGS=--no-browser"],
                            cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    lines: list[str] = []
    found = threading.Event()
    url_re = re.compile(rf"(http://127\.0\.0\.1:{port}/lab\?token=([0-9a-f]+))")

    def read() -> None:
        for line in proc.stdout:  # type: ignore[union-attr]
            lines.append(line)
            if url_re.search(line):
                found.set()
        found.set()                                  # the process ended: stop waiting

    threading.Thread(target=read, daemon=True).start()
    try:
        found.wait(START_DEADLINE_S)
        out = "".join(lines)
        match = url_re.search(out)
        assert match, f"make lab printed no URL with a token within {START_DEADLINE_S} s:\n{out[-3000:]}"
        assert "Running as root is not recommended" not in out
        url, token = match.groups()
        assert _status(port, token, proc) == 200
        with pytest.raises(urllib.error.HTTPError):        # and the token is needed
            urllib.request.urlopen(f"http://127.0.0.1:{port}/api/contents", timeout=30)
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
