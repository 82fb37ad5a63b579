"""The digital twin of cintra2021's robot: the body, its two steppers and its IMU, run by the firmware's loop.

One tick of :func:`run` is one pass of the firmware's ``loop()`` (5 ms):

1. the IMU (:class:`~coursekit.sim.imu.ImuModel`) returns its 16-bit reading;
2. the firmware mirror (:class:`~coursekit.sim.firmware.Firmware`) runs ``loop()``
   and leaves the two step timers' periods;
3. each stepper turns its wheel, relative to the chassis, at the pulse rate
   its timer produces (``2 MHz / (OCR + 1)``) times ``2 pi / (200 m)`` rad per
   pulse for ``m`` micro-steps per full step. The timer's interrupt emits whole
   pulses, counted as the firmware counts them (``steps1``, ``steps2``:
   :meth:`~coursekit.sim.firmware.Firmware.timer_compare`), so the commanded wheel
   angle moves in whole micro-steps. The motors are kinematic (no missed step, no
   slip) and the rotor follows its field: the body sees the wheel's rate move
   linearly, over the tick, from the last rate to the new one (a jump would need
   an infinite torque), so its wheel angle stays within a fraction of a step of
   the pulses' (:attr:`TwinRun.steps`) except where the command chatters about
   zero at the timer's slowest rate (30.5 pulses/s): there the real wheel moves
   by single steps in whichever direction is current when the timer fires, and
   the body moves it by the average (:meth:`TwinRun.step_lag` measures the gap). The two wheels are averaged for the pitch
   motion (the model is planar); ``wiring_sign`` says which way a positive
   firmware speed turns the wheels in the model's convention;
4. the body (:class:`~coursekit.sim.body.Body`) is integrated over the tick with
   that wheel acceleration and the push, and the IMU's filter is advanced.

What the hardware would have had to give is evaluated on the whole run
afterwards (:class:`TwinRun`): each motor's torque against the stepper's (Table 9's
holding torque, constant up to 600 RPM as the thesis's Section 4.1.1 says, then
falling as 600/RPM, a constant-power approximation), the friction coefficient at
the tyres against ``friction`` (0.6 by default: rubber on a floor, an assumption),
and the IMU's saturation. A run that needs more is *not physically credible*:
it is not counted as balancing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from coursekit import validators
from coursekit.params import TwoWheeledPendulumParams, corrected_robot_params
from coursekit.sim.body import Body, body_for
from coursekit.sim.firmware import Firmware, FirmwareOptions
from coursekit.sim.imu import ImuModel, specific_force
from coursekit.sources import cintra2021 as src

__all__ = ["MICROSTEPS", "Hardware", "Push", "Scenario", "TwinRun", "corrected_params", "run", "run_arguments"]

#: The A4988's modes (Table 7): full step and 1/2, 1/4, 1/8, 1/16.
MICROSTEPS = tuple(p // int(src.EQ18_FULL_STEPS_PER_REV.value) for p in src.TABLE2_PULSES_PER_REV.value)
_FULL_STEPS = float(src.EQ18_FULL_STEPS_PER_REV.value)
#: The tilt at which the chassis is taken to lie on the floor (the run ends), degrees.
FALLEN = 80.0


#: The course's corrected robot (one definition: :func:`coursekit.params.corrected_robot_params`).
corrected_params = corrected_robot_params


@dataclass(frozen=True)
class Hardware:
    """The robot's hardware as the twin models it. See the module docstring.

    ``microstep``: micro-steps per full step (1, 2, 4, 8 or 16; the thesis does not
    say, and the listings never drive the A4988's MS pins). ``wiring_sign``: +1 if a
    positive firmware speed turns the wheels in the model's positive direction.
    ``imu_height``: m above the axle (``None``: the centre of mass, ``l``).
    ``loop_period``: s (Apêndice XI's ``sampleTime``). ``friction``: the tyres'
    friction coefficient available.
    """

    microstep: int = 16
    wiring_sign: int = -1
    imu_height: float | None = None
    noise: bool = False
    bias: bool = False
    seed: int = 0
    loop_period: float = src.APPENDIX_XI_SAMPLE_TIME.value * 1e-6
    friction: float = 0.6
    holding_torque: float = src.TABLE9_HOLDING_TORQUE.value / 100.0          # N cm -> N m
    constant_torque_rpm: float = float(src.SECTION_4_1_1_CONSTANT_TORQUE_SPEED.value)

    def __post_init__(self) -> None:
        if isinstance(self.microstep, bool) or self.microstep not in MICROSTEPS:
            raise ValueError(f"microstep must be a power of two the A4988 offers, one of {MICROSTEPS}, "
                             f"got {self.microstep!r}")
        validators.sign("wiring_sign", self.wiring_sign)
        if self.imu_height is not None:
            validators.nonnegative("imu_height", self.imu_height)
        validators.positive("loop_period", self.loop_period)
        validators.positive("friction", self.friction)
        validators.positive("holding_torque", self.holding_torque)
        validators.positive("constant_torque_rpm", self.constant_torque_rpm)
        validators.integer("seed", self.seed, 0)

    @property
    def rad_per_pulse(self) -> float:
        """Wheel rotation per STEP pulse, rad."""
        return 2.0 * math.pi / (_FULL_STEPS * self.microstep)

    def available_torque(self, rpm: np.ndarray) -> np.ndarray:
        """The stepper's torque at ``rpm`` (relative to the chassis), N m."""
        r = np.abs(np.asarray(rpm, dtype=float))
        return self.holding_torque * np.minimum(1.0, self.constant_torque_rpm / np.maximum(r, 1e-12))


@dataclass(frozen=True)
class Push:
    """A horizontal force ``force`` (N, + in the model's +x) on the chassis's centre of mass, from ``start`` for ``duration`` s."""

    start: float
    duration: float
    force: float

    def __post_init__(self) -> None:
        validators.nonnegative("start", self.start)
        validators.positive("duration", self.duration)
        validators.finite_number("force", self.force)

    @property
    def impulse(self) -> float:
        """N s."""
        return self.force * self.duration

    def mean_force(self, t0: float, t1: float) -> float:
        """The push's mean force over ``[t0, t1)``."""
        overlap = min(t1, self.start + self.duration) - max(t0, self.start)
        return self.force * overlap / (t1 - t0) if overlap > 0 else 0.0


@dataclass(frozen=True)
class Scenario:
    """One experiment: the robot held at rest at ``initial_tilt`` (degrees) and released at t = 0.

    ``commands``: ``(time, character)`` pairs sent to ``serialData`` at that time
    (``"f"``, ``"b"``, ``"T"``: the set-point ramps' directions; ``"H"``: the speed
    loop on/off). ``angle_ramp``: replaces the ``angulo`` ramp's ``(inc, dec, limit)``
    (``setInc``, ``setDec``, ``setLimit``), e.g. to make it a step.
    """

    duration: float
    initial_tilt: float = 0.0
    initial_rate: float = 0.0
    push: Push | None = None
    commands: tuple[tuple[float, str], ...] = ()
    angle_ramp: tuple[float, float, float] | None = None
    name: str = ""

    def __post_init__(self) -> None:
        validators.positive("duration", self.duration)
        validators.finite_number("initial_tilt", self.initial_tilt)
        validators.finite_number("initial_rate", self.initial_rate)
        if abs(self.initial_tilt) >= FALLEN:
            raise ValueError(f"initial_tilt must be within ±{FALLEN} degrees, got {self.initial_tilt!r}")
        if self.push is not None:
            if not isinstance(self.push, Push):
                raise ValueError(f"push must be a Push, got {type(self.push).__name__}")
            if self.push.start + self.push.duration > self.duration:
                raise ValueError(f"push must end within the run ({self.duration} s), but it ends at "
                                 f"{self.push.start + self.push.duration} s")
        cmds = tuple((validators.nonnegative("commands time", t), str(c)) for t, c in self.commands)
        object.__setattr__(self, "commands", tuple(sorted(cmds, key=lambda tc: tc[0])))
        if self.angle_ramp is not None:
            ramp = tuple(validators.positive("angle_ramp", v) for v in self.angle_ramp)
            if len(ramp) != 3:
                raise ValueError(f"angle_ramp must be (inc, dec, limit), got {self.angle_ramp!r}")
            object.__setattr__(self, "angle_ramp", ramp)


@dataclass
class TwinRun:
    """One run of the twin: per-tick records (arrays) and what the hardware would have needed."""

    scenario: Scenario
    hardware: Hardware
    options: FirmwareOptions
    t: np.ndarray                 # s, start of each tick
    tilt: np.ndarray              # deg, true, at the start of each tick
    tilt_rate: np.ndarray         # deg/s
    estimate: np.ndarray          # deg, the firmware's currentAngle
    target: np.ndarray            # deg, targetAngle
    command: np.ndarray           # speed units, controlOutput
    motor_speed: np.ndarray       # speed units, the limited speedMotor1 and speedMotor2 (n, 2)
    step_rate: np.ndarray         # pulse/s, signed, both motors (n, 2)
    wheel_rate: np.ndarray        # rad/s relative to the chassis, end of the tick (mean of the wheels)
    position: np.ndarray          # m, the axle's x
    balancing: np.ndarray         # bool
    accel: np.ndarray             # rad/s^2, the wheels' acceleration relative to the chassis over the tick
    push_force: np.ndarray        # N, over the tick
    tilt_acc: np.ndarray          # rad/s^2 at the end of the tick
    imu_raw: np.ndarray           # (n, 3) int: ay, az, gx
    fell: bool
    steps: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), dtype=int))  # pulses counted, end of tick
    loads: dict[str, np.ndarray] = field(default_factory=dict)

    def __post_init__(self) -> None:
        body = body_for(corrected_params())
        n = len(self.t)
        th = np.radians(np.append(self.tilt[1:], self.tilt[-1]))[:n]
        w = np.radians(np.append(self.tilt_rate[1:], self.tilt_rate[-1]))[:n]
        torque, friction, normal = body.loads(th, w, self.accel, self.push_force, self.tilt_acc)
        rpm = np.abs(self.wheel_rate) * 60.0 / (2.0 * math.pi)
        self.loads = {"torque": np.abs(torque), "available_torque": self.hardware.available_torque(rpm),
                      "friction": np.abs(friction) / np.maximum(normal, 1e-9), "normal": normal, "rpm": rpm}

    # -- verdicts ---------------------------------------------------------------------------------
    @property
    def torque_ratio(self) -> float:
        """Peak of needed / available motor torque while the firmware drives the motors."""
        m = self.driving
        return float(np.max(self.loads["torque"][m] / self.loads["available_torque"][m])) if m.any() else 0.0

    @property
    def peak_friction(self) -> float:
        """Peak friction coefficient the tyres needed while driving (``inf`` if a wheel left the ground)."""
        m = self.driving
        if not m.any():
            return 0.0
        if np.any(self.loads["normal"][m] <= 0):
            return math.inf
        return float(np.max(self.loads["friction"][m]))

    @property
    def imu_saturated(self) -> bool:
        """Whether any reading hit the 16-bit full scale while the firmware was driving the motors."""
        return bool(np.any(np.abs(self.imu_raw[self.driving]) >= 32767))

    @property
    def driving(self) -> np.ndarray:
        """The ticks in which the firmware drives the motors (balancing, and not past its stop angle)."""
        return self.balancing & (np.abs(self.tilt) < self.options.stop_angle)

    def limits_exceeded(self) -> list[str]:
        """Which of torque, friction and the IMU's range the run needed more of than the hardware has."""
        out = []
        if self.torque_ratio > 1.0:
            out.append("torque")
        if self.peak_friction > self.hardware.friction:
            out.append("friction")
        if self.imu_saturated:
            out.append("imu-range")
        return out

    @property
    def credible(self) -> bool:
        return not self.limits_exceeded()

    @property
    def step_angle(self) -> np.ndarray:
        """The wheels' angle relative to the chassis that the counted pulses command, rad (mean of the two)."""
        return self.steps.mean(axis=1) * self.hardware.rad_per_pulse * self.hardware.wiring_sign

    @property
    def wheel_angle(self) -> np.ndarray:
        """The body's wheel angle relative to the chassis at the end of each tick, rad."""
        p = corrected_params()
        end_tilt = np.radians(np.append(self.tilt[1:], self.tilt[-1]))
        return self.position / p.R - end_tilt

    def step_lag(self) -> float:
        """The largest gap between the body's wheel angle and the counted pulses' angle, in micro-steps."""
        gap = np.abs(self.wheel_angle[:-1] - self.step_angle[:-1])
        return float(np.max(gap) / self.hardware.rad_per_pulse) if gap.size else 0.0

    @property
    def upright(self) -> bool:
        """Did not fall, and ended balancing within 1 degree of its target, with the tilt's last second calm."""
        if self.fell or not self.balancing[-1]:
            return False
        last = self.t >= self.t[-1] - 1.0
        return bool(np.max(np.abs(self.tilt[last] - self.target[last])) < 1.0 and np.ptp(self.tilt[last]) < 2.0)

    @property
    def balanced(self) -> bool:
        """Upright at the end and physically credible."""
        return self.upright and self.credible


