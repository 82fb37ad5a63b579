"""Claims of taking the firmware to the robot: cintra2021's listing (Apêndices XI-XVII) built for its board (Table 5).

The board build itself is :mod:`coursekit.views.firmware_build`; it extracts the
listing from the thesis's text when it runs (the course cites the listing, it does
not republish it), applies :data:`PRINTED_FIXES` and compiles it with the Arduino
AVR core for the ATmega32U4. The fixes are data here, one layer below the build,
so that the claims can read them without running a compiler:

* each :class:`TextEdit` of :data:`PRINTED_FIXES` changes the text as printed in
  one place (or in the places one mistake repeats), and names the claim that
  records the mistake: the code review of chapter 7 (``twip.twin.code.*``), or
  ``twip.build.printed`` itself for the stray closing braces that review does not
  list. Two of those, like the one that ends ``loop()`` early, sit just before a
  page break of the thesis and close the blocks opened on that page while the
  next page carries on inside them: they may be the text extraction's rather than
  the thesis's, which the text alone cannot tell;
* :data:`STRICT_FIXES` are needed only by a compiler without the Arduino build's
  ``-fpermissive``;
* tests/test_firmware_build.py builds the listing with every fix and checks that
  leaving out any one of them breaks the build.

:data:`PRINTED_BUILD` records what that build occupies (flash and static RAM,
bytes, with the toolchain named there); the test rebuilds it and fails if the
record is off by more than :data:`PRINTED_BUILD_TOLERANCE`, so ``twip.build.flash``
reads a checked measurement instead of running the compiler.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from coursekit.claims import Claim, Tolerance
from coursekit.sources import cintra2021 as src

__all__ = ["PRINTED_BUILD", "PRINTED_BUILD_TOLERANCE", "PRINTED_FIXES", "STRICT_FIXES", "TextEdit", "claims",
           "fixes_needed"]

SOURCE = "cintra2021"
#: The listing's main program, by the name the course's build gives it (the thesis names none).
MAIN = "cintra2021_firmware.ino"


@dataclass(frozen=True)
class TextEdit:
    """One change to the text of one file of the listing.

    ``old`` is the text as it stands (a regular expression when ``regex``), ``new``
    what replaces it (a :func:`re.sub` template when ``regex``); ``count`` is how
    many times ``old`` occurs in ``file``: :meth:`apply` refuses a text where it
    does not occur exactly that often, so an edit can never land somewhere else.
    ``claim``: the id of the claim that records the mistake (``None`` for an edit
    that only undoes the text extraction).
    """

    id: str
    what: str
    file: str
    old: str
    new: str
    count: int = 1
    claim: str | None = None
    regex: bool = False

    def __post_init__(self) -> None:
        for name in ("id", "what", "file", "old"):
            if not isinstance(getattr(self, name), str) or not getattr(self, name):
                raise ValueError(f"{name} must be a non-empty string, got {getattr(self, name)!r}")
        if isinstance(self.count, bool) or not isinstance(self.count, int) or self.count < 1:
            raise ValueError(f"count must be a positive integer, got {self.count!r}")

    def pattern(self) -> re.Pattern[str]:
        return re.compile(self.old if self.regex else re.escape(self.old))

    def occurrences(self, text: str) -> int:
        return len(self.pattern().findall(text))

    def apply(self, text: str) -> str:
        """``text`` with every occurrence of ``old`` replaced; ValueError unless there are ``count``."""
        found = self.occurrences(text)
        if found != self.count:
            raise ValueError(f"text: edit {self.id!r} expects {self.count} occurrence(s) of {self.old!r} "
                             f"in {self.file}, found {found}")
        if self.regex:
            return self.pattern().sub(self.new, text)
        return text.replace(self.old, self.new)


#: The smallest list of changes that makes the printed listing build with the Arduino AVR core (1.8) and its
#: flags, each tied to the claim that records the mistake. Applied after the extraction clean-ups.
PRINTED_FIXES: tuple[TextEdit, ...] = (
    TextEdit("declarations", "drop the repeated name from the six gain declarations "
             "('float stabilityKp stabilityKp = ...' becomes 'float stabilityKp = ...')",
             MAIN, r"float (\w+) \1 =", r"float \1 =", 6, "twip.twin.code.declarations", regex=True),
    TextEdit("read_eeprom_name", "call readEEPROM(), the function defined, where readEEProm() is called "
             "(setup() and the 'U' command)", MAIN, "readEEProm()", "readEEPROM()", 2,
             "twip.twin.code.eeprom_names"),
    TextEdit("save_eeprom_name", "call saveEEPROM(), the function defined, where saveEEProm() is called "
             "(the 'S' command)", MAIN, "saveEEProm()", "saveEEPROM()", 1, "twip.twin.code.eeprom_names"),
    TextEdit("loop_end", "drop the brace that closes loop() before its stop block, so the block and "
             "serialData() run inside loop() up to '} //loop'",
             MAIN, "setSpeedMotor2(motor2);\n    }\n}\n", "setSpeedMotor2(motor2);\n    }\n", 1,
             "twip.twin.code.stop_block"),
    TextEdit("motor1_brace", "drop the brace that closes setSpeedMotor1() after its first two branches, "
             "so its 'else' and the timer period stay inside it (a page break follows the brace)",
             MAIN, "speedMotor1 += MAX_ACCEL;\n}\n", "speedMotor1 += MAX_ACCEL;\n", 1, "twip.build.printed"),
    TextEdit("meansensors_braces", "drop the three braces that close meansensors() in the middle of its "
             "loop, so the gyro means and 'i++' stay inside it (a page break follows them)",
             "mpu6050.cpp", "_azMean = azBuff / _bufferSize;\n        }\n    }\n}\n",
             "_azMean = azBuff / _bufferSize;\n", 1, "twip.build.printed"),
    TextEdit("wire_calls", "call Wire.beginTransmission, as init() does, where Wire.beginTransaction is "
             "called (getMotion, getAcceleration, getTemperature, getRotation and the six offset setters)",
             "mpu6050.cpp", "Wire.beginTransaction(", "Wire.beginTransmission(", 10, "twip.twin.code.wire_calls"),
    TextEdit("mpu6050_end", "drop the unmatched brace after setZGyroOffset(), the file's last line",
             "mpu6050.cpp", r"\}\n\}\n*\Z", "}\n", 1, "twip.build.printed", regex=True),
)

#: Needed as well when the compiler runs without ``-fpermissive`` (ISO C++): a string literal assigned to a char.
STRICT_FIXES: tuple[TextEdit, ...] = (
    TextEdit("char_literal", "reset the command character with a character, not a string literal "
             "(command = \"\" becomes command = ' ')", MAIN, 'command = "";', "command = ' ';", 2,
             "twip.twin.code.char_literal"),
)

#: The printed firmware's board build (PRINTED_FIXES applied), bytes: flash (.text + .data) and static RAM
#: (.data + .bss), as tests/test_firmware_build.py measures it with Debian 12's gcc-avr 5.4.0, avr-libc 2.0.0
#: and arduino-core-avr 1.8.7 (board: Leonardo, the Arduino IDE's flags).
PRINTED_BUILD = {"flash": 18618, "ram": 905}
#: How far (relative) a rebuild may be from :data:`PRINTED_BUILD` before the test fails (another toolchain).
PRINTED_BUILD_TOLERANCE = 0.05


def fixes_needed() -> tuple[str, ...]:
    """The ids of the fixes the printed listing needs to build with the Arduino flags."""
    return tuple(f.id for f in PRINTED_FIXES)


def _usable_flash_kb() -> float:
    flash, bootloader, _sram, _eeprom = src.TABLE5_MEMORY.value
    return float(flash - bootloader)


def claims() -> list[Claim]:
    flash, bootloader, sram, _eeprom = src.TABLE5_MEMORY.value
    return [
        Claim("twip.build.printed", SOURCE, "Apêndice XI", "the listing as printed builds for the ATmega32U4",
              "builds", "", "differs",
              f"It builds after {len(PRINTED_FIXES)} textual fixes: the six gain declarations, the two EEPROM "
              "names, the Wire method, and closing braces in four places (three just before a page break); the "
              "Arduino build's -fpermissive lets command = \"\" pass with a warning.",
              recompute=fixes_needed, compare=lambda p, r: len(r) == 0, cause="typo"),
        Claim("twip.build.flash", SOURCE, "Table 5",
              f"flash the printed firmware (fixed) occupies, within the {flash - bootloader} kB the bootloader "
              "leaves", _usable_flash_kb(), "kB", "reproduced",
              f"Recorded from the board build (checked by tests/test_firmware_build.py): "
              f"{PRINTED_BUILD['flash'] / 1024:.1f} kB of flash and {PRINTED_BUILD['ram']} of {sram * 1024} bytes "
              "of SRAM before the stack.",
              recompute=lambda: PRINTED_BUILD["flash"] / 1024.0, tolerance=Tolerance(),
              compare=lambda p, r: 0 < r <= p),
    ]
