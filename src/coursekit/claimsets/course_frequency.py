"""The course's own statements (source ``course2026``) of chapter 10's frequency-domain foundations (sensitivity functions, Bode's integral, the crossover window).

Same contract as :mod:`coursekit.claimsets.course`: each number, word or law the chapter states
about a result is a claim recomputed independently of the code that produced what the page shows.

* ``course.ch10.sensitivity.<design>``: the peaks of ``|S|``, ``|T|``, ``|PS|`` and of ``|CS|`` above
  ``2 p`` (the page: the formulas on the loop's frequency response); recomputed from the closed
  loops python-control forms (``control.feedback``; the LQR's from its state-space closed loop) on
  another grid.
* ``course.ch10.sensitivity_lags.<design>``: the peak of ``|S|`` with the gyro's filter and the hold's
  lag; recomputed from the closed loop python-control forms without ``minreal``
  (the LQR's: the state-space loop with the two filter states and the lag's state).
* ``course.ch10.bode_integral.<design>`` and ``..._lags.<design>``: the integral of ``ln|S|``
  (numerical quadrature); recomputed as its right-hand side, ``pi`` times the unstable pole less
  ``(pi/2) lim s L`` for relative degree 1 (from the transfer function's coefficients), and ``pi``
  times the state-space model's unstable eigenvalue for the loops with the lags (relative degree >= 2).
* ``course.ch10.waterbed.redesign``: the two areas of ``ln|S|`` (trapezoids); recomputed by adaptive quadrature.
* ``course.ch10.window.thesis_pid``: the thesis's PID is unstable at every gain (no crossover helps).
* ``course.ch10.window``: ``[2 p, 1 rad / tau]``; recomputed from the state-space model's
  eigenvalue and from the phase slope of the zero-order hold and of the gyro's filter at low frequency.
* ``course.ch10.window.<design>``: where the design's crossover sits ("inside"); recomputed with
  ``control.stability_margins``' crossover against the recomputed window.
"""

from __future__ import annotations

import math

import control
import numpy as np

from coursekit.claims import Claim, Tolerance

_COURSE = "course2026"
_SENS, _BODE, _WINDOW = ("Chapter 10, sec-bal-sensitivity", "Chapter 10, sec-bal-waterbed",
                         "Chapter 10, sec-bal-window")
_KEYS = {"root-locus redesign": "redesign", "firmware gains": "firmware", "LQR": "lqr"}


def _state_space_pole() -> float:
    from coursekit.models import twip_statespace

    return float(max(np.linalg.eigvals(twip_statespace.state_space().A).real))


def _grid() -> np.ndarray:
    return np.geomspace(1e-2, 1e4, 40001)


def _mag(sys: object, w: np.ndarray) -> np.ndarray:
    return np.abs(np.asarray(control.frequency_response(sys, w).complex).reshape(-1))


