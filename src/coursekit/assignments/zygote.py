"""One warm process that forks the assignments' workers: otter's imports paid once, not per worker.

Every ``otter assign`` (a chapter's build) and every ``otter run`` (a submission's grading) runs in
a worker process of its own. Started with ``python -m``, each worker spends about 3.5 s importing
otter-grader (pandas, nbconvert, nbformat ...) before it does anything; a batch of twenty
submissions pays that twenty times. A :class:`Zygote` is one process that imports those modules
once (:data:`PRELOAD`; nothing of a submission) and then forks one child per worker:

- each child is a fresh process, a copy of the zygote taken before any submission ran, in a
  session of its own (``os.setsid``), with its own working folder, environment (the grading
  kernel's profile and cell limit, :func:`coursekit.assignments.kernel.kernel_env`) and log file;
- :meth:`Child.wait` waits for it to end (up to a time limit), :meth:`Child.kill` kills its whole
  session, as killing a ``subprocess.Popen`` worker's session did. The kernels otter starts are
  its children (jupyter_client gives them sessions of their own); each ends when its parent does
  (ipykernel watches its parent process), so killing a worker ends its kernel too.

So a worker forked from the zygote runs exactly what a worker started with ``python -m`` ran, in
the same environment, minus the imports. The zygote is a child of the process that made it and
reports each child's exit status on its stdout, one JSON line per event. It ends when its stdin
closes (:meth:`Zygote.close`, or the end of the process that made it), killing the sessions of
the children still running (none, after :meth:`Child.wait` of each).
"""

from __future__ import annotations

import importlib
import json
import os
import selectors
import signal
import subprocess
import sys
import threading
import traceback
from pathlib import Path

__all__ = ["PRELOAD", "Zygote", "Child"]

#: What the zygote imports before it forks anything (the workers' slow imports).
PRELOAD = ("otter.run", "otter.assign", "coursekit.assignments.grading", "coursekit.assignments.build")


