"""Ziegler-Nichols ultimate-gain tuning (Ogata, Table 8-2; teles2019 Section 3.3 and Table 2).

From the ultimate gain ``K_cr`` and period ``P_cr`` of the proportional loop
(:func:`coursekit.design.stability.ultimate_gain`) the rules give ``Kp``, ``Ti``
and ``Td`` of the standard (ISA) form ``Kp (1 + 1/(Ti s) + Td s)``;
:attr:`ZieglerNicholsGains.pid` is the same controller in parallel form.

Bad input raises :class:`ValueError` naming the parameter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from coursekit import validators
from coursekit.design.pid import PID
from coursekit.sources import teles2019 as teles

__all__ = ["ZN_ULTIMATE_GAIN_TABLE", "ZieglerNicholsGains", "ziegler_nichols"]


_KP_P, _KP_PI, _KP_PID, _TI_PI, _TI_PID, _TD_PID = teles.TABLE2_ZIEGLER_NICHOLS.value

#: Ziegler-Nichols ultimate-gain rules (Ogata, Table 8-2; teles2019 Table 2):
#: kind -> (Kp / Kcr, Ti / Pcr, Td / Pcr).
ZN_ULTIMATE_GAIN_TABLE: dict[str, tuple[float, float, float]] = {
    "P": (_KP_P, math.inf, 0.0),
    "PI": (_KP_PI, _TI_PI, 0.0),
    "PID": (_KP_PID, _TI_PID, _TD_PID),
}


@dataclass(frozen=True)
class ZieglerNicholsGains:
    """``Kp``, ``Ti``, ``Td`` of the standard (ISA) form ``Kp (1 + 1/(Ti s) + Td s)``."""

    kind: str
    kp: float
    ti: float
    td: float

    @property
    def pid(self) -> PID:
        """The same controller in parallel form: ``ki = Kp/Ti``, ``kd = Kp Td``."""
        ki = 0.0 if math.isinf(self.ti) else self.kp / self.ti
        return PID(self.kp, ki, self.kp * self.td)


def ziegler_nichols(k_cr: float, p_cr: float, kind: str = "PID") -> ZieglerNicholsGains:
    """Ziegler-Nichols ultimate-gain tuning from ``k_cr`` and ``p_cr`` (seconds)."""
    validators.choice("kind", kind, tuple(ZN_ULTIMATE_GAIN_TABLE))
    k = validators.positive("k_cr", k_cr)
    p = validators.positive("p_cr", p_cr)
    a, b, c = ZN_ULTIMATE_GAIN_TABLE[kind]
    return ZieglerNicholsGains(kind, a * k, b * p, c * p)
