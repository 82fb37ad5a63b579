"""From time-domain specifications to a design pole.

A closed loop whose dominant poles are the pair of an ideal second-order system
``wn^2 / (s^2 + 2 zeta wn s + wn^2)`` (no zeros, ``0 < zeta < 1``) has

* **percent overshoot** ``OS = 100 exp(-zeta pi / sqrt(1 - zeta^2))``, so
  ``zeta = -ln(OS/100) / sqrt(pi^2 + ln^2(OS/100))`` (:func:`damping_ratio`);
* an exponential envelope ``1 +- exp(-zeta wn t) / sqrt(1 - zeta^2)``. The
  **2 % settling time** is the time that envelope takes to enter the band
  ``|y - 1| <= 0.02``. :func:`natural_frequency` inverts it, by one of:

  ``"2%"`` (default, the textbook rule; cintra2021 Eq. (68), Nise, Ogata)
      ``Ts ~ 4 / (zeta wn)``: ``-ln(0.02) = 3.91 ~ 4``, and the
      ``1/sqrt(1 - zeta^2)`` factor of the envelope is ignored;
  ``"2%-envelope-exact"``
      ``Ts = -ln(0.02 sqrt(1 - zeta^2)) / (zeta wn)``: the envelope exactly
      (the response itself enters the band at or before this time);
  ``"5%"``
      ``Ts ~ 3 / (zeta wn)``, the 5 % band's rule of thumb.

* the **design pole** (upper one of the pair)
  ``P_d = -zeta wn + j wn sqrt(1 - zeta^2)`` (:func:`design_pole`; cintra2021
  Eq. (66)). Its real part ``-zeta wn = -4 / Ts`` under the ``"2%"`` rule
  does not depend on the overshoot.

These formulas hold for the ideal second-order system only; a real loop's
zeros, extra poles and feedthrough change the response (the root-locus chapter
shows by how much), so a design is always checked on its simulated step
response (:mod:`coursekit.metrics`).

Inputs are validated: a NaN, an infinity, a bool or an out-of-range value raises
:class:`ValueError` naming the parameter.
"""

from __future__ import annotations

import math
from numbers import Real
from typing import Literal

__all__ = [
    "SETTLING_CRITERIA",
    "SettlingCriterion",
    "damping_ratio",
    "design_pole",
    "natural_frequency",
    "overshoot_from_damping",
    "settling_time_estimate",
]

SettlingCriterion = Literal["2%", "2%-envelope-exact", "5%"]

#: The settling-time criteria :func:`natural_frequency` understands.
SETTLING_CRITERIA: tuple[str, ...] = ("2%", "2%-envelope-exact", "5%")


def _real(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    v = float(value)
    if math.isnan(v):
        raise ValueError(f"{name} must be a number, got NaN")
    if math.isinf(v):
        raise ValueError(f"{name} must be finite, got {v}")
    return v


def _overshoot(overshoot_pct: object) -> float:
    os_ = _real("overshoot_pct", overshoot_pct)
    if not 0.0 < os_ < 100.0:
        raise ValueError(
            f"overshoot_pct must be strictly between 0 and 100 (percent), got {os_}; "
            "0 % means zeta >= 1 (no complex design pole) and 100 % means zeta = 0")
    return os_


def _zeta(damping_ratio: object) -> float:
    z = _real("damping_ratio", damping_ratio)
    if not 0.0 < z < 1.0:
        raise ValueError(f"damping_ratio must be strictly between 0 and 1 (underdamped), got {z}")
    return z


def _settling(settling_time: object) -> float:
    ts = _real("settling_time", settling_time)
    if ts <= 0.0:
        raise ValueError(f"settling_time must be positive, got {ts}")
    return ts


def _criterion(criterion: object) -> str:
    if criterion not in SETTLING_CRITERIA:
        raise ValueError(f"criterion must be one of {SETTLING_CRITERIA}, got {criterion!r}")
    return str(criterion)


def damping_ratio(overshoot_pct: float) -> float:
    """``zeta = -ln(OS/100) / sqrt(pi^2 + ln^2(OS/100))`` for a percent overshoot in (0, 100)."""
    x = math.log(_overshoot(overshoot_pct) / 100.0)
    return -x / math.sqrt(math.pi**2 + x * x)


def overshoot_from_damping(damping_ratio: float) -> float:
    """Percent overshoot ``100 exp(-zeta pi / sqrt(1 - zeta^2))`` of the ideal second-order system."""
    z = _zeta(damping_ratio)
    return 100.0 * math.exp(-z * math.pi / math.sqrt(1.0 - z * z))


def _settling_numerator(zeta: float, criterion: str) -> float:
    """``c`` in ``Ts = c / (zeta wn)`` for each criterion."""
    if criterion == "2%":
        return 4.0
    if criterion == "5%":
        return 3.0
    return -math.log(0.02 * math.sqrt(1.0 - zeta * zeta))


def natural_frequency(damping_ratio: float, settling_time: float,
                      criterion: SettlingCriterion = "2%") -> float:
    """``wn`` (rad/s) giving settling time ``settling_time`` (s) at damping ``damping_ratio``.

    ``criterion="2%"``: ``wn = 4 / (zeta Ts)``; ``"2%-envelope-exact"``:
    ``wn = -ln(0.02 sqrt(1 - zeta^2)) / (zeta Ts)``; ``"5%"``: ``wn = 3 / (zeta Ts)``
    (module docstring).
    """
    z = _zeta(damping_ratio)
    ts = _settling(settling_time)
    return _settling_numerator(z, _criterion(criterion)) / (z * ts)


def settling_time_estimate(damping_ratio: float, natural_frequency: float,
                           criterion: SettlingCriterion = "2%") -> float:
    """The inverse of :func:`natural_frequency`: ``Ts = c / (zeta wn)``."""
    z = _zeta(damping_ratio)
    wn = _real("natural_frequency", natural_frequency)
    if wn <= 0.0:
        raise ValueError(f"natural_frequency must be positive, got {wn}")
    return _settling_numerator(z, _criterion(criterion)) / (z * wn)


def design_pole(overshoot_pct: float, settling_time: float,
                criterion: SettlingCriterion = "2%") -> complex:
    """The upper design pole ``-zeta wn + j wn sqrt(1 - zeta^2)`` (its conjugate is the other).

    ``zeta`` from :func:`damping_ratio`, ``wn`` from :func:`natural_frequency`
    with the given settling ``criterion``.
    """
    z = damping_ratio(overshoot_pct)
    wn = natural_frequency(z, settling_time, criterion)
    return complex(-z * wn, wn * math.sqrt(1.0 - z * z))
