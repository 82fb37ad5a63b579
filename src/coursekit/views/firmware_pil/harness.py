"""The PIL harness (``harness.c``) from Python: building it against libsimavr, and talking to it
(:class:`Harness`: one subprocess per run, a line protocol on its stdin and stdout; :class:`Sample`,
:class:`Profile` and :class:`Fault` are what it reports and the faults it plays). The closed loop
and the check against the Python twin are :mod:`coursekit.views.firmware_pil`'s.
"""

from __future__ import annotations

import hashlib
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from coursekit import validators

__all__ = ["CLOCK_HZ", "EEPROM_BYTES", "FORWARD_DIR_LEVEL", "HARNESS_SOURCE", "TWBR", "TWSR", "Fault", "Harness",
           "Profile", "Sample", "build_harness", "data_symbol", "simavr_missing", "symbol_range"]

HARNESS_SOURCE = Path(__file__).with_name("harness.c")
#: The board's clock (the thesis's Table 5: 16 MHz).
CLOCK_HZ = 16_000_000
#: The DIR level with which each motor turns its wheel forward (the robot's wiring; the thesis's
#: Apêndice XI sets motor 2's DIR opposite to motor 1's, since it is mounted mirrored).
FORWARD_DIR_LEVEL = (0, 1)
_SIMAVR_HEADER = Path("/usr/include/simavr/sim_avr.h")
#: The ATmega32U4's TWI bit rate and status registers (data-space addresses).
TWBR, TWSR = 0xB8, 0xB9
#: The ATmega32U4's EEPROM, bytes (its datasheet, section 5.3).
EEPROM_BYTES = 1024
#: Where avr-gcc's ELF puts the data space (SRAM address 0 is this virtual address).
_DATA_OFFSET = 0x800000


def simavr_missing() -> str | None:
    """Why the harness cannot be built here (None when it can): gcc and Debian's libsimavr-dev."""
    if shutil.which("gcc") is None:
        return "gcc not found (Debian: gcc)"
    if not _SIMAVR_HEADER.is_file():
        return f"{_SIMAVR_HEADER} not found (Debian: simavr libsimavr-dev)"
    return None


def build_harness(cache_dir: str | Path) -> Path:
    """Compile ``harness.c`` against libsimavr into ``cache_dir`` (once per source text)."""
    missing = simavr_missing()
    if missing:
        raise RuntimeError(f"cannot build the PIL harness: {missing}")
    text = HARNESS_SOURCE.read_bytes()
    cache = Path(cache_dir)
    cache.mkdir(parents=True, exist_ok=True)
    exe = cache / f"pil-harness-{hashlib.sha256(text).hexdigest()[:16]}"
    if not exe.is_file():
        tmp = exe.with_suffix(".tmp")
        proc = subprocess.run(["gcc", "-O2", "-Wall", "-Wextra", "-Werror", "-o", str(tmp), str(HARNESS_SOURCE),
                               "-lsimavr"], capture_output=True, text=True)
        if proc.returncode != 0:
            raise RuntimeError(f"gcc could not build the PIL harness:\n{proc.stderr[-3000:]}")
        tmp.replace(exe)
    return exe


@dataclass(frozen=True)
class Sample:
    """What one ``tick`` of the harness reports: why it stopped (``"sample"``: the firmware started a
    burst read of the sensors; ``"timeout"``: none within the cycles allowed; ``"crashed"``,
    ``"done"``), the cycle, the STEP pulses since the last report by motor, DIR level and ENABLE
    level (``pulses[m][dir][enable]``), the pins' levels now, and running counts."""

    reason: str
    cycle: int
    pulses: tuple[tuple[tuple[int, int], tuple[int, int]], tuple[tuple[int, int], tuple[int, int]]]
    dir_level: tuple[int, int]
    enable_level: tuple[int, int]
    led: int
    bursts: int
    whoami_reads: int
    register_writes: int
    naks: int
    sensor_awake: bool

    @classmethod
    def parse(cls, line: str) -> Sample:
        parts = line.split()
        if len(parts) != 21 or parts[0] != "tick":
            raise RuntimeError(f"the PIL harness answered {line!r}")
        n = [int(p) for p in parts[2:]]
        c = n[1:9]
        pulses = (((c[0], c[1]), (c[2], c[3])), ((c[4], c[5]), (c[6], c[7])))
        return cls(parts[1], n[0], pulses, (n[9], n[10]), (n[11], n[12]), n[13], n[14], n[15], n[16], n[17],
                   bool(n[18]))

    def wheel_pulses(self, motor: int) -> int:
        """Pulses that turned ``motor``'s wheel, forward positive: only those sent while its driver
        was enabled (ENABLE low), signed by the DIR level through :data:`FORWARD_DIR_LEVEL`."""
        forward = FORWARD_DIR_LEVEL[motor]
        return self.pulses[motor][forward][0] - self.pulses[motor][1 - forward][0]

    def ignored_pulses(self, motor: int) -> int:
        """Pulses sent to ``motor`` while its driver was disabled."""
        return self.pulses[motor][0][1] + self.pulses[motor][1][1]


