"""The Section 5.3 method again, on the corrected robot: a root-locus PID with a derivative filter.

cintra2021 designs ``G_PID = K (s + z_1)(s + z_2)/s`` by placing the design pole
``P_d`` (Section 5.3's 10 % overshoot and 0.5 s) with the angle condition for the
PD zero and the magnitude condition for ``K``. Redone on the corrected plant
``G(s) = b s / (s^2 - a)`` (``b < 0``), with a derivative filter
``1/(tau s + 1)`` so that the controller is proper and can be sampled:

.. math:: C(s) = K \\frac{(s + z_1)(s + z_2)}{s(\\tau s + 1)}, \\qquad
          (\\tau s + 1)(s^2 - a) + K b (s + z_1)(s + z_2) = 0 .

**The right locus for the gain's sign.** The characteristic polynomial's
coefficients are ``tau``, ``1 + K b``, ``K b (z_1 + z_2) - a tau`` and
``K b z_1 z_2 - a``: all positive only if ``K b > 0``, i.e. ``K`` has the sign of
``b`` (negative, as the thesis's plant already needed). On that branch the
negative-feedback (180°) rules apply to ``L~ = sign(b) G (s + z_1)(s + z_2)/(s(tau s + 1))``.
Seen from ``P_d`` the plant's poles at ``±sqrt(a)`` and the filter's pole take
about 248°, so the zeros must supply about 428° (68° mod 360): not one PD zero
and a PI zero near the origin as in the thesis (the angle condition then asks
the PD zero for a negative angle), but two zeros well to the left. By default
they share the angle equally (:func:`rootlocus_redesign` with ``pi_zero=None``).

**Sampled at 5 ms.** :func:`sampled_check` discretizes the plant with a
zero-order hold and the controller with Tustin's rule (as
:class:`coursekit.sim.laws.PIDLaw` runs it) and measures the step response
with and without a reference prefilter ``z_1 z_2/((s + z_1)(s + z_2))`` that
keeps the controller's zeros out of the reference path.
:func:`redesign_for_sampled_loop` lowers the design overshoot until the sampled
loop meets the requirement.

**The steady-state requirement** (Section 5.1: less than 2 % error to a step of
the tilt reference) is examined in :func:`steady_state_error`: the plant's zero
at the origin cancels the PID's integrator, so the loop is of type 0 and
``e_ss = a / (a - b k_i)`` for *every* controller of this structure, never 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np
import sympy as sp

from coursekit import metrics, validators
from coursekit.design import rootlocus as rl
from coursekit.design import specs
from coursekit.design.loops import tf_polynomials

__all__ = ["FilteredPID", "Redesign", "SampledCheck", "redesign_for_sampled_loop", "rootlocus_redesign",
           "sampled_check", "steady_state_error", "steady_state_error_symbolic", "third_pole_for_error"]

_s = control.tf("s")


@dataclass(frozen=True)
class FilteredPID:
    """``kp + ki/s + kd s/(tau s + 1)``, the plant's units."""

    kp: float
    ki: float
    kd: float
    tau: float

    def __post_init__(self) -> None:
        for name in ("kp", "ki", "kd"):
            validators.finite_number(name, getattr(self, name))
        validators.positive("tau", self.tau)

    def transfer_function(self) -> control.TransferFunction:
        return self.kp + self.ki / _s + self.kd * _s / (self.tau * _s + 1)

    def discrete(self, sample_time: float) -> control.TransferFunction:
        """Tustin's rule at ``sample_time`` (what :class:`~coursekit.sim.laws.PIDLaw` computes)."""
        return control.sample_system(self.transfer_function(), validators.sample_time(sample_time), "tustin")


@dataclass(frozen=True)
class Redesign:
    """One root-locus design: the design pole, the zeros, the signed gain and the resulting PID."""

    design_pole: complex
    design_overshoot_pct: float
    settling_time: float
    gain_sign: int               # sign of the plant's high-frequency gain b: the branch K b > 0
    deficiency_deg: float        # angle the two zeros must supply at P_d (mod 360)
    zeros: tuple[float, float]   # z_1, z_2: zeros at s = -z
    gain: float                  # K, signed
    pid: FilteredPID
    poles: np.ndarray            # continuous closed-loop poles (the cancelled s = 0 removed)


