"""Every number the course takes from a source, typed once, with its label and unit.

One module per source:

* :mod:`coursekit.sources.cintra2021`: Cintra (2021), the two-wheeled inverted
  pendulum (thesis, UFT);
* :mod:`coursekit.sources.teles2019`: Teles, Cardoso, Santos and Farias (2019),
  the propeller pendulum (course report, UFAM).

Each published number is a module-level :class:`Published` constant whose name
says what it is in the problem's words (``TABLE3_CHASSIS_MASS``,
``EQS86_88_PID_GAINS``). Parameters, studies, plants and claims read the number
from there (``TABLE3_CHASSIS_MASS.value``) and never type it again; a test
(``tests/test_sources.py``) fails if a distinctive published number appears as a
literal anywhere else under ``src/coursekit``.

A :class:`Published` records:

``value``
    the number as printed (decimal comma read as a point): a float or int, a
    complex number (a point of the s-plane), a string (a printed formula), or a
    tuple of these (coefficients that belong together, a matrix as a tuple of
    rows). Lists are stored as tuples, so a constant cannot be changed.
``unit``
    the unit, ``""`` when the number is dimensionless or the source prints it
    without one; for a tuple value it may be a tuple with one unit per element.
``where``
    the source's own label, exactly as the course cites it: ``Eq. (64)``,
    ``Eqs. (86)-(88)``, ``Table 3``, ``Fig. 43``, ``Section 4.5``,
    ``Apêndice XI``, ``Abstract`` (several joined by ``", "``). It is checked
    against :data:`LABEL_PATTERN` on construction.
``quantity``
    what the number is, in words (symbols as the notation page writes them).
``printed``
    optional: the digits exactly as printed, when ``repr(value)`` would lose
    some (``"0.850"``, trailing zeros carry the precision). :attr:`Published.text`
    gives it (or ``repr``) for rules that read the printed precision.

This layer sits just above :mod:`coursekit.validators` and imports nothing
else of the package; the source modules import only the standard library and
this module.
"""

from __future__ import annotations

import importlib
import re
from collections.abc import Iterator
from dataclasses import dataclass
from types import ModuleType
from typing import Any, Union

from coursekit import validators

__all__ = [
    "LABEL_PATTERN",
    "SOURCE_MODULES",
    "Published",
    "all_published",
    "source_module",
]

#: The keys of the sources and the modules that hold their numbers.
SOURCE_MODULES: dict[str, str] = {
    "cintra2021": "coursekit.sources.cintra2021",
    "teles2019": "coursekit.sources.teles2019",
}

_ONE_LABEL = (
    r"(?:Eq\. \(\d+(?:\.\d+)?\)"                          # Eq. (64), Eq. (3.1)
    r"|Eqs\. \(\d+(?:\.\d+)?\)-\(\d+(?:\.\d+)?\)"          # Eqs. (86)-(88)
    r"|Table \d+"                                         # Table 3
    r"|Figs?\. \d+(?:-\d+)?"                              # Fig. 43, Figs. 20-21
    r"|Section \d+(?:\.\d+)*"                             # Section 4.5, Section 5.3.2
    r"|Apêndices? [IVXL]+"                                # Apêndice XI
    r"|Abstract)"
)
#: A source label as the course cites it: one label, or several joined by ``", "``.
LABEL_PATTERN = re.compile(rf"^{_ONE_LABEL}(?:, {_ONE_LABEL})*$")

Value = Union[int, float, complex, str, tuple[Any, ...]]


def _freeze(name: str, value: object) -> Value:
    """``value`` checked and with every list turned into a tuple."""
    if isinstance(value, bool):
        raise ValueError(f"{name} must be a number, a string or a tuple of them, got a bool")
    if isinstance(value, (list, tuple)):
        if not value:
            raise ValueError(f"{name} must not be an empty sequence")
        return tuple(_freeze(f"{name}[{i}]", v) for i, v in enumerate(value))
    if isinstance(value, str):
        if not value.strip():
            raise ValueError(f"{name} must not be an empty string")
        return value
    if isinstance(value, (int, float)):
        validators.real(name, value)
        return value
    if isinstance(value, complex):
        return validators.complex_point(name, value)
    raise ValueError(f"{name} must be a number, a string or a tuple of them, got {type(value).__name__}")


