"""The course firmware's serial link, protocol version 2 (issue 23, item 5), and its EEPROM record.

The firmware (``views/firmware_templates/board.ino``) talks on Serial1, the ATmega32U4's USART1
where the thesis's Bluetooth module sits, at :data:`~coursekit.views.firmware_source.TELEMETRY`'s
baud rate (115,200, 8N1). Everything is little-endian, as the AVR stores it.

**Telemetry frame** (:class:`Frame`): :data:`FRAME_BYTES` bytes every fourth loop period (50 Hz at
5 ms):

====== ====== =========================================================================
offset type   field
====== ====== =========================================================================
0      u8     sync ``0xA5``
1      u8     sync ``0x5A``
2      u8     protocol version (2)
3      u8     frame length in bytes (24)
4      u32    ``millis()``, ms
8      i16    the estimated tilt, hundredths of a degree
10     i16    the gyro's pitch-rate reading less its calibrated offset (131 LSB per deg/s)
12     i16    the command ``control_output``, speed units
14     i32    motor 1's step count as its interrupt counted it
18     i32    motor 2's step count
22     u8     status: bit 0 balancing, bit 1 stopped by a command, bit 2 engage allowed (still
              near upright), bit 3 calibrated, bits 4-7 the fault's blink code (2: no sensor,
              3: the sensor lost)
23     u8     checksum: the sum of bytes 2..22, modulo 256
====== ====== =========================================================================

**Parameter frame** (:class:`Param`), :data:`PARAM_BYTES` bytes, the answer to every packet:
sync ``A5 5A``, version, length (20), the parameter's index (u8), how many parameters there are
(u8), flags (u8: bit 0 written, bit 1 refused), its value (f32), its name (8 bytes, NUL-padded),
the checksum (bytes 2..18). Parameter 0 is the trim (degrees added to the estimated tilt, at most
:data:`TRIM_LIMIT`); then the law's gains, named by the firmware (``kp``, ``ki``, ``kd``, ``tau`` for
a PID). Index :data:`CAL_INDEX` answers a calibration (its value is the new gyro-x offset, LSB),
:data:`HOLD_INDEX` a hold.

**Commands**: the bytes ``S`` (stop: both drivers off at once, the control routine stops) and ``G``
(go: the control routine starts afresh; balancing engages through its usual checks), and packets of
:data:`CMD_BYTES` (:func:`packet`): ``A5``, the version, the command (``W`` write, ``R`` read, ``C``
calibrate: the robot is stopped first; ``H`` hold: stopped, with both drivers enabled and no steps,
so the motors lock the wheels to the chassis, for the fall test), the parameter's index, a float32
value, the checksum (the sum of bytes 1..7, modulo 256). A packet with a bad version or checksum, or not complete within
:data:`CMD_TIMEOUT_MS`, is dropped unanswered.

A frame is sent only if the transmit buffer has room for all of it, never waited for: the loop's
period comes first. :class:`Decoder` parses a byte stream (resynchronising after noise, dropping
frames whose checksum, version or length is wrong).

**The calibration record** in EEPROM (:func:`calibration_record`, :func:`read_calibration`): ``CK``,
its version (u8), the gyro's offsets x, y, z (i16, LSB), the readings they are the mean of (u16),
and a CRC-16/XMODEM of the bytes before it (u16; avr-libc's ``_crc_xmodem_update``, Python's
``binascii.crc_hqx``).
"""

from __future__ import annotations

import binascii
import math
import struct
from dataclasses import dataclass

from coursekit.views.firmware_source import FAILSAFE, TELEMETRY

__all__ = ["CAL_INDEX", "HOLD_INDEX", "CMD_BYTES", "FRAME_BYTES", "GO", "PARAM_BYTES", "STOP", "Calibration", "Decoder", "Frame",
           "Param", "calibration_record", "encode", "encode_param", "frames", "packet", "parse", "read_calibration"]

