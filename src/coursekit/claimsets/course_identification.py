"""The course's own statements (source ``course2026``) of chapter 1's identification lab (swing test, logarithmic decrement).

Same contract as :mod:`coursekit.claimsets.course`: each number, word or law the chapter states
about a result is a claim recomputed independently of the code that produced what the page shows.

What the page shows comes from :mod:`coursekit.studies.identification` (zero crossings, peaks
refined by parabolas, the logarithmic decrement). The recomputations use other methods:

* a least-squares fit (SciPy's ``curve_fit``) of a damped oscillation to every sample of each
  noisy record: ``A e^(-s t) cos(w t + phi) + offset`` for the gyro's swing, the step response
  ``y_f (1 - e^(-s t)(cos w t + (s/w) sin w t))`` for the propeller; ``omega_n^2 = w^2 + s^2``,
  ``zeta = s / omega_n``;
* the damping ratio the stated bearing friction gives, ``b / (2 sqrt(J_a m_p g l))``;
* the exact period of a pendulum swinging through ``theta_0``, ``T_0 (2/pi) K(sin^2(theta_0/2))``
  (SciPy's complete elliptic integral), averaged over the decaying amplitudes of the record;
* the analytic derivative of ``J_p`` with respect to ``l``;
* a spread is recomputed on twenty fresh noise seeds (a spread of twenty samples is itself
  uncertain by about a sixth, hence the tolerance).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from scipy.optimize import curve_fit
from scipy.special import ellipk

from coursekit.claims import Claim, Tolerance
from coursekit.params import TwoWheeledPendulumParams
from coursekit.sources import teles2019
from coursekit.studies import identification as idn

_COURSE = "course2026"
_SWING = "Chapter 1, sec-plants-identification (swing test)"
_STEP = "Chapter 1, sec-plants-identification (propeller step)"
#: Fresh seeds for the spreads: not those the page uses.
FRESH_SEEDS = tuple(range(100, 120))


# ---------------------------------------------------------------- independent fits
def _swing_model(t: np.ndarray, A: float, s: float, w: float, ph: float, o: float) -> np.ndarray:
    return A * np.exp(-s * t) * np.cos(w * t + ph) + o


@lru_cache(maxsize=4)
def swing_fits(chassis_inertia: str = "uniform-rectangle", seeds: tuple[int, ...] = idn.SEEDS
               ) -> np.ndarray:
    """Per seed ``(J_p, zeta, damped period)`` from a least-squares fit of the whole gyro record."""
    p = TwoWheeledPendulumParams(chassis_inertia=chassis_inertia)  # type: ignore[arg-type]
    t, _, rate = idn.swing_trajectory(p)
    w0 = math.sqrt(p.m_p * p.g * p.l / p.J_about_axle)
    out = []
    for seed in seeds:
        y = idn.gyro_record(t, rate, seed=seed, g=p.g)
        (A, s, w, ph, o), _ = curve_fit(_swing_model, t, y, p0=[float(np.max(y)), 0.1, w0, 0.0, 0.0])
        wn2 = w * w + s * s
        out.append((p.m_p * p.g * p.l / wn2 - p.m_p * p.l**2, s / math.sqrt(wn2), 2.0 * math.pi / w))
    return np.array(out)


def _step_model(t: np.ndarray, yf: float, s: float, w: float) -> np.ndarray:
    return yf * (1.0 - np.exp(-s * t) * (np.cos(w * t) + s / w * np.sin(w * t)))


@lru_cache(maxsize=4)
def step_fits(seeds: tuple[int, ...] = idn.SEEDS) -> dict[str, np.ndarray]:
    """Per seed ``zeta, omega_n, J, c, K`` from a least-squares fit of the whole step record."""
    q = idn.step_lab().truth
    rows = []
    for seed in seeds:
        t, y = idn.step_record(q, seed=seed)
        (yf, s, w), _ = curve_fit(_step_model, t, y, p0=[float(np.mean(y[-50:])), 0.3, 3.0])
        wn = math.hypot(w, s)
        J = q.m * q.g * q.L / wn**2
        rows.append((s / wn, wn, J, 2.0 * s * J, q.m * q.g * q.L * yf / idn.STEP_VOLTS))
    a = np.array(rows)
    return {name: a[:, i] for i, name in enumerate(("zeta", "omega_n", "J", "c", "K"))}


@lru_cache(maxsize=2)
def _fresh_step_lab() -> idn.StepLab:
    return idn.step_lab(FRESH_SEEDS)


@lru_cache(maxsize=2)
def _fresh_swing_lab() -> idn.SwingLab:
    return idn.swing_lab(seeds=FRESH_SEEDS)


# ---------------------------------------------------------------- other recomputations
def release_bias_elliptic(lab: idn.SwingLab | None = None) -> float:
    """``J_p`` estimate minus the true ``J_p`` (kg m^2) that a swing from ``release_deg`` gives, from
    the exact pendulum period averaged over the cycles of the record (amplitude decaying as
    ``e^(-zeta omega_n t)``)."""
    lab = lab or idn.swing_lab()
    p = lab.truth
    wn = math.sqrt(p.m_p * p.g * p.l / p.J_about_axle)
    T0 = 2.0 * math.pi / wn
    cycles = int((lab.t[-1] - 0.0) / T0) - 1
    t_mid = (np.arange(cycles) + 0.5) * T0
    amplitude = math.radians(lab.release_deg) * np.exp(-lab.true_zeta * wn * t_mid)
    periods = T0 * (2.0 / math.pi) * ellipk(np.sin(amplitude / 2.0) ** 2)
    T = float(np.mean(periods))
    return p.m_p * p.g * p.l * (T**2 - T0**2) / (4.0 * math.pi**2)


def l_shift_analytic(lab: idn.SwingLab | None = None, dl: float = idn.L_HALF_DIGIT) -> float:
    """``J_p(l + dl) - J_p(l) = m_p (g T_0^2 / (4 pi^2) - 2 l) dl - m_p dl^2``: the derivative's term
    and the curvature's (not small here: the two terms of ``dJ_p/dl`` nearly cancel)."""
    lab = lab or idn.swing_lab()
    p = lab.truth
    T0 = lab.mean("period") * math.sqrt(1.0 - lab.mean("zeta") ** 2)
    return p.m_p * (p.g * T0**2 / (4.0 * math.pi**2) - 2.0 * p.l) * dl - p.m_p * dl**2