def _symbols(elf: str | Path, *flags: str) -> list[list[str]]:
    """avr-nm's symbol table of ``elf``, a list of fields per line."""
    nm = shutil.which("avr-nm")
    if nm is None:
        raise RuntimeError("avr-nm not found (Debian: binutils-avr, with gcc-avr)")
    out = subprocess.run([nm, *flags, str(elf)], capture_output=True, text=True, check=True).stdout
    return [line.split() for line in out.splitlines()]


def symbol_range(elf: str | Path, name: str) -> tuple[int, int]:
    """The byte addresses ``[start, end)`` of function ``name`` in ``elf`` (avr-nm's symbol table)."""
    for parts in _symbols(elf, "-S"):
        if len(parts) == 4 and parts[3] == name and parts[2] in ("T", "t"):
            start, size = int(parts[0], 16), int(parts[1], 16)
            return start, start + size
    raise ValueError(f"name: no function {name!r} in {elf}")


def data_symbol(elf: str | Path, name: str) -> int:
    """The data-space address of variable ``name`` in ``elf`` (avr-nm's symbol table)."""
    for parts in _symbols(elf):
        if len(parts) == 3 and parts[2] == name and parts[1] in ("B", "b", "D", "d"):
            return int(parts[0], 16) - _DATA_OFFSET
    raise ValueError(f"name: no variable {name!r} in {elf}")


@dataclass(frozen=True)
class Profile:
    """Where the cycles went between two ``profile`` commands (harness.c says how they are counted):
    the sensor reads' bus time (START of the pointer write to STOP), the control computation
    (the read's STOP to loop()'s first call of ``micros()``), the step timers' interrupts (with the
    longest single one), and every other interrupt (timer 0's for ``millis()``, the TWI's, USB's)."""

    cycles: int
    reads: int
    read_max: int
    read_sum: int
    controls: int
    control_max: int
    control_sum: int
    step_isr_cycles: int
    step_isr_entries: int
    step_isr_max: int
    other_isr_cycles: int

    @classmethod
    def parse(cls, line: str) -> Profile:
        parts = line.split()
        if len(parts) != 12 or parts[0] != "profile":
            raise RuntimeError(f"the PIL harness answered {line!r}")
        return cls(*(int(p) for p in parts[1:]))


@dataclass(frozen=True)
class Fault:
    """A sensor fault for the harness to play: the chip answers another WHO_AM_I (``whoami``), or
    stops answering ``vanish_s`` seconds after power-up (a loose wire) and, with ``return_s``,
    answers again from then on; or, from ``stuck_s`` on (until ``unstuck_s``), it stops in the
    middle of a read: it sends no byte, and simavr's TWI completes each with what its data register
    holds (the same byte over and over); or, from ``stall_s`` on (until ``unstall_s``), the bus is
    held low: the TWI never reports the end of a step (its interrupt is kept from running), and only
    the firmware's Wire timeout gets it out of the wait."""

    whoami: int = 0x68
    vanish_s: float | None = None
    return_s: float | None = None
    stuck_s: float | None = None
    unstuck_s: float | None = None
    stall_s: float | None = None
    unstall_s: float | None = None

    def __post_init__(self) -> None:
        if validators.integer("whoami", self.whoami, 0) > 255:
            raise ValueError(f"whoami must be a register value 0..255, got {self.whoami!r}")
        if self.vanish_s is not None:
            validators.positive("vanish_s", self.vanish_s)
        if self.return_s is not None:
            if self.vanish_s is None or not self.return_s > self.vanish_s:
                raise ValueError(f"return_s must come after vanish_s, got {self.return_s!r} and {self.vanish_s!r}")
        for start, end in (("stuck_s", "unstuck_s"), ("stall_s", "unstall_s")):
            a, b = getattr(self, start), getattr(self, end)
            if a is not None:
                validators.positive(start, a)
            if b is not None and (a is None or not b > a):
                raise ValueError(f"{end} must come after {start}, got {b!r} and {a!r}")

    def arguments(self) -> list[str]:
        args = ["--whoami", str(self.whoami)]
        if self.vanish_s is not None:
            args += ["--vanish-after-cycles", str(int(self.vanish_s * CLOCK_HZ))]
        if self.return_s is not None:
            args += ["--return-after-cycles", str(int(self.return_s * CLOCK_HZ))]
        for name, value in (("stuck-after", self.stuck_s), ("unstuck-after", self.unstuck_s),
                            ("stall-after", self.stall_s), ("unstall-after", self.unstall_s)):
            if value is not None:
                args += [f"--{name}-cycles", str(int(value * CLOCK_HZ))]
        return args


