"""The batched twin (coursekit.sim.twin_batch.run_batch) against one twin.run per member.

Every member of a batch must be the run that :func:`coursekit.sim.twin.run` gives
with its gains: the tilt trace to 1e-9 deg, the flags equal, the peaks to 1e-9
relative. The scenarios cover the firmware's branches (engage and stop, the
cascade and the angle ramp, the commands, the timer's wrap when the direction
test disagrees with the speed, ``motor1_direction``, ``ta_as_printed``), the push,
the micro-step modes, both wiring signs, and the IMU's noise and bias. The gain
sets include ones that fall (Kp = 2 without damping; a negative Kp, which
``setPID`` turns into 0).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from coursekit.sim import twin
from coursekit.sim.firmware import FirmwareOptions
from coursekit.sim.twin_batch import BatchResult, run_batch
from coursekit.sources import cintra2021

BASE = np.asarray(cintra2021.APPENDIX_XI_STABILITY_GAINS.value, dtype=float)
GAINS = np.array([BASE, [25.0, 0.5, 4.0], [6.0, 2.0, 0.5], [2.0, 0.0, 0.0], [-3.0, 1.0, 2.0]])
ANGLE_LOOP = FirmwareOptions(speed_status=False)
RELEASE = twin.Scenario(3.0, initial_tilt=3.0, name="release from 3 deg")


def compare(scenario: twin.Scenario, hardware: twin.Hardware, options: FirmwareOptions,
            gains: np.ndarray = GAINS, speed_gains: np.ndarray | None = None) -> tuple[BatchResult, list]:
    """Assert that every member of the batch is its own twin.run; return the batch and the runs."""
    batch = run_batch(scenario, hardware, gains, speed_gains, options, record=True)
    assert batch.tilt is not None and batch.tilt.shape == (len(gains), int(round(scenario.duration /
                                                                                 hardware.loop_period)))
    runs = []
    for i, g in enumerate(gains):
        speed = options.speed_gains if speed_gains is None else tuple(speed_gains[i])
        r = twin.run(scenario, hardware, options.with_(stability_gains=tuple(g), speed_gains=speed))
        runs.append(r)
        m = len(r.t)
        assert batch.ticks[i] == m, i
        np.testing.assert_allclose(batch.tilt[i, :m], r.tilt, rtol=0, atol=1e-9, err_msg=f"member {i}")
        assert np.all(np.isnan(batch.tilt[i, m:])), i
        assert bool(batch.fell[i]) == r.fell, i
        assert bool(batch.upright[i]) == r.upright, i
        assert bool(batch.balanced[i]) == r.balanced, i
        assert bool(batch.imu_saturated[i]) == r.imu_saturated, i
        fell_at = r.t[-1] + hardware.loop_period if r.fell else math.nan
        np.testing.assert_allclose(batch.fell_at[i], fell_at, rtol=1e-12, equal_nan=True)
        for got, want in ((batch.peak_torque_ratio[i], r.torque_ratio), (batch.peak_friction[i], r.peak_friction),
                          (batch.peak_rpm[i], np.max(r.loads["rpm"])), (batch.max_abs_tilt[i], np.max(np.abs(r.tilt))),
                          (batch.final_tilt[i], r.tilt[-1]), (batch.final_position[i], r.position[-1])):
            np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-12, err_msg=f"member {i}")
    return batch, runs


def wraps(runs: list) -> int:
    """Ticks where motor 1's step direction disagrees with its speed (timer_period's modulo-2^16 branch)."""
    return sum(int(np.sum((np.sign(r.step_rate[:, 0]) != np.sign(r.motor_speed[:, 0]))
                          & (r.motor_speed[:, 0] != 0))) for r in runs)


@pytest.mark.parametrize("microstep", [1, 4, 16])
def test_release_matches_run_for_every_microstep(microstep: int) -> None:
    batch, runs = compare(RELEASE, twin.Hardware(microstep=microstep), ANGLE_LOOP)
    assert batch.fell[4] and not batch.fell[0]            # Kp < 0 (setPID makes it 0) falls
    assert batch.fell[3] == (microstep != 1)              # Kp = 2 alone holds only with full steps
    if microstep == 4:
        assert batch.upright[:3].all() and batch.balanced[0]
        assert wraps(runs) > 0                            # the tspeed test disagrees with the speed sometimes
    if microstep == 1:
        assert batch.peak_torque_ratio.max() > 1.0 and not batch.balanced.any()


def test_wiring_sign_plus_one_falls_and_matches() -> None:
    batch, _ = compare(twin.Scenario(2.0, initial_tilt=3.0), twin.Hardware(microstep=16, wiring_sign=1),
                       ANGLE_LOOP)
    assert batch.fell.all()
    assert np.all(batch.fell_at < 1.0)


@pytest.mark.parametrize("force", [3.0, -4.0])
def test_push_matches_run(force: float) -> None:
    scenario = twin.Scenario(3.0, push=twin.Push(0.5, 0.1, force))
    batch, _ = compare(scenario, twin.Hardware(microstep=4, wiring_sign=-1), ANGLE_LOOP)
    assert not batch.fell[:3].any() and batch.fell[3:].all()
    assert np.all(batch.max_abs_tilt[:3] > 2.0)           # the push tilted the survivors


def test_push_in_the_last_tick() -> None:
    """TwinRun's loads on the last tick use that tick's own start (no next tick is recorded)."""
    hardware = twin.Hardware(microstep=4)
    scenario = twin.Scenario(1.0, initial_tilt=1.0, push=twin.Push(1.0 - hardware.loop_period, hardware.loop_period,
                                                                    150.0))
    batch, runs = compare(scenario, hardware, ANGLE_LOOP, gains=GAINS[:3])
    for r, ratio in zip(runs, batch.peak_torque_ratio):
        driving = r.balancing & (np.abs(r.tilt) < ANGLE_LOOP.stop_angle)
        per_tick = r.loads["torque"] / r.loads["available_torque"]
        assert driving[-1] and np.argmax(np.where(driving, per_tick, -1.0)) == len(r.t) - 1


@pytest.mark.parametrize("motor1_direction", ["tspeed", "speedMotor1"])
def test_commands_f_and_t_with_the_angle_ramp(motor1_direction: str) -> None:
    commands = ((0.5, "f"), (1.0, "l"), (2.0, "T"), (2.5, "t"))
    scenario = twin.Scenario(4.0, initial_tilt=1.0, commands=commands)
    options = ANGLE_LOOP.with_(motor1_direction=motor1_direction)
    batch, runs = compare(scenario, twin.Hardware(microstep=4), options)
    assert not batch.fell[:3].any()
    assert abs(batch.final_position[0]) > 0.05            # the target angle made it drive
    assert (wraps(runs) > 0) == (motor1_direction == "tspeed")


def test_cascade_on_with_speed_gain_sets() -> None:
    speed = np.asarray(cintra2021.APPENDIX_XI_SPEED_GAINS.value) * np.array([[1.0], [0.5], [2.0], [1.0], [1.0]])
    batch, _ = compare(twin.Scenario(4.0, initial_tilt=3.0), twin.Hardware(microstep=1), FirmwareOptions(),
                       speed_gains=speed)
    assert batch.fell.any() and not batch.fell.all()


def test_cascade_on_microstep_16() -> None:
    batch, _ = compare(twin.Scenario(3.0, initial_tilt=3.0), twin.Hardware(microstep=16), FirmwareOptions())
    assert batch.fell.any() and not batch.fell.all()


def test_noise_and_bias_are_the_runs_own() -> None:
    hardware = twin.Hardware(microstep=4, noise=True, bias=True, seed=5)
    batch, runs = compare(RELEASE, hardware, ANGLE_LOOP)
    quiet = run_batch(RELEASE, twin.Hardware(microstep=4), GAINS, options=ANGLE_LOOP, record=True)
    assert np.nanmax(np.abs(batch.tilt[0] - quiet.tilt[0])) > 1e-3      # the noise changed the run


def test_gain_offset_mode_and_eeprom_commands() -> None:
    """Gain steps, the offset, 'E' (stop) and 'H' (cascade) toggles, 'S' and 'U' (save and read the EEPROM)."""
    commands = ((0.1, "U"), (0.3, "X"), (0.6, "z"), (0.9, "O"), (1.0, "E"), (1.3, "E"), (1.5, "y"), (2.0, "o"),
                (2.2, "S"), (2.4, "H"), (2.6, "I"), (2.8, "j"), (3.0, "H"), (3.1, "x"), (3.2, "O"), (3.3, "R"),
                (3.5, "U"))
    batch, runs = compare(twin.Scenario(4.0, initial_tilt=2.0, commands=commands), twin.Hardware(microstep=4),
                          ANGLE_LOOP)
    stopped = (runs[0].t >= 1.0) & (runs[0].t < 1.3)
    assert not runs[0].balancing[stopped].any()           # 'E' stopped the firmware for 0.3 s
    assert not batch.fell[0]


def test_ta_as_printed_false_and_angle_ramp() -> None:
    options = ANGLE_LOOP.with_(ta_as_printed=False)
    gains = np.array([[0.5, 0.0, 0.0], [2.0, 0.0, 0.01], BASE * 0.01])
    scenario = twin.Scenario(2.0, initial_tilt=2.0, commands=((0.2, "b"),), angle_ramp=(1.0, 1.0, 2.0))
    compare(scenario, twin.Hardware(microstep=16), options, gains=gains)


def test_one_member_and_without_record() -> None:
    batch = run_batch(RELEASE, twin.Hardware(microstep=4), BASE[None, :], options=ANGLE_LOOP)
    r = twin.run(RELEASE, twin.Hardware(microstep=4), ANGLE_LOOP)
    assert batch.size == 1 and batch.tilt is None
    assert batch.final_tilt[0] == pytest.approx(r.tilt[-1], abs=1e-12)
    with pytest.raises(ValueError):
        batch.fell[0] = True                              # the result's arrays are read-only


@pytest.mark.parametrize("gains, match", [
    (BASE, "stability_gains must have shape"),
    (np.zeros((0, 3)), "stability_gains must hold at least one"),
    (np.ones((2, 2)), "stability_gains must have shape"),
    (np.array([[1.0, math.nan, 0.0]]), "stability_gains must be finite"),
    (np.array([[1.0, math.inf, 0.0]]), "stability_gains must be finite"),
    ([["a", "b", "c"]], "stability_gains must be an array"),
])
def test_bad_stability_gains(gains: object, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        run_batch(RELEASE, twin.Hardware(), gains)


def test_bad_arguments() -> None:
    with pytest.raises(ValueError, match="speed_gains must have as many"):
        run_batch(RELEASE, twin.Hardware(), GAINS, speed_gains=np.ones((2, 3)))
    with pytest.raises(ValueError, match="speed_gains must be finite"):
        run_batch(RELEASE, twin.Hardware(), GAINS[:1], speed_gains=[[math.nan, 0.0, 0.0]])
    with pytest.raises(ValueError, match="scenario"):
        run_batch("release", twin.Hardware(), GAINS)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="hardware"):
        run_batch(RELEASE, None, GAINS)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="options"):
        run_batch(RELEASE, twin.Hardware(), GAINS, options={})  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="record"):
        run_batch(RELEASE, twin.Hardware(), GAINS, record=1)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="scenario.duration"):
        run_batch(twin.Scenario(0.001), twin.Hardware(), GAINS)
    with pytest.raises(ValueError, match="command"):
        run_batch(twin.Scenario(0.1, commands=((0.0, "q"),)), twin.Hardware(), GAINS)