def formulas_apart() -> str:
    """``"apart"`` if the fits of the swings of the two chassis formulas give estimates that do not
    overlap (every one from the rectangle below every one from Eq. (62) as printed)."""
    rect = swing_fits("uniform-rectangle")[:, 0]
    printed = swing_fits("eq62-as-printed")[:, 0]
    return "apart" if float(np.max(rect)) < float(np.min(printed)) else "overlap"


def printed_c_position() -> str:
    """Where the report's printed ``c`` lies against the peaks' estimate on fresh seeds."""
    lab = _fresh_step_lab()
    inside = abs(teles2019.SECTION_3_1_FRICTION.value - lab.mean("c")) < lab.std("c")
    return "within one spread" if inside else "outside one spread"


def fit_scatters_less() -> str:
    """``"less"`` if the fits scatter less than the peaks, for zeta and c."""
    lab, fits = idn.step_lab(), step_fits()
    less = all(float(np.std(fits[n], ddof=1)) < lab.std(n) for n in ("zeta", "c"))
    return "less" if less else "not less"


# ---------------------------------------------------------------- the claims
def _number(name: str, where: str, quantity: str, published: float, unit: str, recompute, rel: float,
            note: str) -> Claim:
    return Claim(id=f"course.ch1.{name}", source=_COURSE, where=where, quantity=quantity,
                 published=published, unit=unit, recompute=recompute, tolerance=Tolerance(rel=rel),
                 verdict="reproduced", note=note)


def _word(name: str, where: str, quantity: str, published: str, recompute, note: str) -> Claim:
    return Claim(id=f"course.ch1.{name}", source=_COURSE, where=where, quantity=quantity,
                 published=published, unit="", recompute=recompute, compare=lambda p, r: p == r,
                 verdict="reproduced", note=note)


