"""Step-response metrics, each with its definition written down.

All metrics take sampled data ``t`` (strictly increasing) and ``y`` (same
length), plus the ``reference`` the response should reach. The step is taken
to go from ``initial`` (default ``0``: the loop starts at rest, the usual unit
step convention, the same as ``control.step_info``) to ``reference``; its size
is ``step = reference - initial``.

* **Overshoot** (%): how far the response goes past the reference in the
  direction of the step, relative to the step size,
  ``100 * max(0, max(sign(step) * (y - reference))) / |step|``.
* **Peak**: the sample where ``sign(step) * y`` is largest (the extreme in the
  direction of the step); for a zero step (regulation) the sample of largest
  ``|y - reference|``.
* **Settling time** (band ``threshold``, default 2 %): the instant after
  which the response stays inside ``|y - reference| <= threshold * |step|``
  for good. It is the last time the response is outside the band, computed as
  the band crossing interpolated linearly between the last sample outside the
  band and the next sample (inside); ``t[0]`` if the response never leaves the
  band; ``inf`` if the last sample is outside (the response has not settled
  within the data, or never will).
* **Rise time** (10-90 %): time from the first crossing of
  ``initial + 0.1 step`` to the first crossing of ``initial + 0.9 step``, each
  crossing interpolated linearly between samples; ``inf`` if the response
  never reaches 90 %.
* **Steady-state error**: ``reference`` minus the mean of ``y`` over the last
  5 % of the samples (at least one sample), an absolute measure.

**Zero references.** Overshoot, settling time (relative band) and rise time
are relative to the step size; for a step of size 0 (regulation problems,
``reference == initial``) they are undefined and raise :class:`ValueError`
naming ``reference``, never a NaN. For regulation use absolute measures:
``settling_time(..., band=...)`` with an absolute band half-width, ``peak``
(largest deviation) and ``steady_state_error``. ``control.step_info`` instead
divides by the final value and returns garbage when it is 0.

``control.step_info`` differs in two conventions: it measures everything
against the *final value* (not the reference), and it uses sample times
without interpolation (settling time is the first sample after the last one
outside the band; rise-time crossings are the first samples at or past the
levels). With a fine grid and a response whose final value equals the
reference, the two agree to within one sample interval.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from coursekit.validators import finite_number as _finite_number

__all__ = [
    "Peak",
    "StepMetrics",
    "overshoot_pct",
    "peak",
    "rise_time",
    "settling_time",
    "settling_time_peak_error",
    "steady_state_error",
    "step_metrics",
]


def _validate(t: object, y: object) -> tuple[np.ndarray, np.ndarray]:
    """Both as 1-D float arrays; ValueError naming the offending argument."""
    arrays = []
    for name, value in (("t", t), ("y", y)):
        try:
            arr = np.asarray(value, dtype=float)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{name} must be an array of numbers: {exc}") from exc
        arr = np.squeeze(arr) if arr.ndim > 1 else arr
        if arr.ndim != 1:
            raise ValueError(f"{name} must be one-dimensional, got shape {np.shape(value)}")
        if arr.size == 0:
            raise ValueError(f"{name} must not be empty")
        if np.isnan(arr).any():
            raise ValueError(f"{name} contains NaN (at index {int(np.flatnonzero(np.isnan(arr))[0])})")
        if not np.isfinite(arr).all():
            raise ValueError(f"{name} contains inf")
        arrays.append(arr)
    tt, yy = arrays
    if tt.size != yy.size:
        raise ValueError(f"t and y must have the same length, got {tt.size} and {yy.size}")
    if tt.size < 2:
        raise ValueError("t must have at least two samples")
    if not np.all(np.diff(tt) > 0):
        raise ValueError("t must be strictly increasing")
    return tt, yy


def _response(t: object, y: object, reference: object,
              initial: object) -> tuple[np.ndarray, np.ndarray, float, float]:
    """``t`` and ``y`` checked by :func:`_validate`, then ``reference`` and ``initial`` as finite floats."""
    tt, yy = _validate(t, y)
    return tt, yy, _finite_number("reference", reference), _finite_number("initial", initial)


def _step(reference: float, initial: float, what: str) -> float:
    step = reference - initial
    if step == 0.0:
        raise ValueError(
            f"reference: {what} is relative to the step size, and the step from "
            f"initial={initial} to reference={reference} has size 0; for regulation "
            "use absolute measures (settling_time(..., band=...), peak, steady_state_error)")
    return step


def _first_crossing(t: np.ndarray, s: np.ndarray) -> float:
    """First time ``s`` reaches 0 from below (``s = sign * (y - level)``), linearly interpolated."""
    idx = np.flatnonzero(s >= 0.0)
    if idx.size == 0:
        return math.inf
    i = int(idx[0])
    if i == 0:
        return float(t[0])
    s0, s1 = s[i - 1], s[i]
    return float(t[i - 1] + (t[i] - t[i - 1]) * (-s0) / (s1 - s0))


def overshoot_pct(t: object, y: object, reference: float, *, initial: float = 0.0) -> float:
    """Percent overshoot: ``100 * max(0, max(sign(step)*(y - reference))) / |step|``.

    ``step = reference - initial``; raises ValueError naming ``reference`` if it is 0.
    """
    tt, yy, r, y0 = _response(t, y, reference, initial)
    step = _step(r, y0, "overshoot")
    excess = float(np.max(math.copysign(1.0, step) * (yy - r)))
    return 100.0 * max(0.0, excess) / abs(step)


@dataclass(frozen=True)
class Peak:
    """The peak sample: ``value`` (of ``y``) at ``time``."""

    value: float
    time: float


def peak(t: object, y: object, reference: float | None = None, *, initial: float = 0.0) -> Peak:
    """The extreme of the response in the direction of the step.

    For ``step = reference - initial > 0`` the maximum of ``y``, for ``< 0`` the
    minimum; for a zero step (regulation) the sample of largest
    ``|y - reference|``. With ``reference=None`` the largest ``|y|``, as
    ``control.step_info``'s ``Peak``. Ties: the first such sample.
    """
    tt, yy = _validate(t, y)
    if reference is None:
        i = int(np.argmax(np.abs(yy)))
        return Peak(float(yy[i]), float(tt[i]))
    r = _finite_number("reference", reference)
    step = r - _finite_number("initial", initial)
    if step == 0.0:
        i = int(np.argmax(np.abs(yy - r)))
    else:
        i = int(np.argmax(math.copysign(1.0, step) * yy))
    return Peak(float(yy[i]), float(tt[i]))


def settling_time(
    t: object,
    y: object,
    reference: float,
    threshold: float = 0.02,
    *,
    initial: float = 0.0,
    band: float | None = None,
) -> float:
    """Time after which ``|y - reference|`` stays within the band for good.

    The band half-width is ``threshold * |reference - initial|`` (2 % of the
    step by default), or the absolute ``band`` if given (use that for
    regulation, where the step is 0). The settling time is the last time the
    response is outside the band: the crossing into the band interpolated
    linearly between the last sample outside and the next sample. Returns
    ``t[0]`` if no sample is outside, and ``inf`` if the last sample is outside
    (not settled within the data).
    """
    tt, yy, r, y0 = _response(t, y, reference, initial)
    if band is None:
        thr = _finite_number("threshold", threshold)
        if thr <= 0.0:
            raise ValueError(f"threshold must be positive, got {thr}")
        width = thr * abs(_step(r, y0, "the settling band (threshold)"))
    else:
        width = _finite_number("band", band)
        if width <= 0.0:
            raise ValueError(f"band must be positive, got {width}")
    dev = np.abs(yy - r)
    outside = np.flatnonzero(dev > width)
    if outside.size == 0:
        return float(tt[0])
    i = int(outside[-1])
    if i == tt.size - 1:
        return math.inf
    d0, d1 = dev[i], dev[i + 1]
    frac = (d0 - width) / (d0 - d1) if d0 != d1 else 1.0
    return float(tt[i] + (tt[i + 1] - tt[i]) * frac)


def settling_time_peak_error(
    t: object,
    y: object,
    final_value: float | None = None,
    threshold: float = 0.02,
) -> float:
    """Settling time as MATLAB R2021a's ``stepinfo`` defines it.

    The error to the final value, ``e(t) = |y(t) - final_value|``, must stay
    below ``threshold`` (2 %) of its *peak* ``max e``; the crossing is
    interpolated as in :func:`settling_time`. ``final_value`` defaults to the last
    sample. Unlike :func:`settling_time` this needs no step size, so it also
    measures a response that decays from an initial jump towards a final value
    far from the reference (cintra2021 Apêndice IX's simulation is one). Returns
    ``t[0]`` if the response never moves (peak error 0).
    """
    tt, yy = _validate(t, y)
    yf = float(yy[-1]) if final_value is None else _finite_number("final_value", final_value)
    thr = _finite_number("threshold", threshold)
    if not 0.0 < thr < 1.0:
        raise ValueError(f"threshold must be in (0, 1), got {thr}")
    peak_error = float(np.max(np.abs(yy - yf)))
    if peak_error == 0.0:
        return float(tt[0])
    return settling_time(tt, yy, yf, band=thr * peak_error)


def rise_time(
    t: object,
    y: object,
    reference: float,
    limits: tuple[float, float] = (0.1, 0.9),
    *,
    initial: float = 0.0,
) -> float:
    """10-90 % rise time: first crossing of ``initial + 0.9 step`` minus first crossing of ``initial + 0.1 step``.

    Crossings are interpolated linearly between samples. ``inf`` if the
    response never reaches the upper level. Raises ValueError naming
    ``reference`` for a zero step, ``limits`` unless ``0 <= low < high <= 1``.
    """
    tt, yy, r, y0 = _response(t, y, reference, initial)
    step = _step(r, y0, "rise time")
    try:
        low, high = (float(v) for v in limits)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"limits must be a pair (low, high): {exc}") from exc
    if not (0.0 <= low < high <= 1.0):
        raise ValueError(f"limits must satisfy 0 <= low < high <= 1, got {limits!r}")
    sgn = math.copysign(1.0, step)
    t_low = _first_crossing(tt, sgn * (yy - (y0 + low * step)))
    t_high = _first_crossing(tt, sgn * (yy - (y0 + high * step)))
    if math.isinf(t_high):
        return math.inf
    return t_high - t_low


def steady_state_error(t: object, y: object, reference: float, tail_fraction: float = 0.05) -> float:
    """``reference`` minus the mean of ``y`` over the last ``tail_fraction`` of the samples.

    At least one sample is used. An absolute measure, so a zero reference is fine.
    """
    _tt, yy = _validate(t, y)
    r = _finite_number("reference", reference)
    frac = _finite_number("tail_fraction", tail_fraction)
    if not 0.0 < frac <= 1.0:
        raise ValueError(f"tail_fraction must be in (0, 1], got {frac}")
    n = max(1, int(math.ceil(frac * yy.size)))
    return r - float(np.mean(yy[-n:]))


@dataclass(frozen=True)
class StepMetrics:
    """All step metrics of one response (definitions in :mod:`coursekit.metrics`)."""

    overshoot_pct: float
    settling_time: float
    rise_time: float
    peak_value: float
    peak_time: float
    steady_state_error: float
    reference: float
    initial: float


def step_metrics(
    t: object,
    y: object,
    reference: float,
    *,
    initial: float = 0.0,
    threshold: float = 0.02,
) -> StepMetrics:
    """Overshoot, settling time (``threshold`` band), 10-90 % rise time, peak and steady-state error.

    Raises ValueError naming ``reference`` for a zero step (see the module
    docstring for the absolute measures to use then).
    """
    tt, yy, r, y0 = _response(t, y, reference, initial)
    _step(r, y0, "step_metrics (overshoot, settling and rise time)")
    p = peak(tt, yy, r, initial=y0)
    return StepMetrics(
        overshoot_pct=overshoot_pct(tt, yy, r, initial=y0),
        settling_time=settling_time(tt, yy, r, threshold, initial=y0),
        rise_time=rise_time(tt, yy, r, initial=y0),
        peak_value=p.value,
        peak_time=p.time,
        steady_state_error=steady_state_error(tt, yy, r),
        reference=r,
        initial=y0,
    )