def _numbers(value: Value) -> Iterator[float]:
    if isinstance(value, tuple):
        for v in value:
            yield from _numbers(v)
    elif isinstance(value, complex):
        yield value.real
        yield value.imag
    elif isinstance(value, (int, float)):
        yield float(value)


def _text(value: Value) -> str | tuple[Any, ...]:
    if isinstance(value, tuple):
        return tuple(_text(v) for v in value)
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _matches(printed: object, value: Value) -> bool:
    if isinstance(value, tuple):
        return (isinstance(printed, tuple) and len(printed) == len(value)
                and all(_matches(p, v) for p, v in zip(printed, value)))
    if isinstance(value, (int, float)) and isinstance(printed, str):
        try:
            return float(printed) == float(value)
        except ValueError:
            return False
    return printed == _text(value)


@dataclass(frozen=True)
class Published:
    """One number (or group of numbers) as a source prints it. See the module docstring."""

    value: Value
    unit: str | tuple[str, ...]
    where: str
    quantity: str
    printed: str | tuple[Any, ...] | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "value", _freeze("value", self.value))
        unit = self.unit
        if isinstance(unit, list):
            unit = tuple(unit)
            object.__setattr__(self, "unit", unit)
        if isinstance(unit, tuple):
            if not isinstance(self.value, tuple) or len(unit) != len(self.value):
                raise ValueError("unit: a tuple of units needs a tuple value of the same length, "
                                 f"got {len(unit)} units for {self.value!r}")
            if not all(isinstance(u, str) for u in unit):
                raise ValueError(f"unit must be strings, got {unit!r}")
        elif not isinstance(unit, str):
            raise ValueError(f"unit must be a string (\"\" if dimensionless), got {unit!r}")
        if not isinstance(self.where, str) or not LABEL_PATTERN.match(self.where):
            raise ValueError(f"where must be the source's label (e.g. 'Eq. (64)', 'Table 3'), got {self.where!r}")
        if not isinstance(self.quantity, str) or not self.quantity.strip():
            raise ValueError("quantity must say in words what the number is")
        if self.printed is not None:
            printed = self.printed
            if isinstance(printed, list):
                printed = tuple(printed)
                object.__setattr__(self, "printed", printed)
            if not _matches(printed, self.value):
                raise ValueError(f"printed {printed!r} does not match the value {self.value!r}")

    @property
    def text(self) -> str | tuple[Any, ...]:
        """The number as printed: :attr:`printed` if given, else ``repr`` (a tuple for a tuple value)."""
        return self.printed if self.printed is not None else _text(self.value)

    def numbers(self) -> tuple[float, ...]:
        """Every real number in :attr:`value` (a complex number gives its real and imaginary parts)."""
        return tuple(_numbers(self.value))

    def unit_of(self, index: int) -> str:
        """The unit of element ``index`` of a tuple value."""
        if not isinstance(self.value, tuple):
            raise ValueError(f"index: {self.where} {self.quantity!r} is not a tuple")
        n = len(self.value)
        if isinstance(index, bool) or not isinstance(index, int) or not -n <= index < n:
            raise ValueError(f"index must be an integer in [{-n}, {n}), got {index!r}")
        return self.unit[index] if isinstance(self.unit, tuple) else self.unit


def source_module(key: str) -> ModuleType:
    """The module of source ``key`` (``"cintra2021"`` or ``"teles2019"``)."""
    if key not in SOURCE_MODULES:
        raise ValueError(f"key must be one of {tuple(SOURCE_MODULES)}, got {key!r}")
    return importlib.import_module(SOURCE_MODULES[key])


def all_published() -> Iterator[tuple[str, str, Published]]:
    """``(source key, constant name, Published)`` for every constant of every source, in file order."""
    for key in SOURCE_MODULES:
        module = source_module(key)
        for name, value in vars(module).items():
            if isinstance(value, Published) and not name.startswith("_"):
                yield key, name, value
