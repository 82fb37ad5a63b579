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
from typing import Any

import control
import numpy as np

from coursekit import validators
from coursekit.design.loops import as_siso_tf
from coursekit.design.pid import PID

__all__ = ["Margins", "loop_margins", "margins", "nyquist_count", "pid_frequency_response", "reduced_loop"]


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


# ----------------------------------------------------------------------------- the studio's reference

#: A root with ``|Re| <= AXIS_RTOL * |root|`` is on the imaginary axis (frequency.js's FQ_AXIS_RTOL).
AXIS_RTOL = 1e-9
#: ``|num(jw)|`` or ``|den(jw)|`` below this share of the sum of its terms' sizes is zero (FQ_ROUNDING).
ROUNDING = 1e-10


def reduced_loop(loop: object) -> tuple[np.ndarray, np.ndarray, int]:
    """``(num, den, k)`` of ``loop`` (highest power first) with the factor ``s^k`` common to both cancelled.

    The cancellation is exact (the trailing zero coefficients of both), so a controller's
    integrator on a plant's zero at ``s = 0`` leaves ``L(0)`` finite, as ``frequency.js`` does.
    ``loop``: a SISO continuous-time python-control system or a ``(num, den)`` pair, proper, with
    finite coefficients and a non-zero numerator; ValueError naming ``loop`` otherwise.
    """
    from coursekit.numerics import siso_polynomials

    num, den = siso_polynomials(loop, "loop")
    k = 0
    while num.size > 1 and den.size > 1 and num[-1] == 0.0 and den[-1] == 0.0:
        num, den, k = num[:-1], den[:-1], k + 1
    return num, den, k


def _is_zero_at(poly: np.ndarray, w: float) -> bool:
    value = abs(np.polyval(poly, 1j * w))
    return bool(value <= ROUNDING * np.polyval(np.abs(poly), abs(w)))


def loop_margins(loop: object) -> dict[str, Any]:
    """Every crossover of ``loop`` and its margins, from ``control.stability_margins(L, returnall=True)``.

    ``L`` is :func:`reduced_loop` ``loop``. With ``GM, PM, SM, wpc, wgc, wms`` what python-control
    returns (its polynomial method: the roots of ``Im L(jw) = 0`` and of ``|L(jw)| = 1``):

    * ``phase_crossovers``: ``[{"w": wpc[i], "gain_margin": GM[i]}]`` sorted by ``w`` (python-control
      keeps ``w >= 0`` with ``Re L(jw) <= 0``; ``GM = 1/|L(jw)|``, the factor that puts ``L`` on -1),
      leaving out the points that are roots of ``num(jw)`` or ``den(jw)`` on the imaginary axis
      (``L = 0`` or a pole there, where python-control reports ``1/|L|`` of a rounding-level value,
      about ``1e16`` or ``1e-16``; neither is a crossing of the negative real axis) and a repeated
      ``w = 0``;
    * ``gain_crossovers``: ``[{"w": wgc[i], "phase_margin_deg": PM[i]}]`` sorted by ``w`` (``w > 0``,
      ``PM = (arg L mod 360) - 180`` degrees, in ``[-180, 180)``);
    * ``gm_upper``/``wpc_upper``: the smallest gain margin above 1 and its ``w`` (``inf``/``nan`` if
      none): how far the loop gain may rise; ``gm_lower``/``wpc_lower``: the largest below 1 (``0``/
      ``nan`` if none): how far it may drop before an open-loop unstable loop goes unstable (the
      lower gain margin of chapter 10);
    * ``pm_deg``/``wgc``: the phase margin of smallest ``|PM|`` and its ``w`` (the first in ``w`` on a
      tie, as python-control picks it; ``nan`` if ``|L|`` never crosses 1).
    """
    import warnings

    num, den, _ = reduced_loop(loop)
    L = control.tf(num, den)
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        gm, pm, _sm, wpc, wgc, _wms = (np.atleast_1d(np.asarray(v)) for v in control.stability_margins(L, returnall=True))
    phase: list[dict[str, float]] = []
    for w, g in sorted(zip(np.real(wpc).astype(float), np.real(gm).astype(float))):
        if _is_zero_at(den, w) or _is_zero_at(num, w) or (phase and w == 0.0 and phase[-1]["w"] == 0.0):
            continue
        phase.append({"w": float(w), "gain_margin": float(g)})
    gain = [{"w": float(w), "phase_margin_deg": float(p)}
            for w, p in sorted(zip(np.real(wgc).astype(float), np.real(pm).astype(float)))]
    upper = [c for c in phase if c["gain_margin"] > 1.0]
    lower = [c for c in phase if c["gain_margin"] < 1.0]
    up = min(upper, key=lambda c: c["gain_margin"]) if upper else {"w": math.nan, "gain_margin": math.inf}
    lo = max(lower, key=lambda c: c["gain_margin"]) if lower else {"w": math.nan, "gain_margin": 0.0}
    best = min(gain, key=lambda c: abs(c["phase_margin_deg"])) if gain else {"w": math.nan, "phase_margin_deg": math.nan}
    return {"gain_crossovers": gain, "phase_crossovers": phase,
            "gm_upper": up["gain_margin"], "wpc_upper": up["w"], "gm_lower": lo["gain_margin"], "wpc_lower": lo["w"],
            "pm_deg": best["phase_margin_deg"], "wgc": best["w"]}


def nyquist_count(loop: object) -> dict[str, Any]:
    """The Nyquist criterion for ``loop`` (:func:`reduced_loop`), counted two ways that must agree.

    ``N``: ``control.nyquist_response(L).count``, python-control's clockwise encirclements of -1
    (its contour indents to the right of poles on the imaginary axis, radius 1e-4); ``P``: the
    open-loop poles it counts in the right half-plane (``Re > 0``); ``Z = N + P``; ``Z_poles``: the
    closed-loop poles of ``control.feedback(L, 1)`` with ``Re > 0`` (those within :data:`AXIS_RTOL`
    of the axis not counted); ``through_minus_one``: a closed-loop pole on the imaginary axis (the
    Nyquist curve passes through -1 and the count is undefined); ``defined``: python-control
    raised no warning (its count is trusted) and the loop does not pass through -1; ``agree``:
    ``Z == Z_poles`` (when defined). ``hidden_at_origin``: the ``k`` of the cancelled ``s^k``.
    """
    import warnings

    num, den, k = reduced_loop(loop)
    L = control.tf(num, den)
    cl = np.atleast_1d(control.feedback(L, 1).poles())
    on_axis = np.abs(cl.real) <= AXIS_RTOL * np.maximum(np.abs(cl), np.finfo(float).tiny)
    through = bool(on_axis.any()) or bool(num.size == den.size and num[0] + den[0] == 0.0)
    z_poles = int(np.sum((cl.real > 0) & ~on_axis))
    with warnings.catch_warnings(record=True) as caught, np.errstate(all="ignore"):
        warnings.simplefilter("always")
        try:
            count = int(control.nyquist_response(L).count)
        except (RuntimeError, ValueError):
            count = None
    P = int(np.sum(np.atleast_1d(L.poles()).real > 0))
    defined = count is not None and not caught and not through
    Z = count + P if count is not None else None
    return {"P": P, "N": count, "Z": Z, "Z_poles": z_poles, "through_minus_one": through, "defined": defined,
            "agree": bool(defined and Z == z_poles), "hidden_at_origin": k,
            "warnings": [str(w.message) for w in caught]}
