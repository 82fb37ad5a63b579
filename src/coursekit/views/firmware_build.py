"""Building the robot's firmware: for the board (avr-g++ and the Arduino AVR core) and for the host (g++, ctypes).

**The board.** :func:`build_for_board` compiles a sketch as the Arduino IDE (1.8)
does for a Leonardo, the ATmega32U4 board the Pro Micro is compatible with: the
``.ino`` becomes C++ (``#include <Arduino.h>`` and a prototype of each of its
functions, :func:`ino_to_cpp`), the sketch, the libraries it includes (Wire,
EEPROM) and the core are compiled with the flags of the core's ``platform.txt``
(``-Os``, LTO, ``-fpermissive``) for ``-mmcu=atmega32u4`` and ``F_CPU`` from the
thesis's Table 5 (16 MHz), the core is archived and linked, and ``avr-size`` gives
the flash (``.text + .data``) and the static RAM (``.data + .bss + .noinit``; the
stack and the heap come on top at run time). A :class:`BuildReport` holds them
against Table 5's limits (32 kB of flash of which the bootloader takes 2, 2 kB of
SRAM) and the core's for the board (``boards.txt``: 28 kB, since the Caterina
bootloader a Pro Micro ships with takes 4 kB, and the chip's real 2.5 kB of SRAM).
:attr:`BuildReport.fits` tests the stricter of each pair: 28 kB of flash, what the
upload accepts on a real Pro Micro, and 2 kB of SRAM, the thesis's figure, which
leaves the chip's other 0.5 kB to the stack.

**The printed listing.** :func:`build_printed_firmware` reads the listing from the
thesis's text when it runs (the course cites the program, it does not republish
it), undoes what the text extraction did (:data:`EXTRACTION_CLEANUPS`: the code
fences opened and closed at every page, the spaces at line ends), applies the
fixes (:data:`~coursekit.claimsets.firmware_build.PRINTED_FIXES`, each tied to the
claim that records the mistake) and builds it. The files are named as its
``#include`` lines name them (``dPID.h``, ``mpu6050.h``, ``rampa.h``; the appendix
titles say ``PID.H``, ``MPU6050.H``, ``RAMPA.H``).

**The host.** :func:`build_for_host` compiles the control routine of a
:class:`~coursekit.views.firmware_source.FirmwareSource` (``control.cpp``, no
Arduino dependency) with the system's g++ and ``-DCOURSEKIT_HOST`` (``real_t`` is
double) into a shared library, a :class:`HostRoutine` through :mod:`ctypes`: an
IMU reading, ``dt`` and the step counters in; ``controlOutput``, the motor speeds,
the timer periods and the directions out, for the software-in-the-loop test.

Compiled objects are cached by a hash of their command and text (``cache_dir``):
a rebuild compiles only the files that changed.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import re
import shlex
import shutil
import subprocess
import threading
from collections.abc import Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from coursekit.claimsets.firmware_build import MAIN, PRINTED_FIXES, STRICT_FIXES, TextEdit
from coursekit.sources import cintra2021 as src
from coursekit.views.firmware_source import FirmwareSource

__all__ = ["ARDUINO_AVR", "EXTRACTION_CLEANUPS", "LISTING_FILES", "PRINTED_FIXES", "SEED_NAME", "STRICT_FIXES",
           "BoardLimits", "BuildError", "BuildReport", "Cleanup", "HostRoutine", "HostTick", "apply_fixes",
           "board_limits", "build_for_board", "build_for_host", "build_printed_firmware", "find_seed",
           "host_compiler_missing", "ino_to_cpp", "printed_listing", "toolchain_missing"]

#: The Arduino AVR core (Debian: arduino-core-avr); ``$COURSEKIT_ARDUINO_AVR`` overrides.
ARDUINO_AVR = Path(os.environ.get("COURSEKIT_ARDUINO_AVR", "/usr/share/arduino/hardware/arduino/avr"))
BOARD = "leonardo"
MCU = "atmega32u4"
#: The IDE version the core's preprocessor symbol ARDUINO carries (Debian 12's Arduino IDE, 1.8.19).
ARDUINO_VERSION = "10819"
SEED_NAME = "000_9baff1a7f6a88528.txt"
#: The listing's files: its appendix and the name the build gives the file (as the #include lines say).
LISTING_FILES = (("XI", MAIN), ("XII", "dPID.h"), ("XIII", "dPID.cpp"), ("XIV", "mpu6050.h"),
                 ("XV", "mpu6050.cpp"), ("XVI", "rampa.h"), ("XVII", "rampa.cpp"))
_TOOLS = ("avr-gcc", "avr-g++", "avr-gcc-ar", "avr-size", "avr-objcopy")


class BuildError(RuntimeError):
    """A tool is missing, or the host routine does not compile."""


@dataclass(frozen=True)
class Cleanup:
    """A change that undoes the text extraction (not a change of the program): ``re.subn`` per line."""

    id: str
    what: str
    pattern: str
    replacement: str

    def apply(self, text: str) -> tuple[str, int]:
        return re.subn(self.pattern, self.replacement, text, flags=re.MULTILINE)


#: What the PDF's text extraction added to the listing, undone before any fix.
EXTRACTION_CLEANUPS: tuple[Cleanup, ...] = (
    Cleanup("page_fences", "drop the code fences the extraction opens and closes around each page of code",
            r"^[ \t]*```[^\n]*\n?", ""),
    Cleanup("trailing_spaces", "drop the spaces the extraction leaves at line ends (markdown line breaks)",
            r"[ \t]+$", ""),
)


# ---------------------------------------------------------------------------- the toolchain
def toolchain_missing() -> str | None:
    """Why the board build cannot run here, or ``None`` (avr-gcc, avr-libc and the core are installed)."""
    for tool in _TOOLS:
        if shutil.which(tool) is None:
            return f"{tool} not found (Debian: apt-get install gcc-avr binutils-avr avr-libc)"
    if not (ARDUINO_AVR / "cores" / "arduino" / "Arduino.h").is_file():
        return f"the Arduino AVR core is not in {ARDUINO_AVR} (Debian: apt-get install arduino-core-avr)"
    return None


def host_compiler_missing() -> str | None:
    """Why the host build cannot run here, or ``None``."""
    return None if shutil.which("g++") else "g++ not found (Debian: apt-get install g++)"


def _properties(path: Path, prefix: str = "") -> dict[str, str]:
    out = {}
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith(prefix) and "=" in line and not line.lstrip().startswith("#"):
            key, value = line[len(prefix):].split("=", 1)
            out[key.strip()] = value.strip()
    return out


def _board() -> dict[str, str]:
    return _properties(ARDUINO_AVR / "boards.txt", f"{BOARD}.")


@dataclass(frozen=True)
class BoardLimits:
    """Flash and static RAM a program may use, bytes, and where the figures come from."""

    flash: int
    ram: int
    where: str


def board_limits() -> tuple[BoardLimits, BoardLimits]:
    """Table 5's limits, and the core's for the board (``boards.txt``)."""
    flash, bootloader, sram, _eeprom = src.TABLE5_MEMORY.value
    table5 = BoardLimits((flash - bootloader) * 1024, sram * 1024, "cintra2021 Table 5")
    board = _board()
    core = BoardLimits(int(board["upload.maximum_size"]), int(board["upload.maximum_data_size"]),
                       f"Arduino AVR core, boards.txt ({BOARD}: Caterina bootloader, ATmega32U4)")
    return table5, core


def _flags() -> dict[str, list[str]]:
    platform = _properties(ARDUINO_AVR / "platform.txt")
    board = _board()
    warning = platform.get("compiler.warning_flags", "-w")

    def expand(key: str) -> list[str]:
        return [f for f in shlex.split(platform[key].replace("{compiler.warning_flags}", warning)) if f != "-MMD"]

    manufacturer = platform.get("build.usb_manufacturer", '"Unknown"')
    usb = [f"-DUSB_VID={board['build.vid']}", f"-DUSB_PID={board['build.pid']}",
           f"-DUSB_MANUFACTURER={manufacturer}", f"-DUSB_PRODUCT={board['build.usb_product']}"]
    defines = [f"-mmcu={MCU}", f"-DF_CPU={int(src.TABLE5_CLOCK.value * 1e6)}L", f"-DARDUINO={ARDUINO_VERSION}",
               f"-DARDUINO_{board['build.board']}", "-DARDUINO_ARCH_AVR", *usb]
    # GCC 5's <float.h> (Debian's gcc-avr) defines DECIMAL_DIG for C99 only, not for C++11 as GCC >= 6 and the
    # IDE's avr-gcc 7 do; the core's WString.cpp (1.8.7) needs it. Defined as that <float.h> would.
    cpp_shim = ["-DDECIMAL_DIG=__DECIMAL_DIG__"]
    return {"c": expand("compiler.c.flags") + defines, "cpp": expand("compiler.cpp.flags") + defines + cpp_shim,
            "S": expand("compiler.S.flags") + defines, "elf": expand("compiler.c.elf.flags") + [f"-mmcu={MCU}"]}


_COMPILER = {"c": "avr-gcc", "cpp": "avr-g++", "S": "avr-gcc"}
_KIND = {".c": "c", ".cpp": "cpp", ".S": "S"}


def _run(cmd: list[str], cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=600)


def _scratch(target: Path) -> Path:
    """A temporary name beside ``target``, unique to this process and thread (renamed into place when done)."""
    return target.with_name(f"{target.name}.{os.getpid()}.{threading.get_ident()}.tmp")


def _compile_all(units: list[tuple[Path, str]], includes: list[Path], flags: dict[str, list[str]],
                 cache: Path) -> tuple[list[Path], str]:
    """Compile ``(source, text-for-the-key)`` pairs into cached objects; returns the objects and the log."""
    cache.mkdir(parents=True, exist_ok=True)

    def one(unit: tuple[Path, str]) -> tuple[Path | None, str]:
        source, keytext = unit
        kind = _KIND[source.suffix]
        cmd = [_COMPILER[kind], *flags[kind], *(f"-I{i}" for i in includes)]
        key = hashlib.sha256("\0".join([*cmd, source.name, keytext]).encode()).hexdigest()[:24]
        obj = cache / f"{source.stem}-{key}.o"
        if obj.is_file():
            return obj, ""
        tmp = _scratch(obj)
        proc = _run([*cmd, str(source), "-o", str(tmp)])
        if proc.returncode != 0:
            return None, proc.stderr
        os.replace(tmp, obj)
        return obj, proc.stderr

    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        results = list(pool.map(one, units))
    log = "".join(msg for _obj, msg in results)
    if any(obj is None for obj, _msg in results):
        return [], log
    return [obj for obj, _msg in results if obj is not None], log


def _core_archive(flags: dict[str, list[str]], cache: Path) -> Path:
    core = ARDUINO_AVR / "cores" / "arduino"
    variant = ARDUINO_AVR / "variants" / _board()["build.variant"]
    sources = sorted(p for p in core.iterdir() if p.suffix in _KIND)
    key = hashlib.sha256("\0".join([*map(str, flags["c"] + flags["cpp"]), *(p.name for p in sources)]).encode())
    archive = cache / f"core-{key.hexdigest()[:24]}.a"
    if archive.is_file():
        return archive
    objs, log = _compile_all([(p, str(p.stat().st_size)) for p in sources], [core, variant], flags, cache / "core")
    if not objs:
        raise BuildError(f"the Arduino core does not compile:\n{log}")
    tmp = _scratch(archive)
    proc = _run(["avr-gcc-ar", "rcs", str(tmp), *map(str, objs)])
    if proc.returncode != 0:
        raise BuildError(f"avr-gcc-ar failed:\n{proc.stderr}")
    os.replace(tmp, archive)
    return archive


# ---------------------------------------------------------------------------- the .ino
_KEYWORDS = {"if", "for", "while", "switch", "return", "else", "do", "sizeof", "ISR", "SIGNAL"}
_FUNCTION = re.compile(r"^[ \t]*((?:[A-Za-z_][\w<>]*[ \t\*&]+)+?)\**([A-Za-z_]\w*)[ \t]*\(([^;{}()]*)\)\s*\{", re.M)


def _blank_comments_and_strings(text: str) -> str:
    """``text`` with comments and string/char literals replaced by spaces (newlines kept), same length."""
    pattern = re.compile(r"//[^\n]*|/\*.*?\*/|\"(?:\\.|[^\"\\\n])*\"|'(?:\\.|[^'\\\n])*'", re.S)
    return pattern.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)


def ino_to_cpp(name: str, text: str) -> str:
    """The C++ the Arduino IDE makes of a ``.ino``: Arduino.h, then a prototype of every function before the first."""
    code = _blank_comments_and_strings(text)
    prototypes, first = [], None
    for m in _FUNCTION.finditer(code):
        kind, fname = m.group(1).strip(), m.group(2)
        depth = code.count("{", 0, m.start()) - code.count("}", 0, m.start())
        if depth != 0 or fname in _KEYWORDS or kind.split()[0] in _KEYWORDS:
            continue
        params = " ".join(text[m.start(3):m.end(3)].split())
        stars = code[m.end(1):m.start(2)].strip()
        prototypes.append(f"{kind} {stars}{fname}({params});")
        first = m.start() if first is None else first
    if first is None:
        return f'#include <Arduino.h>\n#line 1 "{name}"\n{text}'
    line = text.count("\n", 0, first) + 1
    return (f'#include <Arduino.h>\n#line 1 "{name}"\n{text[:first]}' + "\n".join(prototypes)
            + f'\n#line {line} "{name}"\n{text[first:]}')


# ---------------------------------------------------------------------------- the board build
@dataclass(frozen=True)
class BuildReport:
    """What a board build gave: ``ok``, the bytes of flash and static RAM, the compiler's messages."""

    ok: bool
    flash: int | None
    ram: int | None
    eeprom: int | None
    log: str
    table5: BoardLimits
    core: BoardLimits
    elf: Path | None = None
    hex: Path | None = None
    notes: tuple[str, ...] = ()

    @property
    def flash_limit(self) -> int:
        """The flash tested against: the stricter of Table 5's 30 kB and the Caterina bootloader's 28 kB."""
        return min(self.table5.flash, self.core.flash)

    @property
    def ram_limit(self) -> int:
        """The static RAM tested against: the stricter of Table 5's 2 kB and the chip's 2.5 kB."""
        return min(self.table5.ram, self.core.ram)

    @property
    def fits(self) -> bool:
        return bool(self.ok and self.flash is not None and self.ram is not None
                    and self.flash <= self.flash_limit and self.ram <= self.ram_limit)

    def errors(self) -> list[str]:
        """The compiler's and the linker's error lines."""
        return [line for line in self.log.splitlines() if "error" in line.lower()]

    def summary(self) -> str:
        if not self.ok:
            return "does not build: " + "; ".join(self.errors()[:3])
        t, c = self.table5, self.core
        return (f"flash {self.flash} B ({100 * self.flash / t.flash:.1f} % of Table 5's {t.flash // 1024} kB, "
                f"{100 * self.flash / c.flash:.1f} % of the Caterina board's {c.flash // 1024} kB); static RAM "
                f"{self.ram} B ({100 * self.ram / t.ram:.1f} % of Table 5's {t.ram} B, "
                f"{100 * self.ram / c.ram:.1f} % of the chip's {c.ram} B)")


