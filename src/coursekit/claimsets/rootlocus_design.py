"""Claims of the root-locus PID design: cintra2021 Section 5.3 (Eqs. (66)-(89)) and its scripts.

teles2019's rltool PID (Sections 3.4 and 4.1) prints no gains; its claims
(``prop.s34.gains``, ``prop.s41.*``: not checkable, except that the reported
5.7 % and 2.98 s are inside the report's margins) are in
:mod:`coursekit.claimsets.propeller`.

**The plant the procedure is checked on.** Every number of Section 5.3 is
recomputed on the thesis's own plant, ``ROBOT.transfer_function("published")``: Eq. (64) at
full precision (``-0.840064 s / (s^2 - 91.4248)``), the ``gs`` that the thesis's
MATLAB script builds from Table 3 (Apêndice II) and feeds to the design
(Apêndices IV and X). The printed digits come from that full-precision chain:
for example ``z_c`` is 5.32774 with it, but 5.32750 from the printed Eq. (74)
inputs, and ``K_PD`` is 1.78464 with it but 1.78455 from the printed Eq. (77)
inputs; the thesis prints 5.3277 and 1.7846.

**Independence.** Each value is recomputed from the specifications (OS = 10 %,
Ts = 0.5 s) with :mod:`coursekit.design` (the angle and magnitude conditions,
zero placement, PID expansion, the closed loop), never from the thesis's
intermediate numbers, except where the step under test is the thesis's own
arithmetic on its printed numbers (Eq. (67)'s formula, Eq. (85)'s zero).
The tests recompute the key numbers again by hand formulas.

**Tolerance rule.** Half a unit in the last printed place, plus the first-order
effect of rounding the printed inputs that the equation shows (each is itself
uncertain by half a unit in its last place). A number computed correctly from
the thesis's own rounded numbers is therefore ``reproduced``: Eq. (72)'s
103.758 is exactly 148.14 + 81.858 - 126.24, while full precision gives 103.757.

**What is separate.** The requirements of Section 5.3 are checked on the
continuous closed loop (Eq. (89)) with :mod:`coursekit.metrics`. What the
thesis's printed controller does on the course's corrected plant is in the
claims whose ids end in ``.corrected``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import control
import numpy as np

from coursekit import metrics
from coursekit.claims import Claim, Tolerance
from coursekit.design import rootlocus as rl
from coursekit.design import specs
from coursekit.plants import ROBOT

#: Section 5.3's requirements.
OVERSHOOT_PCT = 10.0
SETTLING_TIME = 0.5
SS_ERROR_MAX = 0.02
#: The PI zero the thesis chose (Eq. (80)).
PI_ZERO = 0.1
#: The controller as printed, Eqs. (86)-(88).
PRINTED_GAINS = (9.7289, 0.9549, 1.7924)

_CINTRA = "cintra2021"


# ---------------------------------------------------------------- tolerance rule
def _half_unit(text: str) -> float:
    """Half a unit in the last place of a printed decimal (``"10.915"`` -> 0.0005)."""
    decimals = len(text.split(".")[1]) if "." in text else 0
    return 0.5 * 10.0 ** (-decimals)


def _tol(printed: str, f: Callable[..., Any] | None = None, **inputs: str) -> Tolerance:
    """The tolerance rule of the module docstring.

    ``f(**inputs)`` is the equation as printed, evaluated at the printed inputs
    (given as the printed text); its sensitivity to each input times that
    input's half unit is added (central differences, first order).
    """
    tol = _half_unit(printed)
    if f is not None:
        x = {k: float(v) for k, v in inputs.items()}
        for k, v in inputs.items():
            h = _half_unit(v)
            up, dn = dict(x), dict(x)
            up[k] += h
            dn[k] -= h
            tol += abs(complex(f(**up)) - complex(f(**dn))) / 2.0
    return Tolerance(abs=tol)


@lru_cache(maxsize=None)
def _plant(version: str) -> control.TransferFunction:
    """``ROBOT.transfer_function(version)``, built once (it goes through SymPy)."""
    return ROBOT.transfer_function(version)


# ---------------------------------------------------------------- the design, recomputed
@dataclass(frozen=True)
class _Design:
    zeta: float
    wn: float
    pd: complex
    pole_angles: tuple[float, ...]   # from +9.56, then -9.56
    zero_angle: float                # from the zero at the origin
    theta_z: float
    zc: float
    k_pd: float
    pi_zero_from_angle: float
    pi_deficiency: float             # angle still missing at Pd after the PI (deg)
    k_pi: float
    gains: tuple[float, float, float]
    closed_loop: control.TransferFunction
    closed_loop_poles: np.ndarray


@lru_cache(maxsize=1)
def design() -> _Design:
    """Section 5.3 at full precision on ``ROBOT.transfer_function("published")``, with coursekit.design."""
    G = _plant("published")
    zeta = specs.damping_ratio(OVERSHOOT_PCT)
    wn = specs.natural_frequency(zeta, SETTLING_TIME)
    pd = specs.design_pole(OVERSHOOT_PCT, SETTLING_TIME)
    c = rl.angle_contributions(G, pd)
    gain_sign = rl.rule_sign(G)                       # -1: Eq. (71)'s rules
    theta = rl.angle_deficiency(G, pd, gain_sign)
    zc = rl.zero_for_angle(pd, theta)
    L_pd = G * rl.pd(zc, 1.0)
    k_pd = rl.gain_for_point(L_pd, pd)
    L_pd_integrator = L_pd * control.tf([1.0], [1.0, 0.0])
    pi_zero = rl.zero_for_angle(pd, rl.angle_deficiency(L_pd_integrator, pd, gain_sign))
    L_pid = G * rl.pid_from_zeros(zc, PI_ZERO, 1.0)
    k_pi = rl.gain_for_point(L_pid, pd)
    gains = rl.pid_gains(zc, PI_ZERO, k_pi)
    C = rl.pid(*gains)
    return _Design(
        zeta=zeta, wn=wn, pd=pd, pole_angles=c.pole_angles, zero_angle=c.zero_angles[0],
        theta_z=theta, zc=zc, k_pd=k_pd, pi_zero_from_angle=pi_zero,
        pi_deficiency=rl.angle_deficiency(L_pid, pd, gain_sign), k_pi=k_pi, gains=gains,
        closed_loop=rl.closed_loop(G, C), closed_loop_poles=rl.closed_loop_poles(G, C),
    )


def _printed_controller() -> control.TransferFunction:
    return rl.pid(*PRINTED_GAINS)


@dataclass(frozen=True)
class LoopCheck:
    """The step response of a closed loop against Section 5.3's requirements."""

    stable: bool
    poles: tuple[complex, ...]
    metrics: metrics.StepMetrics | None   # None if unstable
    final_value: float                     # T(0), nan if unstable
    feedthrough: float                     # T(inf) = y(0+)

    @property
    def meets_settling(self) -> bool:
        return self.stable and self.metrics is not None and self.metrics.settling_time <= SETTLING_TIME

    @property
    def meets_overshoot(self) -> bool:
        return self.stable and self.metrics is not None and self.metrics.overshoot_pct <= OVERSHOOT_PCT

    @property
    def meets_steady_state_error(self) -> bool:
        return (self.stable and self.metrics is not None
                and abs(self.metrics.steady_state_error) < SS_ERROR_MAX)