FRAME_BYTES = TELEMETRY["FRAME_BYTES"]
PARAM_BYTES = TELEMETRY["PARAM_BYTES"]
CMD_BYTES = TELEMETRY["CMD_BYTES"]
CMD_TIMEOUT_MS = TELEMETRY["CMD_TIMEOUT_MS"]
CAL_INDEX = TELEMETRY["CAL_INDEX"]
TRIM_LIMIT = TELEMETRY["TRIM_LIMIT"]
SYNC = bytes((TELEMETRY["SYNC1"], TELEMETRY["SYNC2"]))
VERSION = TELEMETRY["VERSION"]
STOP = bytes((TELEMETRY["CMD_STOP"],))
GO = bytes((TELEMETRY["CMD_GO"],))
HOLD_INDEX = TELEMETRY["HOLD_INDEX"]
COMMANDS = {"write": TELEMETRY["CMD_WRITE"], "read": TELEMETRY["CMD_READ"], "calibrate": TELEMETRY["CMD_CALIBRATE"],
            "hold": TELEMETRY["CMD_HOLD"]}
_LAYOUT = struct.Struct("<2sBBIhhhiiBB")
_PARAM = struct.Struct(f"<2sBBBBBf{TELEMETRY['NAME_BYTES']}sB")
_PACKET = struct.Struct("<BBBBfB")
_RECORD = struct.Struct("<2sBhhhHH")
assert _LAYOUT.size == FRAME_BYTES and _PARAM.size == PARAM_BYTES and _PACKET.size == CMD_BYTES
assert _RECORD.size == FAILSAFE["CAL_BYTES"]


@dataclass(frozen=True)
class Frame:
    """One telemetry frame."""

    t_ms: int
    tilt_deg: float
    gx: int
    command: int
    steps: tuple[int, int]
    balancing: bool
    stopped: bool
    fault: int
    armed: bool = False
    calibrated: bool = False


@dataclass(frozen=True)
class Param:
    """One parameter frame: the firmware's answer to a packet."""

    index: int
    count: int
    value: float
    name: str
    written: bool
    refused: bool


def _checked(body: bytes) -> bytes:
    return body[:-1] + bytes((sum(body[2:-1]) & 0xFF,))


def encode(frame: Frame) -> bytes:
    """The bytes the firmware sends for ``frame`` (for tests and for a host-side simulator)."""
    status = (int(frame.balancing) | (int(frame.stopped) << 1) | (int(frame.armed) << 2) | (int(frame.calibrated) << 3)
              | (frame.fault << 4))
    return _checked(_LAYOUT.pack(SYNC, VERSION, FRAME_BYTES, frame.t_ms & 0xFFFFFFFF,
                                 round(frame.tilt_deg * TELEMETRY["ANGLE_SCALE"]), frame.gx, frame.command,
                                 frame.steps[0], frame.steps[1], status, 0))


def encode_param(p: Param) -> bytes:
    """The bytes of a parameter frame (for tests)."""
    return _checked(_PARAM.pack(SYNC, VERSION, PARAM_BYTES, p.index, p.count, int(p.written) | (int(p.refused) << 1),
                                p.value, p.name.encode("ascii"), 0))