def _sketch_files(source: object) -> dict[str, str]:
    if isinstance(source, FirmwareSource):
        return dict(source.files)
    if isinstance(source, Mapping):
        return {str(k): str(v) for k, v in source.items()}
    if isinstance(source, Path) or (isinstance(source, str) and "\n" not in source and Path(source).is_dir()):
        folder = Path(source)
        if not folder.is_dir():
            raise ValueError(f"source must be a sketch folder, a sketch's text or its files, got {source!r}")
        return {p.name: p.read_text(encoding="utf-8") for p in sorted(folder.iterdir())
                if p.suffix in (".ino", ".cpp", ".c", ".h", ".S")}
    if isinstance(source, str):
        return {"sketch.ino": source}
    raise ValueError(f"source must be a sketch folder, a sketch's text or its files, got {type(source).__name__}")


def _libraries(files: Mapping[str, str]) -> list[Path]:
    included = set(re.findall(r"#include\s*<([\w.]+)>", "\n".join(files.values())))
    return [lib / "src" for lib in sorted((ARDUINO_AVR / "libraries").iterdir())
            if (lib / "src").is_dir() and any((lib / "src" / h).is_file() for h in included)]


def build_for_board(source: object, out_dir: str | Path, *, permissive: bool = True,
                    cache_dir: str | Path | None = None) -> BuildReport:
    """Build ``source`` (a sketch folder, a ``.ino``'s text, ``{name: text}`` or a FirmwareSource) for the Pro Micro.

    Returns a :class:`BuildReport` (``ok`` False with the compiler's messages when it
    does not build); raises :class:`BuildError` when the toolchain is missing.
    ``permissive=False`` drops the Arduino flags' ``-fpermissive`` (ISO C++).
    ``cache_dir``: where compiled objects are kept (default ``out_dir/objects``).
    """
    if missing := toolchain_missing():
        raise BuildError(missing)
    files = _sketch_files(source)
    inos = [n for n in files if n.endswith(".ino")]
    if len(inos) != 1:
        raise ValueError(f"source must have exactly one .ino, got {inos}")
    out = Path(out_dir)
    sketch = out / "sketch"
    shutil.rmtree(sketch, ignore_errors=True)
    sketch.mkdir(parents=True)
    for name, text in files.items():
        target = sketch / (name + ".cpp" if name.endswith(".ino") else name)
        target.write_text(ino_to_cpp(name, text) if name.endswith(".ino") else text, encoding="utf-8")
    cache = Path(cache_dir) if cache_dir is not None else out / "objects"
    flags = _flags()
    if not permissive:
        flags = {k: [f for f in v if f != "-fpermissive"] for k, v in flags.items()}
    table5, core_limits = board_limits()
    core = ARDUINO_AVR / "cores" / "arduino"
    variant = ARDUINO_AVR / "variants" / _board()["build.variant"]
    libraries = _libraries(files)
    archive = _core_archive(flags, cache)
    everything = "\0".join(f"{n}\0{t}" for n, t in sorted(files.items()))
    units = [(p, everything) for p in sorted(sketch.iterdir()) if p.suffix in _KIND]
    units += [(p, str(p.stat().st_size)) for lib in libraries for p in sorted(lib.rglob("*")) if p.suffix in _KIND]
    objs, log = _compile_all(units, [sketch, core, variant, *libraries], flags, cache)
    if not objs:
        return BuildReport(False, None, None, None, log, table5, core_limits)
    elf, hexfile = out / "firmware.elf", out / "firmware.hex"
    link = _run(["avr-gcc", *flags["elf"], "-o", str(elf), *map(str, objs), str(archive), f"-L{out}", "-lm"])
    log += link.stderr
    if link.returncode != 0:
        return BuildReport(False, None, None, None, log, table5, core_limits)
    _run(["avr-objcopy", "-O", "ihex", "-R", ".eeprom", str(elf), str(hexfile)])
    sections = {m.group(1): int(m.group(2)) for m in re.finditer(r"^\.(\w+)\s+(\d+)", _run(
        ["avr-size", "-A", str(elf)]).stdout, re.M)}
    flash = sections.get("text", 0) + sections.get("data", 0) + sections.get("bootloader", 0)
    ram = sections.get("data", 0) + sections.get("bss", 0) + sections.get("noinit", 0)
    return BuildReport(True, flash, ram, sections.get("eeprom", 0), log, table5, core_limits, elf, hexfile)