def _lqr_closed(lags: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(A_cl, B_d, C_tilt, K)`` of the continuous LQR loop; ``lags``: with two filter states on the tilt
    and its rate and a first-order state for the hold (input disturbance enters at the plant)."""
    from coursekit.studies import balancing_frequency as bf
    from coursekit.studies import balancing_lqr as bq

    d = bq.lqr_design(discrete=False)
    A, B, K = np.asarray(d.sys.A), np.asarray(d.sys.B), np.asarray(d.K).reshape(-1)
    if not lags:
        return A - B @ K[None, :], B, np.eye(4)[:1], K
    tg, th = bf.GYRO_DELAY, bf.HOLD_DELAY
    Acl = np.zeros((7, 7))
    Acl[:4, :4] = A
    Acl[:4, 6] = B[:, 0]
    Acl[4, 0], Acl[4, 4], Acl[5, 1], Acl[5, 5] = 1 / tg, -1 / tg, 1 / tg, -1 / tg
    Acl[6, [4, 5, 2, 3]] = -K / th
    Acl[6, 6] = -1 / th
    Bd = np.zeros((7, 1))
    Bd[:4, 0] = B[:, 0]
    return Acl, Bd, np.eye(7)[:1], K


def recomputed_peaks(design: str) -> list[float]:
    """``[max |S|, max |T|, max |PS|, max |CS| at or above the crossover]`` from python-control's closed loops."""
    from coursekit.studies import balancing as bl
    from coursekit.studies import balancing_frequency as bf

    w = _grid()
    G = bl.plant()
    if design == "LQR":
        Acl, Bd, Ct, K = _lqr_closed(False)
        L = bf.loop(design)
        S = _mag(control.feedback(1, L), w)
        # tilt per wheel-acceleration disturbance, times s: per wheel-rate disturbance
        PS = _mag(control.ss(Acl, Bd, Ct, 0), w) * w
        CS = abs(K[0]) * S / w
        T = _mag(control.feedback(L, 1), w)
    else:
        C = bf.controller(design)
        S = _mag(control.feedback(1, C * G), w)
        T = _mag(control.feedback(C * G, 1), w)
        PS = _mag(control.feedback(G, C), w)
        CS = _mag(control.feedback(C, G), w)
        L = C * G
    band = w >= 2.0 * _state_space_pole()                          # the noise band, above 2 p
    return [float(np.max(S)), float(np.max(T)), float(np.max(PS)), float(np.max(CS[band]))]


def recomputed_peak_with_lags(design: str) -> float:
    from coursekit.studies import balancing as bl
    from coursekit.studies import balancing_frequency as bf

    w = _grid()
    if design == "LQR":
        Acl, Bd, Ct, K = _lqr_closed(True)
        # S at the plant input: what reaches the plant (the lagged command plus the disturbance) per disturbance
        ret = control.ss(Acl, Bd, np.eye(7)[6:7], 1.0)
        return float(np.max(_mag(ret, w)))
    s = control.tf("s")
    L = bf.controller(design) * bl.plant() / ((bf.GYRO_DELAY * s + 1) * (bf.HOLD_DELAY * s + 1))
    return float(np.max(_mag(control.feedback(1, L), w)))


def _relative_degree_one_rhs(design: str) -> float:
    from coursekit.studies import balancing_frequency as bf

    L = bf.loop(design)
    num, den = np.trim_zeros(np.asarray(L.num[0][0], float), "f"), np.asarray(L.den[0][0], float)
    assert len(den) - len(num) == 1
    return math.pi * _state_space_pole() - math.pi / 2 * num[0] / den[0]


def recomputed_window() -> list[float]:
    from coursekit.studies import balancing_frequency as bf

    w = 1e-3
    T = bf.SAMPLE_TIME
    zoh = (1 - np.exp(-1j * w * T)) / (1j * w * T)
    lag = complex(control.frequency_response(control.tf([1.0], [bf.GYRO_DELAY, 1.0]), [w]).complex.reshape(-1)[0])
    tau = -(np.angle(zoh) + np.angle(lag)) / w
    return [2.0 * _state_space_pole(), 1.0 / float(tau)]


def recomputed_where(design: str) -> str:
    from coursekit.studies import balancing_frequency as bf

    low, high = recomputed_window()
    wc = float(np.atleast_1d(control.stability_margins(bf.loop(design))[4])[0])
    return "below" if wc < low else ("above" if wc > high else "inside")


def recomputed_waterbed(design: str) -> list[float]:
    """``[-(area of ln|S| below 0), area above 0]`` of the loop with the lags, up to 1e4 rad/s, by adaptive
    quadrature on log-spaced pieces (the page: trapezoids on a dense grid)."""
    from scipy import integrate

    from coursekit.studies import balancing_frequency as bf

    L = bf.loop_with_lags(design)

    def ln_s(w: float) -> float:
        return float(-np.log(np.abs(1.0 + complex(L(1j * w)))))

    edges = np.geomspace(1e-6, 1e4, 81)
    neg = sum(integrate.quad(lambda w: min(ln_s(w), 0.0), a, b, limit=200)[0] for a, b in zip(edges[:-1], edges[1:]))
    pos = sum(integrate.quad(lambda w: max(ln_s(w), 0.0), a, b, limit=200)[0] for a, b in zip(edges[:-1], edges[1:]))
    return [-neg, pos]


def thesis_pid_unstable_at_every_gain() -> bool:
    """Whether the thesis's PID loop (the pair at s = 0 cancelled) keeps a right-half-plane pole at every gain factor."""
    from coursekit.studies import balancing as bl

    L = bl.reduced_loop("thesis PID")
    return all(np.any(np.real(control.poles(control.feedback(k * L, 1))) > 0)
               for k in np.geomspace(1e-3, 1e3, 61))


def claims() -> list[Claim]:
    from coursekit.studies import balancing_frequency as bf

    out: list[Claim] = []
    for design, key in _KEYS.items():
        out.append(Claim(
            id=f"course.ch10.sensitivity.{key}", source=_COURSE, where=_SENS,
            quantity=f"peaks of |S|, |T|, |PS| (rad per rad/s) and of |CS| above 2 p ((rad/s) per rad) "
                     f"of the {design}'s continuous loop",
            published=bf.sensitivities(design).peaks, unit="",
            recompute=lambda d=design: recomputed_peaks(d), tolerance=Tolerance(rel=2e-3),
            verdict="reproduced",
            note="The formulas on the loop's frequency response give the peaks python-control's closed loops "
                 "(feedback) give; |CS| is taken above 2 p, the noise band, as it grows without bound at w -> 0 for "
                 "the PIDs (the integrator: the drift)."))
        out.append(Claim(
            id=f"course.ch10.sensitivity_lags.{key}", source=_COURSE, where=_SENS,
            quantity=f"peak of |S| of the {design}'s loop with the gyro's 13.4 ms filter and the hold's 2.5 ms lag",
            published=round(bf.sensitivities(design, True).peak_s, 6), unit="",
            recompute=lambda d=design: recomputed_peak_with_lags(d), tolerance=Tolerance(rel=2e-3),
            verdict="reproduced",
            note="The lags make the loop roll off faster than 1/w, so |S| must rise above 1 somewhere (Bode's "
                 "integral); recomputed on the closed loop formed without cancelling anything."))
        out.append(Claim(
            id=f"course.ch10.bode_integral.{key}", source=_COURSE, where=_BODE,
            quantity=f"integral of ln|S(jw)| over w > 0 of the {design}'s continuous loop (relative degree 1)",
            published=round(bf.bode_integral(bf.loop(design)), 4), unit="rad/s",
            recompute=lambda d=design: _relative_degree_one_rhs(d), tolerance=Tolerance(abs=1e-3),
            verdict="reproduced",
            note="Quadrature agrees with pi p - (pi/2) lim s L(s), the relative-degree-1 form of Bode's integral."))
        out.append(Claim(
            id=f"course.ch10.bode_integral_lags.{key}", source=_COURSE, where=_BODE,
            quantity=f"integral of ln|S(jw)| over w > 0 of the {design}'s loop with the two lags",
            published=round(bf.bode_integral(bf.loop_with_lags(design)), 4), unit="rad/s",
            recompute=lambda: math.pi * _state_space_pole(), tolerance=Tolerance(abs=1e-3),
            verdict="reproduced",
            note="With relative degree >= 2 the integral is pi times the unstable pole, whatever the controller: "
                 "the area of |S| < 1 is paid back above 1."))
        out.append(Claim(
            id=f"course.ch10.window.{key}", source=_COURSE, where=_WINDOW,
            quantity=f"where the {design}'s continuous crossover sits in the window [2 p, 1 rad / tau]",
            published=bf.crossover_window().where(bf.crossovers()[design]), unit="",
            recompute=lambda d=design: recomputed_where(d), compare=lambda p, r: p == r,
            verdict="reproduced",
            note="python-control's gain crossover against the window recomputed from the state-space pole and "
                 "the delays' phase slopes."))
    reduction, amplification = bf.waterbed_areas(bf.loop_with_lags("root-locus redesign"))
    out.append(Claim(
        id="course.ch10.waterbed.redesign", source=_COURSE, where=_BODE,
        quantity="areas of ln|S| below and above 0 of the root-locus redesign's loop with the two lags, to 1e4 rad/s",
        published=[round(-reduction, 4), round(amplification, 4)], unit="rad/s",
        recompute=lambda: recomputed_waterbed("root-locus redesign"), tolerance=Tolerance(abs=5e-3),
        verdict="reproduced",
        note="The amplification outweighs the reduction by pi p (less the tail beyond 1e4 rad/s): the waterbed."))
    out.append(Claim(
        id="course.ch10.window.thesis_pid", source=_COURSE, where=_WINDOW,
        quantity="the thesis's PID on the course's plant, its loop gain scaled by any factor from 1e-3 to 1e3",
        published="unstable at every gain", unit="",
        recompute=thesis_pid_unstable_at_every_gain, compare=lambda _p, r: r is True,
        verdict="reproduced",
        note="With the wrong sign the closed loop's constant term -a + k K b z_1 z_2 stays negative for every "
             "k > 0, so no crossover makes the loop stable; checked on the closed-loop poles."))
    win = bf.crossover_window()
    out.append(Claim(
        id="course.ch10.window", source=_COURSE, where=_WINDOW,
        quantity="the crossover window: 2 p (the unstable pole) and 1 rad over the loop's delay "
                 "(the hold's half period and the gyro filter's 13.4 ms)",
        published=[round(win.low, 6), round(win.high, 6)], unit="rad/s",
        recompute=recomputed_window, tolerance=Tolerance(rel=1e-5),
        verdict="reproduced",
        note="The lower edge from the state-space model's eigenvalue, the upper from the phase slopes of the "
             "exact zero-order hold and of the filter at low frequency."))
    return out
