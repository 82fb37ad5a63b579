"""The course's own statements (source ``course2026``) of chapter 5's worked design from requirements.

Same contract as :mod:`coursekit.claimsets.course`: each number, word or law the chapter states
about a result is a claim recomputed independently of the code that produced what the page shows
(:mod:`coursekit.studies.requirements_design`, which uses python-control and
:mod:`coursekit.design.rootlocus`). The recomputations here use other routes: SymPy for the
design pole and for matching the characteristic polynomial's coefficients, NumPy polynomials for
the angles and the poles, ``control.step_info`` for the step metrics, SciPy's zero-order hold
and a hand-written difference-equation loop for the sampled loop.
"""

from __future__ import annotations

import math

import control
import numpy as np
import sympy as sp
from scipy import optimize, signal

from coursekit.claims import Claim, Tolerance
from coursekit.sources import cintra2021
from coursekit.studies import requirements_design as rd

_COURSE = "course2026"
_WHERE = "Chapter 5, sec-rl-worked"


def _d() -> rd.WorkedDesign:
    return rd.worked_design()


def _plant_ab() -> tuple[float, float]:
    """b, a of G(s) = b s/(s^2 - a), read from the plant's polynomials with NumPy."""
    G = _d().plant
    num, den = np.asarray(G.num[0][0], float), np.asarray(G.den[0][0], float)
    return float(num[0] / den[0]), float(-den[-1] / den[0])


def design_pole_sympy() -> complex:
    """P_d from the overshoot equation solved numerically (SymPy) and sigma = 4/T_s."""
    r = rd.REQUIREMENTS
    zeta = sp.Symbol("zeta", positive=True)
    z = float(sp.nsolve(sp.exp(-sp.pi * zeta / sp.sqrt(1 - zeta**2)) - r.overshoot_pct / 100, zeta, 0.5))
    sigma = 4.0 / r.settling_time
    wn = sigma / z
    return complex(-sigma, wn * math.sqrt(1 - z * z))


def angle_needed_numpy() -> float:
    """The angle the zeros must add, from arg(G(P_d)/P_d) evaluated with np.polyval (K < 0)."""
    G = _d().plant
    Pd = design_pole_sympy()
    value = np.polyval(G.num[0][0], Pd) / np.polyval(G.den[0][0], Pd) / Pd
    # arg(K (P_d + z)^2 G(P_d)/P_d) = 180 with K < 0: the zeros add -arg(G(P_d)/P_d) (mod 360)
    return float(math.degrees(-np.angle(value)) % 360.0)


def zero_and_gain_by_coefficients() -> tuple[float, float]:
    """(z, K < 0) from matching (1 + b K) s^2 + 2 b K z s + (b K z^2 - a) to s^2 + 2 sigma s + wn^2."""
    b, a = _plant_ab()
    Pd = design_pole_sympy()
    sigma, wn2 = -Pd.real, abs(Pd) ** 2
    K, z = sp.symbols("K z", real=True)
    sols = sp.solve([2 * b * K * z - 2 * sigma * (1 + b * K), b * K * z**2 - a - wn2 * (1 + b * K)], [K, z],
                    dict=True)
    # two solutions: K < 0 (the sign chosen), and K > 0 with 1 + b K < 0 (the thesis's sign)
    real = [(float(s[z]), float(s[K])) for s in sols if s[K].is_real and s[z].is_real and float(s[K]) < 0]
    if len(real) != 1:
        raise ValueError(f"expected one design with K < 0, got {sols}")
    return real[0]


def closed_loop_poles_numpy() -> list[complex]:
    """The roots of s [(1 + b K_d) s^2 + b K_p s + (b K_i - a)], the loop with nothing cancelled."""
    b, a = _plant_ab()
    kp, ki, kd = _d().gains
    roots = np.roots(np.polymul([1.0, 0.0], [1 + b * kd, b * kp, b * ki - a]))
    return sorted((complex(r) for r in roots), key=lambda p: (round(p.real, 9), p.imag))


