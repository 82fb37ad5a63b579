"""Chapter 10's state-feedback design: discrete LQR on the four-state model, with a steady-state Kalman filter.

The gain is a discrete LQR at 5 ms with Bryson's rule (:data:`MAXIMA`: each state
and the input weighted by one over the square of its largest acceptable value).
Compared with :func:`coursekit.design.lqr.example_robot_lqr` it asks the motors
for less: 40 rad/s^2 of wheel acceleration instead of 100. The example's faster
loop (crossover about 40 rad/s) balances the linear model but oscillates on the
twin, where the gyro's 10 Hz filter, the complementary filter's lag and the
``MAX_ACCEL`` limit eat its phase margin; at 40 rad/s^2 the crossover drops and
the twin balances in every mode the hardware allows.
The estimator (:func:`coursekit.design.lqr.kalman_gain`, current form) uses what
the robot measures, each with the noise the twin's sensor chain gives it:

* the firmware's tilt estimate (the complementary filter of Eq. (103)), standard
  deviation :data:`TILT_NOISE` rad (its error under the chassis's own acceleration);
* the gyro's rate, :data:`RATE_NOISE` rad/s (datasheet noise behind the 10 Hz filter,
  and the filter's lag);
* the wheel angle from the step count, quantized to one micro-step (uniform, so
  ``step / sqrt(12)``).

The wheel rate is not estimated: the firmware commands it
(:class:`coursekit.sim.laws.StateFeedbackLaw`).
"""

from __future__ import annotations

import math
from functools import lru_cache

import control
import numpy as np

from coursekit.design import lqr
from coursekit.models import twip_statespace
from coursekit.sim.laws import StateFeedbackLaw, Units
from coursekit.sources import cintra2021 as src

__all__ = ["MAXIMA", "RATE_NOISE", "TILT_NOISE", "estimator", "lqr_design", "lqr_law", "lqr_loop_at_input", "weights"]

#: Standard deviations the estimator assumes for the tilt estimate (rad) and the gyro (rad/s).
TILT_NOISE = math.radians(0.5)
RATE_NOISE = math.radians(1.0)
#: Process noise per sample: a disturbance of the tilt rate (rad/s), e.g. an unmodelled push.
PROCESS_NOISE = 0.02
_T = src.SECTION_5_4_SAMPLE_TIME.value
#: Bryson's rule: the largest acceptable tilt (rad), tilt rate (rad/s), wheel angle (rad: 2 cm of travel),
#: wheel rate (rad/s) and wheel acceleration (rad/s^2).
MAXIMA = {"tilt": math.radians(10.0), "tilt_rate": 2.0, "wheel_angle": 0.5, "wheel_rate": 10.0,
          "wheel_acceleration": 40.0}


def weights(maxima: dict[str, float] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``(Q, R)`` by Bryson's rule from ``maxima`` (default :data:`MAXIMA`): each weight is 1/max^2."""
    m = MAXIMA if maxima is None else maxima
    labels = twip_statespace.state_space().state_labels
    return (np.diag([1.0 / m[n] ** 2 for n in labels]),
            np.array([[1.0 / m["wheel_acceleration"] ** 2]]))


@lru_cache(maxsize=2)
def lqr_design(discrete: bool = True) -> lqr.StateFeedbackDesign:
    """The chapter's LQR: discrete at 5 ms (or the continuous one with the same weights)."""
    Q, R = weights()
    sys = twip_statespace.state_space()
    return lqr.dlqr_gains(sys, Q, R, _T) if discrete else lqr.lqr_gains(sys, Q, R)


def _measured() -> control.StateSpace:
    sys = twip_statespace.state_space()
    C = np.eye(4)[:3]                  # tilt, tilt rate, wheel angle
    return control.ss(sys.A, sys.B, C, np.zeros((3, 1)), states=sys.state_labels,
                      outputs=["tilt", "tilt_rate", "wheel_angle"], inputs=sys.input_labels)


@lru_cache(maxsize=8)
def estimator(microstep: int) -> lqr.EstimatorDesign:
    """The steady-state Kalman filter for ``microstep`` (its step count's quantization)."""
    step = Units(microstep).rad_per_pulse
    Rn = np.diag([TILT_NOISE**2, RATE_NOISE**2, step**2 / 12.0])
    Qn = np.diag([1e-8, PROCESS_NOISE**2, 1e-8, 1e-8])
    return lqr.kalman_gain(_measured(), Qn, Rn, _T)


def lqr_law(units: Units) -> StateFeedbackLaw:
    """The LQR design with its estimator as a balance law for ``units``."""
    design = lqr_design()
    est = estimator(units.microstep)
    sysd = est.sys
    return StateFeedbackLaw(sysd.A, sysd.B[:, 0], sysd.C, design.K[0], est.L, units, _T)


def lqr_loop_at_input(sample_time: float | None = _T) -> control.StateSpace:
    """``K (zI - A)^-1 B`` (or ``K (sI - A)^-1 B``): the full-state loop broken at the plant input."""
    if sample_time is None:
        d = lqr_design(discrete=False)
        return control.ss(d.sys.A, d.sys.B, d.K, 0)
    d = lqr_design()
    return control.ss(d.sys.A, d.sys.B, d.K, 0, d.sys.dt)