# ---------------------------------------------------------------------------- the printed listing
def find_seed() -> Path | None:
    """The thesis's text: ``$COURSEKIT_SEEDS/<seed>``, else ``../shared/seeds/<seed>`` beside the repository."""
    configured = os.environ.get("COURSEKIT_SEEDS", "").strip()
    candidates = [Path(configured) / SEED_NAME] if configured else []
    here = Path(__file__).resolve()
    candidates += [parent.parent / "shared" / "seeds" / SEED_NAME for parent in here.parents
                   if (parent / "pyproject.toml").is_file()]
    return next((p for p in candidates if p.is_file()), None)


_HEADING = re.compile(r"^(?:#+ +|\*\*)APÊNDICE ([IVXL]+)\b[^\n]*$", re.MULTILINE)


def printed_listing(seed_text: str) -> tuple[dict[str, str], dict[str, int]]:
    """The listing's files as printed (the extraction undone), and how often each clean-up applied."""
    heads = list(_HEADING.finditer(seed_text))
    sections = {m.group(1): seed_text[m.end():(heads[i + 1].start() if i + 1 < len(heads) else len(seed_text))]
                for i, m in enumerate(heads)}
    files, counts = {}, {c.id: 0 for c in EXTRACTION_CLEANUPS}
    for numeral, name in LISTING_FILES:
        if numeral not in sections:
            raise ValueError(f"seed_text must hold the thesis's Apêndice {numeral}")
        text = sections[numeral]
        for cleanup in EXTRACTION_CLEANUPS:
            text, n = cleanup.apply(text)
            counts[cleanup.id] += n
        files[name] = text.strip("\n") + "\n"
    return files, counts