def _reduced_closed_loop() -> control.TransferFunction:
    b, a = _plant_ab()
    kp, ki, kd = _d().gains
    return control.tf([b * kd, b * kp, b * ki], [1 + b * kd, b * kp, b * ki - a])


def step_info_metrics() -> dict[str, float]:
    """control.step_info of the reduced closed loop (it measures against the final value)."""
    T = _reduced_closed_loop()
    info = control.step_info(T, T=np.linspace(0.0, 3.0, 60001), SettlingTimeThreshold=0.02)
    return {"overshoot": float(info["Overshoot"]), "settling": float(info["SettlingTime"])}


def _zoh_plant(h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    b, a = _plant_ab()
    A = np.array([[0.0, 1.0], [a, 0.0]])
    B = np.array([[0.0], [1.0]])
    C = np.array([[0.0, b]])                              # y = b x2, x1'' = a x1 + u: Y/U = b s/(s^2 - a)
    Ad, Bd, Cd, _Dd, _ = signal.cont2discrete((A, B, C, np.zeros((1, 1))), h, method="zoh")
    return Ad, Bd, Cd


def sampled_poles_scipy() -> list[complex]:
    """The 5 ms loop's poles: SciPy's zero-order hold, then (z^2 - z) den + (a z^2 + b z + c) num."""
    h = rd.REQUIREMENTS.sample_time
    Ad, Bd, Cd = _zoh_plant(h)
    num, den = signal.ss2tf(Ad, Bd, Cd, np.zeros((1, 1)))
    num = np.trim_zeros(np.real_if_close(num[0]), "f")
    kp, ki, kd = _d().gains
    ca = kp + ki * h / 2 + kd / h
    cb = -kp + ki * h / 2 - 2 * kd / h
    cc = kd / h
    char = np.polyadd(np.polymul([1.0, -1.0, 0.0], den), np.polymul([ca, cb, cc], num))
    return sorted((complex(r) for r in np.roots(char)), key=lambda p: (round(p.real, 9), p.imag))


def sampled_step_by_hand(n: int = 600) -> tuple[np.ndarray, np.ndarray]:
    """The 5 ms loop's unit step, simulated sample by sample (x[k+1] = Ad x + Bd u, Section 5.4's PID)."""
    h = rd.REQUIREMENTS.sample_time
    Ad, Bd, Cd = _zoh_plant(h)
    kp, ki, kd = _d().gains
    ca, cb, cc = kp + ki * h / 2 + kd / h, -kp + ki * h / 2 - 2 * kd / h, kd / h
    x = np.zeros((2, 1))
    u = e1 = e2 = 0.0
    ys = []
    for _k in range(n + 1):
        y = float((Cd @ x)[0, 0])
        ys.append(y)
        e = 1.0 - y
        u = u + ca * e + cb * e1 + cc * e2
        e2, e1 = e1, e
        x = Ad @ x + Bd * u
    return np.arange(n + 1) * h, np.array(ys)


def sampled_metrics_by_hand() -> dict[str, float]:
    t, y = sampled_step_by_hand()
    final = float(np.mean(y[-20:]))                      # settled well before 3 s
    over = 100.0 * (float(np.max(y)) - final) / final
    outside = np.nonzero(np.abs(y - final) > 0.02 * abs(final))[0]
    return {"overshoot": over, "settling": float(t[outside[-1] + 1]), "final": final}


def nyquist_gain_control(gains: tuple[float, float, float]) -> float:
    """|C(e^{j pi})| of the difference equation, from python-control's frequency response."""
    h = rd.REQUIREMENTS.sample_time
    kp, ki, kd = gains
    ca, cb, cc = kp + ki * h / 2 + kd / h, -kp + ki * h / 2 - 2 * kd / h, kd / h
    C = control.tf([ca, cb, cc], [1.0, -1.0, 0.0], h)
    return float(abs(C(np.exp(1j * math.pi * (1 - 1e-12)))))


def ki_for_error(error: float = 0.02) -> float:
    """|K_i| for which the closed loop's DC gain is 1 + error (root-finding on control.dcgain)."""
    G = _d().plant
    kp, _ki, kd = _d().gains

    def excess(x: float) -> float:
        T = control.minreal(control.feedback(control.tf([kd, kp, -x], [1.0, 0.0]) * G, 1), verbose=False)
        return float(control.dcgain(T)) - (1.0 + error)

    return float(optimize.brentq(excess, 200.0, 1e6, xtol=1e-9))


def claims() -> list[Claim]:
    d = _d()
    r = d.requirements
    rel = Tolerance(rel=1e-6)
    out = [
        Claim(id="course.ch5.req.design_pole", source=_COURSE, where=_WHERE,
              quantity=f"design pole for {r.overshoot_pct:g} % overshoot and a {r.settling_time:g} s settling time",
              published=d.design_pole, unit="1/s", recompute=design_pole_sympy, tolerance=Tolerance(abs=1e-9),
              verdict="reproduced",
              note="zeta from the overshoot equation solved by SymPy, the real part -4/T_s."),
        Claim(id="course.ch5.req.angle_needed", source=_COURSE, where=_WHERE,
              quantity="angle the PID's two zeros must add at P_d, with K < 0 (180 deg rules)",
              published=d.angle_needed, unit="deg", recompute=angle_needed_numpy, tolerance=Tolerance(abs=1e-6),
              verdict="reproduced",
              note="From arg of G(P_d)/P_d evaluated with NumPy: the PI's pole at s = 0 is in the loop before "
                   "the zeros are placed."),
        Claim(id="course.ch5.req.zero", source=_COURSE, where=_WHERE,
              quantity="the double zero z (both PID zeros at s = -z) from the angle condition",
              published=d.zero, unit="1/s", recompute=lambda: zero_and_gain_by_coefficients()[0],
              tolerance=rel, verdict="reproduced",
              note="The same zero follows from matching the closed loop's characteristic polynomial to "
                   "(s - P_d)(s - conj P_d) (SymPy)."),
        Claim(id="course.ch5.req.gain", source=_COURSE, where=_WHERE,
              quantity="the loop gain K (negative) from the magnitude condition",
              published=d.gain, unit="", recompute=lambda: zero_and_gain_by_coefficients()[1],
              tolerance=rel, verdict="reproduced",
              note="The coefficient matching gives the same K, with its sign."),
        Claim(id="course.ch5.req.poles", source=_COURSE, where=_WHERE,
              quantity="closed-loop poles of the worked PID on the corrected plant, nothing cancelled",
              published=[complex(p) for p in d.poles], unit="1/s", recompute=closed_loop_poles_numpy,
              tolerance=Tolerance(abs=1e-6), verdict="reproduced",
              note="Both poles of T(s) sit at P_d and its conjugate; the third, at s = 0, is the PI's pole "
                   "that the plant's zero hides from the tilt."),
        Claim(id="course.ch5.req.feedthrough", source=_COURSE, where=_WHERE,
              quantity="y(0+) of the tilt's unit step (feedthrough of the pure derivative)",
              published=d.feedthrough, unit="", recompute=lambda: (lambda b: b * d.gains[2] / (1 + b * d.gains[2]))(
                  _plant_ab()[0]), tolerance=Tolerance(abs=1e-6), verdict="reproduced",
              note="T(infinity) = b K_d/(1 + b K_d)."),
        Claim(id="course.ch5.req.final_value", source=_COURSE, where=_WHERE,
              quantity="T(0), the tilt a unit tilt-reference step settles to",
              published=d.final_value, unit="",
              recompute=lambda: (lambda L0: L0 / (1 + L0))(_plant_ab()[0] * d.gains[1] / -_plant_ab()[1]),
              tolerance=rel, verdict="reproduced",
              note="L(0) = b K_i/(-a) after the cancellation at s = 0; the zero steady-state error required "
                   "is not met."),
        Claim(id="course.ch5.req.overshoot_final", source=_COURSE, where=_WHERE,
              quantity="overshoot against the final value (%), continuous loop", published=d.overshoot_final_pct,
              unit="%", recompute=lambda: step_info_metrics()["overshoot"], tolerance=Tolerance(abs=0.01),
              verdict="reproduced",
              note="control.step_info, which measures against the final value; above the 5 % required: the "
                   "double zero adds overshoot that the ideal second-order formula does not count."),
        Claim(id="course.ch5.req.settling_final", source=_COURSE, where=_WHERE,
              quantity="2 % settling time against the final value (s), continuous loop",
              published=d.settling_final, unit="s", recompute=lambda: step_info_metrics()["settling"],
              tolerance=Tolerance(abs=1e-3), verdict="reproduced", note="control.step_info."),
        Claim(id="course.ch5.req.sampled_poles", source=_COURSE, where=_WHERE,
              quantity="poles of the 5 ms loop (zero-order hold, Section 5.4's difference equation)",
              published=sorted((complex(p) for p in d.sampled_poles), key=lambda p: (round(p.real, 9), p.imag)),
              unit="", recompute=sampled_poles_scipy, tolerance=Tolerance(abs=1e-6), verdict="reproduced",
              note="SciPy's cont2discrete instead of control.sample_system; z = 1 is the hidden pole, the "
                   "negative real one the derivative's fast pole."),
        Claim(id="course.ch5.req.sampled_radius", source=_COURSE, where=_WHERE,
              quantity="largest |z| of the 5 ms loop's poles other than the hidden z = 1",
              published=d.sampled_radius, unit="",
              recompute=lambda: max(abs(p) for p in sampled_poles_scipy() if abs(p - 1) > 1e-6),
              tolerance=Tolerance(abs=1e-6), verdict="reproduced",
              note="Below 1: stable as seen from the tilt."),
        Claim(id="course.ch5.req.sampled_step", source=_COURSE, where=_WHERE,
              quantity="the 5 ms loop's step: overshoot against its final value (%), 2 % settling time (s)",
              published=[d.sampled_overshoot_final_pct, d.sampled_settling_final], unit="% / s",
              recompute=lambda: [sampled_metrics_by_hand()["overshoot"], sampled_metrics_by_hand()["settling"]],
              tolerance=Tolerance(abs=0.01), verdict="reproduced",
              note="Simulated sample by sample with the difference equation; settling at the first sample "
                   "after the last one outside the band."),
        Claim(id="course.ch5.req.noise_gain", source=_COURSE, where=_WHERE,
              quantity="|C(z = -1)| of the worked PID and of the thesis's PID at 5 ms ((rad/s) per rad)",
              published=[d.noise_gain, d.thesis_noise_gain], unit="(rad/s)/rad",
              recompute=lambda: [nyquist_gain_control(d.gains),
                                 nyquist_gain_control(tuple(cintra2021.EQS86_88_PID_GAINS.value))],
              tolerance=Tolerance(rel=1e-6), verdict="reproduced",
              note="python-control's frequency response at the Nyquist frequency; the derivative term "
                   "2 K_d/T dominates both."),
        Claim(id="course.ch5.req.ki_for_two_percent", source=_COURSE, where=_WHERE,
              quantity="|K_i| a PID would need for a 2 % steady-state tilt error",
              published=rd.steady_state_error_needs(), unit="(rad/s)/(rad s)", recompute=ki_for_error,
              tolerance=Tolerance(rel=1e-6), verdict="reproduced",
              note="Root-finding on python-control's DC gain of the closed loop."),
    ]
    return out
