"""Claims of chapter 7, the firmware simulated: cintra2021 Section 7.2, Figs. 43-46, Apêndices XI-XV, Eq. (103).

Three groups, every verdict computed on the digital twin (:mod:`coursekit.sim.twin`)
by :mod:`coursekit.studies.twin` and :mod:`coursekit.studies.twin_review`:

* **What Section 7.2 says the robot did** (ids ``twip.twin.fig43.*`` to
  ``twip.twin.s72.*``): each statement is rerun in every micro-step mode, and its
  recomputed value says, mode by mode, what the twin did. A statement *holds*
  when the twin shows it in at least one mode in which the run is physically
  credible (the motors' torque, the tyres' friction and the IMU's range suffice);
  the recomputed text names the modes.
* **The listing read as a code reviewer would** (``twip.twin.code.*``): what does
  not compile as printed, what is ambiguous, and what probably does not do what
  its author meant; each choice the mirror makes is a
  :class:`~coursekit.sim.firmware.FirmwareOptions` field.
* **Why it balanced** (``twip.twin.why.*``): the firmware's effective gains, the
  sign its error needs, and the designed PID run in the same loop.

Plus Eq. (103), the complementary filter, which no other chapter covers.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import lru_cache
from typing import Any

import numpy as np

from coursekit.claims import Claim, Tolerance
from coursekit.models.twip_nonlinear import simulate_fall
from coursekit.sim.twin import MICROSTEPS, Hardware, Scenario, corrected_params, run
from coursekit.sources import cintra2021 as src
from coursekit.studies import twin as st
from coursekit.studies import twin_review as rv
from coursekit.studies.firmware import FIRMWARE

SOURCE = "cintra2021"
_OS_LIMIT = src.SECTION_5_3_OVERSHOOT.value
_TS_LIMIT = src.SECTION_5_3_SETTLING_TIME.value


def _mode(m: int) -> str:
    return "full step" if m == 1 else f"1/{m} step"


def _holds(ok: bool, text: str) -> str:
    return ("holds: " if ok else "does not hold: ") + text


def _agrees(_published: Any, recomputed: Any) -> bool:
    return isinstance(recomputed, str) and recomputed.startswith("holds")


def _statement(id_: str, where: str, quantity: str, published: str, recompute: Callable[[], str],
               verdict: str, note: str, cause: str | None = None) -> Claim:
    return Claim(id=id_, source=SOURCE, where=where, quantity=quantity, published=published, unit="",
                 recompute=recompute, compare=_agrees, verdict=verdict, cause=cause, note=note)


def _verdict_of(r: Any) -> str:
    if r.balanced:
        return "balances"
    if r.upright:
        return "upright but needs " + " and ".join(r.limits_exceeded())
    return "falls"


# ---------------------------------------------------------------- Fig. 43: the release
@lru_cache(maxsize=None)
def _release_summary() -> str:
    parts = []
    ok = False
    for cfg in ("stability", "cascade"):
        rows = []
        for m in MICROSTEPS:
            r = st.release(m, cfg)
            ok |= r.balanced
            rows.append(f"{_mode(m)} {_verdict_of(r)}")
        parts.append(f"{cfg}: " + ", ".join(rows))
    return _holds(ok, "; ".join(parts))


def _balancing_modes(cfg: str = "stability") -> list[int]:
    return [m for m in MICROSTEPS if st.release(m, cfg).balanced]


def _settling_summary() -> str:
    ms = _balancing_modes()
    ts = {m: st.regulation(st.release(m)).settling_time for m in ms}
    return _holds(any(v <= _TS_LIMIT for v in ts.values()),
                  ", ".join(f"{_mode(m)} {v:.2f} s" for m, v in ts.items()) + " (speed loop off)")


def _overshoot_summary() -> str:
    ms = _balancing_modes()
    os_ = {m: st.regulation(st.release(m)).overshoot_pct for m in ms}
    return _holds(bool(ms) and all(v > _OS_LIMIT for v in os_.values()),
                  ", ".join(f"{_mode(m)} {v:.0f} %" for m, v in os_.items()) + " past upright")


def _oscillation_summary() -> str:
    ms = _balancing_modes()
    osc = {m: st.regulation(st.release(m)).oscillation for m in ms}
    return _holds(bool(ms) and all(v < 0.5 for v in osc.values()),
                  ", ".join(f"{_mode(m)} {v:.3f} deg" for m, v in osc.items()) + " peak to peak over the last 2 s")


def _linearization_summary() -> str:
    err = simulate_fall(src.FIG43_RELEASE_ANGLE.value, params=corrected_params()).max_relative_error
    kp, ki, kd = rv.effective_gains(4)
    return _holds(err > 0.05, f"the linear and nonlinear falls from 3 deg differ by {100 * err:.2f} % over 0.3 s; "
                  f"the robot ran gains of {kp:.0f}, {ki:.0f}, {kd:.3f} (1/4 step, plant units), not the "
                  "designed PID")


# ---------------------------------------------------------------- Fig. 44: the push
def _push_summary() -> str:
    rows, ok = [], False
    for m in MICROSTEPS:
        rec = st.largest_push(m)
        credible = rec.largest > 0 and st.release(m).balanced
        ok |= credible
        rows.append(f"{_mode(m)} up to {rec.largest:.3f} N s ({rec.failure} beyond)" if rec.largest > 0
                    else f"{_mode(m)} none")
    return _holds(ok, "; ".join(rows))


# ---------------------------------------------------------------- Figs. 45-46: set-point changes
def _rising(kind: str, m: int) -> list[Any]:
    return [s for s in st.setpoint_steps(st.setpoint_program(m, kind)) if abs(s.end) > abs(s.start)]


def _program_summary() -> str:
    rows, ok = [], False
    for m in MICROSTEPS:
        r = st.setpoint_program(m, "step")
        ok |= not r.fell and r.credible
        if r.fell:
            rows.append(f"{_mode(m)} falls at {r.t[-1]:.1f} s")
        else:
            rows.append(f"{_mode(m)} completes" + ("" if r.credible else
                                                   " but needs " + " and ".join(r.limits_exceeded())))
    return _holds(ok, "; ".join(rows) + " (5 deg steps, speed loop off)")


def _immediate_summary() -> str:
    delays = {m: max(s.delay for s in _rising("step", m)) for m in MICROSTEPS if _rising("step", m)}
    return _holds(bool(delays) and all(d <= 0.05 for d in delays.values()),
                  ", ".join(f"{_mode(m)} {1000 * d:.0f} ms" for m, d in delays.items())
                  + " until the tilt has moved 10 % of the step")


def _step_overshoot_summary() -> str:
    os_ = {m: float(np.mean([s.overshoot_pct for s in _rising("step", m)])) for m in MICROSTEPS if _rising("step", m)}
    return _holds(bool(os_) and all(v > _OS_LIMIT for v in os_.values()),
                  ", ".join(f"{_mode(m)} {v:.0f} %" for m, v in os_.items()) + " (mean over the steps away from 0)")


def _ramp_summary() -> str:
    rows, ok = [], True
    for m in MICROSTEPS:
        s, r = _rising("step", m), _rising("ramp", m)
        if not s or not r:
            continue
        a, b = float(np.mean([x.overshoot_pct for x in s])), float(np.mean([x.overshoot_pct for x in r]))
        ok &= b < a
        rows.append(f"{_mode(m)} {a:.0f} % -> {b:.0f} %")
    return _holds(ok and bool(rows), ", ".join(rows) + " (step -> ramp)")


@lru_cache(maxsize=None)
def _tuning_summary() -> str:
    found = {m: st.low_overshoot_gains(m) for m in st.credible_modes()}
    ok = all(not v for v in found.values())
    rows = [f"{_mode(m)}: " + (f"{len(v)} gain sets balance with < {_OS_LIMIT:g} %, e.g. Kp, Ki, Kd = "
                               f"{v[0][0]:g}, {v[0][1]:g}, {v[0][2]:g}" if v else "none balances below "
                               f"{_OS_LIMIT:g} %") for m, v in found.items()]
    return _holds(ok, "; ".join(rows))


# ---------------------------------------------------------------- Section 7.2: leaning
_LEANS = (0.5, 1.0, 2.0, 3.0)


def _lean_direction() -> str:
    rows, ok = [], True
    for m in st.credible_modes():
        r = st.lean(m, 2.0, duration=4.0)
        moved = float(r.position[-1] - r.position[int(np.searchsorted(r.t, 1.0))])
        ok &= moved > 0
        rows.append(f"{_mode(m)} {moved:+.2f} m in 3 s")
    return _holds(ok, ", ".join(rows) + " with a +2 deg lean")


def _lean_speed() -> str:
    m = st.credible_modes()[0]
    rows, rates, steady = [], [], True
    for a in _LEANS:
        s = st.lean_speed(m, a)
        rates.append(s["acceleration"] / a)
        steady &= s["steady"]
        rows.append(f"{a:g} deg: {s['acceleration']:.2f} m/s^2")
    return _holds(steady, f"{_mode(m)}: the speed grows at " + ", ".join(rows)
                  + " until the wheels reach MAX_SPEED: the lean sets the acceleration")


def _lean_falls() -> str:
    m = st.credible_modes()[0]
    ends = {a: st.lean(m, a).t[-1] if st.lean(m, a).fell else math.inf for a in _LEANS}
    fell = [a for a, t in ends.items() if math.isfinite(t)]
    return _holds(bool(fell), f"{_mode(m)}: " + ", ".join(
        f"{a:g} deg " + (f"falls at {t:.1f} s" if math.isfinite(t) else "holds 12 s") for a, t in ends.items()))


def _stop_summary() -> str:
    r = st.stop_run()
    i = int(np.argmax(np.abs(r.estimate) > src.APPENDIX_XI_STOP_ANGLE.value))
    after = np.abs(r.motor_speed[i:, 0])
    stopped = np.flatnonzero(after == 0)
    ok = bool(i > 0 and stopped.size)
    return _holds(ok, f"estimate passes 40 deg at {r.t[i]:.2f} s; the motors are stopped "
                  f"{(stopped[0] * FIRMWARE.loop_period) if stopped.size else math.inf:.3f} s later "
                  "(the acceleration limit applies to stopping too)")


# ---------------------------------------------------------------- the listing as printed
def _code_claims() -> list[Claim]:
    c = []
    c.append(Claim("twip.twin.code.declarations", SOURCE, "Apêndice XI",
                   "the six gain declarations are valid C++", src.APPENDIX_XI_GAIN_DECLARATION.value, "",
                   "differs", "Each repeats the name ('float stabilityKp stabilityKp = 12.0;'), which no C++ "
                   "compiler accepts; the mirror reads 'float stabilityKp = 12.0;'.",
                   recompute=lambda: "valid" if rv.declaration_compiles() else "not a declaration (name repeated)",
                   compare=lambda p, r: r == "valid", cause="typo"))
    c.append(Claim("twip.twin.code.eeprom_names", SOURCE, "Apêndice XI",
                   "the EEPROM functions setup() calls are the ones defined", src.APPENDIX_XI_EEPROM_NAMES.value, "",
                   "differs", "readEEProm()/saveEEProm() are called, readEEPROM()/saveEEPROM() defined: C++ names "
                   "are case-sensitive, so the listing does not link; the mirror calls the defined ones.",
                   recompute=lambda: rv.eeprom_name_mismatch(), compare=lambda p, r: not r, cause="typo"))
    c.append(Claim("twip.twin.code.stop_block", SOURCE, "Apêndice XI",
                   "the stop test (abs(currentAngle) > 40) is inside loop()", src.APPENDIX_XI_LOOP_END.value, "",
                   "differs", "As printed, loop() closes before the stop block, leaving statements outside any "
                   "function (it would not compile); the closing '} //loop' shows the intent, and the mirror runs "
                   "the block at the end of loop().",
                   recompute=lambda: f"{rv.loop_end_depth()} statement(s) outside any function",
                   compare=lambda p, r: r.startswith("0 "), cause="typo"))
    c.append(Claim("twip.twin.code.wire_calls", SOURCE, "Apêndice XV",
                   "the Mpu6050 class calls one I2C method of Wire", src.APPENDIX_XV_WIRE_CALLS.value, "",
                   "differs", "getMotion(), getAcceleration(), getRotation(), getTemperature() and the offset "
                   "setters call Wire.beginTransaction, which Wire does not have; init() calls beginTransmission, "
                   "meant everywhere.",
                   recompute=lambda: "two different methods" if rv.wire_method_mismatch() else "one method",
                   compare=lambda p, r: r == "one method", cause="typo"))
    c.append(Claim("twip.twin.code.char_literal", SOURCE, "Apêndice XI",
                   "serialData() resets its command character", src.APPENDIX_XI_CHAR_ASSIGNMENT.value, "",
                   "differs", "command = \"\" assigns a string literal to a char: an error in ISO C++, a warning "
                   "under the Arduino build's -fpermissive; the reset does nothing useful either way.",
                   recompute=lambda: ("a string literal assigned to a char" if rv.char_from_string_literal()
                                      else "a character assigned"),
                   compare=lambda p, r: r == "a character assigned", cause="typo"))
    c.append(Claim("twip.twin.code.motor1_direction", SOURCE, "Apêndice XI",
                   "both motors take their direction from the limited speed", src.APPENDIX_XI_DIRECTION_TESTS.value,
                   "speed unit", "differs",
                   "setSpeedMotor1 tests the command, setSpeedMotor2 the limited speed: while motor 1 decelerates "
                   "through a sign change it turns slowly the wrong way (its negative period wraps in the 16-bit "
                   "register). Switch: FirmwareOptions.motor1_direction; the release runs balance either way.",
                   recompute=lambda: rv.motor1_wrong_direction(),
                   compare=lambda p, r: math.copysign(1, r["motor1_rate"]) == math.copysign(1, r["motor2_rate"]),
                   cause="method"))
    c.append(_statement(
        "twip.twin.code.ta_overwrite", "Apêndice XIII", "the gains balance the robot with the period updatePID "
        "is given (Ta = dt)", "Ta = 1.0;", _ta_summary, "differs",
        "With Ta = dt the same gains have a derivative term 200 times larger and the twin falls in every mode; "
        "the overwritten period is what makes the printed gains work. Switch: FirmwareOptions.ta_as_printed.",
        cause="method"))
    c.append(Claim("twip.twin.code.speed_estimate", SOURCE, "Apêndice XI",
                   "weight of angularVelocity (deg/s) in estimatedSpeed (speed units)",
                   src.APPENDIX_XI_SPEED_ESTIMATE.value[1], "", "differs",
                   "The sum adds speed units to degrees per second; the ground speed in speed units needs the tilt "
                   "rate times m/45 (recomputed for 1/16 step: 0.36), so the printed estimate is dominated by the "
                   "tilt rate.", recompute=lambda: rv.speed_estimate_weight(16),
                   tolerance=Tolerance(rel=0.05), cause="method"))
    c.append(Claim("twip.twin.code.step_rate", SOURCE, "Apêndice XI",
                   "STEP pulses per second per speed unit, at the speed limit",
                   src.APPENDIX_XI_PULSES_PER_SPEED_UNIT.value, "pulse/s", "reproduced",
                   "The timer fires every OCR + 1 counts of 2 MHz and the period is truncated to an integer: at 300 "
                   "units the rate is 0.13 % low; below 1.22 units the period clamps at 65535 and the motor steps at "
                   "30.5 pulses/s, so no speed between 0 and 1.22 units exists.",
                   recompute=lambda: _top_speed_rate(), tolerance=Tolerance(rel=0.01)))
    c.append(Claim("twip.twin.code.speed_status", SOURCE, "Apêndice XI",
                   "the cascade is off unless speedStatus is changed to true (Apêndice I)",
                   "false", "", "differs",
                   "The listing already sets speedStatus = true, so it runs the cascade as printed, although "
                   "Apêndice I says it must be switched on and Figs. 45-46 need the target angle set directly "
                   "(speedStatus false). The twin runs both.",
                   recompute=lambda: src.APPENDIX_XI_SPEED_STATUS.value, compare=lambda p, r: p == r,
                   cause="inconsistent-data"))
    c.append(Claim("twip.twin.code.eeprom_gains", SOURCE, "Apêndice XI",
                   "a gain readEEPROM() loads when nothing was saved", src.APPENDIX_XI_STABILITY_GAINS.value[0],
                   "", "differs",
                   "setup() replaces the initial gains by the EEPROM's; erased bytes (0xFF) read as NaN, so the "
                   "author must have saved gains with 'S', and which ones is not published: the twin uses the "
                   "initial values.", recompute=rv.erased_eeprom_gain,
                   compare=lambda p, r: not math.isnan(r) and r == p, cause="inconsistent-data"))
    return c


def _top_speed_rate() -> float:
    from coursekit.sim.firmware import step_rate, timer_period

    v = float(src.APPENDIX_XI_SPEED_LIMIT.value)
    return step_rate(*timer_period(v, v)) / v


def _ta_summary() -> str:
    rows, ok = [], False
    for m in MICROSTEPS:
        r = run(Scenario(4.0, src.FIG43_RELEASE_ANGLE.value), Hardware(microstep=m),
                st.CONFIGS["stability"].with_(ta_as_printed=False))
        ok |= r.balanced
        rows.append(f"{_mode(m)} {_verdict_of(r)}")
    return _holds(ok, ", ".join(rows))


# ---------------------------------------------------------------- why it balanced
def _sign_summary() -> str:
    rows, ok, wrong = [], False, False
    for m in MICROSTEPS:
        good = run(Scenario(4.0, src.FIG43_RELEASE_ANGLE.value), Hardware(microstep=m, wiring_sign=-1),
                   st.CONFIGS["stability"])
        bad = run(Scenario(4.0, src.FIG43_RELEASE_ANGLE.value), Hardware(microstep=m, wiring_sign=1),
                  st.CONFIGS["stability"])
        ok |= good.balanced
        wrong |= bad.upright
        rows.append(f"{_mode(m)} {_verdict_of(good)}")
    return _holds(ok and not wrong, "wired so that a positive speed drives the wheels towards -x: "
                  + ", ".join(rows) + "; wired the other way it falls in every mode")


def _designed_summary() -> str:
    rows, ok = [], False
    for m in MICROSTEPS:
        gains = rv.designed_pid_gains(m)
        opts = st.CONFIGS["stability"].with_(ta_as_printed=False, stability_gains=gains)
        for sign in (-1, 1):
            r = run(Scenario(4.0, src.FIG43_RELEASE_ANGLE.value), Hardware(microstep=m, wiring_sign=sign), opts)
            ok |= r.balanced
        rows.append(f"{_mode(m)} Kp {gains[0]:.3f}: " + _verdict_of(r))
    return _holds(ok, ", ".join(rows) + " (either wiring)")


def _gains_summary() -> tuple[float, float, float]:
    return rv.effective_gains(4)


def _why_claims() -> list[Claim]:
    return [
        Claim("twip.twin.why.effective_gains", SOURCE, "Apêndice XI",
              "the program's PID is the designed one (Eqs. (86)-(88)) in the plant's units, 1/4 step",
              src.EQS86_88_PID_GAINS.value, "", "differs",
              "With Ta = 1.0 at 5 ms, stabilityKp, Ki, Kd = 12, 1, 2 act as K_p = 12, K_i = 200 /s, K_d = 0.01 s "
              "in the firmware's units, times 45/m in rad/s per rad: a stiff PI with little derivative, "
              "nothing like the designed PID.", recompute=_gains_summary, tolerance=Tolerance(rel=0.05),
              cause="method"),
        _statement("twip.twin.why.error_sign", "Apêndice XIII",
                   "the error setpoint - input can balance the robot", "_ek = setpoint - input;", _sign_summary,
                   "reproduced", "It does if the motors are wired so that a positive firmware speed drives the "
                   "wheels against the model's positive tilt: the sign the designed loop lacked is in the wiring."),
        _statement("twip.twin.why.designed_pid", "Section 7.2",
                   "the designed PID balances the prototype", "Utilizando o controlador PID projetado, o pêndulo "
                   "se equilibra", _designed_summary, "differs",
                   "The designed gains, run faithfully in the same loop (Ta = dt, Eq. (102)'s coefficients), fall in "
                   "every mode with either wiring: the robot balanced with other gains.", cause="model"),
        Claim("twip.eq103.weights", SOURCE, "Eq. (103)", "weights of the complementary filter at dt = 5 ms",
              src.EQ103_FILTER_WEIGHTS.value, "", "reproduced",
              "computeAngle uses 1 - dt and dt with the measured dt in seconds, which is Eq. (103) at 5 ms; the "
              "filter's time constant is then about 1 s whatever the period.",
              recompute=lambda: (1.0 - FIRMWARE.loop_period, FIRMWARE.loop_period), tolerance=Tolerance(abs=1e-9)),
    ]


def claims() -> list[Claim]:
    out = [
        _statement("twip.twin.fig43.balances", "Fig. 43", "released at about 3 deg, the robot balances",
                   "o pêndulo se equilibra", _release_summary, "reproduced",
                   "In 1/4, 1/8 and 1/16 step with the speed loop off, and in 1/4 step as printed (cascade); full "
                   "and half step need more torque or friction than the hardware has."),
        _statement("twip.twin.fig43.settling", "Fig. 43", "the settling time is within the required one",
                   f"<= {_TS_LIMIT:g} s", _settling_summary, "reproduced",
                   "2 % of the 3 deg release; 1/4 and 1/8 step settle within 0.5 s, 1/16 step does not."),
        _statement("twip.twin.fig43.overshoot", "Fig. 43", "the overshoot is larger than designed",
                   f"> {_OS_LIMIT:g} %", _overshoot_summary, "reproduced",
                   "The firmware's stiff PI swings the tilt well past upright in every mode that balances."),
        _statement("twip.twin.fig43.small_oscillations", "Fig. 43", "the robot balances with small oscillations",
                   "pequenas oscilações", _oscillation_summary, "reproduced",
                   "What is left after settling is a limit cycle of hundredths of a degree, from the step rate's "
                   "quantization and the IMU's resolution."),
        _statement("twip.twin.s72.linearization", "Section 7.2",
                   "the difference between simulation and prototype may come from the linearization",
                   "devido à linearização", _linearization_summary, "differs",
                   "At 3 deg the linear model is within a fraction of a percent of the nonlinear one; the difference "
                   "is that the prototype ran another controller (see the why claims).", cause="model"),
        _statement("twip.twin.fig44.push", "Fig. 44", "after a push the robot soon returns to equilibrium",
                   "logo retorna ao equilíbrio", _push_summary, "reproduced",
                   "Pushes of a few tenths of a newton second, 0.1 s long, at the centre of mass; beyond, the "
                   "speed limit or the fall ends it."),
        _statement("twip.twin.fig45.program", "Fig. 45", "the robot follows a target angle changed every 2 s",
                   "o setpoint é alterado a cada 2 segundos", _program_summary, "differs",
                   "Holding a 5 deg lean for 2 s means accelerating for 2 s: no mode completes the routine within "
                   "the hardware's limits, so the prototype's steps were smaller or its speed loop was on.",
                   cause="inconsistent-data"),
        _statement("twip.twin.fig45.immediate", "Fig. 45", "the robot responds at once to a new target angle",
                   "responde forma imediata", _immediate_summary, "reproduced",
                   "Within two or three loop periods in every mode."),
        _statement("twip.twin.fig45.overshoot", "Fig. 45", "a new target angle is overshot, then corrected",
                   "ocorre um sobre-sinal indesejado", _step_overshoot_summary, "reproduced",
                   "Measured on the true tilt, mean over the steps away from 0."),
        _statement("twip.twin.fig45.tuning", "Fig. 45", "gains that reduce the overshoot do not balance the robot",
                   "Ao reduzir o sobre-sinal, o controle não funcionou adequadamente", _tuning_summary, "differs",
                   "On the twin, in 1/4 step, gains without the integral term release from 3 deg with less than "
                   "10 % overshoot and balance; in 1/8 and 1/16 step none of the grid does.", cause="method"),
        _statement("twip.twin.fig46.ramp", "Fig. 46", "a ramp reduces the overshoot", "o sobre sinal é reduzido",
                   _ramp_summary, "reproduced", "The printed ramp (0.05 deg per period up) against a step of the "
                   "same height."),
        Claim("twip.twin.fig46.surface", SOURCE, "Fig. 46", "the peaks come from the test surface's imperfections",
              "imperfeições da superfície", "", "not-checkable",
              "The twin's floor is flat, so it can neither confirm nor refute it; it does show an overshoot at the "
              "end of every ramp on a flat floor (see the chapter)."),
        _statement("twip.twin.s72.lean_direction", "Section 7.2",
                   "a positive lean drives the robot forward, a negative one backward", "anda para frente",
                   _lean_direction, "reproduced", "The credible modes, with the speed loop off."),
        _statement("twip.twin.s72.lean_speed", "Section 7.2", "the speed is proportional to the lean",
                   "A velocidade do deslocamento é proporcional ao ângulo", _lean_speed, "differs",
                   "A held lean needs a constant acceleration (about g tan of the lean), so the speed grows until "
                   "the wheels reach MAX_SPEED; it is proportional to the lean only at a given time.", cause="model"),
        _statement("twip.twin.s72.lean_falls", "Section 7.2", "too large a lean makes the robot fall",
                   "pode não ser capaz de se sustentar", _lean_falls, "reproduced",
                   "The larger the lean, the sooner the wheels reach MAX_SPEED and the robot falls."),
        _statement("twip.twin.stop_angle", "Apêndice XI", "past 40 deg the firmware stops balancing and the motors",
                   "abs(currentAngle) > 40", _stop_summary, "reproduced",
                   "After a push too large to recover from."),
    ]
    return out + _code_claims() + _why_claims()