def apply_fixes(files: Mapping[str, str], fixes: tuple[TextEdit, ...]) -> dict[str, str]:
    out = dict(files)
    for fix in fixes:
        if fix.file not in out:
            raise ValueError(f"fixes: {fix.id!r} names {fix.file!r}, not a file of the listing")
        out[fix.file] = fix.apply(out[fix.file])
    return out


def build_printed_firmware(seed_path: str | Path | None, out_dir: str | Path, *,
                           fixes: tuple[TextEdit, ...] = PRINTED_FIXES, permissive: bool = True,
                           cache_dir: str | Path | None = None) -> BuildReport:
    """Build the thesis's listing (Apêndices XI-XVII) from its text at ``seed_path`` (``None``: :func:`find_seed`)."""
    path = Path(seed_path) if seed_path is not None else find_seed()
    if path is None or not path.is_file():
        raise ValueError(f"seed_path: the thesis's text {SEED_NAME} was not found (set COURSEKIT_SEEDS)")
    files, counts = printed_listing(path.read_text(encoding="utf-8"))
    report = build_for_board(apply_fixes(files, fixes), out_dir, permissive=permissive, cache_dir=cache_dir)
    notes = (*(f"clean-up {k}: {n}" for k, n in counts.items()), *(f"fix {f.id}" for f in fixes))
    return BuildReport(report.ok, report.flash, report.ram, report.eeprom, report.log, report.table5, report.core,
                       report.elf, report.hex, notes)