def claims() -> list[Claim]:
    swing, step = idn.swing_lab(), idn.step_lab()
    fits = step_fits
    out = [
        _number("swing.j_p_mean", _SWING, "J_p recovered from the noisy swing (mean over seeds)",
                round(swing.mean("J_p"), 9), "kg m^2",
                lambda: float(np.mean(swing_fits()[:, 0])), 2e-3,
                "Zero crossings and decrement against a least-squares fit of every sample; both carry "
                "the large release's lengthening of the period."),
        _number("swing.period", _SWING, "damped period of the swing from the rising zero crossings (mean)",
                round(swing.mean("period"), 6), "s", lambda: float(np.mean(swing_fits()[:, 2])), 1e-3,
                "Zero crossings against the frequency of a least-squares fit of every sample."),
        _number("swing.j_p_spread", _SWING, "spread (standard deviation) of J_p over the seeds",
                round(swing.std("J_p"), 12), "kg m^2", lambda: _fresh_swing_lab().std("J_p"), 0.5,
                "The same method on twenty fresh noise seeds."),
        _number("swing.zeta", _SWING, "damping ratio recovered from the swing's decrement",
                round(swing.mean("zeta"), 6), "",
                lambda: swing.true_zeta, 1e-2,
                "Against the damping ratio of the stated bearing friction, b / (2 sqrt(J_a m_p g l))."),
        _number("swing.release_bias", _SWING, "J_p of the noiseless record minus the true J_p (the release)",
                round(swing.noiseless.J_p - swing.J_p_true, 10), "kg m^2",
                lambda: release_bias_elliptic(swing), 0.15,
                "The exact pendulum period (complete elliptic integral) averaged over the record's decaying "
                "amplitudes, against the study's estimate on the record without noise."),
        _number("swing.l_shift", _SWING, "change of the J_p estimate for l half a millimetre longer",
                round(swing.J_p_shift_with_l(), 10), "kg m^2", lambda: l_shift_analytic(swing), 1e-2,
                "The estimate redone with a longer l, against the expanded difference m_p (g T_0^2/(4 pi^2) - 2 l) dl - m_p dl^2."),
        _word("swing.formulas_apart", _SWING,
              "the swings of the two chassis formulas give estimates that do not overlap",
              "apart", formulas_apart,
              "Least-squares fits of both chassis's noisy swings: every estimate of one below every "
              "estimate of the other."),
    ]
    for name, rel, unit in (("zeta", 0.03, ""), ("omega_n", 0.01, "rad/s"), ("J", 0.02, "kg m^2"),
                            ("c", 0.05, "N m s/rad"), ("K", 0.005, "N m/V")):
        out.append(_number(f"step.{name.lower()}_mean", _STEP, f"{name} recovered from the noisy step (mean over seeds)",
                           round(step.mean(name), 8), unit,
                           lambda n=name: float(np.mean(fits()[n])), rel,
                           "Three peaks of the ringing against a least-squares fit of every sample; the "
                           "tolerance is about three times the peaks' spread of the mean."))
    out += [
        _number("step.zeta_first_peak", _STEP, "zeta from the first peak alone (mean over seeds)",
                round(step.mean("zeta_first_peak"), 6), "", lambda: float(np.mean(fits()["zeta"])), 0.03,
                "The first peak's height over the final value, as half a period of decay, against the fit."),
        _number("step.first_peak_fraction", _STEP, "how far the first peak passes the final value, "
                "as a fraction of it (mean)", round(step.mean("first_peak_fraction"), 6), "",
                lambda: float(np.mean(np.exp(-math.pi * fits()["zeta"] / np.sqrt(1.0 - fits()["zeta"] ** 2)))),
                0.02, "The peak's height read off the record against exp(-pi zeta / sqrt(1 - zeta^2)) "
                "with the fit's zeta."),
        *[_number(f"step.{name.lower()}_spread", _STEP, f"spread of {name} over the seeds (three peaks)",
                  round(step.std(name), 9), unit, lambda n=name: _fresh_step_lab().std(n), 0.5,
                  "The same method on twenty fresh noise seeds.")
          for name, unit in (("zeta", ""), ("omega_n", "rad/s"), ("J", "kg m^2"), ("c", "N m s/rad"))],
        _word("step.printed_c", _STEP, "the report's printed c against the peaks' estimate",
              "within one spread", printed_c_position,
              "On fresh seeds: the printed 0.00349 is closer to the mean estimate than one standard deviation."),
        _word("step.fit_scatters_less", _STEP, "a fit of every sample scatters less than three peaks",
              "less", fit_scatters_less,
              "The fits' standard deviations of zeta and c against the peaks' ones, same seeds."),
    ]
    return out
