"""Frequency response: stability margins and a PID designed on the Bode plot (teles2019 Section 3.5).

teles2019 declared the frequency-response method impossible for its plant (the
phase of ``b0/(s^2 + a1 s + a0)`` never reaches -180 degrees, so there is no
gain margin to read). :func:`margins` shows what the Bode plot does give, and
:func:`pid_frequency_response` designs a PID for a chosen crossover and phase
margin.

Bad input raises :class:`ValueError` naming the parameter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np

from coursekit import validators
from coursekit.design.loops import as_siso_tf
from coursekit.design.pid import PID

__all__ = ["Margins", "margins", "pid_frequency_response"]


@dataclass(frozen=True)
class Margins:
    """Stability margins of a loop transfer function ``L(s)``.

    ``gain_margin`` (absolute, not dB) at the phase crossover ``phase_crossover``
    (rad/s; ``nan`` if the phase never reaches -180 degrees, then the gain margin
    is ``inf``); ``phase_margin`` (degrees) at the gain crossover
    ``gain_crossover`` (``nan`` if ``|L|`` never crosses 1, then the phase margin
    is ``inf``); ``peak_gain``: ``max |L(j omega)|`` on a fine grid.
    """

    gain_margin: float
    phase_margin: float
    phase_crossover: float
    gain_crossover: float
    peak_gain: float
    peak_frequency: float

    @property
    def has_gain_crossover(self) -> bool:
        return not math.isnan(self.gain_crossover)

    @property
    def has_phase_crossover(self) -> bool:
        return not math.isnan(self.phase_crossover)


def margins(loop: object) -> Margins:
    """:func:`control.margin` of ``loop`` and the peak of ``|L(j omega)|``."""
    L = as_siso_tf("loop", loop)
    gm, pm, wcg, wcp = control.margin(L)
    w = np.logspace(-3, 3, 20001)
    mag = np.abs(np.squeeze(L(1j * w)))
    i = int(np.argmax(mag))
    return Margins(float(gm), float(pm), float(wcg), float(wcp), float(mag[i]), float(w[i]))


def pid_frequency_response(plant: object, crossover: float, phase_margin: float,
                           ti_over_td: float = 4.0) -> PID:
    """A PID that makes ``|L(j wc)| = 1`` with the given phase margin (degrees) at ``wc``.

    With ``C(jw) = Kp (1 + j(w Td - 1/(w Ti)))`` and ``Ti = ti_over_td * Td``
    (4 is Ziegler and Nichols's ratio), the phase the controller must add at
    ``wc`` is ``theta = -180 + PM - angle(G(j wc))``; then ``Kp = cos(theta)/|G|``
    and ``x = wc Td`` solves ``x - 1/(alpha x) = tan(theta)``. Needs
    ``|theta| < 90`` degrees (a PID cannot add more): ValueError naming
    ``crossover`` otherwise.
    """
    wc = validators.positive("crossover", crossover)
    pm = validators.real("phase_margin", phase_margin)
    if not 0.0 < pm < 90.0:
        raise ValueError(f"phase_margin must be between 0 and 90 degrees, got {pm}")
    alpha = validators.positive("ti_over_td", ti_over_td)
    G = as_siso_tf("plant", plant)
    gj = complex(np.squeeze(G(1j * wc)))
    theta = math.radians(-180.0 + pm) - np.angle(gj)
    theta = (theta + math.pi) % (2 * math.pi) - math.pi
    if abs(theta) >= math.pi / 2:
        raise ValueError(
            f"crossover: at {wc} rad/s the PID would have to add {math.degrees(theta):.1f} degrees "
            "of phase; choose another crossover")
    kp = math.cos(theta) / abs(gj)
    tan = math.tan(theta)
    x = (tan + math.sqrt(tan**2 + 4.0 / alpha)) / 2.0
    td = x / wc
    ti = alpha * td
    return PID(kp, kp / ti, kp * td)