def _dc(T: control.TransferFunction) -> float:
    num, den = np.asarray(T.num[0][0], float), np.asarray(T.den[0][0], float)
    return float(num[-1] / den[-1])


def _feedthrough(T: control.TransferFunction) -> float:
    num, den = np.asarray(T.num[0][0], float), np.asarray(T.den[0][0], float)
    return float(num[0] / den[0]) if num.size == den.size else 0.0


@lru_cache(maxsize=None)
def loop_check(version: str, controller: str = "printed") -> LoopCheck:
    """Unit-step check of the unity negative-feedback loop on ``ROBOT.transfer_function(version)``.

    ``controller="printed"``: the thesis's Kp, Ki, Kd (Eqs. (86)-(88));
    ``"recomputed"``: the full-precision design. Metrics over 0-4 s (the
    slowest stable mode here decays as exp(-8 t)), 4001 samples.
    """
    G = _plant(version)
    C = _printed_controller() if controller == "printed" else rl.pid(*design().gains)
    T = rl.closed_loop(G, C)
    poles = tuple(complex(p) for p in rl.closed_loop_poles(G, C))
    stable = all(p.real < 0 for p in poles)
    if not stable:
        return LoopCheck(False, poles, None, math.nan, _feedthrough(T))
    t = np.linspace(0.0, 4.0, 4001)
    y = np.asarray(control.step_response(T, t).outputs, dtype=float)
    return LoopCheck(True, poles, metrics.step_metrics(t, y, 1.0), _dc(T), _feedthrough(T))