class Harness:
    """The harness as a subprocess: ``with Harness(elf, exe) as h: h.tick(...)``."""

    def __init__(self, elf: str | Path, exe: str | Path, *, startup_cycles: int = 0, absent: bool = False,
                 wait_pc: tuple[int, int] | None = None, fault: Fault | None = None, eeprom: bytes | None = None,
                 release_addr: int | None = None, work_dir: str | Path | None = None) -> None:
        elf = Path(elf)
        if not elf.is_file():
            raise ValueError(f"elf must be a firmware image file, got {str(elf)!r}")
        validators.integer("startup_cycles", startup_cycles, 0)
        args = [str(exe), str(elf), "--startup-cycles", str(startup_cycles)] + (["--absent"] if absent else [])
        if fault is not None:
            args += fault.arguments()
        if wait_pc is not None:
            lo, hi = wait_pc
            if not 0 <= lo < hi:
                raise ValueError(f"wait_pc must be (start, end) byte addresses, got {wait_pc!r}")
            args += ["--wait-pc", f"{lo:x}:{hi:x}"]
        if release_addr is not None:
            args += ["--release-addr", f"{validators.integer('release_addr', release_addr, 1):x}"]
        self._eeprom_file = None
        if eeprom is not None:
            if not isinstance(eeprom, (bytes, bytearray)) or not 0 < len(eeprom) <= EEPROM_BYTES:
                raise ValueError(f"eeprom must be 1 to {EEPROM_BYTES} bytes, got {eeprom!r:.80}")
            f = tempfile.NamedTemporaryFile(prefix="pil-eeprom-", suffix=".bin", dir=work_dir, delete=False)
            f.write(bytes(eeprom))
            f.close()
            self._eeprom_file = Path(f.name)
            args += ["--eeprom", f.name]
        self._proc = subprocess.Popen(args, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                      text=True, bufsize=1)
        while True:                                 # simavr's loader prints its own lines first
            line = self._readline()
            if line.startswith("ready"):
                break

    def _readline(self) -> str:
        line = self._proc.stdout.readline() if self._proc.stdout else ""
        if not line:
            err = self._proc.stderr.read() if self._proc.stderr else ""
            raise RuntimeError(f"the PIL harness stopped: {err[-2000:]}")
        return line.strip()

    def _ask(self, command: str) -> str:
        assert self._proc.stdin is not None
        self._proc.stdin.write(command + "\n")
        self._proc.stdin.flush()
        return self._readline()

    def tick(self, max_cycles: int) -> Sample:
        validators.integer("max_cycles", max_cycles, 1)
        return Sample.parse(self._ask(f"tick {max_cycles}"))

    def set_imu(self, words: tuple[int, int, int, int, int, int, int]) -> None:
        if len(words) != 7 or any(not -32768 <= int(w) <= 32767 for w in words):
            raise ValueError(f"words must be seven 16-bit values (ax ay az temp gx gy gz), got {words!r}")
        answer = self._ask("imu " + " ".join(str(int(w)) for w in words))
        if answer != "ok":
            raise RuntimeError(f"the PIL harness refused the IMU words: {answer}")

    def profile(self) -> Profile:
        """Where the cycles went since the last call (the first: since the start)."""
        return Profile.parse(self._ask("profile"))

    def data(self, address: int) -> int:
        """One byte of the data space (an I/O register), e.g. TWBR at 0xB8."""
        validators.integer("address", address, 0)
        answer = self._ask(f"data {address}").split()
        if answer[0] != "data":
            raise ValueError(f"address: the harness answered {' '.join(answer)!r} for {address:#x}")
        return int(answer[1])

    def uart_read(self) -> bytes:
        """The bytes the firmware sent on Serial1 since the last call."""
        parts = self._ask("uart").split()
        if parts[0] != "uart":
            raise RuntimeError(f"the PIL harness answered {' '.join(parts)[:200]!r}")
        if int(parts[1]):
            raise RuntimeError(f"the PIL harness dropped {parts[1]} bytes of Serial1's output")
        return bytes.fromhex(parts[2]) if len(parts) > 2 else b""

    def uart_send(self, data: bytes) -> None:
        """Put ``data`` into Serial1's receiver, as a host on the serial line would."""
        if not isinstance(data, (bytes, bytearray)) or not data or len(data) > 200:
            raise ValueError(f"data must be 1 to 200 bytes, got {data!r}")
        answer = self._ask("send " + bytes(data).hex())
        if answer != f"sent {len(data)}":
            raise RuntimeError(f"the PIL harness answered {answer!r}")

    def eeprom(self, n: int = EEPROM_BYTES) -> bytes:
        """The EEPROM's first ``n`` bytes now."""
        if validators.integer("n", n, 1) > EEPROM_BYTES:
            raise ValueError(f"n must be at most {EEPROM_BYTES}, got {n}")
        parts = self._ask(f"eeprom {n}").split()
        if parts[0] != "eeprom":
            raise RuntimeError(f"the PIL harness answered {' '.join(parts)!r}")
        return bytes.fromhex(parts[1])

    def registers(self) -> bytes:
        """The MPU-6050's register file as the firmware left it (128 bytes)."""
        parts = self._ask("regs").split()
        return bytes(int(p, 16) for p in parts[1:])

    def close(self) -> None:
        if self._eeprom_file is not None:
            self._eeprom_file.unlink(missing_ok=True)
            self._eeprom_file = None
        if self._proc.poll() is None:
            try:
                self._ask("quit")
            except (RuntimeError, BrokenPipeError, OSError):
                pass
            try:
                self._proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait()

    def __enter__(self) -> Harness:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