class Child:
    """A worker forked by a :class:`Zygote` (its pid leads its own session)."""

    def __init__(self, pid: int) -> None:
        self.pid = pid
        self.returncode: int | None = None
        self._done = threading.Event()

    def _exited(self, returncode: int) -> None:
        self.returncode = returncode
        self._done.set()

    def wait(self, timeout: float | None = None) -> int:
        """Its exit code; :class:`subprocess.TimeoutExpired` if it is still running after ``timeout`` s."""
        if not self._done.wait(timeout):
            raise subprocess.TimeoutExpired(f"worker {self.pid}", timeout)
        assert self.returncode is not None
        return self.returncode

    def kill(self) -> None:
        """SIGKILL to its whole session (the worker and the kernels it started)."""
        try:
            os.killpg(self.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass


class Zygote:
    """The warm process (see the module). A context manager; thread-safe :meth:`start`."""

    def __init__(self, preload: tuple[str, ...] = PRELOAD) -> None:
        self._proc = subprocess.Popen([sys.executable, "-P", "-m", "coursekit.assignments.zygote", *preload],
                                      stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)
        self._lock = threading.Lock()
        self._next = 0
        self._started: dict[int, tuple[threading.Event, list[Child]]] = {}
        self._children: dict[int, Child] = {}
        self._dead = False
        self._reader = threading.Thread(target=self._read, name="coursekit-zygote", daemon=True)
        self._reader.start()

    def _read(self) -> None:
        assert self._proc.stdout is not None
        for line in self._proc.stdout:
            msg = json.loads(line)
            with self._lock:
                if "pid" in msg:
                    child = self._children[msg["pid"]] = Child(msg["pid"])
                    event, box = self._started.pop(msg["id"])
                    box.append(child)
                    event.set()
                else:
                    child = self._children.pop(msg["exited"])
                    child._exited(int(msg["returncode"]))
        with self._lock:                 # the zygote ended: nothing more will start or be reported
            self._dead = True
            for event, _ in self._started.values():
                event.set()
            for child in self._children.values():
                child._exited(-1)
            self._children.clear()

    def start(self, target: str, args: list[str], *, cwd: Path, env: dict[str, str], log: Path) -> Child:
        """Fork a worker that runs ``module:function(*args)`` in ``cwd`` with exactly ``env`` as its
        environment, its stdout and stderr into ``log``; exit code 0 when it returned, 1 when it raised
        (the traceback in the log)."""
        event, box = threading.Event(), []
        with self._lock:
            if self._dead:
                raise RuntimeError("the assignments' zygote process has ended")
            self._next += 1
            self._started[self._next] = (event, box)
            request = {"id": self._next, "target": target, "args": [str(a) for a in args],
                       "cwd": str(cwd), "env": dict(env), "log": str(log)}
            assert self._proc.stdin is not None
            self._proc.stdin.write(json.dumps(request) + "\n")
            self._proc.stdin.flush()
        event.wait()
        if not box:
            raise RuntimeError("the assignments' zygote process ended before it started the worker")
        return box[0]

    def close(self) -> None:
        """End the zygote (its stdin closes; children still running are not waited for)."""
        try:
            if self._proc.stdin is not None:
                self._proc.stdin.close()
        except OSError:
            pass
        self._proc.wait()
        self._reader.join()

    def __enter__(self) -> Zygote:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


# ----------------------------------------------------------------------- the zygote's side

def _child(request: dict, inherited: list[int]) -> None:
    """In the forked child: become the worker the request describes; never returns."""
    code = 1
    try:
        os.setsid()
        for fd in inherited:
            os.close(fd)
        log = os.open(request["log"], os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        null = os.open(os.devnull, os.O_RDONLY)
        os.dup2(null, 0)
        os.dup2(log, 1)
        os.dup2(log, 2)
        os.close(log)
        os.close(null)
        os.chdir(request["cwd"])
        os.environ.clear()
        os.environ.update(request["env"])
        module, _, function = request["target"].partition(":")
        getattr(importlib.import_module(module), function)(*request["args"])
        code = 0
    except BaseException:   # noqa: BLE001 - whatever it was, the log says it and the exit code is 1
        traceback.print_exc()
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(code)


def _serve(preload: list[str]) -> None:
    from coursekit.assignments.kernel import skip_slow_imports

    skip_slow_imports()
    for name in preload:
        importlib.import_module(name)
    out = sys.stdout
    selector = selectors.DefaultSelector()
    selector.register(0, selectors.EVENT_READ, None)
    pidfds: dict[int, int] = {}           # pidfd -> pid
    pending = b""

    def say(msg: dict) -> None:
        out.write(json.dumps(msg) + "\n")
        out.flush()

    while True:
        for key, _ in selector.select():
            if key.data is not None:      # a child ended
                pid = key.data
                selector.unregister(key.fd)
                os.close(key.fd)
                del pidfds[key.fd]
                _, status = os.waitpid(pid, 0)
                say({"exited": pid, "returncode": os.waitstatus_to_exitcode(status)})
                continue
            chunk = os.read(0, 65536)
            if not chunk:                 # stdin closed: the zygote's work is over
                for pid in pidfds.values():
                    try:
                        os.killpg(pid, signal.SIGKILL)
                    except (ProcessLookupError, PermissionError):
                        pass
                return
            pending += chunk
            while b"\n" in pending:
                line, pending = pending.split(b"\n", 1)
                request = json.loads(line)
                pid = os.fork()
                if pid == 0:
                    _child(request, [*pidfds, selector.fileno()])
                fd = os.pidfd_open(pid)
                pidfds[fd] = pid
                selector.register(fd, selectors.EVENT_READ, pid)
                say({"id": request["id"], "pid": pid})


if __name__ == "__main__":
    _serve(sys.argv[1:])