@lru_cache(maxsize=1)
def pd_loop_settling() -> float:
    """2 % settling time (band 0.02 about the final value 0) of the PD loop, Fig. 30."""
    d = design()
    T = rl.closed_loop(_plant("published"), rl.pd(d.zc, d.k_pd))
    t = np.linspace(0.0, 2.0, 20001)
    y = np.asarray(control.step_response(T, t).outputs, dtype=float)
    return metrics.settling_time(t, y, _dc(T), band=0.02)


def zero_compensador_as_printed(sys: control.TransferFunction, point: complex) -> float:
    """Apêndice VII's ``zeroCompensador`` transcribed literally (MATLAB ``atan`` is in radians)."""
    poles = control.poles(sys)
    zeros = control.zeros(sys)

    def theta(r: complex) -> float:
        a = math.atan(point.imag / abs(point.real - r.real))
        return abs(a - 180.0) if point.real < r.real else abs(a)

    theta_zero = sum(theta(p) for p in poles) - sum(theta(z) for z in zeros)
    return point.imag / math.tan(math.radians(theta_zero)) + abs(point.real)


# ---------------------------------------------------------------- printed equations as functions
def _g_printed(s: complex, b: float, a0: float) -> complex:
    return -b * s / (s * s - a0)


def _eq77(zc: float, b: float, a0: float, wd: float) -> float:
    s = complex(-8.0, wd)
    return abs(1.0 / ((s + zc) * _g_printed(s, b, a0)))


def _eq82(zc: float, b: float, a0: float, wd: float) -> float:
    s = complex(-8.0, wd)
    return abs(1.0 / ((s + zc) * ((s + PI_ZERO) / s) * _g_printed(s, b, a0)))


def _c(id_: str, where: str, quantity: str, published: Any, unit: str, recompute: Callable[[], Any] | None,
       note: str, tolerance: Tolerance | None = None, verdict: str = "reproduced",
       cause: str | None = None, compare: Callable[[Any, Any], bool] | None = None,
       source: str = _CINTRA) -> Claim:
    return Claim(id=id_, source=source, where=where, quantity=quantity, published=published, unit=unit,
                 recompute=recompute, tolerance=tolerance, verdict=verdict, cause=cause,
                 note=note, compare=compare)


def _eq66_holds() -> bool:
    """Eq. (66) against the poles of wn^2 / (s^2 + 2 zeta wn s + wn^2) for a grid of zeta, wn."""
    for z in (0.1, 0.3, 0.591, 0.8, 0.95):
        for wn in (0.5, 3.0, 13.5):
            poles = np.roots([1.0, 2 * z * wn, wn * wn])
            upper = complex(poles[np.argmax(poles.imag)])
            if abs(upper - complex(-z * wn, wn * math.sqrt(1 - z * z))) > 1e-9 * wn:
                return False
    return True


def _eq73_holds() -> bool:
    """tan(theta_z) = omega_d / (z_c - sigma_d) for the zero at -z_c seen from Pd = -sigma_d + j omega_d."""
    d = design()
    angle = math.atan2(d.pd.imag, d.pd.real + d.zc)
    return math.isclose(math.tan(angle), d.pd.imag / (d.zc - (-d.pd.real)), rel_tol=1e-12) and \
        math.isclose(math.degrees(angle), d.theta_z, abs_tol=1e-9)


def _nearest_closed_loop_pole(L: control.TransferFunction, K: float) -> complex:
    """The closed-loop pole of ``K L`` nearest P_d (python-control's root locus)."""
    loci = np.asarray(control.root_locus_map(L, [K]).loci[0])
    return complex(loci[np.argmin(np.abs(loci - design().pd))])


