"""The course firmware's serial link, protocol version 1 (issue 23, item 5).

The firmware (``views/firmware_templates/board.ino``) talks on Serial1, the ATmega32U4's USART1
where the thesis's Bluetooth module sits, at :data:`~coursekit.views.firmware_source.TELEMETRY`'s
baud rate (115,200, 8N1).

**Telemetry**: one :data:`FRAME_BYTES`-byte frame every fourth loop period (50 Hz at 5 ms),
little-endian:

====== ====== =========================================================================
offset type   field
====== ====== =========================================================================
0      u8     sync ``0xA5``
1      u8     sync ``0x5A``
2      u8     protocol version (1)
3      u8     frame length in bytes (24)
4      u32    ``millis()``, ms
8      i16    the estimated tilt, hundredths of a degree
10     i16    the gyro's raw pitch-rate reading (131 LSB per deg/s at ±250 deg/s)
12     i16    the command ``control_output``, speed units
14     i32    motor 1's step count as its interrupt counted it
18     i32    motor 2's step count
22     u8     status: bit 0 balancing, bit 1 stopped by a command, bits 4-7 the fault's blink
              code (2: no sensor, 3: the sensor lost)
23     u8     checksum: the sum of bytes 2..22, modulo 256
====== ====== =========================================================================

A frame is sent only if the transmit buffer has room for all of it, never waited for: the
loop's period comes first.

**Commands** (one byte each): ``S`` stops (both drivers off at once, the control routine
stops), ``G`` goes again (the control routine starts afresh; balancing engages through its usual
check). Setting gains and trim is not in version 1.

:func:`frames` parses a byte stream (resynchronising after noise, dropping frames whose
checksum, version or length is wrong).
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

from coursekit.views.firmware_source import TELEMETRY

__all__ = ["FRAME_BYTES", "STOP", "GO", "Frame", "frames", "encode"]

FRAME_BYTES = TELEMETRY["FRAME_BYTES"]
SYNC = bytes((TELEMETRY["SYNC1"], TELEMETRY["SYNC2"]))
VERSION = TELEMETRY["VERSION"]
STOP = bytes((TELEMETRY["CMD_STOP"],))
GO = bytes((TELEMETRY["CMD_GO"],))
_LAYOUT = struct.Struct("<2sBBIhhhiiBB")


@dataclass(frozen=True)
class Frame:
    t_ms: int
    tilt_deg: float
    gx: int
    command: int
    steps: tuple[int, int]
    balancing: bool
    stopped: bool
    fault: int


def encode(frame: Frame) -> bytes:
    """The bytes the firmware sends for ``frame`` (for tests and for a host-side simulator)."""
    status = int(frame.balancing) | (int(frame.stopped) << 1) | (frame.fault << 4)
    body = _LAYOUT.pack(SYNC, VERSION, FRAME_BYTES, frame.t_ms & 0xFFFFFFFF,
                        round(frame.tilt_deg * TELEMETRY["ANGLE_SCALE"]), frame.gx, frame.command,
                        frame.steps[0], frame.steps[1], status, 0)
    return body[:-1] + bytes((sum(body[2:-1]) & 0xFF,))


def frames(data: bytes) -> tuple[list[Frame], int]:
    """The valid frames in ``data``, and how many bytes were skipped (noise, bad frames)."""
    if not isinstance(data, (bytes, bytearray)):
        raise ValueError(f"data must be bytes, got {type(data).__name__}")
    out, skipped, i = [], 0, 0
    while i + FRAME_BYTES <= len(data):
        if data[i:i + 2] != SYNC:
            i += 1
            skipped += 1
            continue
        chunk = bytes(data[i:i + FRAME_BYTES])
        sync, version, length, t, tilt, gx, command, s1, s2, status, checksum = _LAYOUT.unpack(chunk)
        if version != VERSION or length != FRAME_BYTES or (sum(chunk[2:-1]) & 0xFF) != checksum:
            i += 1
            skipped += 1
            continue
        out.append(Frame(t, tilt / TELEMETRY["ANGLE_SCALE"], gx, command, (s1, s2), bool(status & 1),
                         bool(status & 2), status >> 4))
        i += FRAME_BYTES
    return out, skipped + (len(data) - i)