# ---------------------------------------------------------------------------- the host
class _Tick(ctypes.Structure):
    _fields_ = [("control_output", ctypes.c_double), ("speed_motor", ctypes.c_double * 2),
                ("current_angle", ctypes.c_double), ("target_angle", ctypes.c_double),
                ("ocr", ctypes.c_int32 * 2), ("dir", ctypes.c_int32 * 2), ("steps", ctypes.c_int32 * 2),
                ("balancing", ctypes.c_int32)]


@dataclass(frozen=True)
class HostTick:
    """One pass of the host-compiled ``loop()``."""

    control_output: float
    speed_motor: tuple[float, float]
    ocr: tuple[int, int]
    direction: tuple[int, int]
    steps: tuple[int, int]
    current_angle: float
    target_angle: float
    balancing: bool


class HostRoutine:
    """The control routine compiled for this machine, through :mod:`ctypes`. :meth:`setup` resets every state."""

    def __init__(self, library: str | Path) -> None:
        self.library = Path(library)
        self._lib = ctypes.CDLL(str(self.library))
        self._lib.ck_host_setup.argtypes = [ctypes.c_int16, ctypes.c_int16]
        self._lib.ck_host_loop.argtypes = [ctypes.c_int16] * 3 + [ctypes.c_double, ctypes.c_int32, ctypes.c_int32,
                                                                  ctypes.POINTER(_Tick)]
        self._tick = _Tick()

    def setup(self, ay: int, az: int) -> None:
        self._lib.ck_host_setup(int(ay), int(az))

    def loop(self, ay: int, az: int, gx: int, dt: float, steps: tuple[int, int] = (0, 0)) -> HostTick:
        """One ``loop()`` with the step counters at ``steps`` (what the interrupts counted since)."""
        t = self._tick
        self._lib.ck_host_loop(int(ay), int(az), int(gx), float(dt), int(steps[0]), int(steps[1]), ctypes.byref(t))
        return HostTick(t.control_output, (t.speed_motor[0], t.speed_motor[1]), (t.ocr[0], t.ocr[1]),
                        (t.dir[0], t.dir[1]), (t.steps[0], t.steps[1]), t.current_angle, t.target_angle,
                        bool(t.balancing))


