"""Root-locus design by hand: angle and magnitude conditions, zero placement, PD/PI/PID.

Conventions (used by every function here and by the widgets built on them)
---------------------------------------------------------------------------
A SISO open loop is written ``L(s) = k0 N(s) / D(s)`` with ``N`` and ``D``
monic; ``k0`` is the ratio of the leading coefficients, the zeros ``z_i`` are
the roots of ``N`` and the poles ``p_j`` the roots of ``D``.

*Angle from a zero (or pole) to a test point* ``s``: ``arg(s - z)`` in
degrees, in ``(-180, 180]``. This is pure geometry, what a student measures on
the s-plane drawing; **the sign of** ``k0`` **is not part of it**.

*The root locus* is the set of ``s`` with ``1 + k N(s)/D(s) = 0`` for some real
``k``. ``gain_sign`` is the sign of that ``k``:

``gain_sign=+1`` (negative-feedback rules)
    ``sum(zero angles) - sum(pole angles) = 180 deg (mod 360)``: a loop whose
    leading coefficient is positive, closed with negative feedback and a
    positive controller gain.
``gain_sign=-1`` ("positive-feedback rules")
    ``sum(zero angles) - sum(pole angles) = 0 deg (mod 360)``: whenever ``k < 0``,
    that is positive feedback of a positive loop, *or* negative feedback of a loop
    whose leading coefficient is negative. The second case is cintra2021's: its
    plant ``-0.8401 s / (s^2 - 91.42)`` is closed with negative feedback, and
    the thesis (Eq. (71)) rightly uses these rules. :func:`rule_sign` works the
    sign out from the loop, the feedback sign and the controller gain's sign.

Equivalently, with the full phase ``arg L(s)`` (numpy.angle of the evaluated
transfer function, ``k0`` included): a point is on the negative-feedback locus
of ``L`` for a *positive* gain when ``arg L(s) = 180 deg``, and for a negative
gain when ``arg L(s) = 0``.

*Coincidence*: a test point within ``1e-9 * max(1, |point|)`` of a pole or
zero is "on" it; the angle from it is undefined. :func:`angle_contributions`
raises :class:`ValueError` naming the pole or zero (or, with
``on_coincident="nan"``, gives NaN for that angle and for the sums);
:func:`angle_deficiency` raises; :func:`angle_deficiency_or_nan` (for widgets)
never raises and returns NaN instead.

Every bad input (NaN, infinity, bool, non-SISO system, gain sign other than
+-1, impossible angle) raises :class:`ValueError` naming the parameter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from numbers import Complex, Real
from typing import Literal

import control
import numpy as np

__all__ = [
    "AngleContributions",
    "angle_contributions",
    "angle_deficiency",
    "angle_deficiency_or_nan",
    "closed_loop",
    "closed_loop_poles",
    "gain_for_point",
    "locus_gain",
    "on_locus",
    "pd",
    "pi",
    "pid",
    "pid_from_zeros",
    "pid_gains",
    "pole_for_angle",
    "pole_zero",
    "rule_sign",
    "wrap_angle",
    "zero_for_angle",
]

#: A test point this close (relative to ``max(1, |point|)``) to a pole or zero is on it.
COINCIDENCE_RTOL = 1e-9


# ------------------------------------------------------------------ validation
from coursekit.design.specs import _real  # noqa: E402  (one validator, shared)


def _point(value: object, name: str = "point") -> complex:
    if isinstance(value, bool) or not isinstance(value, Complex):
        raise ValueError(f"{name} must be a complex number, got {value!r}")
    p = complex(value)
    if math.isnan(p.real) or math.isnan(p.imag):
        raise ValueError(f"{name} must be a number, got NaN ({p})")
    if math.isinf(p.real) or math.isinf(p.imag):
        raise ValueError(f"{name} must be finite, got {p}")
    return p


def _sign(name: str, value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, Real) or float(value) not in (1.0, -1.0):
        raise ValueError(f"{name} must be +1 or -1, got {value!r}")
    return int(value)


def _tf(sys: object, name: str = "sys") -> control.TransferFunction:
    """A SISO transfer function from ``sys`` (a TransferFunction or StateSpace)."""
    if isinstance(sys, control.StateSpace):
        sys = control.ss2tf(sys)
    if not isinstance(sys, control.TransferFunction):
        raise ValueError(f"{name} must be a control.TransferFunction or StateSpace, "
                         f"got {type(sys).__name__}")
    if sys.ninputs != 1 or sys.noutputs != 1:
        raise ValueError(f"{name} must be SISO (one input, one output), got "
                         f"{sys.noutputs} output(s) x {sys.ninputs} input(s)")
    return sys


def _coeffs(sys: control.TransferFunction, name: str) -> tuple[np.ndarray, np.ndarray]:
    nums, dens = control.tfdata(sys)
    num = np.trim_zeros(np.atleast_1d(np.asarray(nums[0][0], dtype=float)), "f")
    den = np.trim_zeros(np.atleast_1d(np.asarray(dens[0][0], dtype=float)), "f")
    if num.size == 0:
        raise ValueError(f"{name} is identically zero: it has no root locus")
    if den.size == 0:
        raise ValueError(f"{name} has a zero denominator")
    if not (np.all(np.isfinite(num)) and np.all(np.isfinite(den))):
        raise ValueError(f"{name} has non-finite coefficients")
    return num, den


def pole_zero(sys: object) -> tuple[np.ndarray, np.ndarray, float]:
    """``(zeros, poles, k0)`` of a SISO system: ``L = k0 prod(s - z) / prod(s - p)``.

    No cancellation is made: a zero on top of a pole stays in both lists.
    """
    tf = _tf(sys)
    num, den = _coeffs(tf, "sys")
    return np.roots(num), np.roots(den), float(num[0] / den[0])


def wrap_angle(angle_deg: float) -> float:
    """An angle in degrees brought into ``(-180, 180]`` (NaN stays NaN)."""
    a = float(angle_deg)
    if math.isnan(a):
        return a
    w = (a + 180.0) % 360.0 - 180.0
    return 180.0 if w == -180.0 else w


# ------------------------------------------------------------------ angle condition
@dataclass(frozen=True)
class AngleContributions:
    """The angle (degrees) from each finite zero and each pole to a test point.

    ``net = sum(zero_angles) - sum(pole_angles)`` (not wrapped). A NaN angle
    (only with ``on_coincident="nan"``) makes the sums NaN.
    """

    point: complex
    zeros: tuple[complex, ...]
    zero_angles: tuple[float, ...]
    poles: tuple[complex, ...]
    pole_angles: tuple[float, ...]
    gain: float  #: ``k0``, the ratio of leading coefficients (its sign is not in the angles)

    @property
    def zero_sum(self) -> float:
        return float(sum(self.zero_angles))

    @property
    def pole_sum(self) -> float:
        return float(sum(self.pole_angles))

    @property
    def net(self) -> float:
        return self.zero_sum - self.pole_sum

    def rows(self) -> list[tuple[str, complex, float]]:
        """``(kind, location, angle)`` rows, zeros first, for a table."""
        return ([("zero", z, a) for z, a in zip(self.zeros, self.zero_angles)]
                + [("pole", p, a) for p, a in zip(self.poles, self.pole_angles)])


def _angles(roots: np.ndarray, point: complex, kind: str,
            on_coincident: str) -> tuple[tuple[complex, ...], tuple[float, ...]]:
    scale = COINCIDENCE_RTOL * max(1.0, abs(point))
    locs, angs = [], []
    for r in sorted((complex(r) for r in roots), key=lambda c: (-c.real, -c.imag)):
        d = point - r
        if abs(d) <= scale:
            if on_coincident == "raise":
                raise ValueError(
                    f"point {point} is on a {kind} of sys (at {r}): the angle from a {kind} "
                    "to itself is undefined")
            angs.append(math.nan)
        else:
            angs.append(wrap_angle(math.degrees(math.atan2(d.imag, d.real))))
        locs.append(r)
    return tuple(locs), tuple(angs)


def angle_contributions(sys: object, point: complex, *,
                        on_coincident: Literal["raise", "nan"] = "raise") -> AngleContributions:
    """Angles from every finite zero and pole of ``sys`` to ``point`` (module conventions).

    Zeros and poles are listed in order of decreasing real part. A point on a
    pole or zero raises :class:`ValueError` naming it, or gives NaN for that
    angle with ``on_coincident="nan"``.
    """
    if on_coincident not in ("raise", "nan"):
        raise ValueError(f"on_coincident must be 'raise' or 'nan', got {on_coincident!r}")
    zeros, poles, k0 = pole_zero(sys)
    s = _point(point)
    zl, za = _angles(zeros, s, "zero", on_coincident)
    pl, pa = _angles(poles, s, "pole", on_coincident)
    return AngleContributions(s, zl, za, pl, pa, k0)


def angle_deficiency(sys, point: complex, gain_sign: int = 1) -> float:
    """The angle (deg, in ``(-180, 180]``) a compensator must add at ``point`` for it to be on the locus.

    ``theta`` such that ``sum(zero angles) + theta - sum(pole angles)`` is
    ``180 (mod 360)`` for ``gain_sign=+1`` (negative-feedback rules) or
    ``0 (mod 360)`` for ``gain_sign=-1`` (positive-feedback rules; module
    docstring). A positive ``theta`` can come from one zero
    (:func:`zero_for_angle`), a negative one from one pole
    (:func:`pole_for_angle`). Raises :class:`ValueError` if ``point`` is on a
    pole or zero of ``sys``, or for bad inputs.
    """
    sgn = _sign("gain_sign", gain_sign)
    c = angle_contributions(sys, point)
    target = 180.0 if sgn == 1 else 0.0
    return wrap_angle(target - c.net)


def angle_deficiency_or_nan(sys, point: complex, gain_sign: int = 1) -> float:
    """:func:`angle_deficiency`, but NaN instead of any exception (for widget callbacks)."""
    try:
        return angle_deficiency(sys, point, gain_sign)
    except (ValueError, TypeError, ArithmeticError, np.linalg.LinAlgError):
        return math.nan


def on_locus(sys: object, point: complex, gain_sign: int = 1, tol_deg: float = 1e-6) -> bool:
    """Whether ``point`` satisfies the angle condition of ``sys`` within ``tol_deg``.

    A point on an open-loop pole or zero is on the locus (gain 0 or infinity).
    """
    tol = _real("tol_deg", tol_deg)
    sgn = _sign("gain_sign", gain_sign)
    c = angle_contributions(sys, point, on_coincident="nan")
    if math.isnan(c.net):
        return True
    return abs(wrap_angle((180.0 if sgn == 1 else 0.0) - c.net)) <= tol


def rule_sign(sys: object, *, controller_gain: float = 1.0, feedback: int = -1) -> int:
    """The ``gain_sign`` for the angle condition of the loop ``controller_gain * sys``.

    With ``feedback=-1`` the characteristic equation is ``1 + K k0 N/D = 0``,
    with ``feedback=+1`` it is ``1 - K k0 N/D = 0``; the root-locus gain is
    ``k = -feedback * K * k0`` and this returns its sign. cintra2021: ``sys`` =
    its plant (``k0 = -0.8401``), ``K > 0``, negative feedback, so ``-1``
    (positive-feedback rules).
    """
    K = _real("controller_gain", controller_gain)
    if K == 0.0:
        raise ValueError("controller_gain must be nonzero (only its sign matters)")
    fb = _sign("feedback", feedback)
    _z, _p, k0 = pole_zero(sys)
    return 1 if -fb * K * k0 > 0 else -1


def zero_for_angle(point: complex, angle_deg: float) -> float:
    """``z`` such that a real zero at ``s = -z`` contributes ``angle_deg`` at ``point``.

    The zero's factor is then ``(s + z)`` (the form of :func:`pd`): with
    ``point = -sigma + j omega_d``, ``tan(theta) = omega_d / (z - sigma)``,
    ``z = omega_d / tan(theta) + sigma`` (cintra2021 Eqs. (73)-(74)). A real
    zero seen from a point in the upper half-plane contributes an angle strictly
    between 0 and 180 deg (from the lower half-plane, between -180 and 0); 0 or
    180 would need a zero at infinity, and an angle of the other sign needs a
    pole (:func:`pole_for_angle`): both raise :class:`ValueError` naming
    ``angle_deg``. ``angle_deg`` is first wrapped into ``(-180, 180]``.
    """
    s = _point(point)
    if s.imag == 0.0:
        raise ValueError(f"point must be off the real axis (a real zero seen from a real point "
                         f"contributes only 0 or 180 deg), got {s}")
    theta = wrap_angle(_real("angle_deg", angle_deg))
    if s.imag < 0:
        s, theta = s.conjugate(), -theta
    if not 0.0 < theta < 180.0:
        raise ValueError(
            f"angle_deg must make a real zero possible: from {complex(point)} a zero contributes "
            f"strictly between {'0 and 180' if complex(point).imag > 0 else '-180 and 0'} deg, "
            f"got {wrap_angle(float(angle_deg))} (0 or 180 puts the zero at infinity; "
            "the other sign needs a pole, pole_for_angle)")
    r = math.radians(theta)
    location = s.real - s.imag * math.cos(r) / math.sin(r)
    return -location


def pole_for_angle(point: complex, angle_deg: float) -> float:
    """``p`` such that a real pole at ``s = -p`` contributes ``angle_deg`` (negative) at ``point``.

    A pole subtracts its geometric angle, so from the upper half-plane it
    contributes strictly between -180 and 0 deg; anything else raises
    :class:`ValueError` naming ``angle_deg``.
    """
    theta = wrap_angle(_real("angle_deg", angle_deg))
    try:
        return zero_for_angle(point, -theta)
    except ValueError as exc:
        if str(exc).startswith("angle_deg"):
            s = complex(point)
            raise ValueError(
                f"angle_deg must make a real pole possible: from {s} a pole contributes strictly "
                f"between {'-180 and 0' if s.imag > 0 else '0 and 180'} deg, got {theta}") from None
        raise


# ------------------------------------------------------------------ magnitude condition
def gain_for_point(sys: object, point: complex) -> float:
    """The magnitude condition: ``K = 1 / |L(point)|`` (cintra2021 Eq. (76)), always >= 0.

    Only a magnitude. Which sign the gain needs follows from the angle
    condition: ``+K`` (negative feedback, a positive gain) if
    ``arg L(point) = 180 deg``, ``-K`` if ``arg L(point) = 0``;
    :func:`locus_gain` returns the signed value and checks that ``point`` is on
    the locus at all (this function does not: off the locus the number puts no
    closed-loop pole at ``point``). ``0`` at a pole of ``L`` (the locus starts
    there), ``inf`` at a zero (it ends there), NaN on a pole and a zero at
    once (a cancelled pair), each within the coincidence tolerance.
    """
    zeros, poles, k0 = pole_zero(sys)
    s = _point(point)
    scale = COINCIDENCE_RTOL * max(1.0, abs(s))
    on_pole = bool(poles.size) and float(np.min(np.abs(s - poles))) <= scale
    on_zero = bool(zeros.size) and float(np.min(np.abs(s - zeros))) <= scale
    if on_pole and on_zero:
        return math.nan
    if on_pole:
        return 0.0
    if on_zero:
        return math.inf
    num = float(np.prod(np.abs(s - poles))) if poles.size else 1.0
    den = abs(k0) * (float(np.prod(np.abs(s - zeros))) if zeros.size else 1.0)
    return num / den


def locus_gain(sys: object, point: complex, tol_deg: float = 1e-6) -> float:
    """The real ``k`` with ``1 + k L(point) = 0``: ``k = -1 / L(point)``.

    ``k > 0``: close the loop ``k L`` with negative feedback; ``k < 0``: the
    same with a negative gain (``control.root_locus_map(L, [k])`` accepts both).
    Raises :class:`ValueError` naming ``point`` if the angle condition fails by
    more than ``tol_deg`` for both signs (no real gain puts a pole there), or if
    ``point`` is a zero of ``L``.
    """
    tol = _real("tol_deg", tol_deg)
    K = gain_for_point(sys, point)
    if math.isnan(K):
        raise ValueError(f"point {complex(point)} is on both a pole and a zero of sys (a cancelled "
                         "pair): the gain there is undefined")
    if math.isinf(K):
        raise ValueError(f"point {complex(point)} is a zero of sys: only an infinite gain puts a "
                         "closed-loop pole there")
    if K == 0.0:
        return 0.0
    c = angle_contributions(sys, point)
    phase = wrap_angle(c.net + (180.0 if c.gain < 0 else 0.0))  # arg L(point), k0 included
    if abs(wrap_angle(phase - 180.0)) <= tol:
        return K
    if abs(phase) <= tol:
        return -K
    raise ValueError(
        f"point {complex(point)} is not on the root locus of sys for either sign of gain: "
        f"arg L(point) = {phase:.6g} deg, not 0 or 180; a compensator must add "
        f"{wrap_angle(180.0 - phase):.6g} deg (gain > 0) or {wrap_angle(-phase):.6g} deg (gain < 0)")


# ------------------------------------------------------------------ compensators
def pd(zero: float, gain: float) -> control.TransferFunction:
    """PD compensator ``gain * (s + zero)`` (improper: a pure derivative term)."""
    z, K = _real("zero", zero), _real("gain", gain)
    return control.tf([K, K * z], [1.0])


def pi(zero: float, gain: float) -> control.TransferFunction:
    """PI compensator ``gain * (s + zero) / s``."""
    z, K = _real("zero", zero), _real("gain", gain)
    return control.tf([K, K * z], [1.0, 0.0])


def pid_from_zeros(pd_zero: float, pi_zero: float, gain: float) -> control.TransferFunction:
    """PID ``gain * (s + pd_zero) (s + pi_zero) / s`` (cintra2021 Eq. (84)).

    Equals ``Kd s + Kp + Ki / s`` with the gains of :func:`pid_gains`.
    """
    kp, ki, kd = pid_gains(pd_zero, pi_zero, gain)
    return pid(kp, ki, kd)


def pid_gains(pd_zero: float, pi_zero: float, gain: float) -> tuple[float, float, float]:
    """``(Kp, Ki, Kd)`` from ``K (s + a)(s + b) / s = K s + K (a + b) + K a b / s``.

    ``Kp = K (a + b)``, ``Ki = K a b``, ``Kd = K``.
    """
    a, b, K = _real("pd_zero", pd_zero), _real("pi_zero", pi_zero), _real("gain", gain)
    return K * (a + b), K * a * b, K


def pid(kp: float, ki: float, kd: float) -> control.TransferFunction:
    """Ideal PID ``Kp + Ki / s + Kd s = (Kd s^2 + Kp s + Ki) / s`` (no derivative filter)."""
    p, i, d = _real("kp", kp), _real("ki", ki), _real("kd", kd)
    return control.tf([d, p, i], [1.0, 0.0])


# ------------------------------------------------------------------ closing the loop
def _strip_common_s(num: np.ndarray, den: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Remove factors of ``s`` common to both (exactly zero trailing coefficients)."""
    k = 0
    while k < min(num.size, den.size) - 1 and num[num.size - 1 - k] == 0.0 and den[den.size - 1 - k] == 0.0:
        k += 1
    if k:
        num, den = num[: num.size - k], den[: den.size - k]
    return num, den


