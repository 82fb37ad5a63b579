"""Claims of the root-locus PID design, step by step: cintra2021 Section 5.3, Eqs. (66)-(89).

teles2019's rltool PID (Sections 3.4 and 4.1) prints no gains; its claims
(``prop.s34.gains``, ``prop.s41.*``: not checkable, except that the reported
5.7 % and 2.98 s are inside the report's margins) are in
:mod:`coursekit.claimsets.propeller_tuning`.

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
continuous closed loop (Eq. (89)) with :mod:`coursekit.metrics`; those claims,
the thesis's scripts (Apêndices IV and VII) and what the thesis's printed
controller does on the course's corrected plant (the claims whose ids end in
``.corrected``) are in :mod:`coursekit.claimsets.rootlocus_results`, which uses
this module's design (:func:`design`), loop check (:func:`loop_check`) and
tolerance rule (:func:`printed_tol`).

The published numbers (requirements, printed results and gains) are read from
:mod:`coursekit.sources.cintra2021`; none is typed here.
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
from coursekit.sources.cintra2021 import (
    EQ64_PLANT,
    EQ67_DAMPING_RATIO,
    EQ68_NATURAL_FREQUENCY,
    EQ69_DESIGN_POLE,
    EQ72_LHP_POLE_ANGLE,
    EQ72_PD_ZERO_ANGLE,
    EQ72_RHP_POLE_ANGLE,
    EQ72_ZERO_ANGLE,
    EQ74_PD_ZERO,
    EQ77_PD_GAIN,
    EQ79_NUMERATOR,
    EQ80_PI_ZERO,
    EQ82_PID_GAIN,
    EQ85_PI_ZERO,
    EQ89_CLOSED_LOOP,
    EQS86_88_PID_GAINS,
    SECTION_5_3_OVERSHOOT,
    SECTION_5_3_SETTLING_TIME,
    SECTION_5_3_STEADY_STATE_ERROR,
)

#: Section 5.3's requirements.
OVERSHOOT_PCT: float = SECTION_5_3_OVERSHOOT.value
SETTLING_TIME: float = SECTION_5_3_SETTLING_TIME.value
#: The steady-state error bound as a fraction (the thesis prints 2 %).
SS_ERROR_MAX: float = SECTION_5_3_STEADY_STATE_ERROR.value / 100.0
#: The PI zero the thesis chose (Eq. (80)).
PI_ZERO: float = EQ80_PI_ZERO.value
#: The controller as printed, Eqs. (86)-(88): (Kp, Ki, Kd).
PRINTED_GAINS: tuple[float, float, float] = EQS86_88_PID_GAINS.value
#: Eq. (69)'s design pole P_d = -8 + j10.915, and the printed digits of its imaginary part.
_PD = EQ69_DESIGN_POLE.value
_WD = repr(_PD.imag)

_CINTRA = "cintra2021"


# ---------------------------------------------------------------- tolerance rule
def _half_unit(text: str) -> float:
    """Half a unit in the last place of a printed decimal (``"10.915"`` -> 0.0005)."""
    decimals = len(text.split(".")[1]) if "." in text else 0
    return 0.5 * 10.0 ** (-decimals)


def printed_tol(printed: str, f: Callable[..., Any] | None = None, **inputs: str) -> Tolerance:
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
    G = ROBOT.transfer_function("published")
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


def _polynomials(T: control.TransferFunction) -> tuple[np.ndarray, np.ndarray]:
    nums, dens = control.tfdata(T)
    return np.asarray(nums[0][0], float), np.asarray(dens[0][0], float)


def _dc(T: control.TransferFunction) -> float:
    num, den = _polynomials(T)
    return float(num[-1] / den[-1])


def _feedthrough(T: control.TransferFunction) -> float:
    num, den = _polynomials(T)
    return float(num[0] / den[0]) if num.size == den.size else 0.0


@lru_cache(maxsize=None)
def loop_check(version: str, controller: str = "printed") -> LoopCheck:
    """Unit-step check of the unity negative-feedback loop on ``ROBOT.transfer_function(version)``.

    ``controller="printed"``: the thesis's Kp, Ki, Kd (Eqs. (86)-(88));
    ``"recomputed"``: the full-precision design. Metrics over 0-4 s (the
    slowest stable mode here decays as exp(-8 t)), 4001 samples.
    """
    G = ROBOT.transfer_function(version)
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
    T = rl.closed_loop(ROBOT.transfer_function("published"), rl.pd(d.zc, d.k_pd))
    t = np.linspace(0.0, 2.0, 20001)
    y = np.asarray(control.step_response(T, t).outputs, dtype=float)
    return metrics.settling_time(t, y, _dc(T), band=0.02)


# ---------------------------------------------------------------- printed equations as functions
def _g_printed(s: complex, b: float, a0: float) -> complex:
    """Eq. (64): G(s) = b s / (s^2 + a0), with the printed b = -0.8401 and a0 = -91.4209."""
    return b * s / (s * s + a0)


def _eq77(zc: float, b: float, a0: float, wd: float) -> float:
    s = complex(_PD.real, wd)
    return abs(1.0 / ((s + zc) * _g_printed(s, b, a0)))


def _eq82(zc: float, b: float, a0: float, wd: float) -> float:
    s = complex(_PD.real, wd)
    return abs(1.0 / ((s + zc) * ((s + PI_ZERO) / s) * _g_printed(s, b, a0)))


def claim(id_: str, where: str, quantity: str, published: Any, unit: str, recompute: Callable[[], Any] | None,
          note: str, tolerance: Tolerance | None = None, verdict: str = "reproduced",
          cause: str | None = None, compare: Callable[[Any, Any], bool] | None = None,
          source: str = _CINTRA) -> Claim:
    """A cintra2021 claim of Section 5.3 (positional: id, where, quantity, published, unit, recompute, note)."""
    return Claim(id=id_, source=source, where=where, quantity=quantity, published=published, unit=unit,
                 recompute=recompute, tolerance=tolerance, verdict=verdict, cause=cause,
                 note=note, compare=compare)


def _eq66_holds() -> bool:
    """Eq. (66) against the poles of wn^2 / (s^2 + 2 zeta wn s + wn^2) for a grid of zeta, wn."""
    for z in (0.1, 0.3, EQ67_DAMPING_RATIO.value, 0.8, 0.95):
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
    G = lambda: ROBOT.transfer_function("published")  # noqa: E731
    pid_loop_note = (
        "1 + L = 0 with L = K (s + 5.3277)(s + 0.1)(-0.8401 s)/(s (s^2 - 91.4209)); the controller's "
        "integrator cancels the plant's zero at s = 0 exactly.")
    out = [
        # ---------------------------------------------------------------- 5.3.1 design pole
        claim("twip.eq66", "Eq. (66)", "design poles of an ideal second-order system",
              "P_d = -zeta wn +- j wn sqrt(1 - zeta^2)", "",
              lambda: "roots of s^2 + 2 zeta wn s + wn^2 (0 < zeta < 1)",
              "Right: the roots of s^2 + 2 zeta wn s + wn^2 for 0 < zeta < 1 (checked numerically "
              "on a grid of zeta and wn).",
              compare=lambda _p, _r: _eq66_holds()),
        claim("twip.eq67", "Eq. (67)", "damping ratio for 10 % overshoot", EQ67_DAMPING_RATIO.value, "",
              lambda: d().zeta,
              "zeta = 0.59116; the printed result is right although the printed formula is not "
              "(twip.eq67.formula).",
              tolerance=printed_tol(EQ67_DAMPING_RATIO.text)),
        claim("twip.eq67.formula", "Eq. (67)",
              "Eq. (67)'s formula as printed (with its '* 100'), evaluated at OS = 10 %",
              EQ67_DAMPING_RATIO.value, "",
              lambda: 100.0 * specs.damping_ratio(OVERSHOOT_PCT),
              "The printed formula ends in a stray '* 100', which would give zeta = 59.1; the value "
              "printed after it (0.591) and the MATLAB scripts (Apêndices IV, VI, X) have no factor 100.",
              tolerance=printed_tol(EQ67_DAMPING_RATIO.text), verdict="differs", cause="typo"),
        claim("twip.eq68", "Eq. (68)", "natural frequency for Ts = 0.5 s (2 % rule Ts ~ 4/(zeta wn))",
              EQ68_NATURAL_FREQUENCY.value, "rad/s", lambda: d().wn,
              "wn = 4/(0.5 x 0.59116) = 13.5328 with the unrounded zeta (the printed 0.591 gives 13.536, "
              "within the rounding of zeta). 4/(zeta wn) is the usual 2 % rule; the exact 2 % envelope "
              "would ask for wn = 13.96, but the ideal second-order response with zeta = 0.591, "
              "wn = 13.533 settles (2 %) in 0.438 s, so the rule is safe here.",
              tolerance=printed_tol(EQ68_NATURAL_FREQUENCY.text, lambda zeta: 4.0 / (SETTLING_TIME * zeta),
                                    zeta=EQ67_DAMPING_RATIO.text)),
        claim("twip.eq69", "Eq. (69)", "design pole P_d (upper)", _PD, "rad/s",
              lambda: d().pd,
              "P_d = -8 + j10.9150. Its real part is -4/Ts = -8 exactly, whatever the overshoot.",
              tolerance=printed_tol(_WD)),
        # ---------------------------------------------------------------- 5.3.2 PD
        claim("twip.eq71", "Eq. (71)", "angle condition used: sum of angles = 0 deg + k 360 deg "
              "(positive-feedback rules)", "0 deg (mod 360)", "",
              lambda: "0 deg (mod 360)" if rl.rule_sign(G()) == -1 else "180 deg (mod 360)",
              "Right, for the stated reason: the loop is closed with negative feedback (MATLAB's "
              "feedback(gs, 1), Eq. (89)), and 1 + K G = 0 with G = -0.8401 s/(s^2 - 91.4209) is "
              "1 - 0.8401 K s/(s^2 - 91.4209) = 0, so the pole-zero angles must sum to 0 deg for K > 0. "
              "'Positive feedback' names the rule, not the loop."),
        claim("twip.eq72.pole_rhp", "Eq. (72)", "angle from the pole at +9.5616 to P_d",
              EQ72_RHP_POLE_ANGLE.value, "deg",
              lambda: d().pole_angles[0], "148.138 deg.", tolerance=printed_tol(EQ72_RHP_POLE_ANGLE.text)),
        claim("twip.eq72.pole_lhp", "Eq. (72)", "angle from the pole at -9.5616 to P_d",
              EQ72_LHP_POLE_ANGLE.value, "deg",
              lambda: d().pole_angles[1], "81.858 deg.", tolerance=printed_tol(EQ72_LHP_POLE_ANGLE.text)),
        claim("twip.eq72.zero", "Eq. (72)", "angle from the plant's zero at the origin to P_d",
              EQ72_ZERO_ANGLE.value, "deg",
              lambda: d().zero_angle, "126.239 deg.", tolerance=printed_tol(EQ72_ZERO_ANGLE.text)),
        claim("twip.eq72", "Eq. (72)", "angle theta_z the PD zero must add at P_d",
              EQ72_PD_ZERO_ANGLE.value, "deg",
              lambda: d().theta_z,
              "103.7568 deg at full precision (python-control's phase of G at P_d agrees); the printed "
              "103.758 is exactly (148.14 + 81.858) - 126.24, the arithmetic on the rounded angles.",
              tolerance=printed_tol(EQ72_PD_ZERO_ANGLE.text, lambda a, b, c: a + b - c,
                                    a=EQ72_RHP_POLE_ANGLE.text, b=EQ72_LHP_POLE_ANGLE.text,
                                    c=EQ72_ZERO_ANGLE.text)),
        claim("twip.eq73", "Eq. (73)", "tan(theta_z) = omega_d / (z_c - sigma_d)",
              "tan(theta_z) = omega_d / (z_c - sigma_d)", "",
              lambda: "tan(theta_z) = omega_d / (z_c - sigma_d), sigma_d = |Re P_d|",
              "Right with sigma_d = |Re P_d| = 8: the zero at -z_c sees P_d at horizontal distance "
              "z_c - sigma_d (negative here, since theta_z > 90 deg).",
              compare=lambda _p, _r: _eq73_holds()),
        claim("twip.eq74", "Eq. (74)", "PD zero z_c (zero at s = -z_c)", EQ74_PD_ZERO.value, "",
              lambda: d().zc,
              "z_c = 5.32774 at full precision; the printed inputs 10.915/tan(103.758) + 8 give 5.32750, "
              "inside their rounding.",
              tolerance=printed_tol(EQ74_PD_ZERO.text,
                                    lambda wd, th: wd / math.tan(math.radians(th)) - _PD.real,
                                    wd=_WD, th=EQ72_PD_ZERO_ANGLE.text)),
        claim("twip.eq75", "Eq. (75)", "PD zero in G_PD(s) = K_PD (s + z_c)", EQ74_PD_ZERO.value, "",
              lambda: d().zc, "Restates Eq. (74).", tolerance=printed_tol(EQ74_PD_ZERO.text)),
        claim("twip.eq76", "Eq. (76)",
              "closed-loop pole placed by the magnitude condition K = 1/(|G_PD| |G|) (P_d)",
              _PD, "rad/s",
              lambda: _nearest_closed_loop_pole(G() * rl.pd(d().zc, 1.0), d().k_pd),
              "Right, with G_PD = (s + z_c) without its gain, as Eq. (77) uses it: P_d satisfies the angle "
              "condition, so K = 1/|L(P_d)| places a closed-loop pole there (python-control's "
              "root_locus_map finds it within 1e-9 of the full-precision P_d).",
              tolerance=printed_tol(_WD)),
        claim("twip.eq77", "Eq. (77)", "PD gain K_PD", EQ77_PD_GAIN.value, "",
              lambda: d().k_pd,
              "K_PD = 1.78464 at full precision (the printed inputs give 1.78455).",
              tolerance=printed_tol(EQ77_PD_GAIN.text, _eq77, zc=EQ74_PD_ZERO.text,
                                    b=EQ64_PLANT.text[0], a0=EQ64_PLANT.text[1], wd=_WD)),
        claim("twip.eq78", "Eq. (78)", "G_PD = K_PD (s + z_c): gain and zero",
              [EQ77_PD_GAIN.value, EQ74_PD_ZERO.value], "",
              lambda: [d().k_pd, d().zc], "Restates Eqs. (74) and (77).",
              tolerance=printed_tol(EQ77_PD_GAIN.text)),
        # ---------------------------------------------------------------- 5.3.3 PI
        claim("twip.eq79", "Eq. (79)", "numerator of G(s)(s + z_c): coefficients of s^2 and s",
              list(EQ79_NUMERATOR.value), "",
              lambda: [float(c) for c in np.polymul(_polynomials(G())[0], [1.0, d().zc])[:2]],
              "-0.8401 s (s + 5.3277) = -0.8401 s^2 - 4.4758 s (full precision -4.4756): the printed "
              "4.5134 matches no rounding of the inputs (it would need z_c = 5.3725). Nothing downstream "
              "uses it: Eq. (82) is evaluated from the factors.",
              tolerance=printed_tol(EQ79_NUMERATOR.text[1], lambda b, zc: b * zc, b=EQ79_NUMERATOR.text[0],
                                    zc=EQ74_PD_ZERO.text),
              verdict="differs", cause="arithmetic"),
        claim("twip.eq80", "Eq. (80)", "PI zero from the angle condition (G G_PD with a pole at 0)",
              EQ80_PI_ZERO.value, "",
              lambda: d().pi_zero_from_angle,
              "Not from the angle condition: P_d is already on the PD locus, so the PI's pole at 0 "
              "(-126.24 deg) is repaid only by a zero at exactly 0 (recomputed: 0 to 1e-15), which "
              "cancels the PI. The scripts (Apêndices IV, X) compute zci and then overwrite it with "
              "zci = 0.1: a choice of a zero near the origin (an 'ideal integral' compensator), "
              "not a calculation as the text says.",
              tolerance=printed_tol(EQ80_PI_ZERO.text), verdict="differs", cause="method"),
        claim("twip.eq81", "Eq. (81)", "magnitude condition of Eq. (81) puts a closed-loop pole at P_d",
              _PD, "rad/s",
              lambda: _nearest_closed_loop_pole(G() * rl.pid_from_zeros(d().zc, PI_ZERO, 1.0), d().k_pi),
              "With the chosen PI zero 0.1, P_d misses the angle condition by 0.34 deg, so no gain puts "
              "a pole there; K = 1/|L(P_d)| is still a number, and the closed-loop poles land at "
              "-8.080 +- j10.820 (zeta = 0.598, wn = 13.50): close, because the PI zero and pole "
              "nearly cancel. " + pid_loop_note,
              tolerance=printed_tol(_WD), verdict="differs", cause="method"),
        claim("twip.eq82", "Eq. (82)", "PID gain K (K_PI) from the magnitude condition",
              EQ82_PID_GAIN.value, "",
              lambda: d().k_pi,
              "K = 1.79244 at full precision (the printed inputs give 1.79234).",
              tolerance=printed_tol(EQ82_PID_GAIN.text, _eq82, zc=EQ74_PD_ZERO.text,
                                    b=EQ64_PLANT.text[0], a0=EQ64_PLANT.text[1], wd=_WD)),
        claim("twip.eq83", "Eq. (83)", "G_PI = K_PI (s + 0.1)/s: gain and zero",
              [EQ82_PID_GAIN.value, EQ80_PI_ZERO.value], "",
              lambda: [d().k_pi, PI_ZERO], "Restates Eqs. (80) and (82).",
              tolerance=printed_tol(EQ82_PID_GAIN.text)),
        # ---------------------------------------------------------------- 5.3.4 PID
        claim("twip.eq84", "Eq. (84)", "overall gain K of G_PID = K (s + 0.1)(s + 5.3277)/s",
              EQ82_PID_GAIN.value, "",
              lambda: rl.gain_for_point(G() * rl.pid_from_zeros(d().zc, PI_ZERO, 1.0), d().pd),
              "K = K_PI = 1.79244, the magnitude condition of the whole loop. Read literally, "
              "G_PI G_PD would carry K_PI K_PD = 3.199; the thesis rightly does not use K_PD again.",
              tolerance=printed_tol(EQ82_PID_GAIN.text)),
        claim("twip.eq85", "Eq. (85)", "PI zero in the factored G_PID", EQ85_PI_ZERO.value, "",
              lambda: float(min(abs(np.roots([PRINTED_GAINS[2], PRINTED_GAINS[0], PRINTED_GAINS[1]])))),
              "Prints (s + 0,01) but means 0.1: the expanded form printed beside it, "
              "1.7924 s^2 + 9.7289 s + 0.9549, has zeros at -0.1000 and -5.3277, and Eqs. (80), (83), "
              "(84) and (89) all have 0.1. Its coefficients are checked as Eqs. (86)-(88).",
              tolerance=printed_tol(EQ85_PI_ZERO.text), verdict="differs", cause="typo"),
        claim("twip.eq86", "Eq. (86)", "proportional gain Kp = K (z_c + 0.1)", PRINTED_GAINS[0], "",
              lambda: d().gains[0], "Kp = 9.72890 at full precision.",
              tolerance=printed_tol(EQS86_88_PID_GAINS.text[0], lambda K, zc: K * (zc + PI_ZERO),
                                    K=EQ82_PID_GAIN.text, zc=EQ74_PD_ZERO.text)),
        claim("twip.eq87", "Eq. (87)", "integral gain Ki = 0.1 K z_c", PRINTED_GAINS[1], "1/s",
              lambda: d().gains[1],
              "Ki = 0.954966 at full precision, which rounds to 0.9550; the printed 0.9549 is "
              "1.7924 x 0.1 x 5.3277 = 0.95494, from the rounded K and z_c (inside their rounding).",
              tolerance=printed_tol(EQS86_88_PID_GAINS.text[1], lambda K, zc: K * zc * PI_ZERO,
                                    K=EQ82_PID_GAIN.text, zc=EQ74_PD_ZERO.text)),
        claim("twip.eq88", "Eq. (88)", "derivative gain Kd = K", PRINTED_GAINS[2], "s",
              lambda: d().gains[2], "Kd = 1.79244.", tolerance=printed_tol(EQS86_88_PID_GAINS.text[2])),
        claim("twip.eq89", "Eq. (89)", "closed-loop gain (s^2 coefficient of the numerator, monic denominator)",
              EQ89_CLOSED_LOOP.value[0], "",
              lambda: float(_polynomials(d().closed_loop)[0][0]),
              "2.97720 with the full-precision controller (the printed, rounded Kd gives 2.97734: the "
              "gain is 0.8401 Kd/(0.8401 Kd - 1), a small difference in the denominator). It is also the "
              "step response's jump at t = 0+: the improper PID on a relative-degree-one plant makes the "
              "loop biproper. " + pid_loop_note,
              tolerance=printed_tol(EQ89_CLOSED_LOOP.text[0])),
        claim("twip.eq89.zeros", "Eq. (89)", "closed-loop zeros (at s = -5.3277 and s = -0.1)",
              [EQ74_PD_ZERO.value, EQ80_PI_ZERO.value], "",
              lambda: sorted((float(-z.real) for z in np.roots(_polynomials(d().closed_loop)[0])),
                             reverse=True),
              "The controller's zeros, as expected of unity feedback.",
              tolerance=printed_tol(EQ74_PD_ZERO.text)),
        claim("twip.eq89.s1", "Eq. (89)", "closed-loop denominator, coefficient of s",
              EQ89_CLOSED_LOOP.value[1], "1/s",
              lambda: float(_polynomials(d().closed_loop)[1][1]),
              "0.8401 Kp/(0.8401 Kd - 1) = 16.1595 at full precision (16.1606 with the printed gains).",
              tolerance=printed_tol(EQ89_CLOSED_LOOP.text[1])),
        claim("twip.eq89.s0", "Eq. (89)", "closed-loop denominator, constant term",
              EQ89_CLOSED_LOOP.value[2], "1/s^2",
              lambda: float(_polynomials(d().closed_loop)[1][2]),
              "(91.42 + 0.8401 Ki)/(0.8401 Kd - 1) = 182.352 at full precision (182.364 with the printed "
              "gains).",
              tolerance=printed_tol(EQ89_CLOSED_LOOP.text[2])),
        claim("twip.eq89.stable", "Eq. (89)", "the continuous PID loop is stable", True, "",
              lambda: loop_check("published").stable,
              "Stable, poles -8.080 +- j10.820, but only because 0.8401 Kd = 1.506 > 1 flips the sign of "
              "the leading coefficient: the characteristic polynomial (1 - 0.8401 Kd) s^2 - 0.8401 Kp s "
              "- (91.42 + 0.8401 Ki) has its other two coefficients negative for any positive gains. "
              "A derivative filter Kd s/(tau s + 1), however fast, makes the loop unstable (a real pole "
              "near +(0.8401 Kd - 1)/tau, +5082 for tau = 0.1 ms)."),
    ]
    return out


def claims() -> list[Claim]:
    """Eqs. (66)-(89) (the requirements, scripts and corrected-plant claims of Section 5.3 are
    in :mod:`coursekit.claimsets.rootlocus_results`; teles2019's rltool claims, prop.s34.* and
    prop.s41.*, in :mod:`coursekit.claimsets.propeller_tuning`)."""
    return _cintra_claims()