def build_for_host(source: object, out_dir: str | Path) -> HostRoutine:
    """Compile ``source``'s ``control.cpp`` (a FirmwareSource, its folder or files) for this machine and load it."""
    if missing := host_compiler_missing():
        raise BuildError(missing)
    files = _sketch_files(source)
    if "control.cpp" not in files or "control.h" not in files:
        raise ValueError("source must hold control.cpp and control.h (coursekit.views.firmware_source)")
    key = hashlib.sha256((files["control.cpp"] + "\0" + files["control.h"]).encode()).hexdigest()[:16]
    folder = Path(out_dir) / f"host-{key}"
    library = folder / "libcontrol.so"
    if not library.is_file():
        folder.mkdir(parents=True, exist_ok=True)
        for name in ("control.cpp", "control.h"):
            (folder / name).write_text(files[name], encoding="utf-8")
        tmp = _scratch(library)
        proc = _run(["g++", "-std=c++11", "-O2", "-fPIC", "-shared", "-DCOURSEKIT_HOST", "-ffp-contract=off",
                     "-Wall", "-o", str(tmp), str(folder / "control.cpp")])
        if proc.returncode != 0:
            raise BuildError(f"the control routine does not compile on the host:\n{proc.stderr}")
        os.replace(tmp, library)
    return HostRoutine(library)
