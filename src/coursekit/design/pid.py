"""The PID controller of the course: one type, continuous and discrete.

:class:`PID` is the parallel form (cintra2021 Eq. (3), teles2019 Section 3.6)

.. math:: C(s) = K_p + \\frac{K_i}{s} + K_d s,

optionally with a first-order filter on the derivative,
:math:`K_d s / (T_f s + 1)` (``derivative_filter = T_f``). Without a
``sample_time`` it is a continuous design (:meth:`PID.transfer_function`, its
zeros, its gains). With one it is also the discrete controller a loop runs,
discretized term by term as in cintra2021 Section 5.4 (Tustin's rule for the
integral, the backward difference for the derivative), in velocity form:
``u[k] = u[k-1] + a e[k] + b e[k-1] + c e[k-2]`` with ``a = K_p + K_i T/2 + K_d/T``,
``b = -K_p + K_i T/2 - 2 K_d/T``, ``c = K_d/T`` (:func:`pid_coefficients`).
:mod:`coursekit.design.discretization` derives this with SymPy (the lesson), and
the tests check one against the other. :meth:`PID.update` runs it with output
limits and a choice of anti-windup.

The firmware of cintra2021 (Apêndices XI and XIII) runs this controller with two
quirks, available here as explicit options rather than as a second class:

* ``coefficient_sample_time``: ``dPID::updatePID`` overwrites the measured loop
  period with ``Ta = 1.0`` before computing ``a, b, c``; the firmware's
  controller is ``PID(..., sample_time=0.005, coefficient_sample_time=1.0)``
  (:meth:`PID.equivalent_gains` gives the gains that would give the same
  ``a, b, c`` at the real sample time);
* ``max_change_per_sample``: ``setSpeedMotor`` moves the motor speed towards
  the controller's output by at most ``MAX_ACCEL = 10`` units per period.

So the firmware's stability controller is
``PID(12, 1, 2, sample_time=0.005, coefficient_sample_time=1.0, u_min=-300, u_max=300, max_change_per_sample=10)``.

Sign convention (the same everywhere in the package): the error is
:math:`e = r - y` (reference minus measurement) and the controller output is
:math:`u = C\\,e`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any, Literal

import control
import numpy as np

from coursekit import validators

__all__ = ["ANTI_WINDUP", "PID", "AntiWindup", "pid_coefficients"]


def pid_coefficients(kp: float, ki: float, kd: float, sample_time: float) -> tuple[float, float, float]:
    """The coefficients ``(a, b, c)`` of ``u[k] = u[k-1] + a e[k] + b e[k-1] + c e[k-2]``.

    ``a = kp + ki*T/2 + kd/T``, ``b = -kp + ki*T/2 - 2*kd/T``, ``c = kd/T``
    (Tustin integral, backward-Euler derivative; see
    :func:`coursekit.design.discretization.derive_difference_equation`, which the
    tests check this against).
    """
    t = validators.sample_time(sample_time)
    kp = validators.gain(kp, "kp")
    ki = validators.gain(ki, "ki")
    kd = validators.gain(kd, "kd")
    return (kp + ki * t / 2.0 + kd / t,
            -kp + ki * t / 2.0 - 2.0 * kd / t,
            kd / t)


AntiWindup = Literal["clamp-stored-output", "conditional-integration"]
#: The anti-windup choices :class:`PID` understands.
ANTI_WINDUP: tuple[str, ...] = ("clamp-stored-output", "conditional-integration")

# the configuration fields shown by repr when they differ from their default
_OPTIONAL = ("sample_time", "u_min", "u_max", "anti_windup", "derivative_filter",
             "coefficient_sample_time", "max_change_per_sample")


@dataclass(eq=True, unsafe_hash=True)
class PID:
    """Parallel PID ``kp + ki/s + kd s`` (or ``kd s/(T_f s + 1)``), continuous or discrete.

    Configuration (compared by ``==`` and hashed; the running state is not):

    ``kp, ki, kd``
        the gains; any sign (a plant with negative gain may need negative
        gains), finite.
    ``sample_time``
        ``None`` for a continuous design; the sample time ``T`` (s) of the
        discrete controller that :meth:`update` runs.
    ``u_min, u_max``
        output limits, ``u_min < u_max`` (default unbounded).
    ``anti_windup``
        what the controller remembers while the output is limited (below).
    ``derivative_filter``
        ``None``, or the time constant ``T_f > 0`` (s) of the derivative's
        filter, ``K_d s / (T_f s + 1)``. (With the common parameter ``N``,
        ``T_f = K_d / (K_p N)``.) Discretized by backward Euler as well:
        ``D[k] = (T_f D[k-1] + K_d (e[k] - e[k-1])) / (T_f + T)``.
    ``coefficient_sample_time``
        ``None`` (the difference equation uses ``sample_time``), or the time
        the coefficients are computed with instead (the firmware's ``Ta = 1.0``).
    ``max_change_per_sample``
        ``None`` (no limit), or the largest change of the returned output from
        one sample to the next (the firmware's ``MAX_ACCEL = 10``), applied
        after the output limits, as the firmware's ``setSpeedMotor`` does: it
        limits what leaves the controller, not what the controller remembers.

    Without limits, every call of :meth:`update` computes, with
    ``e[k] = reference - measurement``, the velocity-form difference equation

    ``u[k] = u[k-1] + a e[k] + b e[k-1] + c e[k-2]``

    (``a, b, c`` from :func:`pid_coefficients`), in both anti-windup modes.
    With limits ``u_min < u_max`` the output is clipped,
    ``u[k] = clip(v, u_min, u_max)``, and what the controller *remembers*
    depends on ``anti_windup``:

    ``"clamp-stored-output"`` (default; cintra2021's firmware, Appendix XIII)
        the velocity form above, storing the *clipped* ``u[k]`` as the next
        ``u[k-1]``. In the velocity form the stored output is the controller's
        whole memory of its integral, so the integral cannot wind up beyond the
        limit, and when the increment ``a e[k] + b e[k-1] + c e[k-2]`` points
        back into the band (e.g. the error changes sign) the output leaves
        saturation on that same sample. The price: the stored output also
        forgets the *proportional and derivative* parts that were clipped, and
        the later increments still subtract them. After a step in the error
        that saturates the output, the next sample's increment
        ``(a + b) e = -(K_d/T - K_i T/2) e`` (the end of the derivative kick)
        can throw the output to the *opposite* limit, from where only the
        integral brings it back, at ``K_i T e`` per sample. The tests show this
        on the thesis's gains.
    ``"conditional-integration"``
        the same controller in position form, ``u = K_p e + I + K_d (e[k] - e[k-1])/T``
        with the Tustin integral ``I += K_i T (e[k] + e[k-1]) / 2``, except that
        the integral is frozen while the output is saturated and the increment
        would push it further into saturation. P and D are never forgotten;
        the integral does not wind up.

    Invalid values raise :class:`ValueError` naming the parameter, also when
    assigned after construction (``pid.kp = 2.0`` is checked). The hash follows
    the configuration: do not change a PID's gains while it is a key of a dict.
    """

    kp: float
    ki: float
    kd: float
    sample_time: float | None = None
    u_min: float = -math.inf
    u_max: float = math.inf
    anti_windup: AntiWindup = "clamp-stored-output"
    derivative_filter: float | None = None
    coefficient_sample_time: float | None = None
    max_change_per_sample: float | None = None
    _u1: float = field(default=0.0, init=False, repr=False, compare=False)
    _e1: float = field(default=0.0, init=False, repr=False, compare=False)
    _e2: float = field(default=0.0, init=False, repr=False, compare=False)
    _integral: float = field(default=0.0, init=False, repr=False, compare=False)
    _d1: float = field(default=0.0, init=False, repr=False, compare=False)
    _out: float = field(default=0.0, init=False, repr=False, compare=False)

    def __setattr__(self, name: str, value: Any) -> None:
        if name in {"kp", "ki", "kd"}:
            value = validators.gain(value, name)
        elif name in {"sample_time", "coefficient_sample_time"}:
            value = None if value is None else validators.sample_time(value, name)
        elif name in {"u_min", "u_max"}:
            value = validators.real_or_nan(name, value)
            other = "u_max" if name == "u_min" else "u_min"
            if other in self.__dict__:
                lo, hi = (value, self.__dict__[other]) if name == "u_min" else (self.__dict__[other], value)
                validators.limits(lo, hi)
        elif name == "anti_windup":
            validators.choice("anti_windup", value, ANTI_WINDUP)
        elif name in {"derivative_filter", "max_change_per_sample"}:
            value = None if value is None else validators.positive(name, value)
        object.__setattr__(self, name, value)

    def __post_init__(self) -> None:
        validators.limits(self.u_min, self.u_max)

    def __repr__(self) -> str:
        defaults = {f.name: f.default for f in fields(self)}
        shown = [f"kp={self.kp!r}", f"ki={self.ki!r}", f"kd={self.kd!r}"]
        shown += [f"{n}={getattr(self, n)!r}" for n in _OPTIONAL if getattr(self, n) != defaults[n]]
        return f"PID({', '.join(shown)})"

    # ------------------------------------------------------------------ continuous
    def transfer_function(self) -> control.TransferFunction:
        """The continuous controller: ``(kd s^2 + kp s + ki) / s`` (improper when ``kd != 0``;
        fine in series with the plant), or with the filter
        ``((kp T_f + kd) s^2 + (kp + ki T_f) s + ki) / (T_f s^2 + s)``."""
        tf_ = self.derivative_filter
        if tf_ is not None:
            num = [self.kp * tf_ + self.kd, self.kp + self.ki * tf_, self.ki]
            if self.ki == 0.0:
                return control.tf(num[:2], [tf_, 1.0])
            return control.tf(num, [tf_, 1.0, 0.0])
        if self.ki == 0.0:
            return control.tf([self.kd, self.kp], [1.0]) if self.kd else control.tf([self.kp], [1.0])
        return control.tf([self.kd, self.kp, self.ki], [1.0, 0.0])

    @property
    def zeros(self) -> np.ndarray:
        """The controller's zeros, roots of ``kd s^2 + kp s + ki`` (with the filter, of its numerator)."""
        if self.derivative_filter is not None:
            tf_ = self.derivative_filter
            return np.roots(np.trim_zeros([self.kp * tf_ + self.kd, self.kp + self.ki * tf_, self.ki], "f"))
        return np.roots(np.trim_zeros([self.kd, self.kp, self.ki], "f"))

    def as_tuple(self) -> tuple[float, float, float]:
        """``(kp, ki, kd)``."""
        return (self.kp, self.ki, self.kd)

    # ------------------------------------------------------------------ discrete
    def _coefficient_time(self) -> float:
        """The ``T`` of the difference equation's formulas: ``coefficient_sample_time``, else ``sample_time``."""
        if self.coefficient_sample_time is not None:
            return self.coefficient_sample_time
        if self.sample_time is None:
            raise ValueError("sample_time must be set for the discrete controller (it is None: a continuous PID)")
        return self.sample_time

    def _discrete_sample_time(self) -> float:
        if self.sample_time is None:
            raise ValueError("sample_time must be set for the discrete controller (it is None: a continuous PID)")
        return self.sample_time

    @property
    def coefficients(self) -> tuple[float, float, float]:
        """``(a, b, c)`` of the difference equation for the current gains, at the sample time
        (or at ``coefficient_sample_time`` when it is set). Not defined with a derivative filter."""
        if self.derivative_filter is not None:
            raise ValueError("derivative_filter: a filtered PID has no three-coefficient difference equation "
                             "(use discrete_transfer_function)")
        return pid_coefficients(self.kp, self.ki, self.kd, self._coefficient_time())

    def equivalent_gains(self, sample_time: float | None = None) -> tuple[float, float, float]:
        """The gains that give the same ``(a, b, c)`` in the Section 5.4 formulas at ``sample_time``.

        With ``T_a`` the time the coefficients are computed with (the firmware's
        1.0) and ``T`` the sample time: ``K_p = kp``, ``K_i = ki T_a / T``,
        ``K_d = kd T / T_a``. Default ``T``: the PID's ``sample_time``.
        """
        ta = self._coefficient_time()
        T = self._discrete_sample_time() if sample_time is None else validators.sample_time(sample_time)
        return self.kp, self.ki * ta / T, self.kd * T / ta

    def discrete_transfer_function(self) -> control.TransferFunction:
        """The discrete controller ``U(z)/E(z)`` with ``dt = sample_time``.

        ``(a z^2 + b z + c) / (z^2 - z)`` without a derivative filter; with one,
        ``K_p + K_i T/2 (z+1)/(z-1) + K_d (z-1)/((T_f+T) z - T_f)``. This is the
        linear controller: output limits and the rate limit are not part of it.
        """
        dt = self._discrete_sample_time()
        if self.derivative_filter is None:
            a, b, c = self.coefficients
            return control.tf([a, b, c], [1.0, -1.0, 0.0], dt)
        T, tf_ = self._coefficient_time(), self.derivative_filter
        pi_num = np.array([self.kp + self.ki * T / 2.0, -self.kp + self.ki * T / 2.0])  # over (z - 1)
        d_num = self.kd * np.array([1.0, -1.0])                                          # over ((Tf+T) z - Tf)
        d_den = np.array([tf_ + T, -tf_])
        num = np.polyadd(np.polymul(pi_num, d_den), np.polymul(d_num, [1.0, -1.0]))
        den = np.polymul([1.0, -1.0], d_den)
        return control.tf(num / den[0], den / den[0], dt)

    @property
    def state(self) -> tuple[float, float, float]:
        """``(u[k-1], e[k-1], e[k-2])``: the memory of the velocity form."""
        return self._u1, self._e1, self._e2

    @property
    def integral(self) -> float:
        """The integral term ``I`` of the position form (``"conditional-integration"`` only; else 0)."""
        return self._integral

    @property
    def last_output(self) -> float:
        """The last output returned (differs from ``u[k-1]`` only under ``max_change_per_sample``)."""
        return self._out if self.max_change_per_sample is not None else self._u1

    def reset(self) -> None:
        """Forget the past: ``u[k-1] = e[k-1] = e[k-2] = I = 0`` (and the filter's and rate limit's memory)."""
        self._u1 = self._e1 = self._e2 = self._integral = 0.0
        self._d1 = self._out = 0.0

    def update(self, reference: float, measurement: float) -> float:
        """One sample: error ``e = reference - measurement``, returns the limited output ``u[k]``."""
        r = validators.real_or_nan("reference", reference)
        y = validators.real_or_nan("measurement", measurement)
        return self.update_error(r - y)

    def update_error(self, error: float) -> float:
        """One sample driven by the error directly (``e[k] = error``); returns ``u[k]``."""
        e = validators.real_or_nan("error", error)
        self._discrete_sample_time()
        if self.derivative_filter is not None:
            u = self._update_filtered(e)
        elif self.anti_windup == "clamp-stored-output":
            a, b, c = self.coefficients
            v = self._u1 + a * e + b * self._e1 + c * self._e2
            u = min(max(v, self.u_min), self.u_max)
        else:
            T = self._coefficient_time()
            p_and_d = self.kp * e + self.kd * (e - self._e1) / T
            step = self.ki * T * (e + self._e1) / 2.0
            v = p_and_d + self._integral + step
            pushing_out = (v > self.u_max and step > 0.0) or (v < self.u_min and step < 0.0)
            if not pushing_out:
                self._integral += step
            u = min(max(p_and_d + self._integral, self.u_min), self.u_max)
        self._u1, self._e2, self._e1 = u, self._e1, e
        if self.max_change_per_sample is None:
            return u
        # the firmware's setSpeedMotor: move towards u by at most the limit
        m, prev = self.max_change_per_sample, self._out
        if prev - u > m:
            out = prev - m
        elif prev - u < -m:
            out = prev + m
        else:
            out = u
        self._out = out
        return out

    def _update_filtered(self, e: float) -> float:
        """One sample with the filtered derivative ``D[k] = (T_f D[k-1] + K_d (e[k] - e[k-1])) / (T_f + T)``."""
        T, tf_ = self._coefficient_time(), self.derivative_filter
        assert tf_ is not None
        d = (tf_ * self._d1 + self.kd * (e - self._e1)) / (tf_ + T)
        step = self.ki * T * (e + self._e1) / 2.0
        if self.anti_windup == "clamp-stored-output":
            v = self._u1 + self.kp * (e - self._e1) + step + (d - self._d1)
            u = min(max(v, self.u_min), self.u_max)
        else:
            v = self.kp * e + d + self._integral + step
            pushing_out = (v > self.u_max and step > 0.0) or (v < self.u_min and step < 0.0)
            if not pushing_out:
                self._integral += step
            u = min(max(self.kp * e + d + self._integral, self.u_min), self.u_max)
        self._d1 = d
        return u
