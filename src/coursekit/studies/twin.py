"""Chapter 7: cintra2021's Section 7.2 experiments rerun on the digital twin (:mod:`coursekit.sim.twin`).

Each experiment is a :class:`~coursekit.sim.twin.Scenario`; each is run for every
micro-step mode (:data:`~coursekit.sim.twin.MICROSTEPS`) in one of two firmware
configurations (:data:`CONFIGS`): ``"stability"`` (the stability PID alone, the
target angle from the ``angulo`` ramp: ``speedStatus`` off, which Figs. 45 and 46
need) and ``"cascade"`` (the listing as printed, ``speedStatus = true``).

* :func:`release`: held still at Fig. 43's 3° and let go (Fig. 43);
* :func:`push`: a push of given impulse, 0.1 s long, after 2 s of balancing (Fig. 44);
* :func:`setpoint_program`: the target angle changed every 2 s (Fig. 45's routine,
  which is not in the listings: here it is the ``angulo`` ramp driven by the
  Bluetooth commands ``f``, ``T``, ``b``, ``T``, with the ramp made a step
  (``setInc``/``setDec`` equal to its limit) for Fig. 45 and as printed for Fig. 46);
* :func:`lean`: a steady lean command (Section 7.2's last paragraph);
* :func:`recoverable_tilt` and :func:`largest_push`: the largest initial tilt and
  the largest push the firmware recovers from, by bisection, and what fails
  first just beyond (:func:`first_limit`).

Everything returns data; the chapter draws it (:mod:`coursekit.views.figures.twin`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from coursekit import metrics, validators
from coursekit.sim.firmware import FirmwareOptions
from coursekit.sim.twin import MICROSTEPS, Hardware, Push, Scenario, TwinRun, run
from coursekit.sources import cintra2021 as src

__all__ = [
    "CONFIGS",
    "PUSH_DURATION",
    "Recovery",
    "Regulation",
    "SetpointStep",
    "first_limit",
    "largest_push",
    "lean",
    "push",
    "recoverable_tilt",
    "regulation",
    "release",
    "setpoint_program",
    "setpoint_steps",
]

#: The two firmware configurations the experiments are run in.
CONFIGS: dict[str, FirmwareOptions] = {"stability": FirmwareOptions(speed_status=False),
                                       "cascade": FirmwareOptions()}
#: How long a push lasts, s (the thesis does not say; a short shove).
PUSH_DURATION = 0.1
_PERIOD = src.FIG45_SETPOINT_PERIOD.value
_SPEED_LIMIT = float(src.APPENDIX_XI_SPEED_LIMIT.value)


def _config(config: str) -> FirmwareOptions:
    return CONFIGS[validators.choice("config", config, tuple(CONFIGS))]


def _hardware(microstep: int, **kw: object) -> Hardware:
    return Hardware(microstep=microstep, **kw)  # type: ignore[arg-type]


# ----------------------------------------------------------------------------- the experiments
@lru_cache(maxsize=64)
def release(microstep: int, config: str = "stability", tilt: float = src.FIG43_RELEASE_ANGLE.value,
            duration: float = 6.0) -> TwinRun:
    """Fig. 43: the robot held at rest at ``tilt`` degrees and released (the firmware engages below 5°)."""
    return run(Scenario(duration, tilt, name="release"), _hardware(microstep), _config(config))


@lru_cache(maxsize=128)
def push(microstep: int, impulse: float, config: str = "stability", start: float = 2.0,
         duration: float = 6.0) -> TwinRun:
    """Fig. 44: balancing from rest upright, then a push of ``impulse`` N s over :data:`PUSH_DURATION`."""
    p = Push(start, PUSH_DURATION, impulse / PUSH_DURATION)
    return run(Scenario(duration, 0.0, push=p, name="push"), _hardware(microstep), _config(config))


def _program(cycles: int) -> tuple[tuple[float, str], ...]:
    return tuple((_PERIOD * (1 + i), c) for i, c in enumerate("fTbT" * cycles))


@lru_cache(maxsize=64)
def setpoint_program(microstep: int, kind: str = "step", amplitude: float | None = None,
                     config: str = "stability", cycles: int = 2) -> TwinRun:
    """Figs. 45-46: from near 5° (Fig. 45's start), the target angle changed every 2 s: +A, 0, -A, 0, ...

    ``kind="step"``: the ``angulo`` ramp with increment and decrement equal to its
    limit ``A`` (a step per period); ``"ramp"``: the ramp as printed (0.05° up,
    0.1° down per period, limit 5°) with ``A`` as its limit. ``A`` defaults to the
    printed limit. The start tilt is 90 % of Fig. 45's 5°: at 5° exactly the
    firmware never engages (``abs(currentAngle) < 5``).
    """
    validators.choice("kind", kind, ("step", "ramp"))
    inc, dec, limit = src.APPENDIX_XI_ANGLE_RAMP.value
    a = limit if amplitude is None else validators.positive("amplitude", amplitude)
    ramp = (a, a, a) if kind == "step" else (inc, dec, a)
    sc = Scenario(_PERIOD * (1 + 4 * cycles), 0.9 * src.FIG45_START_ANGLE.value, commands=_program(cycles),
                  angle_ramp=ramp, name=f"setpoint-{kind}")
    return run(sc, _hardware(microstep), _config(config))


@lru_cache(maxsize=64)
def lean(microstep: int, angle: float, duration: float = 12.0) -> TwinRun:
    """A steady lean: the ``angulo`` ramp (as printed, limit ``angle``) sent ``f`` at 1 s and held."""
    inc, dec, _ = src.APPENDIX_XI_ANGLE_RAMP.value
    sc = Scenario(duration, 0.0, commands=((1.0, "f"),), angle_ramp=(inc, dec, validators.positive("angle", angle)),
                  name="lean")
    return run(sc, _hardware(microstep), _config("stability"))


# ----------------------------------------------------------------------------- what the runs show
@dataclass(frozen=True)
class Regulation:
    """How a run returns to upright after a release: overshoot past 0, 2 % settling time, residual oscillation."""

    overshoot_pct: float     # % of the initial tilt, on the other side of upright
    settling_time: float     # s, into +-2 % of the initial tilt (inf if it never stays there)
    oscillation: float       # deg, peak to peak over the last 2 s


def regulation(r: TwinRun) -> Regulation:
    """The :class:`Regulation` of a release run (relative to its initial tilt)."""
    th0 = r.scenario.initial_tilt
    if th0 == 0 or r.fell:
        return Regulation(math.nan, math.inf, math.nan)
    os_ = metrics.overshoot_pct(r.t, r.tilt, 0.0, initial=th0)
    ts = metrics.settling_time(r.t, r.tilt, 0.0, band=0.02 * abs(th0))
    last = r.t >= r.t[-1] - 2.0
    return Regulation(os_, ts, float(np.ptp(r.tilt[last])))


@dataclass(frozen=True)
class SetpointStep:
    """One change of the target angle in a set-point run."""

    time: float            # s
    start: float           # deg, target before
    end: float             # deg, target after
    delay: float           # s until the tilt has moved 10 % of the change
    overshoot_pct: float   # % of the change
    settling_time: float   # s after the change, 5 % band (inf if not settled before the next change)


def setpoint_steps(r: TwinRun) -> list[SetpointStep]:
    """The steps of a set-point run's target, each with its delay, overshoot and settling time."""
    out = []
    times = [t for t, _ in r.scenario.commands] + [r.scenario.duration]
    for t0, t1 in zip(times[:-1], times[1:]):
        i0, i1 = int(np.searchsorted(r.t, t0)), int(np.searchsorted(r.t, t1))
        if i1 - i0 < 3 or i1 > len(r.t):
            break
        before = float(r.target[max(i0 - 1, 0)])
        after = float(r.target[i1 - 1])
        if after == before:
            continue
        tt, yy = r.t[i0:i1] - r.t[i0], r.tilt[i0:i1]
        y0 = float(r.tilt[i0])
        moved = np.flatnonzero(np.sign(after - before) * (yy - y0) >= 0.1 * abs(after - before))
        delay = float(tt[moved[0]]) if moved.size else math.inf
        os_ = metrics.overshoot_pct(tt, yy, after, initial=before)
        ts = metrics.settling_time(tt, yy, after, band=0.05 * abs(after - before))
        out.append(SetpointStep(float(t0), before, after, delay, os_, ts))
    return out


def first_limit(r: TwinRun) -> tuple[str, float]:
    """What the run hit first, and when (s): ``"torque"``, ``"friction"``, ``"imu-range"``,
    ``"speed-limit"`` (MAX_SPEED), ``"accel-limit"`` (MAX_ACCEL held for 10 periods in a row),
    or ``"none"``."""
    drive = r.balancing
    events = {}
    over = drive & (r.loads["torque"] > r.loads["available_torque"])
    events["torque"] = over
    events["friction"] = drive & ((r.loads["normal"] <= 0) | (r.loads["friction"] > r.hardware.friction))
    events["imu-range"] = drive & np.any(np.abs(r.imu_raw) >= 32767, axis=1)
    events["speed-limit"] = drive & np.any(np.abs(r.motor_speed) >= _SPEED_LIMIT, axis=1)
    lagging = drive & (np.abs(r.command - r.motor_speed[:, 1]) > 1e-9)
    run10 = np.convolve(lagging.astype(float), np.ones(10), "full")[: len(lagging)] >= 10
    events["accel-limit"] = run10
    first = {k: float(r.t[np.argmax(v)]) for k, v in events.items() if v.any()}
    if not first:
        return "none", math.nan
    name = min(first, key=first.__getitem__)
    return name, first[name]


@dataclass(frozen=True)
class Recovery:
    """The largest value (initial tilt, deg, or push, N s) the firmware recovers from, and why more fails."""

    largest: float
    failure: str           # what fails just beyond: a first_limit name, "falls" or "engage-angle"
    failure_time: float


def bisect_largest(ok, lo: float, hi: float, tol: float) -> float:  # type: ignore[no-untyped-def]
    """Bisection for the boundary of ``ok``: ``ok(lo)`` is taken as true; returns the last true point, to ``tol``."""
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo


@lru_cache(maxsize=32)
def recoverable_tilt(microstep: int, config: str = "stability", engage_angle: float | None = None,
                     tol: float = 0.05) -> Recovery:
    """The largest initial tilt (deg) from rest that ends balanced (upright and credible).

    With the firmware's engage angle (5°) the answer cannot exceed it: released
    from 5° or more, the firmware never starts. ``engage_angle`` raises it, to
    see what limit the hardware reaches first.
    """
    opts = _config(config)
    if engage_angle is not None:
        opts = opts.with_(engage_angle=engage_angle)
    hw = _hardware(microstep)

    def attempt(tilt: float) -> TwinRun:
        return run(Scenario(4.0, tilt), hw, opts)

    top = opts.engage_angle
    if attempt(0.98 * top).balanced:
        return Recovery(0.98 * top, "engage-angle", math.nan)
    if not attempt(tol).balanced:
        return Recovery(0.0, first_limit(attempt(tol))[0], math.nan)
    best = bisect_largest(lambda x: attempt(x).balanced, tol, 0.98 * top, tol)
    beyond = attempt(best + tol)
    name, when = first_limit(beyond)
    return Recovery(best, name if name != "none" else "falls", when)


@lru_cache(maxsize=32)
def largest_push(microstep: int, config: str = "stability", tol: float = 0.005) -> Recovery:
    """The largest push (N s over :data:`PUSH_DURATION`, towards +x) after which the robot ends balanced."""
    def ok(impulse: float) -> bool:
        return push(microstep, round(impulse, 6), config, duration=5.0).balanced

    if not ok(tol):
        return Recovery(0.0, first_limit(push(microstep, tol, config, duration=5.0))[0], math.nan)
    hi = 0.05
    while ok(hi) and hi < 10.0:
        hi *= 2.0
    best = bisect_largest(ok, hi / 2.0 if hi > 0.05 else tol, hi, tol)
    beyond = push(microstep, round(best + tol, 6), config, duration=5.0)
    name, when = first_limit(beyond)
    return Recovery(best, name if name != "none" else "falls", when)



def credible_modes(config: str = "stability") -> tuple[int, ...]:
    """The micro-step modes in which the release (Fig. 43) balances within the hardware's limits."""
    return tuple(m for m in MICROSTEPS if release(m, config).balanced)


def lean_speed(microstep: int, angle: float) -> dict[str, float | bool]:
    """What a held lean does: the mean acceleration from 1.5 s to 3 s (m/s^2), the chassis's mean true
    tilt over the same time (``tilt``, deg: the tilt actually held, which the firmware's PI leaves
    beyond the one asked for), the speed at 3 s, and whether the speed is steady (changes less than
    10 % between 2 s and 3 s)."""
    r = lean(microstep, angle)
    v = np.gradient(r.position, r.t)
    i15, i2, i3 = (int(np.searchsorted(r.t, x)) for x in (1.5, 2.0, 3.0))
    if i3 >= len(r.t):
        raise ValueError(f"angle: the robot falls before 3 s with a {angle} deg lean")
    acc = float((v[i3] - v[i15]) / (r.t[i3] - r.t[i15]))
    return {"acceleration": acc, "tilt": float(np.mean(r.tilt[i15:i3 + 1])), "speed": float(v[i3]),
            "steady": bool(abs(v[i3] - v[i2]) < 0.1 * max(abs(v[i3]), 1e-9))}


@lru_cache(maxsize=1)
def stop_run(microstep: int = 4, impulse: float = 2.0) -> TwinRun:
    """A push far beyond the largest recoverable one: the firmware's stop at 40° and what the motors do."""
    p = Push(2.0, PUSH_DURATION, impulse / PUSH_DURATION)
    return run(Scenario(4.0, 0.0, push=p, name="stop"), _hardware(microstep), _config("stability"),
               continue_after_fall=True)


#: The grid of stability gains :func:`low_overshoot_gains` tries (Kp, Ki, Kd in the firmware's units).
GAIN_GRID = (tuple(float(k) for k in (3, 6, 9, 12, 15, 20, 30)), (0.0, 0.5, 1.0, 2.0), (0.0, 1.0, 2.0, 4.0, 8.0))


@lru_cache(maxsize=8)
def low_overshoot_gains(microstep: int) -> tuple[tuple[float, float, float], ...]:
    """The gain sets of :data:`GAIN_GRID` that balance the Fig. 43 release with less than Section 5.3's 10 %
    overshoot, lowest overshoot first."""
    from itertools import product

    from coursekit.sim.twin_batch import run_batch

    gains = np.array(list(product(*GAIN_GRID)), dtype=float)
    sc = Scenario(4.0, src.FIG43_RELEASE_ANGLE.value)
    res = run_batch(sc, _hardware(microstep), gains, options=_config("stability"), record=True)
    th0 = sc.initial_tilt
    os_ = 100.0 * np.maximum(0.0, -np.nanmin(res.tilt * np.sign(th0), axis=1)) / abs(th0)
    ok = res.balanced & (os_ < src.SECTION_5_3_OVERSHOOT.value)
    order = np.argsort(os_[ok], kind="stable")
    return tuple(tuple(float(x) for x in g) for g in gains[ok][order])