def _plant_gain_sign(plant: control.TransferFunction) -> int:
    num, _ = tf_polynomials("plant", plant)
    lead = num[np.flatnonzero(np.abs(num) > 0)[0]]
    return 1 if lead > 0 else -1


def rootlocus_redesign(plant: control.TransferFunction, overshoot_pct: float, settling_time: float,
                       tau: float, pi_zero: float | None = None) -> Redesign:
    """Place ``P_d`` by the angle and magnitude conditions on the branch ``K b > 0``. See the module docstring.

    ``pi_zero``: ``z_2``; the angle condition then gives ``z_1``. ``None``: two equal
    zeros sharing the angle. Raises :class:`ValueError` (naming ``pi_zero``) when
    no real zero can supply the rest of the angle.
    """
    validators.positive("tau", tau)
    pd_ = specs.design_pole(overshoot_pct, settling_time)
    sign = _plant_gain_sign(plant)
    base = sign * plant / (_s * (tau * _s + 1))
    total = rl.angle_deficiency(control.minreal(base, verbose=False), pd_, 1) % 360.0
    if pi_zero is None:
        z = rl.zero_for_angle(pd_, total / 2.0)
        z1 = z2 = z
    else:
        z2 = validators.positive("pi_zero", pi_zero)
        rest = (total - math.degrees(np.angle(pd_ + z2))) % 360.0
        try:
            z1 = rl.zero_for_angle(pd_, rest)
        except ValueError as exc:
            raise ValueError(f"pi_zero = {z2}: the other zero would need {rest:.1f} deg at P_d, which no real "
                             f"zero gives ({exc})") from None
    loop = control.minreal(base * (_s + z1) * (_s + z2), verbose=False)
    k = rl.locus_gain(loop, pd_)
    if k <= 0:
        raise ValueError(f"overshoot_pct/settling_time: P_d = {pd_} is not on the K b > 0 branch")
    K = sign * k
    pid = _pid_from_zeros(K, z1, z2, tau)
    cl = control.minreal(control.feedback(pid.transfer_function() * plant, 1), verbose=False)
    return Redesign(pd_, float(overshoot_pct), float(settling_time), sign, float(total), (float(z1), float(z2)),
                    float(K), pid, np.sort_complex(control.poles(cl)))


def _pid_from_zeros(K: float, z1: float, z2: float, tau: float) -> FilteredPID:
    """``K (s + z_1)(s + z_2)/(s (tau s + 1))`` as ``kp + ki/s + kd s/(tau s + 1)``.

    Partial fractions: ``ki = K z_1 z_2``; ``kp = K (z_1 + z_2) - tau ki``;
    ``kd = K - tau kp``.
    """
    ki = K * z1 * z2
    kp = K * (z1 + z2) - tau * ki
    kd = K - tau * kp
    return FilteredPID(kp, ki, kd, tau)


@dataclass(frozen=True)
class SampledCheck:
    """The design in the zero-order-hold loop at ``sample_time``."""

    sample_time: float
    poles: np.ndarray             # z-plane, the cancelled z = 1 removed
    radius: float
    t: np.ndarray
    response: np.ndarray          # tilt for a unit tilt-reference step, with the prefilter
    raw_response: np.ndarray      # without it
    overshoot_pct: float
    settling_time: float
    final_value: float

    @property
    def stable(self) -> bool:
        return self.radius < 1.0