def _cintra_claims() -> list[Claim]:
    d = design  # evaluated lazily inside each recompute
    G = lambda: _plant("published")  # noqa: E731
    pid_loop_note = (
        "1 + L = 0 with L = K (s + 5.3277)(s + 0.1)(-0.8401 s)/(s (s^2 - 91.4209)); the controller's "
        "integrator cancels the plant's zero at s = 0 exactly.")
    out = [
        # ---------------------------------------------------------------- 5.3.1 design pole
        _c("twip.eq66", "Eq. (66)", "design poles of an ideal second-order system",
           "P_d = -zeta wn +- j wn sqrt(1 - zeta^2)", "",
           lambda: "roots of s^2 + 2 zeta wn s + wn^2 (0 < zeta < 1)",
           "Right: the roots of s^2 + 2 zeta wn s + wn^2 for 0 < zeta < 1 (checked numerically "
           "on a grid of zeta and wn).",
           compare=lambda _p, _r: _eq66_holds()),
        _c("twip.eq67", "Eq. (67)", "damping ratio for 10 % overshoot", 0.591, "",
           lambda: d().zeta,
           "zeta = 0.59116; the printed result is right although the printed formula is not "
           "(twip.eq67.formula).",
           tolerance=_tol("0.591")),
        _c("twip.eq67.formula", "Eq. (67)",
           "Eq. (67)'s formula as printed (with its '* 100'), evaluated at OS = 10 %", 0.591, "",
           lambda: 100.0 * specs.damping_ratio(OVERSHOOT_PCT),
           "The printed formula ends in a stray '* 100', which would give zeta = 59.1; the value "
           "printed after it (0.591) and the MATLAB scripts (Apêndices IV, VI, X) have no factor 100.",
           tolerance=_tol("0.591"), verdict="differs", cause="typo"),
        _c("twip.eq68", "Eq. (68)", "natural frequency for Ts = 0.5 s (2 % rule Ts ~ 4/(zeta wn))",
           13.533, "rad/s", lambda: d().wn,
           "wn = 4/(0.5 x 0.59116) = 13.5328 with the unrounded zeta (the printed 0.591 gives 13.536, "
           "within the rounding of zeta). 4/(zeta wn) is the usual 2 % rule; the exact 2 % envelope "
           "would ask for wn = 13.96, but the ideal second-order response with zeta = 0.591, "
           "wn = 13.533 settles (2 %) in 0.438 s, so the rule is safe here.",
           tolerance=_tol("13.533", lambda zeta: 4.0 / (0.5 * zeta), zeta="0.591")),
        _c("twip.eq69", "Eq. (69)", "design pole P_d (upper)", complex(-8.0, 10.915), "rad/s",
           lambda: d().pd,
           "P_d = -8 + j10.9150. Its real part is -4/Ts = -8 exactly, whatever the overshoot.",
           tolerance=_tol("10.915")),
        # ---------------------------------------------------------------- 5.3.2 PD
        _c("twip.eq71", "Eq. (71)", "angle condition used: sum of angles = 0 deg + k 360 deg "
           "(positive-feedback rules)", "0 deg (mod 360)", "",
           lambda: "0 deg (mod 360)" if rl.rule_sign(G()) == -1 else "180 deg (mod 360)",
           "Right, for the stated reason: the loop is closed with negative feedback (MATLAB's "
           "feedback(gs, 1), Eq. (89)), and 1 + K G = 0 with G = -0.8401 s/(s^2 - 91.4209) is "
           "1 - 0.8401 K s/(s^2 - 91.4209) = 0, so the pole-zero angles must sum to 0 deg for K > 0. "
           "'Positive feedback' names the rule, not the loop."),
        _c("twip.eq72.pole_rhp", "Eq. (72)", "angle from the pole at +9.5616 to P_d", 148.14, "deg",
           lambda: d().pole_angles[0], "148.138 deg.", tolerance=_tol("148.14")),
        _c("twip.eq72.pole_lhp", "Eq. (72)", "angle from the pole at -9.5616 to P_d", 81.858, "deg",
           lambda: d().pole_angles[1], "81.858 deg.", tolerance=_tol("81.858")),
        _c("twip.eq72.zero", "Eq. (72)", "angle from the plant's zero at the origin to P_d", 126.24, "deg",
           lambda: d().zero_angle, "126.239 deg.", tolerance=_tol("126.24")),
        _c("twip.eq72", "Eq. (72)", "angle theta_z the PD zero must add at P_d", 103.758, "deg",
           lambda: d().theta_z,
           "103.7568 deg at full precision (python-control's phase of G at P_d agrees); the printed "
           "103.758 is exactly (148.14 + 81.858) - 126.24, the arithmetic on the rounded angles.",
           tolerance=_tol("103.758", lambda a, b, c: a + b - c, a="148.14", b="81.858", c="126.24")),
        _c("twip.eq73", "Eq. (73)", "tan(theta_z) = omega_d / (z_c - sigma_d)",
           "tan(theta_z) = omega_d / (z_c - sigma_d)", "",
           lambda: "tan(theta_z) = omega_d / (z_c - sigma_d), sigma_d = |Re P_d|",
           "Right with sigma_d = |Re P_d| = 8: the zero at -z_c sees P_d at horizontal distance "
           "z_c - sigma_d (negative here, since theta_z > 90 deg).",
           compare=lambda _p, _r: _eq73_holds()),
        _c("twip.eq74", "Eq. (74)", "PD zero z_c (zero at s = -z_c)", 5.3277, "",
           lambda: d().zc,
           "z_c = 5.32774 at full precision; the printed inputs 10.915/tan(103.758) + 8 give 5.32750, "
           "inside their rounding.",
           tolerance=_tol("5.3277", lambda wd, th: wd / math.tan(math.radians(th)) + 8.0,
                          wd="10.915", th="103.758")),
        _c("twip.eq75", "Eq. (75)", "PD zero in G_PD(s) = K_PD (s + z_c)", 5.3277, "",
           lambda: d().zc, "Restates Eq. (74).", tolerance=_tol("5.3277")),
        _c("twip.eq76", "Eq. (76)",
           "closed-loop pole placed by the magnitude condition K = 1/(|G_PD| |G|) (P_d)",
           complex(-8.0, 10.915), "rad/s",
           lambda: _nearest_closed_loop_pole(G() * rl.pd(d().zc, 1.0), d().k_pd),
           "Right, with G_PD = (s + z_c) without its gain, as Eq. (77) uses it: P_d satisfies the angle "
           "condition, so K = 1/|L(P_d)| places a closed-loop pole there (python-control's "
           "root_locus_map finds it within 1e-9 of the full-precision P_d).",
           tolerance=_tol("10.915")),
        _c("twip.eq77", "Eq. (77)", "PD gain K_PD", 1.7846, "",
           lambda: d().k_pd,
           "K_PD = 1.78464 at full precision (the printed inputs give 1.78455).",
           tolerance=_tol("1.7846", _eq77, zc="5.3277", b="0.8401", a0="91.4209", wd="10.915")),
        _c("twip.eq78", "Eq. (78)", "G_PD = K_PD (s + z_c): gain and zero", [1.7846, 5.3277], "",
           lambda: [d().k_pd, d().zc], "Restates Eqs. (74) and (77).", tolerance=_tol("1.7846")),
        # ---------------------------------------------------------------- 5.3.3 PI
        _c("twip.eq79", "Eq. (79)", "numerator of G(s)(s + z_c): coefficients of s^2 and s",
           [-0.8401, -4.5134], "",
           lambda: [float(c) for c in np.polymul(_plant("published").num[0][0], [1.0, d().zc])[:2]],
           "-0.8401 s (s + 5.3277) = -0.8401 s^2 - 4.4758 s (full precision -4.4756): the printed "
           "4.5134 matches no rounding of the inputs (it would need z_c = 5.3725). Nothing downstream "
           "uses it: Eq. (82) is evaluated from the factors.",
           tolerance=_tol("4.5134", lambda b, zc: b * zc, b="0.8401", zc="5.3277"),
           verdict="differs", cause="arithmetic"),
        _c("twip.eq80", "Eq. (80)", "PI zero from the angle condition (G G_PD with a pole at 0)", 0.1, "",
           lambda: d().pi_zero_from_angle,
           "Not from the angle condition: P_d is already on the PD locus, so the PI's pole at 0 "
           "(-126.24 deg) is repaid only by a zero at exactly 0 (recomputed: 0 to 1e-15), which "
           "cancels the PI. The scripts (Apêndices IV, X) compute zci and then overwrite it with "
           "zci = 0.1: a choice of a zero near the origin (an 'ideal integral' compensator), "
           "not a calculation as the text says.",
           tolerance=_tol("0.1"), verdict="differs", cause="method"),
        _c("twip.eq81", "Eq. (81)", "magnitude condition of Eq. (81) puts a closed-loop pole at P_d",
           complex(-8.0, 10.915), "rad/s",
           lambda: _nearest_closed_loop_pole(G() * rl.pid_from_zeros(d().zc, PI_ZERO, 1.0), d().k_pi),
           "With the chosen PI zero 0.1, P_d misses the angle condition by 0.34 deg, so no gain puts "
           "a pole there; K = 1/|L(P_d)| is still a number, and the closed-loop poles land at "
           "-8.080 +- j10.820 (zeta = 0.598, wn = 13.50): close, because the PI zero and pole "
           "nearly cancel. " + pid_loop_note,
           tolerance=_tol("10.915"), verdict="differs", cause="method"),
        _c("twip.eq82", "Eq. (82)", "PID gain K (K_PI) from the magnitude condition", 1.7924, "",
           lambda: d().k_pi,
           "K = 1.79244 at full precision (the printed inputs give 1.79234).",
           tolerance=_tol("1.7924", _eq82, zc="5.3277", b="0.8401", a0="91.4209", wd="10.915")),
        _c("twip.eq83", "Eq. (83)", "G_PI = K_PI (s + 0.1)/s: gain and zero", [1.7924, 0.1], "",
           lambda: [d().k_pi, PI_ZERO], "Restates Eqs. (80) and (82).", tolerance=_tol("1.7924")),
        # ---------------------------------------------------------------- 5.3.4 PID
        _c("twip.eq84", "Eq. (84)", "overall gain K of G_PID = K (s + 0.1)(s + 5.3277)/s", 1.7924, "",
           lambda: rl.gain_for_point(G() * rl.pid_from_zeros(d().zc, PI_ZERO, 1.0), d().pd),
           "K = K_PI = 1.79244, the magnitude condition of the whole loop. Read literally, "
           "G_PI G_PD would carry K_PI K_PD = 3.199; the thesis rightly does not use K_PD again.",
           tolerance=_tol("1.7924")),
        _c("twip.eq85", "Eq. (85)", "PI zero in the factored G_PID", 0.01, "",
           lambda: float(min(abs(np.roots([1.7924, 9.7289, 0.9549])))),
           "Prints (s + 0,01) but means 0.1: the expanded form printed beside it, "
           "1.7924 s^2 + 9.7289 s + 0.9549, has zeros at -0.1000 and -5.3277, and Eqs. (80), (83), "
           "(84) and (89) all have 0.1. Its coefficients are checked as Eqs. (86)-(88).",
           tolerance=_tol("0.01"), verdict="differs", cause="typo"),
        _c("twip.eq86", "Eq. (86)", "proportional gain Kp = K (z_c + 0.1)", 9.7289, "",
           lambda: d().gains[0], "Kp = 9.72890 at full precision.",
           tolerance=_tol("9.7289", lambda K, zc: K * (zc + PI_ZERO), K="1.7924", zc="5.3277")),
        _c("twip.eq87", "Eq. (87)", "integral gain Ki = 0.1 K z_c", 0.9549, "1/s",
           lambda: d().gains[1],
           "Ki = 0.954966 at full precision, which rounds to 0.9550; the printed 0.9549 is "
           "1.7924 x 0.1 x 5.3277 = 0.95494, from the rounded K and z_c (inside their rounding).",
           tolerance=_tol("0.9549", lambda K, zc: K * zc * PI_ZERO, K="1.7924", zc="5.3277")),
        _c("twip.eq88", "Eq. (88)", "derivative gain Kd = K", 1.7924, "s",
           lambda: d().gains[2], "Kd = 1.79244.", tolerance=_tol("1.7924")),
        _c("twip.eq89", "Eq. (89)", "closed-loop gain (s^2 coefficient of the numerator, monic denominator)",
           2.9772, "",
           lambda: float(d().closed_loop.num[0][0][0]),
           "2.97720 with the full-precision controller (the printed, rounded Kd gives 2.97734: the "
           "gain is 0.8401 Kd/(0.8401 Kd - 1), a small difference in the denominator). It is also the "
           "step response's jump at t = 0+: the improper PID on a relative-degree-one plant makes the "
           "loop biproper. " + pid_loop_note,
           tolerance=_tol("2.9772")),
        _c("twip.eq89.zeros", "Eq. (89)", "closed-loop zeros (at s = -5.3277 and s = -0.1)",
           [5.3277, 0.1], "",
           lambda: sorted((float(-z.real) for z in np.roots(d().closed_loop.num[0][0])), reverse=True),
           "The controller's zeros, as expected of unity feedback.", tolerance=_tol("5.3277")),
        _c("twip.eq89.s1", "Eq. (89)", "closed-loop denominator, coefficient of s", 16.16, "1/s",
           lambda: float(d().closed_loop.den[0][0][1]),
           "0.8401 Kp/(0.8401 Kd - 1) = 16.1595 at full precision (16.1606 with the printed gains).", tolerance=_tol("16.16")),
        _c("twip.eq89.s0", "Eq. (89)", "closed-loop denominator, constant term", 182.4, "1/s^2",
           lambda: float(d().closed_loop.den[0][0][2]),
           "(91.42 + 0.8401 Ki)/(0.8401 Kd - 1) = 182.352 at full precision (182.364 with the printed gains).", tolerance=_tol("182.4")),
        _c("twip.eq89.stable", "Eq. (89)", "the continuous PID loop is stable", True, "",
           lambda: loop_check("published").stable,
           "Stable, poles -8.080 +- j10.820, but only because 0.8401 Kd = 1.506 > 1 flips the sign of "
           "the leading coefficient: the characteristic polynomial (1 - 0.8401 Kd) s^2 - 0.8401 Kp s "
           "- (91.42 + 0.8401 Ki) has its other two coefficients negative for any positive gains. "
           "A derivative filter Kd s/(tau s + 1), however fast, makes the loop unstable (a real pole "
           "near +(0.8401 Kd - 1)/tau, +5082 for tau = 0.1 ms)."),
        # ---------------------------------------------------------------- requirements
        _c("twip.s53.settling", "Section 5.3",
           "the design meets settling time <= 0.5 s (2 % band about the reference)", True, "",
           lambda: loop_check("published").meets_settling,
           "No: the response of Eq. (89) jumps to 2.977 at t = 0+ and decays to its final value "
           "0.0087, so it never enters the 2 % band about the reference 1 (settling time inf); "
           "even about its own final value it settles (2 %) only at 1.19 s. The design pole method "
           "ignores the closed-loop zeros and this feedthrough.",
           verdict="differs", cause="method"),
        _c("twip.s53.overshoot", "Section 5.3", "the design meets overshoot <= 10 %", True, "",
           lambda: loop_check("published").meets_overshoot,
           "No: the peak is the jump at t = 0+, y = 2.977, an overshoot of 197.7 %; the poles alone "
           "(zeta = 0.598) would give about 9.6 %.",
           verdict="differs", cause="method"),
        _c("twip.s53.steady_state_error", "Section 5.3", "the design meets steady-state error < 2 %", True, "",
           lambda: loop_check("published").meets_steady_state_error,
           "No: e_ss = 0.9913 (99.1 %). The PI's pole at s = 0 cancels the plant's zero at s = 0, so "
           "the loop has no integrator left: L(0) = 0.8401 Ki/91.42 = 0.0088 and the closed loop's DC "
           "gain T(0) = L(0)/(1 + L(0)) = 0.0087 (Eq. (89) at s = 0: 2.9772 x 0.53277/182.4). Zero "
           "error to a step would need a second integrator.",
           verdict="differs", cause="method"),
        _c("twip.s532.pd_step", "Section 5.3.2",
           "the PD loop's step response (Fig. 30) has settled within 0.5 s", True, "",
           lambda: pd_loop_settling() <= SETTLING_TIME,
           "It jumps to 3.003 at t = 0+ (the 'peak at the start' the text sees) and decays to 0, not "
           "to the reference: with the poles exactly at P_d it is within 0.02 of its final value "
           "only after 0.61 s (0.37 s if the band is 2 % of the initial jump).",
           verdict="differs", cause="method"),
        # ---------------------------------------------------------------- the thesis's scripts
        _c("twip.apendice7", "Apêndice VII", "PD zero from the function zeroCompensador as printed",
           5.3277, "",
           lambda: zero_compensador_as_printed(_plant("published"), d().pd),
           "The function mixes MATLAB's atan (radians) with 180 and tand (degrees): as printed it gives "
           "theta = 1.81 deg and z_c = 353.2. With atand it gives 103.757 deg and 5.3277, the "
           "printed results.",
           tolerance=_tol("5.3277"), verdict="differs", cause="typo"),
        _c("twip.apendice4.k", "Apêndice IV", "the PID gain quoted in the script's comment", 2.7949, "",
           lambda: d().k_pi,
           "The comment (also in Apêndice X) says 'O ganho encontrado foi K = 2.7949'; the script's own "
           "K line and Eq. (82) give 1.7924.",
           tolerance=_tol("2.7949"), verdict="differs", cause="inconsistent-data"),
    ]
    out += _corrected_claims()
    return out


