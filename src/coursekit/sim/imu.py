"""The MPU-6050 as the firmware configures and reads it (cintra2021 Apêndices XI, XIV, XV).

What the setup code writes (``Mpu6050::init``, Apêndice XV): ``GYRO_CONFIG = 0``
(full scale ±250 °/s, 131 LSB per °/s), ``ACCEL_CONFIG = 0`` (±2 g, 16384 LSB
per g) and ``CONFIG = 0b101`` (digital low-pass filter, DLPF, at about 10 Hz);
those numbers are read from :data:`coursekit.sources.cintra2021.APPENDIX_XV_IMU_CONFIG`.

What the chip does with them is not in the thesis; the figures below are from
the datasheet the thesis cites (InvenSense, *MPU-6000 and MPU-6050 Product
Specification*, revision 3.4, Tables 6.1 and 6.2) and its register map
(revision 4.2, register 26, ``DLPF_CFG = 5``):

* gyro rate-noise spectral density 0.005 °/s/√Hz; accelerometer noise 400 µg/√Hz;
* with ``DLPF_CFG = 5`` the filter delays the accelerometer by 13.8 ms and the
  gyro by 13.4 ms (bandwidth 10 Hz, internal rate 1 kHz).

The model:

* **Where it sits.** The chip is on the chassis at height ``height`` above the
  axle, on the chassis's axis; the thesis does not say where, so it is a
  parameter. Its accelerometer measures the *specific force* there (the
  acceleration of that point minus gravity), so the chassis's own acceleration
  enters the tilt the firmware computes from it. Axes: the firmware's
  ``atan2(ay, az)`` is the tilt at rest (calibrated upright, so ``ay = 0`` and
  ``az = 1 g`` there), and ``gx`` is the tilt rate with the same sign.
* **Filter.** The DLPF as a first-order low-pass per loop period whose time
  constant is the datasheet's delay (a first-order filter delays a slow signal by
  its time constant).
* **Noise and bias** (switches ``noise`` and ``bias``, seeded). White noise of the
  datasheet density over the filter's noise bandwidth (π/2 × 10 Hz). The setup
  writes calibration offsets (Apêndice XI) found by ``Mpu6050::calibration``, which
  stops once every mean is within its dead zone (Apêndice XV: 8 LSB accelerometer,
  1 LSB gyro); the residual bias is drawn uniformly within those dead zones.
* **Quantization.** Each reading is rounded to a 16-bit integer and saturates at
  the full scale (±32767).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from coursekit import validators
from coursekit.sources import cintra2021 as src

__all__ = ["DATASHEET", "ImuModel", "ImuReading", "int16", "specific_force"]

_GYRO_FS, _ACCEL_FS, _ACCEL_LSB_PER_G, _DLPF_HZ = src.APPENDIX_XV_IMU_CONFIG.value
_ACCEL_DEADZONE, _GYRO_DEADZONE = src.APPENDIX_XV_DEADZONES.value

#: The datasheet figures the model uses (not printed in the thesis; see the module docstring).
DATASHEET = {
    "gyro_noise_density": 0.005,        # deg/s/sqrt(Hz), product specification Table 6.1
    "accel_noise_density": 400e-6,      # g/sqrt(Hz), product specification Table 6.2
    "accel_delay": 13.8e-3,             # s, register map, register 26, DLPF_CFG = 5
    "gyro_delay": 13.4e-3,              # s, same row
}
_INT16_MAX = 32767


@dataclass(frozen=True)
class ImuReading:
    """One ``getMotion`` call: the raw 16-bit ``ay``, ``az`` and ``gx`` the firmware uses."""

    ay: int
    az: int
    gx: int


def specific_force(theta: float, omega: float, theta_pp: float, x_pp: float, height: float,
                   g: float) -> tuple[float, float]:
    """``(f_y, f_z)``, m/s^2: the specific force at ``height`` on the chassis axis, in the chip's axes.

    The point is at ``(x + h sin(theta), R + h cos(theta))``; its acceleration is
    ``(x'' + h (theta'' cos - omega^2 sin), -h (theta'' sin + omega^2 cos))``; the
    specific force is that minus gravity ``(0, -g)``. ``f_z`` is along the chassis
    axis; ``f_y`` is against the direction of travel, so that at rest
    ``atan2(f_y, f_z) = theta``.
    """
    s, c = math.sin(theta), math.cos(theta)
    ax = x_pp + height * (theta_pp * c - omega * omega * s)
    ay = -height * (theta_pp * s + omega * omega * c) + g
    return -(ax * c - ay * s), ax * s + ay * c


def int16(value: float) -> int:
    """``value`` as the chip's 16-bit word: rounded, then saturated."""
    q = int(round(value))
    return _INT16_MAX if q > _INT16_MAX else (-_INT16_MAX - 1 if q < -_INT16_MAX - 1 else q)