def _static_reading(imu: ImuModel, theta: float, g: float) -> None:
    fy, fz = specific_force(theta, 0.0, 0.0, 0.0, imu.height, g)
    imu.reset(fy, fz, 0.0)


def run_arguments(scenario: Scenario, hardware: Hardware, options: FirmwareOptions, body: Body | None) -> Body:
    """Check :func:`run`'s arguments (a bad one raises :class:`ValueError` naming it) and return the
    body it runs (``body``, or the corrected parameters' by default)."""
    if not isinstance(scenario, Scenario):
        raise ValueError(f"scenario must be a Scenario, got {type(scenario).__name__}")
    if not isinstance(hardware, Hardware):
        raise ValueError(f"hardware must be a Hardware, got {type(hardware).__name__}")
    if not isinstance(options, FirmwareOptions):
        raise ValueError(f"options must be a FirmwareOptions, got {type(options).__name__}")
    body = body or body_for(corrected_params())
    return body


def run(scenario: Scenario, hardware: Hardware = Hardware(), options: FirmwareOptions = FirmwareOptions(),
        body: Body | None = None, continue_after_fall: bool = False, law: Any = None) -> TwinRun:
    """Run ``scenario`` on the twin. See the module docstring for one tick.

    The run ends when the chassis lies on the floor (:data:`FALLEN`), unless
    ``continue_after_fall``: then the chassis stays there (tilt held, rate 0) and
    the firmware keeps running to the end of the scenario, so that what it does
    after a fall (its stop at 40°) can be seen. ``law``: a balance law
    (:mod:`coursekit.sim.laws`) that replaces the listing's cascade.
    """
    body = run_arguments(scenario, hardware, options, body)
    p = body.params
    T = hardware.loop_period
    n = int(round(scenario.duration / T))
    if n < 1:
        raise ValueError(f"scenario.duration ({scenario.duration} s) must be at least one loop period ({T} s)")
    imu = ImuModel(p.l if hardware.imu_height is None else hardware.imu_height, T, p.g,
                   hardware.noise, hardware.bias, hardware.seed)
    theta, omega = math.radians(scenario.initial_tilt), math.radians(scenario.initial_rate)
    _static_reading(imu, theta, p.g)
    fw = Firmware(options, law)
    r0 = imu.read()
    fw.setup(r0.ay, r0.az)
    if scenario.angle_ramp is not None:
        fw.angulo.set_inc(scenario.angle_ramp[0])
        fw.angulo.set_dec(scenario.angle_ramp[1])
        fw.angulo.set_limit(scenario.angle_ramp[2])
    rec: dict[str, list[Any]] = {k: [] for k in (
        "t", "tilt", "rate", "est", "target", "cmd", "ms", "sr", "wr", "x", "bal", "acc", "F", "thpp", "raw",
        "steps")}
    phase = [0.0, 0.0]
    commands = list(scenario.commands)
    rpp = hardware.rad_per_pulse * hardware.wiring_sign
    wheel_rate, phi, thpp = 0.0, 0.0, 0.0
    push = scenario.push
    fell = False
    deg = 180.0 / math.pi
    for k in range(n):
        t = k * T
        while commands and commands[0][0] <= t + 1e-12:
            fw.serial_command(commands.pop(0)[1])
        reading = imu.read()
        fw.loop(reading.ay, reading.az, reading.gx, T)
        f1, f2 = fw.step_rates()
        for i, f in enumerate((f1, f2)):
            phase[i] += abs(f) * T
            whole = int(phase[i])
            phase[i] -= whole
            fw.timer_compare(i, whole)
        new_rate = 0.5 * (f1 + f2) * rpp
        u = (new_rate - wheel_rate) / T
        force = push.mean_force(t, t + T) if push is not None else 0.0
        rec["t"].append(t)
        rec["tilt"].append(theta * deg)
        rec["rate"].append(omega * deg)
        rec["est"].append(fw.current_angle)
        rec["target"].append(fw.target_angle)
        rec["cmd"].append(fw.control_output)
        rec["ms"].append((fw.speed_motor[0], fw.speed_motor[1]))
        rec["sr"].append((f1, f2))
        rec["bal"].append(fw.balancing)
        rec["raw"].append((reading.ay, reading.az, reading.gx))
        theta, omega, thpp = body.step(theta, omega, u, force, T)
        phi += 0.5 * (wheel_rate + new_rate) * T
        wheel_rate = new_rate
        x_pp = p.R * (u + thpp)
        fy, fz = specific_force(theta, omega, thpp, x_pp, imu.height, p.g)
        imu.advance(fy, fz, omega)
        rec["wr"].append(wheel_rate)
        rec["x"].append(p.R * (phi + theta))
        rec["acc"].append(u)
        rec["F"].append(force)
        rec["thpp"].append(thpp)
        rec["steps"].append((fw.steps[0], fw.steps[1]))
        if fell or abs(theta) * deg > FALLEN or not math.isfinite(theta):
            fell = True
            if not continue_after_fall or not math.isfinite(theta):
                break
            theta, omega, thpp = math.copysign(math.radians(FALLEN), theta), 0.0, 0.0
    a = {k: np.asarray(v) for k, v in rec.items()}
    return TwinRun(scenario, hardware, options, a["t"], a["tilt"], a["rate"], a["est"], a["target"], a["cmd"],
                   a["ms"].reshape(-1, 2), a["sr"].reshape(-1, 2), a["wr"], a["x"], a["bal"].astype(bool),
                   a["acc"], a["F"], a["thpp"], a["raw"].reshape(-1, 3), fell, a["steps"].reshape(-1, 2))

