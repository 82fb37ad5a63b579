"""Chapter 7's firmware limits: windup and anti-windup on the twin and in the plain loop, the quanta."""

from __future__ import annotations

import math

import numpy as np
import pytest

from coursekit.sim import firmware as fwm
from coursekit.sim.twin import Hardware, Scenario, run
from coursekit.studies import firmware_limits as fl
from coursekit.studies import twin as st


def test_positional_pid_equals_the_listing_while_unsaturated():
    """Released from 3 deg nothing saturates: the positional form and the listing's dPID give the same run."""
    law = fl.PositionalPID(12.0, 1.0, 2.0)
    a = run(Scenario(2.0, 3.0), Hardware(microstep=4), st.CONFIGS["stability"], law=law)
    b = st.release(4, duration=2.0)
    assert np.max(np.abs(a.command - b.command)) < 1e-9
    assert np.nanmax(np.abs(fl.implied_integrator(b) - np.array(law.integrator))) < 1e-9


def test_windup_falls_and_anti_windup_recovers_on_the_twin_and_in_the_plain_loop():
    wr = fl.windup_runs()
    assert wr["none"].fell and wr["none"].peak_integrator > 5 * fl.COMMAND_LIMIT
    for name in ("listing", "clamp", "back-calculation"):
        assert not wr[name].fell and wr[name].peak_integrator < fl.COMMAND_LIMIT
        assert wr[name].recovery_time == pytest.approx(0.8, abs=0.1)
    assert fl.plain_loop("none").fell and not fl.plain_loop("clamp").fell
    assert fl.plain_loop("clamp").peak_integrator == pytest.approx(wr["clamp"].peak_integrator, rel=0.02)


def test_back_calculation_with_unit_gain_is_the_velocity_form():
    law = fl.PositionalPID(12.0, 1.0, 2.0, anti_windup="back-calculation", tracking=1.0)
    case = fl.WINDUP_CASE
    r = run(Scenario(case["duration"], case["tilt"]), Hardware(microstep=16),
            st.CONFIGS["stability"].with_(engage_angle=case["engage_angle"]), law=law)
    assert np.max(np.abs(r.command - fl.windup_run("listing").command)) < 1e-6


def test_exact_timer_is_off_by_default_and_gives_25_pulses_per_unit():
    fw = fwm.Firmware(fwm.FirmwareOptions(exact_timer=True))
    fw.set_speed_motor(0, 0.4)                      # below the integer timer's floor
    assert fw.step_rates()[0] == pytest.approx(10.0, rel=1e-12)
    fw = fwm.Firmware()
    fw.set_speed_motor(0, 0.4)
    assert fw.step_rates()[0] == pytest.approx(2e6 / 65536, rel=1e-12)
    with pytest.raises(ValueError, match="exact_timer"):
        fwm.FirmwareOptions(exact_timer=1)


def test_quanta_and_the_limit_cycle():
    q = fl.quanta()
    assert q["accel_lsb_tilt_deg"] == pytest.approx(math.degrees(1 / 16384), rel=1e-6)
    assert q["timer_floor_rate"] == pytest.approx(30.517578125)
    assert q["wheel_step_deg"][16] == pytest.approx(0.1125)
    cycles = {c.microstep: c for c in fl.limit_cycles()}
    for m in (1, 2, 4):
        assert cycles[m].at_floor == 1.0 and cycles[m].oscillation > 10 * cycles[m].oscillation_exact
    for m in (8, 16):
        assert cycles[m].at_floor == 0.0


def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="anti_windup"):
        fl.PositionalPID(1.0, 1.0, 1.0, anti_windup="reset")
    with pytest.raises(ValueError, match="tracking"):
        fl.PositionalPID(1.0, 1.0, 1.0, tracking=2.0)
    with pytest.raises(ValueError, match="controller"):
        fl.windup_run("pid")
    with pytest.raises(ValueError, match="timer"):
        fl.plain_loop("none", timer="float")
    with pytest.raises(ValueError, match="microstep"):
        fl.plain_loop("none", microstep=3)
    with pytest.raises(ValueError, match="period"):
        fl.quanta(0.0)


def test_the_figures_are_legible_on_a_phone_without_collisions():
    """Chapter 7's windup and limit-cycle figures (issue 22): 4.8 in wide, 10 pt, legends below."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from coursekit.views.figure_log import figure_problems, measure
    from coursekit.views.figures.firmware_limits import limit_cycle_figure, windup_figure

    wr = fl.windup_runs()
    plain = {k: fl.plain_loop(k) for k in ("none", "clamp")}
    for fig in (windup_figure(wr, plain), limit_cycle_figure(fl.limit_cycles(), fl.quanta()["accel_lsb_tilt_deg"])):
        record = measure(fig)
        assert figure_problems(record) == [], figure_problems(record)
        assert record.natural_px[0] <= 550 and fig.legends
        plt.close(fig)