def packet(command: str, index: int = 0, value: float = 0.0) -> bytes:
    """A command packet: ``command`` is ``"write"``, ``"read"``, ``"calibrate"`` or ``"hold"``."""
    if command not in COMMANDS:
        raise ValueError(f"command must be one of {sorted(COMMANDS)}, got {command!r}")
    if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index <= 255:
        raise ValueError(f"index must be an integer 0..255, got {index!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"value must be finite, got {value!r}")
    body = _PACKET.pack(TELEMETRY["CMD_SYNC"], VERSION, COMMANDS[command], index, v, 0)
    return body[:-1] + bytes((sum(body[1:-1]) & 0xFF,))


def _frame(chunk: bytes) -> Frame:
    _, _, _, t, tilt, gx, command, s1, s2, status, _ = _LAYOUT.unpack(chunk)
    return Frame(t, tilt / TELEMETRY["ANGLE_SCALE"], gx, command, (s1, s2), bool(status & 1), bool(status & 2),
                 status >> 4, bool(status & 4), bool(status & 8))


def _param(chunk: bytes) -> Param:
    _, _, _, index, count, flags, value, name, _ = _PARAM.unpack(chunk)
    return Param(index, count, value, name.rstrip(b"\0").decode("ascii", "replace"), bool(flags & 1), bool(flags & 2))


_KINDS = {FRAME_BYTES: _frame, PARAM_BYTES: _param}


class Decoder:
    """A byte stream's messages, fed as it arrives (:meth:`feed`): the valid frames and
    parameter frames in order; noise and bad frames are skipped (and counted)."""

    def __init__(self) -> None:
        self._buffer = bytearray()
        self.skipped = 0

    def feed(self, data: bytes) -> list[Frame | Param]:
        if not isinstance(data, (bytes, bytearray)):
            raise ValueError(f"data must be bytes, got {type(data).__name__}")
        buf = self._buffer
        buf += data
        out: list[Frame | Param] = []
        i = 0
        while i + 4 <= len(buf):
            if buf[i:i + 2] != SYNC or buf[i + 2] != VERSION or buf[i + 3] not in _KINDS:
                i += 1
                self.skipped += 1
                continue
            n = buf[i + 3]
            if i + n > len(buf):
                break                                       # the rest has not arrived yet
            chunk = bytes(buf[i:i + n])
            if (sum(chunk[2:-1]) & 0xFF) != chunk[-1]:
                i += 1
                self.skipped += 1
                continue
            out.append(_KINDS[n](chunk))
            i += n
        del buf[:i]
        return out

    @property
    def pending(self) -> int:
        """Bytes kept for the next :meth:`feed` (a message cut short)."""
        return len(self._buffer)


def parse(data: bytes) -> tuple[list[Frame | Param], int]:
    """The valid messages in ``data``, and how many bytes were skipped (noise, bad frames, a tail)."""
    d = Decoder()
    out = d.feed(data)
    return out, d.skipped + d.pending


def frames(data: bytes) -> tuple[list[Frame], int]:
    """The valid telemetry frames in ``data``, and how many bytes were skipped (parameter frames
    are not skipped bytes)."""
    out, skipped = parse(data)
    return [m for m in out if isinstance(m, Frame)], skipped


# ---------------------------------------------------------------------------- the EEPROM record
@dataclass(frozen=True)
class Calibration:
    """The gyro's offsets (x, y, z), LSB, and how many readings they are the mean of."""

    gyro: tuple[int, int, int]
    samples: int


def calibration_record(c: Calibration) -> bytes:
    """The record the firmware keeps in EEPROM for ``c`` (for a board calibrated beforehand)."""
    if len(c.gyro) != 3 or any(not -32768 <= int(g) <= 32767 for g in c.gyro):
        raise ValueError(f"gyro must be three 16-bit offsets, got {c.gyro!r}")
    if not 0 < int(c.samples) < 1 << 16:
        raise ValueError(f"samples must fit the record's u16 (1 or more), got {c.samples!r}")
    body = _RECORD.pack(b"CK", FAILSAFE["CAL_VERSION"], *(int(g) for g in c.gyro), int(c.samples), 0)[:-2]
    return body + struct.pack("<H", binascii.crc_hqx(body, 0))


def read_calibration(data: bytes) -> Calibration | None:
    """The record at the start of ``data`` (the EEPROM), or None if there is none of this version
    with a good CRC (an erased EEPROM reads 0xFF)."""
    if len(data) < _RECORD.size:
        raise ValueError(f"data must hold the {_RECORD.size}-byte record, got {len(data)} bytes")
    magic, version, gx, gy, gz, samples, crc = _RECORD.unpack(bytes(data[:_RECORD.size]))
    if magic != b"CK" or version != FAILSAFE["CAL_VERSION"] or crc != binascii.crc_hqx(data[:_RECORD.size - 2], 0):
        return None
    return Calibration((gx, gy, gz), samples)