def closed_loop(plant: object, controller: object, sign: int = -1) -> control.TransferFunction:
    """``T = C G / (1 - sign C G)`` (``control.feedback(C*G, 1, sign)``), unity feedback.

    ``sign=-1``: negative feedback (the usual, ``T = CG / (1 + CG)``). Factors
    of ``s`` common to the numerator and the denominator are cancelled exactly
    (a PI's pole at the origin against a plant zero at the origin, as in
    cintra2021); no other cancellation is made. Raises :class:`ValueError`
    for a non-SISO system, a sign other than +-1, or an ill-posed loop
    (``1 - sign L(inf) = 0``, the closed loop would be improper). The
    denominator is made monic, so the coefficients compare with printed forms.
    """
    fb = _sign("sign", sign)
    G = _tf(plant, "plant")
    C = _tf(controller, "controller")
    T = control.feedback(C * G, 1, sign=fb)
    num, den = _coeffs(T, "closed loop")
    num, den = _strip_common_s(num, den)
    if num.size > den.size:
        raise ValueError("the loop is ill-posed: 1 - sign * L(inf) = 0, so the closed loop is improper")
    return control.tf(num / den[0], den / den[0], G.dt)


def closed_loop_poles(plant: object, controller: object, sign: int = -1) -> np.ndarray:
    """Poles of :func:`closed_loop`, sorted by decreasing real part."""
    T = closed_loop(plant, controller, sign)
    _, dens = control.tfdata(T)
    poles = np.roots(np.trim_zeros(np.asarray(dens[0][0], dtype=float), "f"))
    return np.array(sorted(poles, key=lambda c: (-c.real, -c.imag)))
