"""What the thesis's MATLAB listings plot: each figure's command, run on the system it is given.

cintra2021 prints the scripts behind its Chapter 5 figures (Apêndices II-IV) and behind the
simulated curve of Fig. 43 (Apêndice IX). This module builds their variables as the scripts
build them and runs python-control's counterpart of each plotting command on them, so that a
claim (:mod:`coursekit.claimsets.source_figures`) can compare what the command draws with what
the thesis's text says the figure shows.

Two facts of MATLAB's arithmetic matter, and python-control shares both:

* ``G1 * G2`` and ``feedback(G1, G2)`` multiply polynomials and cancel nothing, so a factor
  ``s`` in a numerator and in a denominator stays (a pole and a zero at the origin: a hidden pole);
* ``rlocus(X)`` draws the roots of ``den(X) + k num(X)`` for ``k >= 0``, whatever ``X`` is.
  The listings pass it the closed loop ``feedback(X, 1)``: the roots of
  ``1 + k X/(1 + X) = 0`` are those of ``1 + (1 + k) X = 0``, so the curve drawn is the locus
  of ``X`` for gains from 1 upwards, starting at the closed-loop poles with unit gain.

The design numbers are the thesis's design at full precision
(:func:`coursekit.claimsets.rootlocus_design.design` computes the same with the claims; here
:mod:`coursekit.design.rootlocus` does it again on the same plant), with the PI zero fixed at
the listing's ``zci = 0.1``. ``zcd`` is what Apêndice VII's ``zeroCompensador`` returns once its
``atan`` is read as ``atand`` (the printed function gives another number; see
:func:`listing`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import control
import numpy as np

from coursekit import validators
from coursekit.design import rootlocus as rl
from coursekit.design import specs
from coursekit.plants import ROBOT
from coursekit.sources import cintra2021 as src

__all__ = [
    "Curve", "Listing", "LocusSummary", "circle_fit", "complex_branch", "curve", "feedback_unity",
    "fig31_departure", "listing", "locus_summary", "nonzero_roots", "on_plotted_locus",
    "plotted_locus_gain", "pole_line_overshoot", "pole_zero_pairs_at_origin", "red_line_height",
    "roots_at_gains", "same_curve", "zeros_of",
]

#: The listings' time axis: every step and impulse plot of Apêndices III-IV spans 0-1 s.
PLOT_SPAN = 1.0
#: Gains at which a plotted locus is sampled: 0, then 10^-3 to 10^4 (the range chapter 4
#: scans for a stabilizing proportional gain).
LOCUS_GAINS = np.concatenate(([0.0], np.geomspace(1e-3, 1e4, 701)))


@dataclass(frozen=True)
class Listing:
    """The transfer functions of Apêndices II and IV under their MATLAB names.

    ``gs`` is Eq. (64); ``gsmf = feedback(gs, 1)``; ``gpd = s + zcd``;
    ``gspd = gs * gpd``; ``kcd`` is the PD gain by the magnitude condition;
    ``gspdmf = feedback(kcd * gspd, 1)``; ``gpi = (s + zci)/s``; ``gspid = gpi * gspd``;
    ``k`` the PID gain; ``gpid = k (s + zci)(s + zcd)/s``; ``gpidgs = feedback(gpid * gs, 1)``.
    """

    zcd: float
    zci: float
    design_pole: complex
    gs: control.TransferFunction
    gsmf: control.TransferFunction
    gpd: control.TransferFunction
    gspd: control.TransferFunction
    kcd: float
    gspdmf: control.TransferFunction
    gpi: control.TransferFunction
    gspid: control.TransferFunction
    k: float
    gpid: control.TransferFunction
    gpidgs: control.TransferFunction


def listing(zcd: float | None = None) -> Listing:
    """Apêndice IV's variables, built line by line as the script builds them.

    ``zcd`` defaults to the PD zero of the angle condition (what ``zeroCompensador`` gives
    with ``atand``); pass another (for example the printed function's result) to see what
    the script would draw with it. It must be a finite real number.
    """
    return _listing(None if zcd is None else validators.real("zcd", zcd))


@lru_cache(maxsize=8)
def _listing(zcd: float | None) -> Listing:
    s = control.tf("s")
    gs = ROBOT.transfer_function("published")
    pd_ = specs.design_pole(src.SECTION_5_3_OVERSHOOT.value, src.SECTION_5_3_SETTLING_TIME.value)
    if zcd is None:
        zcd = rl.zero_for_angle(pd_, rl.angle_deficiency(gs, pd_, rl.rule_sign(gs)))
    zci = src.EQ80_PI_ZERO.value
    gpd = s + zcd
    gspd = gs * gpd
    kcd = abs(1.0 / (complex(gpd(pd_)) * complex(gs(pd_))))            # abs(1/(evalfr(gpd,Pd)*evalfr(gs,Pd)))
    gpi = (s + zci) / s
    gspid = gpi * gspd
    k = abs(1.0 / (complex(gpi(pd_)) * complex(gpd(pd_)) * complex(gs(pd_))))
    gpid = k * (s + zci) * (s + zcd) / s
    return Listing(
        zcd=float(zcd), zci=float(zci), design_pole=complex(pd_), gs=gs, gsmf=control.feedback(gs, 1),
        gpd=gpd, gspd=gspd, kcd=float(kcd), gspdmf=control.feedback(kcd * gspd, 1), gpi=gpi,
        gspid=gspid, k=float(k), gpid=gpid, gpidgs=control.feedback(gpid * gs, 1),
    )


# --------------------------------------------------------------------- time plots
@dataclass(frozen=True)
class Curve:
    """A step or impulse plot over the listings' span ``[0, t_end]``."""

    kind: str
    t: np.ndarray
    y: np.ndarray

    @property
    def y_end(self) -> float:
        return float(self.y[-1])

    @property
    def diverges(self) -> bool:
        """The curve runs away: at ``t_end`` it is over ten times as large as at ``t_end / 2``
        and still growing."""
        half = float(self.y[len(self.y) // 2])
        tail = np.abs(self.y[-10:])
        return bool(abs(self.y_end) > 10.0 * abs(half) and np.all(np.diff(tail) > 0))

    @property
    def rises(self) -> bool:
        """The curve ends above where it starts (the quantity plotted increases)."""
        return bool(self.y_end > float(self.y[0]))

    def time_beyond(self, level: float) -> float:
        """First time the curve passes ``level`` (moving away from 0), ``inf`` if never."""
        lvl = validators.real("level", level)
        hit = np.nonzero(self.y <= lvl)[0] if lvl < 0 else np.nonzero(self.y >= lvl)[0]
        return float(self.t[hit[0]]) if hit.size else math.inf


def curve(sys: control.TransferFunction, kind: str = "step", t_end: float = PLOT_SPAN,
          samples: int = 2001) -> Curve:
    """``step(sys)`` or ``impulse(sys)`` over ``[0, t_end]``, as the listings plot them."""
    if kind not in ("step", "impulse"):
        raise ValueError(f"kind must be 'step' or 'impulse', got {kind!r}")
    t_end = validators.real("t_end", t_end)
    if t_end <= 0:
        raise ValueError(f"t_end must be > 0 s, got {t_end}")
    if not isinstance(samples, int) or samples < 20:
        raise ValueError(f"samples must be an integer >= 20, got {samples!r}")
    t = np.linspace(0.0, t_end, samples)
    response = control.step_response(sys, t) if kind == "step" else control.impulse_response(sys, t)
    return Curve(kind, t, np.asarray(response.outputs, dtype=float).ravel())


# --------------------------------------------------------------------- loci
def roots_at_gains(sys: control.TransferFunction, gains: np.ndarray | None = None) -> np.ndarray:
    """What ``rlocus(sys)`` draws: the roots of ``den + k num`` at each gain (rows), by
    ``control.root_locus_map``."""
    g = LOCUS_GAINS if gains is None else np.asarray(gains, dtype=float)
    if g.ndim != 1 or g.size == 0:
        raise ValueError("gains must be a non-empty 1-D array")
    if not np.all(np.isfinite(g)) or np.any(g < 0):
        raise ValueError("gains must be finite and >= 0 (rlocus draws k >= 0)")
    return np.asarray(control.root_locus_map(sys, g).loci)


@dataclass(frozen=True)
class LocusSummary:
    """A plotted locus in numbers: where it starts and how far right it reaches."""

    start: tuple[complex, ...]          # the roots at k = 0, sorted by real part, largest first
    rightmost: float                    # largest real part over every gain sampled
    least_rightmost: float              # over the gains, the smallest "largest real part"

    @property
    def always_unstable(self) -> bool:
        """A branch stays in the right half-plane at every gain sampled."""
        return self.least_rightmost > 0.0

    @property
    def never_unstable(self) -> bool:
        """No branch enters the right half-plane at any gain sampled."""
        return self.rightmost < 0.0


def locus_summary(sys: control.TransferFunction, *, drop_origin: bool = False) -> LocusSummary:
    """Summary of ``rlocus(sys)`` over :data:`LOCUS_GAINS`. ``drop_origin`` leaves out a branch
    that sits at ``s = 0`` at every gain (a pole at the origin that a zero there cancels)."""
    loci = roots_at_gains(sys)
    if drop_origin:
        kept = [row[np.abs(row) >= 1e-9] for row in loci]
        dropped = {loci.shape[1] - row.size for row in kept}
        if len(dropped) != 1 or 0 in dropped or kept[0].size == 0:
            raise ValueError("drop_origin: the locus has no root that stays at s = 0 at every gain")
        loci = np.vstack(kept)
    real = loci.real.max(axis=1)
    start = tuple(sorted((complex(r) for r in loci[0]), key=lambda c: (-c.real, -c.imag)))
    return LocusSummary(start=start, rightmost=float(real.max()), least_rightmost=float(real.min()))


def plotted_locus_gain(sys: control.TransferFunction, point: complex) -> float:
    """The gain ``k`` at which ``rlocus(sys)`` passes through ``point`` (``-1/sys(point)``), or
    ``nan`` if no real gain of either sign puts a root there. ``rlocus`` draws ``k >= 0``."""
    try:
        return float(rl.locus_gain(sys, complex(point)))
    except ValueError:
        return math.nan


def on_plotted_locus(sys: control.TransferFunction, point: complex) -> bool:
    """Whether the curve ``rlocus(sys)`` draws (gains ``k >= 0``) passes through ``point``."""
    k = plotted_locus_gain(sys, point)
    return bool(math.isfinite(k) and k >= 0.0)


def circle_fit(points: np.ndarray) -> tuple[float, float, float]:
    """Centre (on the real axis), radius and largest relative deviation of complex ``points``
    from the circle through them (least squares on ``|p - c|^2 = r^2``)."""
    p = np.asarray(points, dtype=complex).ravel()
    if p.size < 3:
        raise ValueError("points must hold at least three complex roots to fit a circle")
    # |p|^2 - 2 c Re(p) + c^2 - r^2 = 0  ->  linear in (c, c^2 - r^2)
    A = np.column_stack([2.0 * p.real, -np.ones(p.size)])
    b = np.abs(p) ** 2
    (c, q), *_ = np.linalg.lstsq(A, b, rcond=None)
    r = math.sqrt(max(c * c - q, 0.0))
    dev = float(np.max(np.abs(np.abs(p - c) - r)) / r) if r > 0 else math.inf
    return float(c), r, dev


def complex_branch(sys: control.TransferFunction) -> np.ndarray:
    """The upper-half-plane roots of ``rlocus(sys)`` over :data:`LOCUS_GAINS` (the complex arc)."""
    loci = roots_at_gains(sys).ravel()
    return loci[loci.imag > 1e-6]


def pole_zero_pairs_at_origin(sys: control.TransferFunction, tol: float = 1e-9) -> int:
    """How many poles at ``s = 0`` a zero at ``s = 0`` cancels in ``sys`` (MATLAB keeps both)."""
    poles = np.asarray(control.poles(sys))
    zeros = np.asarray(control.zeros(sys))
    return int(min(np.sum(np.abs(poles) < tol), np.sum(np.abs(zeros) < tol)))


def pole_line_overshoot(design_pole: complex) -> float:
    """Overshoot (%) of the pole pair on Apêndice VI's red line through ``design_pole``:
    the line ``y = tan(acos(csi)) x`` has slope ``sqrt(1 - csi^2)/csi``."""
    p = complex(design_pole)
    if not (p.real < 0 and p.imag > 0):
        raise ValueError(f"design_pole must be in the upper left half-plane, got {p}")
    return specs.overshoot_from_damping(-p.real / abs(p))


def red_line_height(design_pole: complex, overshoot_pct: float) -> float:
    """Apêndice VI's red line ``y = tan(acos(csi)) x`` at ``x = -Re(design_pole)``."""
    zeta = specs.damping_ratio(overshoot_pct)
    return math.tan(math.acos(zeta)) * -complex(design_pole).real


def feedback_unity(sys: control.TransferFunction) -> control.TransferFunction:
    """MATLAB's ``feedback(sys, 1)``: unity negative feedback, nothing cancelled."""
    return control.feedback(sys, 1)


def zeros_of(sys: control.TransferFunction) -> np.ndarray:
    """The zeros of ``sys`` (MATLAB's ``zero``), common factors included."""
    return np.asarray(control.zeros(sys))


def nonzero_roots(roots: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """``roots`` without those at ``s = 0`` (within ``tol``)."""
    r = np.asarray(roots, dtype=complex)
    return r[np.abs(r) >= tol]


def same_curve(a: Curve, b: Curve, rel: float = 1e-6) -> bool:
    """Whether two plots show the same curve: equal times, values within ``rel`` of the larger."""
    if a.t.shape != b.t.shape or not np.allclose(a.t, b.t):
        return False
    scale = max(float(np.max(np.abs(a.y))), float(np.max(np.abs(b.y))), 1e-300)
    return bool(np.max(np.abs(a.y - b.y)) <= rel * scale)


def fig31_departure() -> float:
    """How far Fig. 31's plotted locus departs from Fig. 28's, as a fraction of ``|P_d|``: the larger
    of the distance between their starting points (the origin's fixed branch left out) and the
    distance between their closed-loop poles at the design gains (``K_PD`` for Fig. 28's PD, ``K``
    for Fig. 31's PI-PD: Fig. 28's poles there are ``P_d``)."""
    L = listing()
    start28 = np.array(locus_summary(feedback_unity(L.gspd)).start)
    start31 = np.array(locus_summary(feedback_unity(L.gspid), drop_origin=True).start)
    if start28.size != start31.size:
        raise ValueError("the two loci must have the same number of branches once the origin's is dropped")
    at_gain = nonzero_roots(roots_at_gains(L.gspid, np.array([L.k]))[0])
    design = np.array([L.design_pole, L.design_pole.conjugate()])
    moved = max(float(np.min(np.abs(design - r))) for r in at_gain)
    start = float(np.max(np.abs(np.sort_complex(start28) - np.sort_complex(start31))))
    return max(start, moved) / abs(L.design_pole)
