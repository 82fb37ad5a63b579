"""The PIL robot behind a serial port (:class:`VirtualPort`): a pseudo-terminal whose other end is
Serial1 of the firmware image running in simavr against the twin's body.

``port`` is a path such as ``/dev/pts/5`` that pyserial, the host tool (``python -m coursekit robot``)
or a terminal program opens as it would the robot's Bluetooth or USB-serial adapter. A thread runs
the closed loop (:class:`~coursekit.views.firmware_pil.loop.PilLoop`): after every control period
it writes what the firmware sent to the terminal and hands what the host wrote to the firmware's
receiver. ``realtime`` paces it to the wall clock (1.0: as fast as the real robot; ``None``: as fast
as the machine can, for tests). Bytes the host does not read are dropped when the terminal's buffer
is full, as a real UART's would be.
"""

from __future__ import annotations

import errno
import os
import select
import termios
import threading
import time
import tty
from pathlib import Path

from coursekit import validators
from coursekit.sim.twin import Hardware
from coursekit.views.firmware_pil.harness import CLOCK_HZ
from coursekit.views.firmware_pil.loop import Hand, PilLoop, Row

__all__ = ["VirtualPort"]


class VirtualPort:
    """``with VirtualPort(elf, exe=harness) as robot: Robot(robot.port)``: see the module docstring.

    ``tilt``: where the robot is held while it boots (deg); ``eeprom``, ``hand``: as for
    :class:`PilLoop`. ``rows`` keeps every control period's :class:`Row` (for checks), and
    ``error`` the exception that stopped the loop, if one did."""

    def __init__(self, elf: str | Path, *, exe: str | Path, hardware: Hardware = Hardware(), tilt: float = 3.0,
                 eeprom: bytes | None = None, hand: Hand | None = None, realtime: float | None = 1.0,
                 max_seconds: float = 600.0, gyro_offset: int = 0) -> None:
        if realtime is not None:
            validators.positive("realtime", realtime)
        validators.positive("max_seconds", max_seconds)
        self._args = dict(exe=exe, hardware=hardware, eeprom=eeprom, hand=hand, gyro_offset=gyro_offset)
        self._elf, self._tilt, self._realtime, self._max = elf, tilt, realtime, max_seconds
        self._master, self._slave = os.openpty()
        tty.setraw(self._slave)
        attrs = termios.tcgetattr(self._slave)
        attrs[3] &= ~termios.ECHO
        termios.tcsetattr(self._slave, termios.TCSANOW, attrs)
        os.set_blocking(self._master, False)
        self.port = os.ttyname(self._slave)
        self.rows: list[Row] = []
        self.dropped = 0
        self.error: BaseException | None = None
        self.booted = threading.Event()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="pil-robot", daemon=True)

    def start(self) -> VirtualPort:
        self._thread.start()
        return self

    @property
    def sim_time(self) -> float:
        """Seconds of the robot's time since the release (0 before)."""
        return self.rows[-1].t if self.rows else 0.0

    def _write(self, data: bytes) -> None:
        try:
            n = os.write(self._master, data)
            self.dropped += len(data) - n
        except OSError as exc:                              # the terminal's buffer is full
            if exc.errno not in (errno.EAGAIN, errno.EWOULDBLOCK):
                raise
            self.dropped += len(data)

    def _read(self) -> bytes:
        ready, _, _ = select.select([self._master], [], [], 0)
        if not ready:
            return b""
        try:
            return os.read(self._master, 64)                # the USART's receiver holds 64 bytes
        except OSError as exc:
            if exc.errno in (errno.EAGAIN, errno.EWOULDBLOCK, errno.EIO):
                return b""
            raise

    def _run(self) -> None:
        try:
            with PilLoop(self._elf, self._tilt, 0.0, **self._args) as loop:
                if not loop.boot():
                    raise RuntimeError("the firmware's setup() did not finish within 2 s")
                self.booted.set()
                wait = int(1.5 * loop.hardware.loop_period * CLOCK_HZ)
                start = time.monotonic()
                while not self._stop.is_set():
                    row = loop.step(wait)
                    self.rows.append(row)
                    out = loop.received()
                    if out:
                        self._write(out)
                    data = self._read()
                    if data:
                        loop.send(data)
                    if row.t >= self._max:
                        break
                    if self._realtime is not None:
                        ahead = row.t / self._realtime - (time.monotonic() - start)
                        if ahead > 0:
                            self._stop.wait(ahead)
        except BaseException as exc:                        # reported through error, and to the host as silence
            self.error = exc
        finally:
            self.booted.set()

    def close(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=30)
        for fd in (self._master, self._slave):
            try:
                os.close(fd)
            except OSError:
                pass

    def __enter__(self) -> VirtualPort:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()
