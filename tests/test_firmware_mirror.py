"""coursekit.sim.firmware: the Python mirror of cintra2021's Arduino program, routine by routine.

Each routine of the listing (Apêndices XI-XVII: the main program, ``dPID``,
``ramp``) is run for one or two ticks from a known state and compared with
numbers worked out by hand from the C++ text; the arithmetic is written out
next to each expected value. The last block cross-checks ``DPID`` against the
package's one PID type configured as the firmware
(:data:`coursekit.studies.firmware.FIRMWARE`).

This file is over 500 lines because it walks every routine of the listing with
the hand arithmetic of each expected number written out beside it.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from coursekit.design.pid import PID
from coursekit.sim.firmware import DPID, Firmware, FirmwareOptions, Ramp, step_rate, timer_period
from coursekit.studies.firmware import FIRMWARE

# the listing's initializers (Apêndice XI), typed here as the test's own hand-copied values
KP, KI, KD = 12.0, 1.0, 2.0              # stabilityKp, stabilityKi, stabilityKd
SKP, SKI, SKD = 0.3, 0.002, 0.0          # speedKp, speedKi, speedKd
DT = 0.005                               # sampleTime = 5000 us
UPRIGHT = (0, 16384)                     # (ay, az) of a chip at rest and upright, 1 g = 16384 LSB


def stability_dpid(**kw: object) -> DPID:
    return DPID(KP, KI, KD, -300.0, 300.0, **kw)


# ============================================================================ dPID::updatePID
def test_update_pid_overwrites_ta_with_one() -> None:
    # Ta = 1.0 whatever dt is passed:
    # a = Kp + Ki*1/2 + Kd/1 = 12 + 0.5 + 2 = 14.5
    # b = -Kp + Ki*1/2 - 2*Kd/1 = -12 + 0.5 - 4 = -15.5
    # c = Kd/1 = 2
    pid = stability_dpid()
    e = [1.0, 0.5, -0.25]
    u0 = pid.update_pid(e[0], 0.0, DT)
    assert u0 == pytest.approx(14.5 * 1.0, abs=1e-12)                      # 14.5
    u1 = pid.update_pid(e[1], 0.0, DT)
    assert u1 == pytest.approx(14.5 + 14.5 * 0.5 - 15.5 * 1.0, abs=1e-12)  # 14.5 + 7.25 - 15.5 = 6.25
    u2 = pid.update_pid(e[2], 0.0, 0.123)                                  # any dt: same coefficients
    # 6.25 + 14.5*(-0.25) - 15.5*0.5 + 2*1.0 = 6.25 - 3.625 - 7.75 + 2 = -3.125
    assert u2 == pytest.approx(-3.125, abs=1e-12)
    assert (pid.ek, pid.ek1, pid.ek2) == (-0.25, -0.25, 0.5)
    assert pid.uk == pid.uk1 == u2


def test_update_pid_with_the_given_dt_when_not_as_printed() -> None:
    # dt = 0.005: a = 12 + 1*0.005/2 + 2/0.005 = 12 + 0.0025 + 400 = 412.0025
    #             b = -12 + 0.0025 - 2*2/0.005 = -12 + 0.0025 - 800 = -811.9975, c = 2/0.005 = 400
    pid = stability_dpid(ta_as_printed=False)
    assert pid.update_pid(0.1, 0.0, DT) == pytest.approx(41.20025, abs=1e-9)    # 412.0025*0.1
    # 41.20025 + 412.0025*0.2 - 811.9975*0.1 = 41.20025 + 82.4005 - 81.19975 = 42.401
    assert pid.update_pid(0.2, 0.0, DT) == pytest.approx(42.401, abs=1e-9)
    # 42.401 + 412.0025*0 - 811.9975*0.2 + 400*0.1 = 42.401 - 162.3995 + 40 = -79.9985
    assert pid.update_pid(0.0, 0.0, DT) == pytest.approx(-79.9985, abs=1e-9)


def test_update_pid_error_is_setpoint_minus_input() -> None:
    pid = stability_dpid()
    u = pid.update_pid(1.0, 3.0, DT)          # e = 1 - 3 = -2
    assert pid.ek == -2.0
    assert u == pytest.approx(14.5 * -2.0)    # -29


def test_update_pid_clamps_and_stores_the_clamped_output() -> None:
    pid = stability_dpid()
    # e = 30: 14.5*30 = 435 -> clamped to 300
    assert pid.update_pid(30.0, 0.0, DT) == 300.0
    assert pid.uk1 == 300.0
    # e = 30 again: from the stored 300: 300 + 14.5*30 - 15.5*30 = 300 + 435 - 465 = 270.
    # (Had it stored 435: 435 - 30 = 405 -> 300; the velocity form's anti-windup is the clamp.)
    assert pid.update_pid(30.0, 0.0, DT) == pytest.approx(270.0, abs=1e-12)
    # e = 30 once more: 270 + 30*(14.5 - 15.5 + 2) = 270 + 30 = 300 (not above: no clamp)
    assert pid.update_pid(30.0, 0.0, DT) == pytest.approx(300.0, abs=1e-12)
    low = stability_dpid()
    assert low.update_pid(-30.0, 0.0, DT) == -300.0       # -435 -> out_min
    assert low.uk1 == -300.0


def test_reset_pid_forgets_everything() -> None:
    pid = stability_dpid()
    for e in (3.0, -1.0, 2.0):
        pid.update_pid(e, 0.0, DT)
    pid.reset_pid()
    assert (pid.uk, pid.uk1, pid.ek, pid.ek1, pid.ek2) == (0.0,) * 5
    assert pid.update_pid(0.5, 0.0, DT) == pytest.approx(14.5 * 0.5)   # as from a fresh start: 7.25


# ============================================================================ dPID setters
def test_set_pid_writes_zero_back_for_a_negative_gain() -> None:
    pid = stability_dpid()
    assert pid.set_pid(-1.0, 2.0, -3.0) == (0.0, 2.0, 0.0)
    assert (pid.kp, pid.ki, pid.kd) == (0.0, 2.0, 0.0)
    assert pid.set_p(-0.5) == 0.0 and pid.kp == 0.0
    assert pid.set_i(-1e-4) == 0.0 and pid.ki == 0.0
    assert pid.set_d(-0.1) == 0.0 and pid.kd == 0.0
    assert pid.set_p(3.0) == 3.0 and pid.kp == 3.0
    assert pid.set_i(0.25) == 0.25 and pid.set_d(0.5) == 0.5


def test_constructor_keeps_a_negative_gain() -> None:
    pid = DPID(-12.0, 1.0, 2.0, -300.0, 300.0)
    assert pid.kp == -12.0
    # a = -12 + 0.5 + 2 = -9.5
    assert pid.update_pid(1.0, 0.0, DT) == pytest.approx(-9.5)


def test_setup_zeroes_a_negative_loaded_gain_through_set_pid() -> None:
    # dPID's constructor keeps it; readEEPROM() -> setPID(&Kp, ...) writes 0 back into the global
    fw = Firmware(FirmwareOptions(stability_gains=(-12.0, 1.0, 2.0)))
    assert fw.stability_pid.kp == -12.0
    fw.setup(*UPRIGHT)
    assert fw.stability_pid.kp == 0.0
    assert fw.gains["stability"] == [0.0, 1.0, 2.0]


def test_set_output_limits_ignores_min_not_below_max() -> None:
    pid = stability_dpid()
    pid.set_output_limits(5.0, 5.0)
    pid.set_output_limits(10.0, -10.0)
    assert (pid.out_min, pid.out_max) == (-300.0, 300.0)
    pid.set_output_limits(-10.0, 10.0)
    assert (pid.out_min, pid.out_max) == (-10.0, 10.0)
    assert pid.update_pid(1.0, 0.0, DT) == 10.0          # 14.5 -> 10


# ============================================================================ ramp::setpoint
def test_ramp_to_plus_limit_and_back_to_zero() -> None:
    r = Ramp(0.25, 0.5, 100.0)                           # velocidade(0.25, 0.5, 100.0)
    assert r.setpoint() == 0.0                            # dir 0 at 0 stays at 0
    r.set_dir(1)
    values = [r.setpoint() for _ in range(402)]
    assert values[0] == 0.25 and values[1] == 0.5
    assert values[399] == 100.0                           # 400 * 0.25 (exact in binary)
    assert values[400] == values[401] == 100.0            # at the limit: no further step
    r.set_dir(0)
    down = [r.setpoint() for _ in range(201)]
    assert down[0] == 99.5                                # by dec = 0.5
    assert down[198] == 0.5                               # 100 - 199*0.5
    assert down[199] == 0.0                               # 0.5 is not > dec: lands on 0 exactly
    assert down[200] == 0.0


def test_ramp_to_minus_limit_and_back() -> None:
    r = Ramp(0.25, 0.5, 100.0)
    r.set_dir(-1)
    values = [r.setpoint() for _ in range(401)]
    assert values[0] == -0.25 and values[399] == -100.0 and values[400] == -100.0
    r.set_dir(0)
    assert r.setpoint() == -99.5                          # towards 0 by dec from below


def test_ramp_overshoots_limit_by_less_than_one_inc() -> None:
    r = Ramp(0.3, 0.5, 1.0)                               # 1.0 is not a multiple of 0.3
    r.set_dir(1)
    up = [r.setpoint() for _ in range(5)]
    # 0.3, 0.6, 0.9 (< 1.0, so one more step), 1.2, then 1.2 stays (1.2 is not < 1.0)
    assert up == pytest.approx([0.3, 0.6, 0.9, 1.2, 1.2], abs=1e-6)  # 32-bit ramp
    assert 0.0 < up[-1] - 1.0 < 0.3
    r.set_dir(0)
    down = [r.setpoint() for _ in range(4)]
    # 1.2 - 0.5 = 0.7, 0.7 - 0.5 = 0.2, 0.2 <= 0.5 -> exactly 0, stays 0
    assert down[:2] == pytest.approx([0.7, 0.2], abs=1e-6)  # 32-bit ramp
    assert down[2] == 0.0 and down[3] == 0.0
    r.set_dir(-1)
    assert [r.setpoint() for _ in range(5)] == pytest.approx([-0.3, -0.6, -0.9, -1.2, -1.2], abs=1e-6)  # 32-bit ramp


def test_angle_ramp_plateau_as_in_32_bit_float() -> None:
    inc, limit = np.float32(0.05), np.float32(5.0)
    s = np.float32(0.0)
    for _ in range(110):                                  # ramp::setpoint with _dir > 0, IEEE single
        if s < limit:
            s = np.float32(s + inc)
    assert float(s) == pytest.approx(5.000001, abs=1e-6)  # the listing's plateau
    r = Ramp(0.05, 0.1, 5.0)
    r.set_dir(1)
    plateau = [r.setpoint() for _ in range(110)][-1]
    assert plateau == pytest.approx(float(s), abs=1e-5)


# ============================================================================ the step timers
def test_timer_period_hand_values() -> None:
    # 2e6 / (300*25) = 2e6 / 7500 = 266.67 -> long 266
    assert timer_period(300.0, 300.0) == (266, 1)
    assert timer_period(-300.0, -300.0) == (266, -1)
    assert timer_period(0.0, 5.0) == (65535, 0)
    assert timer_period(0.0, -5.0) == (65535, 0)
    # 2e6 / (1*25) = 80000 > 65535 -> clamped
    assert timer_period(1.0, 1.0) == (65535, 1)
    assert timer_period(1e-3, 1.0) == (65535, 1)          # 8e7 -> 65535
    # speed +10 in the negative branch: 2e6 / (-10*25) = -8000; OCR1A (16 bit) = 65536 - 8000
    assert timer_period(10.0, -5.0) == (57536, -1)
    # speed +80 with the command 0 (also the negative branch): -1000 -> 64536
    assert timer_period(80.0, 0.0) == (64536, -1)


def test_step_rate_is_timer_clock_over_ocr_plus_one() -> None:
    assert step_rate(8000, 1) == pytest.approx(2e6 / 8001)       # 249.97 pulses/s
    assert step_rate(266, -1) == pytest.approx(-2e6 / 267)       # -7490.6
    assert step_rate(65535, 0) == 0.0                            # dir 0: the ISR returns, no pulse
    assert step_rate(65535, 1) == pytest.approx(2e6 / 65536)     # 30.5, the slowest


# ============================================================================ setSpeedMotor1/2
def test_set_speed_motor_limits_the_change_to_max_accel() -> None:
    fw = Firmware()
    for k in range(1, 4):
        fw.set_speed_motor(0, 300.0)
        assert fw.speed_motor[0] == 10.0 * k                      # 10, 20, 30
    fw.set_speed_motor(0, 35.0)                                    # |30 - 35| <= 10: exactly 35
    assert fw.speed_motor[0] == 35.0
    fw.set_speed_motor(0, -100.0)                                  # 35 - 10 = 25
    assert fw.speed_motor[0] == 25.0
    # tspeed < 0 picks the negative branch while speedMotor1 = +25: 2e6/(-25*25) = -3200 -> 65536 - 3200
    assert fw.ocr[0] == 62336 and fw.dir[0] == -1
    fw.set_speed_motor(1, -4.0)                                    # from 0, within 10
    assert fw.speed_motor[1] == -4.0 and fw.ocr[1] == 20000 and fw.dir[1] == -1   # 2e6/(4*25)


def test_motor1_tests_tspeed_motor2_tests_its_speed() -> None:
    fw = Firmware()
    fw.speed_motor = [20.0, 20.0]
    fw.set_speed_motor(0, -5.0)            # 20 - (-5) = 25 > 10 -> 10; tspeed = -5 < 0: negative branch
    fw.set_speed_motor(1, -5.0)            # same speed 10; speedMotor2 = 10 > 0: positive branch
    assert fw.speed_motor == [10.0, 10.0]
    assert (fw.ocr[0], fw.dir[0]) == (57536, -1)     # 2e6/(-10*25) = -8000 -> 65536 - 8000
    assert (fw.ocr[1], fw.dir[1]) == (8000, 1)       # 2e6/(10*25) = 8000
    r1, r2 = fw.step_rates()
    assert r1 == pytest.approx(-2e6 / 57537)         # -34.76: slow and backwards
    assert r2 == pytest.approx(2e6 / 8001)           # 249.97


def test_motor1_direction_option_speed_motor1() -> None:
    fw = Firmware(FirmwareOptions(motor1_direction="speedMotor1"))
    fw.speed_motor = [20.0, 20.0]
    fw.set_speed_motor(0, -5.0)
    assert fw.speed_motor[0] == 10.0 and (fw.ocr[0], fw.dir[0]) == (8000, 1)


# ============================================================================ computeAngle, setup
def test_compute_angle_hand_tick() -> None:
    fw = Firmware()
    fw.angle = 3.0
    roll = math.degrees(math.atan(1000 / 16000))   # atan2(1000, 16000) = 3.5763343749973 deg
    assert roll == pytest.approx(3.5763343749973, abs=1e-12)
    # gx = -262 -> -262/131 = -2 deg/s; 0.995*(3 + (-2)*0.005) + 0.005*3.5763343749973
    #   = 0.995*2.99 + 0.0178816718750 = 2.97505 + 0.0178816718750 = 2.992931671875
    assert fw.compute_angle(1000, 16000, -262, DT) == pytest.approx(2.992931671875, abs=1e-12)
    assert fw.angle == pytest.approx(2.992931671875, abs=1e-12)
    # a dt of 1 s would weigh the accelerometer alone: 0*(...) + 1*roll
    assert fw.compute_angle(1000, 16000, 5000, 1.0) == pytest.approx(roll, abs=1e-12)


def test_setup_initial_angle() -> None:
    fw = Firmware()
    fw.setup(16384, 16384)                           # atan2(1, 1) = 45 deg
    assert fw.angle == pytest.approx(45.0, abs=1e-12)
    assert fw.gains == {"speed": [SKP, SKI, SKD], "stability": [KP, KI, KD]}


# ============================================================================ loop()
def test_loop_engage_resets_both_pids() -> None:
    fw = Firmware()                                  # speed_status True, as printed
    fw.angle = 2.0
    fw.speed_pid.uk1, fw.speed_pid.ek1 = 7.0, 1.0    # a dirty history the engage must wipe
    fw.stability_pid.uk1, fw.stability_pid.ek1, fw.stability_pid.ek2 = 123.0, 4.0, 5.0
    fw.loop(0, 16384, 131, DT)                       # gx = 131 -> 1 deg/s
    # angle = 0.995*(2 + 1*0.005) + 0.005*0 = 0.995*2.005 = 1.994975
    assert fw.current_angle == pytest.approx(1.994975, abs=1e-12)
    # angularVelocity = (1.994975 - 0)/0.005 = 398.995; estimatedSpeed = -0 + 398.995
    assert fw.angular_velocity == pytest.approx(398.995, abs=1e-9)
    # speedFiltered = 0.99*0 + 0.01*398.995 = 3.98995
    assert fw.speed_filtered == pytest.approx(3.98995, abs=1e-12)
    assert fw.balancing
    # throttle = velocidade.setpoint() = 0 (dir 0); speed PID from reset: a = 0.3 + 0.002/2 + 0 = 0.301
    # targetAngle = 0.301*(0 - 3.98995) = -1.20097495
    assert fw.throttle == 0.0
    assert fw.target_angle == pytest.approx(-1.20097495, abs=1e-12)
    # controlOutput = 14.5*(-1.20097495 - 1.994975) = 14.5*(-3.19594995) = -46.341274275
    assert fw.control_output == pytest.approx(-46.341274275, abs=1e-9)
    assert fw.stability_pid.ek1 == pytest.approx(-3.19594995) and fw.stability_pid.ek2 == 0.0
    # both motors: 0 -> -46.34 limited to -10; 2e6/(10*25) = 8000, reverse
    assert fw.speed_motor == [-10.0, -10.0]
    assert fw.ocr == [8000, 8000] and fw.dir == [-1, -1]


def test_loop_two_ticks_with_the_angle_ramp() -> None:
    fw = Firmware(FirmwareOptions(speed_status=False))
    fw.angle = 2.0
    fw.loop(0, 16384, 131, DT)
    # tick 1: e = 0 - 1.994975; u = 14.5*(-1.994975) = -28.9271375
    assert fw.target_angle == 0.0
    assert fw.control_output == pytest.approx(-28.9271375, abs=1e-9)
    assert fw.speed_motor == [-10.0, -10.0]
    fw.loop(0, 16384, 131, DT)
    # tick 2: angle = 0.995*(1.994975 + 0.005) = 0.995*1.999975 = 1.989975125
    assert fw.current_angle == pytest.approx(1.989975125, abs=1e-12)
    # u = -28.9271375 + 14.5*(-1.989975125) - 15.5*(-1.994975) + 2*0
    #   = -28.9271375 - 28.8546393125 + 30.9221125 = -26.8596643125
    assert fw.control_output == pytest.approx(-26.8596643125, abs=1e-9)
    # motors: -10 - (-26.86) = 16.86 > 10 -> -20; 2e6/(20*25) = 4000
    assert fw.speed_motor == [-20.0, -20.0] and fw.ocr == [4000, 4000]
    # speedFiltered: currentSpeed = (-10 + -10)/2 = -10 at the start of tick 2;
    # angularVelocity = (1.989975125 - 1.994975)/0.005 = -0.999975; estimated = 10 - 0.999975 = 9.000025
    # 0.99*3.98995 + 0.01*9.000025 = 3.9500505 + 0.09000025 = 4.04005075
    assert fw.speed_filtered == pytest.approx(4.04005075, abs=1e-9)


def _balancing_state(options: FirmwareOptions) -> Firmware:
    fw = Firmware(options)
    fw.serial_command("f")                       # velocidade and angulo forward
    fw.balancing = True
    fw.angle = fw.current_angle = 1.0
    fw.speed_motor = [20.0, 10.0]
    fw.speed_filtered = 2.0
    fw.loop(0, 16384, 262, DT)                   # gx = 262 -> 2 deg/s
    return fw


def test_loop_speed_status_true_uses_the_speed_pid() -> None:
    fw = _balancing_state(FirmwareOptions())
    # angle = 0.995*(1 + 2*0.005) = 0.995*1.01 = 1.00495; angularVelocity = 0.00495/0.005 = 0.99
    # currentSpeed = (20 + 10)/2 = 15; estimated = -15 + 0.99 = -14.01
    # speedFiltered = 0.99*2 + 0.01*(-14.01) = 1.98 - 0.1401 = 1.8399
    assert fw.speed_filtered == pytest.approx(1.8399, abs=1e-12)
    # throttle = 0.25 (first step of velocidade forward); target = 0.301*(0.25 - 1.8399) = -0.4785599
    assert fw.throttle == 0.25
    assert fw.target_angle == pytest.approx(-0.4785599, abs=1e-12)
    # control = 14.5*(-0.4785599 - 1.00495) = 14.5*(-1.4835099) = -21.51089355
    assert fw.control_output == pytest.approx(-21.51089355, abs=1e-9)
    # motor 1: 20 - (-21.51) > 10 -> 10, tspeed < 0: 2e6/(-10*25) = -8000 -> 57536, dir -1
    # motor 2: 10 - (-21.51) > 10 -> 0: stopped (65535, 0)
    assert fw.speed_motor == [10.0, 0.0]
    assert fw.ocr == [57536, 65535] and fw.dir == [-1, 0]
    assert fw.angulo.value == 0.0                # the angle ramp was not called


def test_loop_speed_status_false_uses_the_angle_ramp() -> None:
    fw = _balancing_state(FirmwareOptions(speed_status=False))
    # target = angulo.setpoint() = 0.05 (forward); control = 14.5*(0.05 - 1.00495) = -13.846775
    assert fw.target_angle == pytest.approx(0.05, abs=1e-7)
    assert fw.control_output == pytest.approx(-13.846775, abs=1e-7)  # target is the 32-bit 0.05
    assert fw.throttle == 0.0                    # velocidade not called
    assert (fw.speed_pid.uk1, fw.speed_pid.ek1) == (0.0, 0.0)   # speedPID.resetPID()
    # motor 1: 20 -> 10; motor 2: 10 - (-13.85) = 23.85 > 10 -> 0
    assert fw.speed_motor == [10.0, 0.0]


def test_loop_stop_beyond_40_degrees() -> None:
    fw = Firmware(FirmwareOptions(speed_status=False))
    fw.balancing = True
    fw.angle = fw.current_angle = 45.0
    fw.speed_motor = [100.0, -50.0]
    fw.loop(16384, 16384, 0, DT)                 # roll = 45: angle = 0.995*45 + 0.005*45 = 45
    assert fw.current_angle == pytest.approx(45.0, abs=1e-12)
    assert not fw.balancing
    assert fw.target_angle == 0.0 and fw.control_output == 0.0
    assert fw.throttle == 0.0 and fw.steering == 0.0
    # The balancing block ran first: control = 14.5*(0 - 45) = -652.5 -> -300;
    # motor 1: 100 -> 90 (towards -300), then setSpeedMotor1(0): 90 -> 80;
    # motor 2: -50 -> -60, then setSpeedMotor2(0): -60 -> -50. Both limited by MAX_ACCEL = 10.
    assert fw.speed_motor == [80.0, -50.0]
    # motor 1 tests tspeed = 0 (not > 0): negative branch, 2e6/(-80*25) = -1000 -> 64536, dir -1
    # motor 2 tests speedMotor2 = -50: 2e6/(50*25) = 1600, dir -1
    assert fw.ocr == [64536, 1600] and fw.dir == [-1, -1]
    fw.loop(16384, 16384, 0, DT)                 # not balancing now: only the stop block
    assert fw.speed_motor == [70.0, -40.0]


def test_loop_does_not_engage_above_five_degrees() -> None:
    fw = Firmware()
    fw.angle = 6.0
    fw.loop(0, 16384, 0, DT)                     # 0.995*6 = 5.97 > 5
    assert fw.current_angle == pytest.approx(5.97, abs=1e-12)
    assert not fw.balancing and fw.speed_motor == [0.0, 0.0]


# ============================================================================ serialData()
def test_serial_gain_commands() -> None:
    fw = Firmware()
    fw.serial_command("X")                        # stabilityKp += 0.5; setP(&stabilityKp)
    assert fw.gains["stability"][0] == 12.5 and fw.stability_pid.kp == 12.5
    fw.serial_command("Y")                        # stabilityKi += 0.05
    fw.serial_command("Z")                        # stabilityKd += 0.1
    assert fw.stability_pid.ki == pytest.approx(1.05) and fw.stability_pid.kd == pytest.approx(2.1)
    fw.serial_command("I")                        # speedKp += 0.01
    fw.serial_command("J")                        # speedKi += 0.0001
    fw.serial_command("K")                        # speedKd += 0.01
    assert fw.speed_pid.kp == pytest.approx(0.31)
    assert fw.speed_pid.ki == pytest.approx(0.0021)
    assert fw.speed_pid.kd == pytest.approx(0.01)
    for c in "ijkyz":
        fw.serial_command(c)
    assert fw.speed_pid.kp == pytest.approx(0.3) and fw.speed_pid.ki == pytest.approx(0.002)
    assert fw.speed_pid.kd == pytest.approx(0.0, abs=1e-15)
    assert fw.stability_pid.ki == pytest.approx(1.0) and fw.stability_pid.kd == pytest.approx(2.0)
    assert fw.gains["speed"] == pytest.approx([0.3, 0.002, 0.0])


def test_serial_lowercase_x_below_zero_gives_zero() -> None:
    fw = Firmware()
    for _ in range(24):
        fw.serial_command("x")                    # 12 - 24*0.5 = 0
    assert fw.stability_pid.kp == pytest.approx(0.0, abs=1e-12)
    fw.serial_command("x")                        # 0 - 0.5 = -0.5 -> setP writes 0 back
    assert fw.stability_pid.kp == 0.0 and fw.gains["stability"][0] == 0.0
    fw.serial_command("X")                        # from the written-back 0: 0.5, not 0.0
    assert fw.stability_pid.kp == 0.5
    fw.serial_command("k")                        # speedKd 0 - 0.01 -> 0
    assert fw.speed_pid.kd == 0.0 and fw.gains["speed"][2] == 0.0


def test_serial_direction_commands() -> None:
    fw = Firmware()
    for c, d in (("f", 1), ("b", -1), ("T", 0)):
        fw.serial_command(c)
        assert fw.velocidade.direction == d and fw.angulo.direction == d
        assert fw.giro.direction == 0
    for c, d in (("l", 1), ("r", -1), ("t", 0)):
        fw.serial_command(c)
        assert fw.giro.direction == d
        assert fw.velocidade.direction == 0


def test_serial_toggles_and_offset() -> None:
    fw = Firmware()
    fw.serial_command("H")
    assert fw.speed_status is False
    fw.serial_command("H")
    assert fw.speed_status is True
    fw.serial_command("E")
    assert fw.stability_status is False
    fw.serial_command("E")
    assert fw.stability_status is True
    fw.serial_command("O")
    fw.serial_command("O")
    assert fw.angle_offset == pytest.approx(0.2)
    fw.serial_command("o")
    assert fw.angle_offset == pytest.approx(0.1)
    before = (list(fw.gains["speed"]), list(fw.gains["stability"]), fw.angle_offset)
    fw.serial_command("R")                        # refresh: prints only
    assert (fw.gains["speed"], fw.gains["stability"], fw.angle_offset) == before


def test_serial_stability_off_stops_the_loop() -> None:
    fw = Firmware()
    fw.serial_command("E")                        # stabilityStatus = false
    fw.loop(*UPRIGHT, 0, DT)
    assert not fw.balancing                       # never engages, and the stop block runs


@pytest.mark.parametrize("bad", ["?", "a", "", "XY", "F"])
def test_serial_unknown_character_raises(bad: str) -> None:
    with pytest.raises(ValueError, match="command"):
        Firmware().serial_command(bad)


def test_serial_u_reloads_the_eeprom() -> None:
    fw = Firmware()
    fw.setup(*UPRIGHT)
    fw.serial_command("X")
    fw.serial_command("U")
    assert fw.gains["stability"][0] == 12.0 and fw.stability_pid.kp == 12.0


def test_serial_s_then_u_restores_the_saved_gains_and_offset() -> None:
    fw = Firmware()
    fw.setup(*UPRIGHT)
    for c in "XXO":                      # stabilityKp 12 -> 12.5 -> 13.0, angleOffset 0 -> 0.1
        fw.serial_command(c)
    fw.serial_command("S")
    for c in "xxxo":                     # change them again, then reload
        fw.serial_command(c)
    fw.serial_command("U")
    assert fw.gains["stability"][0] == 13.0 and fw.stability_pid.kp == 13.0
    assert fw.angle_offset == pytest.approx(0.1, abs=1e-12)


# ============================================================================ DPID vs the package's PID
def _impulse_coefficients(pid: DPID) -> tuple[float, float, float]:
    """(a, b, c) read off the response to e = 1, 0, 0: u0 = a, u1 = a + b, u2 = a + b + c."""
    u0 = pid.update_pid(1.0, 0.0, DT)
    u1 = pid.update_pid(0.0, 0.0, DT)
    u2 = pid.update_pid(0.0, 0.0, DT)
    return u0, u1 - u0, u2 - u1


def test_dpid_coefficients_match_firmware_pid() -> None:
    assert FIRMWARE.pid.coefficient_sample_time == 1.0 and FIRMWARE.pid.sample_time == DT
    assert FIRMWARE.coefficients == pytest.approx((14.5, -15.5, 2.0), abs=1e-12)
    dpid = DPID(*FIRMWARE.pid.as_tuple(), FIRMWARE.pid.u_min, FIRMWARE.pid.u_max)
    assert _impulse_coefficients(dpid) == pytest.approx(FIRMWARE.coefficients, abs=1e-12)
    # with ta_as_printed=False the coefficients are those of the real period
    free = DPID(KP, KI, KD, -1e9, 1e9, ta_as_printed=False)
    real = dataclasses.replace(FIRMWARE.pid, coefficient_sample_time=None)
    assert _impulse_coefficients(free) == pytest.approx(real.coefficients, rel=1e-12)
    assert real.coefficients == pytest.approx((412.0025, -811.9975, 400.0), rel=1e-12)


def test_dpid_outputs_match_pid_with_the_output_clamp_only() -> None:
    rng = np.random.default_rng(2021)
    errors = rng.uniform(-40.0, 40.0, 50)
    pid = dataclasses.replace(FIRMWARE.pid, max_change_per_sample=None)   # a fresh PID, clamp only
    assert isinstance(pid, PID) and (pid.u_min, pid.u_max) == (-300.0, 300.0)
    dpid = DPID(KP, KI, KD, -300.0, 300.0)
    ours = np.array([dpid.update_pid(e, 0.0, DT) for e in errors])
    theirs = np.array([pid.update_error(e) for e in errors])
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-9)
    clamped = np.isclose(np.abs(ours), 300.0)
    assert 5 < clamped.sum() < 45                 # the comparison covers both regimes


def test_firmware_pid_rate_limit_is_set_speed_motor() -> None:
    # FIRMWARE.pid's max_change_per_sample limits what leaves the controller, not what it stores:
    # that is DPID followed by setSpeedMotor's MAX_ACCEL (with no steering).
    rng = np.random.default_rng(5)
    errors = rng.uniform(-40.0, 40.0, 50)
    pid = dataclasses.replace(FIRMWARE.pid)       # fresh state, with max_change_per_sample = 10
    dpid = DPID(KP, KI, KD, -300.0, 300.0)
    fw = Firmware()
    differs = 0
    for e in errors:
        u = dpid.update_pid(e, 0.0, DT)
        fw.set_speed_motor(0, u)
        assert pid.update_error(e) == pytest.approx(fw.speed_motor[0], abs=1e-9)
        differs += abs(fw.speed_motor[0] - u) > 1e-9
    assert differs > 10                           # the rate limit was active


# ============================================================================ FirmwareOptions validation
@pytest.mark.parametrize("kwargs, name", [
    ({"motor1_direction": "speedMotor2"}, "motor1_direction"),
    ({"stop_angle": 5.0}, "stop_angle"),
    ({"stop_angle": 4.0}, "stop_angle"),
    ({"engage_angle": -1.0}, "engage_angle"),
    ({"stability_gains": (12.0, float("nan"), 2.0)}, r"stability_gains\[1\]"),
    ({"speed_gains": (0.3, 0.002, float("inf"))}, r"speed_gains\[2\]"),
    ({"stability_gains": (12.0, 1.0)}, "stability_gains"),
    ({"speed_gains": (0.3, 0.002, 0.0, 1.0)}, "speed_gains"),
    ({"ta_as_printed": 1}, "ta_as_printed"),
    ({"speed_status": "yes"}, "speed_status"),
])
def test_firmware_options_validation(kwargs: dict, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        FirmwareOptions(**kwargs)


def test_firmware_options_defaults_are_the_listing() -> None:
    o = FirmwareOptions()
    assert o.stability_gains == (KP, KI, KD) and o.speed_gains == (SKP, SKI, SKD)
    assert o.ta_as_printed and o.speed_status and o.motor1_direction == "tspeed"
    assert (o.engage_angle, o.stop_angle) == (5.0, 40.0)
    assert o.with_(speed_status=False).speed_status is False


def test_timer_compare_counts_pulses_with_the_direction_and_the_stop_resets_them() -> None:
    fw = Firmware()
    fw.dir = [1, -1]
    fw.timer_compare(0, 3)              # ISR: steps1++ per compare match while dir_M1 > 0
    fw.timer_compare(1, 2)              # steps2-- while dir_M2 < 0
    assert fw.steps == [3, -2]
    fw.dir = [0, 0]
    fw.timer_compare(0, 5)              # dir 0: no pulse, no count
    assert fw.steps == [3, -2]
    fw.setup(*UPRIGHT)
    fw.loop(0, 16384, 0, DT)            # upright: engages, no stop
    fw.current_angle = 0.0
    fw.angle = 45.0                     # the next loop sees |angle| > 40: the stop block zeroes the counts
    fw.steps = [7, 7]
    fw.loop(11585, 11585, 0, DT)
    assert fw.steps == [0, 0] and not fw.balancing


def test_twin_counts_whole_pulses_that_match_the_timer_rate() -> None:
    from coursekit.sim.twin import Hardware, Scenario, run
    r = run(Scenario(1.0, 3.0), Hardware(microstep=16), FirmwareOptions(speed_status=False))
    assert r.steps.dtype.kind == "i"
    # while the direction does not flip, the count is the integral of the pulse rate, to within one pulse
    # (the timer's fractional phase)
    k = 20
    assert np.all(np.sign(r.step_rate[:k, 1]) == np.sign(r.step_rate[0, 1]))
    assert abs(r.steps[k - 1, 1] - np.sum(r.step_rate[:k, 1]) * DT) < 1.0