def sampled_check(plant: control.TransferFunction, design: Redesign, sample_time: float,
                  t_final: float = 3.0) -> SampledCheck:
    """:class:`SampledCheck` of ``design`` on ``plant`` (metrics relative to the final value, as MATLAB's)."""
    T = validators.sample_time(sample_time)
    Gd = control.sample_system(plant, T, "zoh")
    cl = control.minreal(control.feedback(design.pid.discrete(T) * Gd, 1), tol=1e-9, verbose=False)
    z1, z2 = design.zeros
    F = control.sample_system(z1 * z2 / ((_s + z1) * (_s + z2)), T, "tustin")
    t = np.arange(0.0, t_final + T / 2, T)
    poles = control.poles(cl)
    radius = float(np.max(np.abs(poles)))
    _, y = control.step_response(F * cl, t)
    _, y0 = control.step_response(cl, t)
    if radius < 1.0:
        yf = float(y[-1])
        os_, ts = metrics.overshoot_pct(t, y, yf), metrics.settling_time(t, y, yf)
    else:
        yf, os_, ts = math.nan, math.nan, math.inf
    return SampledCheck(T, np.sort_complex(poles), radius, t, np.asarray(y), np.asarray(y0), os_, ts, yf)


def redesign_for_sampled_loop(plant: control.TransferFunction, overshoot_pct: float, settling_time: float,
                              tau: float, sample_time: float, pi_zero: float | None = None,
                              step_pct: float = 0.5) -> tuple[Redesign, SampledCheck]:
    """Lower the design overshoot by ``step_pct`` until the sampled loop meets both requirements.

    Raises :class:`ValueError` if no design overshoot down to 0.5 % does.
    """
    target = validators.positive("overshoot_pct", overshoot_pct)
    design_os = target
    while design_os >= 0.5:
        d = rootlocus_redesign(plant, design_os, settling_time, tau, pi_zero)
        chk = sampled_check(plant, d, sample_time)
        if chk.stable and chk.overshoot_pct <= target and chk.settling_time <= settling_time:
            return d, chk
        design_os -= validators.positive("step_pct", step_pct)
    raise ValueError(f"overshoot_pct: no design overshoot down to 0.5 % meets {target} % and {settling_time} s "
                     f"in the loop sampled at {sample_time} s")


def steady_state_error_symbolic() -> sp.Expr:
    """``e_ss`` to a unit tilt-reference step for ``G = b s/(s^2 - a)`` and ``C = (kd s^2 + kp s + ki)/(s (tau s + 1))``.

    The final-value theorem on ``E(s) = 1/(s (1 + C G))``: SymPy gives ``a/(a - b ki)``,
    independent of ``kp``, ``kd`` and ``tau``: the plant's zero at ``s = 0`` cancels
    the integrator, and no gain makes it zero.
    """
    s, a, b, kp, ki, kd, tau = sp.symbols("s a b k_p k_i k_d tau")
    C = (kd * s**2 + kp * s + ki) / (s * (tau * s + 1))
    G = b * s / (s**2 - a)
    E = 1 / (s * (1 + C * G))
    return sp.simplify(sp.limit(s * E, s, 0))


def steady_state_error(plant: control.TransferFunction, pid: FilteredPID) -> float:
    """The number: ``a / (a - b k_i)`` with ``G = b s/(s^2 - a)`` read off ``plant``."""
    num, den = tf_polynomials("plant", plant)
    num = np.trim_zeros(num, "f")
    if num.size != 2 or abs(num[-1]) > 1e-12 * abs(num[0]) or den.size != 3 or abs(den[1]) > 1e-12 * abs(den[0]):
        raise ValueError("plant must be b s / (s^2 - a)")
    b, a = num[0] / den[0], -den[2] / den[0]
    return float(a / (a - b * pid.ki))


def third_pole_for_error(plant: control.TransferFunction, design: Redesign, bound: float) -> float:
    """How fast (rad/s) the third closed-loop pole must be for ``|e_ss| <= bound`` with ``design``'s dominant poles.

    With the poles at ``P_d``, ``P_d*`` and ``-p_3`` the constant coefficient gives
    ``b k_i - a = tau wn^2 p_3``, so ``|e_ss| = a / (tau wn^2 p_3)`` and
    ``p_3 >= a / (bound tau wn^2)``.
    """
    validators.positive("bound", bound)
    num, den = tf_polynomials("plant", plant)
    a = -den[-1] / den[0]
    wn2 = abs(design.design_pole) ** 2
    return float(a / (bound * design.pid.tau * wn2))