def _corrected_claims() -> list[Claim]:
    def check() -> LoopCheck:
        return loop_check("corrected")

    why = ("On the corrected plant -0.3869 s/(s^2 - 42.10), 0.3869 Kd = 0.693 < 1: the leading "
           "coefficient of (1 - 0.3869 Kd) s^2 - 0.3869 Kp s - (42.10 + 0.3869 Ki) stays positive "
           "while the others are negative, so one closed-loop pole is at +19.41.")
    printed_poles = sorted((complex(p) for p in np.roots([1.0, 16.16, 182.4])), key=lambda c: -c.imag)
    diverges = "The loop is unstable: the step response jumps to -2.26 and diverges (-3.5e4 at 0.5 s). "
    return [
        _c("twip.eq89.corrected", "Eq. (89)",
           "closed-loop poles with the printed Kp, Ki, Kd on the corrected plant",
           printed_poles, "rad/s",
           lambda: list(check().poles),
           "The printed poles are the roots of s^2 + 16.16 s + 182.4. " + why,
           tolerance=_tol("16.16"), verdict="differs", cause="model"),
        _c("twip.eq89.stable.corrected", "Eq. (89)",
           "the printed PID stabilizes the corrected plant", True, "",
           lambda: check().stable, why, verdict="differs", cause="model"),
        _c("twip.s53.overshoot.corrected", "Section 5.3",
           "on the corrected plant, the printed PID meets overshoot <= 10 %", True, "",
           lambda: check().meets_overshoot,
           diverges + "(The overshoot metric alone would read 0 %: the divergence is downwards.)",
           verdict="differs", cause="model"),
        _c("twip.s53.settling.corrected", "Section 5.3",
           "on the corrected plant, the printed PID meets settling time <= 0.5 s", True, "",
           lambda: check().meets_settling, diverges + "It never settles.",
           verdict="differs", cause="model"),
        _c("twip.s53.steady_state_error.corrected", "Section 5.3",
           "on the corrected plant, the printed PID meets steady-state error < 2 %", True, "",
           lambda: check().meets_steady_state_error,
           diverges + "There is no steady state; were it stabilized, the DC gain would again be "
           "0.0087 (G(s) ~ 0.00919 s at low frequency on every version of the plant).",
           verdict="differs", cause="model"),
    ]


def claims() -> list[Claim]:
    """Section 5.3's claims (teles2019's rltool claims, prop.s34.* and prop.s41.*, live in
    :mod:`coursekit.claimsets.propeller`)."""
    return _cintra_claims()