@dataclass
class ImuModel:
    """The chip on the robot: filter state, noise and bias. See the module docstring.

    ``height``: m above the axle. ``period``: the loop period, s (the filter is
    advanced once per period). ``g``: m/s^2, to express accelerations in g.
    """

    height: float
    period: float
    g: float
    noise: bool = False
    bias: bool = False
    seed: int = 0
    _fy: float = field(default=0.0, init=False)
    _fz: float = field(default=0.0, init=False)
    _rate: float = field(default=0.0, init=False)

    def __post_init__(self) -> None:
        validators.finite_number("height", self.height)
        if self.height < 0:
            raise ValueError(f"height must be >= 0 m above the axle, got {self.height!r}")
        validators.positive("period", self.period)
        validators.positive("g", self.g)
        for name in ("noise", "bias"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} must be True or False, got {getattr(self, name)!r}")
        self._rng = np.random.default_rng(self.seed)
        self.accel_lsb = _ACCEL_LSB_PER_G / self.g                    # LSB per m/s^2
        self.gyro_lsb = src.APPENDIX_XI_GYRO_SCALE.value * 180.0 / math.pi  # LSB per rad/s
        self._alpha_a = math.exp(-self.period / DATASHEET["accel_delay"])
        self._alpha_g = math.exp(-self.period / DATASHEET["gyro_delay"])
        bandwidth = math.pi / 2.0 * _DLPF_HZ
        self.accel_sigma = DATASHEET["accel_noise_density"] * math.sqrt(bandwidth) * _ACCEL_LSB_PER_G
        self.gyro_sigma = (DATASHEET["gyro_noise_density"] * math.sqrt(bandwidth)
                           * src.APPENDIX_XI_GYRO_SCALE.value)
        if self.bias:
            self.bias_lsb = tuple(float(b) for b in self._rng.uniform(
                -1.0, 1.0, 3) * np.array([_ACCEL_DEADZONE, _ACCEL_DEADZONE, _GYRO_DEADZONE]))
        else:
            self.bias_lsb = (0.0, 0.0, 0.0)

    def reset(self, fy: float, fz: float, rate: float) -> None:
        """Settle the filter on a steady signal (the robot held still before the run)."""
        self._fy, self._fz, self._rate = fy, fz, rate

    def advance(self, fy: float, fz: float, rate: float) -> None:
        """Advance the DLPF by one loop period towards the true specific force and rate."""
        a, b = self._alpha_a, self._alpha_g
        self._fy = a * self._fy + (1.0 - a) * fy
        self._fz = a * self._fz + (1.0 - a) * fz
        self._rate = b * self._rate + (1.0 - b) * rate

    def read(self) -> ImuReading:
        """``getMotion``: the filtered values, with bias and noise, quantized to 16 bits."""
        ay = self._fy * self.accel_lsb + self.bias_lsb[0]
        az = self._fz * self.accel_lsb + self.bias_lsb[1]
        gx = self._rate * self.gyro_lsb + self.bias_lsb[2]
        if self.noise:
            n = self._rng.standard_normal(3)
            ay += self.accel_sigma * n[0]
            az += self.accel_sigma * n[1]
            gx += self.gyro_sigma * n[2]
        return ImuReading(int16(ay), int16(az), int16(gx))

    @property
    def full_scale(self) -> tuple[float, float]:
        """The accelerometer's and the gyro's full scale, m/s^2 and rad/s."""
        return _ACCEL_FS * self.g, math.radians(_GYRO_FS)
