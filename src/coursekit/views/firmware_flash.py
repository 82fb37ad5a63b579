"""Flashing the robot's Pro Micro: the avrdude command for its Caterina bootloader (issue 23, item 6).

The command is the Arduino AVR core's own upload recipe (``platform.txt``'s
``tools.avrdude.upload.pattern``) with the board's values (``boards.txt``: the Leonardo entry, whose
ATmega32U4 and Caterina bootloader the Pro Micro shares), filled in for Debian's ``avrdude``, which
finds its own configuration: nothing is typed here but the recipe's placeholders.

The bootloader listens for a few seconds (8 s on the boards we know) after a reset, on a serial port of its own (``/dev/ttyACM0`` on
Linux, a new ``COM`` port on Windows). The Arduino IDE gets it there by opening the sketch's port at
1200 baud (``upload.use_1200bps_touch``); by hand, short RST to GND twice, then run the command
within the 8 s.
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass
from pathlib import Path

from coursekit.views.firmware_build import ARDUINO_AVR, BOARD, _board, _properties

__all__ = ["FlashCommand", "avrdude_command"]


@dataclass(frozen=True)
class FlashCommand:
    """The arguments to run, and what the board's recipe says about getting into the bootloader."""

    args: tuple[str, ...]
    touch_1200bps: bool
    wait_for_port: bool

    def __str__(self) -> str:
        return shlex.join(self.args)


def avrdude_command(hex_file: str | Path, port: str = "/dev/ttyACM0", *, verify: bool = True) -> FlashCommand:
    """The command that writes ``hex_file`` to the board's flash through its bootloader on ``port``."""
    if not isinstance(port, str) or not port.strip() or any(c.isspace() for c in port):
        raise ValueError(f"port must be a serial port's name without spaces, got {port!r}")
    hex_path = Path(hex_file)
    if hex_path.suffix != ".hex":
        raise ValueError(f"hex_file must be an Intel HEX file (.hex, as the board build writes), got {str(hex_path)!r}")
    platform = _properties(ARDUINO_AVR / "platform.txt")
    board = _board()
    pattern = platform["tools.avrdude.upload.pattern"]
    values = {
        "cmd.path": "avrdude", "upload.verbose": "", "upload.verify": "" if verify else "-V",
        "build.mcu": board["build.mcu"], "upload.protocol": board["upload.protocol"], "serial.port": port,
        "upload.speed": board["upload.speed"], "build.path": str(hex_path.parent),
        "build.project_name": hex_path.stem,
    }
    args = []
    for word in shlex.split(pattern):
        if word.startswith("-C{"):                          # the IDE's own avrdude.conf: Debian's is found
            continue
        filled = re.sub(r"\{([^}]+)\}", lambda m: values[m.group(1)], word)
        filled = filled.replace(":w:./", ":w:")             # a file in the current folder: its name
        if filled:
            args.append(filled)
    return FlashCommand(tuple(args), board.get("upload.use_1200bps_touch") == "true",
                        board.get("upload.wait_for_upload_port") == "true")


#: The board entry the recipe is read from (the Pro Micro is the Leonardo's chip and bootloader).
BOARD_ENTRY = BOARD
