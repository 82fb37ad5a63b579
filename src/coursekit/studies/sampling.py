"""Chapter 3's sampled-loop primer: how a mode grows when it is read every sample time.

A mode ``e^{p t}`` read every ``T`` is the sequence ``z^k`` with ``z = e^{p T}``
(:func:`growth_per_sample`); a zero-order hold keeps each reading for a whole period
(:func:`held_samples`). :func:`coursekit.views.figures.closing_loops.hold_primer_figure` draws it.
"""

from __future__ import annotations

import math

import numpy as np

from coursekit import validators

__all__ = ["growth_per_sample", "held_samples"]


def growth_per_sample(pole: float, sample_time: float) -> float:
    """``e^{p T}``: the factor by which a mode ``e^{p t}`` grows from one sample to the next
    (the mode's ``z``; ``|z| > 1`` grows, ``|z| < 1`` dies out). ``sample_time`` must be > 0 s."""
    T = validators.positive("sample_time", sample_time)
    p = validators.finite_number("pole", pole)
    return math.exp(p * T)


def held_samples(pole: float, sample_time: float, t_end: float) -> tuple[np.ndarray, np.ndarray]:
    """The sample instants ``k T`` up to ``t_end`` and the mode ``e^{p t}`` read at them: what a
    zero-order hold keeps for a whole period (``z^k`` with ``z = e^{p T}``)."""
    T = validators.positive("sample_time", sample_time)
    end = validators.positive("t_end", t_end)
    if end < T:
        raise ValueError(f"t_end must be at least one sample_time ({T} s), got {end} s")
    k = np.arange(int(math.floor(end / T + 1e-9)) + 1)
    return k * T, growth_per_sample(pole, T) ** k
