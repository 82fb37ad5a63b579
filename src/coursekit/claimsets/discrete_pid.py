"""Claims of chapter 6, the discrete PID: cintra2021 Section 5.4, Apêndices IX-XIII, Figs. 43-46,
and teles2019's PID run as a discrete controller.

Three groups:

* **Eqs. (90)-(102)**: does each printed step follow from the ones before it
  (:func:`coursekit.design.discretization.check_thesis_equations`, exact SymPy), and do the
  printed coefficients of Eq. (102) follow from the printed gains?
  Eq. (102)'s tolerances come from the printed precision: half a unit of the
  coefficient's last printed digit, plus what rounding the gains to four
  decimals (Eqs. (86)-(88)) can move it.
* **What the discretization does**, on the sampled-data loop the hardware
  has (ZOH plant, the Eq. (102) controller, 5 ms), for the published plant
  (Eq. (64)) and the corrected one, and what the firmware really runs.
* **The thesis's Chapter 7 figures**: the measured curves are not available, so what
  they show is ``not-checkable``; what their text says about the simulation
  (Apêndice IX) and about the firmware can be checked.

Every verdict is computed by :mod:`coursekit.studies`.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

from coursekit.claims import Claim, Tolerance
from coursekit.plants import PROPELLER
from coursekit.design.discretization import THESIS_EQ102, THESIS_SAMPLE_TIME, EquationCheck, check_thesis_equations
from coursekit.design.pid import pid_coefficients

SOURCE = "cintra2021"

#: The gains are printed to 4 decimals (Eqs. (86)-(88)): each may be off by 5e-5.
GAIN_ROUNDING = 5e-5


def _half_unit(printed: float) -> float:
    text = repr(float(printed))
    decimals = len(text.split(".")[1]) if "." in text else 0
    return 0.5 * 10.0 ** (-decimals)


def eq102_tolerance(name: str, sample_time: float = THESIS_SAMPLE_TIME) -> float:
    """Allowed ``|printed - recomputed|`` for Eq. (102)'s coefficient ``name``.

    Half a unit of the coefficient's last printed digit, plus the largest change
    of the coefficient when each gain moves by :data:`GAIN_ROUNDING`:
    ``|da/dK_p| + |da/dK_i| + |da/dK_d| = 1 + T/2 + 1/T`` for ``a``,
    ``1 + T/2 + 2/T`` for ``b``, ``1/T`` for ``c``.
    """
    T = sample_time
    sensitivity = {"a": 1.0 + T / 2.0 + 1.0 / T, "b": 1.0 + T / 2.0 + 2.0 / T, "c": 1.0 / T}
    if name not in sensitivity:
        raise ValueError(f"name must be 'a', 'b' or 'c', got {name!r}")
    return _half_unit(THESIS_EQ102[name]) + GAIN_ROUNDING * sensitivity[name]


@lru_cache(maxsize=1)
def _equation_checks() -> dict[str, EquationCheck]:
    out: dict[str, EquationCheck] = {}
    for c in check_thesis_equations():
        if c.where == "Eq. (102)":
            continue
        out[c.where] = c
    return out


def _check(where: str) -> EquationCheck:
    key = "Eqs. (99)-(100)" if where in ("Eq. (99)", "Eq. (100)") else where
    return _equation_checks()[key]


# number -> (quantity, printed form, note)
_EQUATIONS: dict[int, tuple[str, str, str]] = {
    90: ("Tustin (trapezoidal) approximation of the integral",
         "int e(t) dt = (z + 1) T_a / ((z - 1) 2) E(z)",
         "Tustin's rule 1/s -> (T/2)(z + 1)/(z - 1). The thesis writes a time-domain integral equal "
         "to a z-domain expression; read it as the operator that replaces 1/s."),
    91: ("backward-Euler approximation of the derivative",
         "d/dt e(t) = (z - 1) / (z T_a) E(z)",
         "The backward difference (e[k] - e[k-1])/T, i.e. s -> (z - 1)/(T z); the same mixed "
         "notation as Eq. (90)."),
    92: ("C(z) term by term", "U(z)/E(z) = K_p + K_i T_a (z + 1)/(2(z - 1)) + K_d (z - 1)/(T_a z)",
         "Eq. (4) with Eqs. (90) and (91) substituted."),
    93: ("C(z) over the common denominator z^2 - z",
         "U(z)/E(z) = [(K_p + K_i T_a/2 + K_d/T_a) z^2 + (-K_p + K_i T_a/2 - 2K_d/T_a) z "
         "+ K_d/T_a . z^-2/z^-2] / (z^2 - z)",
         "Right, but the factor z^-2/z^-2 is printed on the last numerator term only; it equals 1 "
         "there. The text means it to multiply the whole fraction, which is what gives Eq. (97)."),
    94: ("coefficient a", "a = K_p + K_i T_a/2 + K_d/T_a", "Read off Eq. (93)'s z^2 term."),
    95: ("coefficient b", "b = -K_p + K_i T_a/2 - 2 K_d/T_a", "Read off Eq. (93)'s z term."),
    96: ("coefficient c", "c = K_d/T_a", "Read off Eq. (93)'s constant term."),
    97: ("C in powers of z^-1", "U(z)/E(z) = (a + b z^-1 + c z^-2) / (1 - z^-1)",
         "Eq. (93) with numerator and denominator divided by z^2."),
    98: ("cross-multiplied", "U(z) - U(z) z^-1 = a E(z) + b E(z) z^-1 + c E(z) z^-2",
         "Eq. (97) cross-multiplied (compared through the U/E it implies)."),
    99: ("time-shift property of the z-transform", "Z{x[k - n]} = z^-n X[z]",
         "Holds for causal sequences (x[k] = 0 for k < 0), which a controller started at rest is; "
         "the thesis does not state the condition."),
    100: ("z-transform of the unshifted sequence", "Z{x[k]} = X[z]",
          "The definition of X; the n = 0 case of Eq. (99)."),
    101: ("the difference equation", "u(k) = u(k - 1) + a e(k) + b e(k - 1) + c e(k - 2)",
          "Eq. (98) with Eqs. (99)-(100): the velocity (incremental) form of the PID."),
}


def _equation_claim(number: int) -> Claim:
    quantity, printed, note = _EQUATIONS[number]
    where = f"Eq. ({number})"
    return Claim(
        id=f"twip.eq{number}",
        source=SOURCE,
        where=where,
        quantity=quantity,
        published=printed,
        unit="",
        recompute=lambda: _derived_text(where),
        compare=lambda _p, _r: bool(_check(where).matches),
        verdict="reproduced",
        note=note,
    )


def _derived_text(where: str) -> str:
    c = _check(where)
    d = c.derived
    return d if isinstance(d, str) else str(d)


# ---------------------------------------------------------------- Eq. (102)
def _coefficient(name: str) -> float:
    from coursekit.studies import THESIS_PID

    a, b, c = pid_coefficients(*THESIS_PID, THESIS_SAMPLE_TIME)
    return {"a": a, "b": b, "c": c}[name]


def _unrounded_coefficients() -> list[float]:
    from coursekit.studies import thesis_design_unrounded

    return list(pid_coefficients(*thesis_design_unrounded().gains, THESIS_SAMPLE_TIME))


def _eq102_claims() -> list[Claim]:
    what = {"a": "coefficient of e(k)", "b": "coefficient of e(k - 1)", "c": "coefficient of e(k - 2)"}
    out = []
    for name in "abc":
        tol = eq102_tolerance(name)
        out.append(Claim(
            id=f"twip.eq102.{name}",
            source=SOURCE,
            where="Eq. (102)",
            quantity=f"{name}, the {what[name]}, from Eqs. (94)-(96) with the gains of Eqs. (86)-(88), T_a = 5 ms",
            published=THESIS_EQ102[name],
            unit="",
            recompute=lambda name=name: _coefficient(name),
            tolerance=Tolerance(abs=tol),
            verdict="reproduced",
            note=(f"Allowed ±{tol:.4g}: half a unit of the printed last digit plus what rounding the "
                  "gains to four decimals can move it. a and c come out one unit lower in the last "
                  "digit from the printed gains; twip.eq102.unrounded shows why."),
        ))
    out.append(Claim(
        id="twip.eq102.unrounded",
        source=SOURCE,
        where="Eq. (102)",
        quantity="a, b, c from the Section 5.3 design computed without rounding (K = 1.79244...)",
        published=[THESIS_EQ102["a"], THESIS_EQ102["b"], THESIS_EQ102["c"]],
        unit="",
        recompute=_unrounded_coefficients,
        tolerance=Tolerance(abs=0.005),
        verdict="reproduced",
        note="With the unrounded gain K = K_d of the MATLAB design (Apêndice X) every printed digit of "
             "Eq. (102) is reproduced: the thesis computed Eq. (102) before rounding the gains it prints.",
    ))
    return out


# ---------------------------------------------------------------- Section 5.4 and the firmware
def _studies() -> Any:
    from coursekit import studies

    return studies


@lru_cache(maxsize=None)
def _loop(version: str) -> Any:
    return _studies().twip_thesis_loop(version, THESIS_SAMPLE_TIME, t_final=1.0)


@lru_cache(maxsize=None)
def _limit(version: str) -> Any:
    S = _studies()
    return S.stability_limit(S._twip_plant(version), S.THESIS_PID, label=version)


@lru_cache(maxsize=None)
def _firmware(version: str, error_sign: int) -> tuple[Any, ...]:
    return _studies().firmware_study(versions=(version,), error_signs=(error_sign,))


def _firmware_text(version: str, error_sign: int) -> str:
    cases = _firmware(version, error_sign)
    n = sum(c.stable for c in cases)
    return f"{n} of {len(cases)} micro-step modes stable"


def _firmware_all_stable(version: str, error_sign: int) -> bool:
    return all(c.stable for c in _firmware(version, error_sign))


_REQ_TEXT = {"settling_time": ("settling time (2 %)", "<= 0.5 s", "s"),
             "overshoot_pct": ("overshoot", "<= 10 %", "%"),
             "steady_state_error_pct": ("steady-state error", "< 2 %", "%")}
_REQ_SHORT = {"settling_time": "settling", "overshoot_pct": "overshoot", "steady_state_error_pct": "ess"}


def _requirement_claim(version: str, name: str) -> Claim:
    label, printed, unit = _REQ_TEXT[name]
    cause = "method" if version == "published" else "model"
    note = ("The ZOH loop is unstable at 5 ms (twip.s54.zoh_stable.published), so it never settles; "
            "the continuous design meets the requirement only on paper, and even there its step "
            "response ends at 0.87 % of the reference (twip.fig43.simulated_final_value)."
            if version == "published" else
            "On the corrected plant the thesis's gains do not stabilize even the continuous loop "
            "(twip.s54.zoh_stable.corrected), so no requirement can be met; the gains would have to "
            "be designed again for this plant.")
    return Claim(
        id=f"twip.s54.requirements.{_REQ_SHORT[name]}.{version}",
        source=SOURCE,
        where="Section 5.3",
        quantity=f"{label} of the discrete loop (Eq. (102), ZOH, 5 ms) on the {version} plant",
        published=printed,
        unit=unit,
        recompute=lambda: getattr(_loop(version).metrics, name),
        compare=lambda _p, _r: _studies().TWIP_REQUIREMENTS.met_by(_loop(version).metrics)[name],
        verdict="differs",
        cause=cause,
        note=note,
    )


def _section54_claims() -> list[Claim]:
    S = _studies
    out = [
        Claim(
            id="twip.s54.sample_time",
            source=SOURCE,
            where="Section 5.4",
            quantity="sample time T_a, taken from the program's execution time",
            published=THESIS_SAMPLE_TIME,
            unit="s",
            recompute=lambda: S().FIRMWARE.loop_period,
            tolerance=Tolerance(abs=0.0),
            verdict="reproduced",
            note="The firmware's main loop waits for sampleTime = 5000 µs (Apêndice XI), and Apêndice IX "
                 "simulates with Ts = 0.005: a fixed 5 ms period, not just 'about 5 ms'.",
        ),
        Claim(
            id="twip.s54.rule_of_thumb",
            source=SOURCE,
            where="Section 5.4",
            quantity="settling time / sample time (the rule asks for at least 15; here 0.5 s / 5 ms)",
            published=15.0,
            unit="",
            recompute=lambda: S().TWIP_REQUIREMENTS.settling_time / THESIS_SAMPLE_TIME,
            compare=lambda p, r: bool(r >= p),
            verdict="reproduced",
            note="The 5 ms sample time satisfies the thesis's rule (0.5 s / 15 = 33 ms) with room to "
                 "spare. The rule says nothing about stability, though: twip.s54.stable_sample_times.",
        ),
        Claim(
            id="twip.s54.zoh_stable.published",
            source=SOURCE,
            where="Section 5.4",
            quantity="largest |z| of the ZOH loop with the Eq. (102) controller at 5 ms, Eq. (64) plant",
            published="|z| < 1 (stable)",
            unit="",
            recompute=lambda: _loop("published").radius,
            compare=lambda _p, _r: bool(_loop("published").stable),
            verdict="differs",
            cause="method",
            note="Unstable. The continuous loop of Eq. (89) is stable only because 0.8401 K_d > 1 flips "
                 "the sign of its leading coefficient; the pole that sampling adds tends to "
                 "z = 0.8401 K_d = 1.506 as T -> 0, outside the unit circle. Apêndice IX's Tustin-mapped "
                 "plant hides this (twip.fig43.simulated_stable).",
        ),
        Claim(
            id="twip.s54.zoh_stable.corrected",
            source=SOURCE,
            where="Section 5.4",
            quantity="largest |z| of the ZOH loop with the Eq. (102) controller at 5 ms, corrected plant",
            published="|z| < 1 (stable)",
            unit="",
            recompute=lambda: _loop("corrected").radius,
            compare=lambda _p, _r: bool(_loop("corrected").stable),
            verdict="differs",
            cause="model",
            note="Unstable, for a different reason: on the corrected plant 0.3869 K_d < 1, so the "
                 "continuous loop with the thesis's gains is already unstable (a real pole near "
                 "+19 rad/s), and sampling keeps that pole.",
        ),
        Claim(
            id="twip.s54.stable_sample_times.published",
            source=SOURCE,
            where="Section 5.4",
            quantity="sample times (10 µs to 100 ms) that make the ZOH loop stable, Eq. (64) plant",
            published="T <= settling time / 15 works",
            unit="",
            recompute=lambda: _limit("published").statement,
            compare=lambda _p, _r: bool(_limit("published").any_stable),
            verdict="differs",
            cause="method",
            note="No sample time works: the smallest |z| over the whole range is the T -> 0 limit 1.506. "
                 "Sampling faster cannot repair a loop whose continuous stability depends on a "
                 "relative degree of zero.",
        ),
        Claim(
            id="twip.s54.stable_sample_times.corrected",
            source=SOURCE,
            where="Section 5.4",
            quantity="sample times (10 µs to 100 ms) that make the ZOH loop stable, corrected plant",
            published="T <= settling time / 15 works",
            unit="",
            recompute=lambda: _limit("corrected").statement,
            compare=lambda _p, _r: bool(_limit("corrected").any_stable),
            verdict="differs",
            cause="model",
            note="None: as T -> 0 the sampled loop inherits the continuous loop's unstable pole.",
        ),
    ]
    for version in ("published", "corrected"):
        for name in _REQ_TEXT:
            out.append(_requirement_claim(version, name))
    out += [
        Claim(
            id="twip.s54.firmware_coefficients",
            source=SOURCE,
            where="Apêndice XIII",
            quantity="a, b, c that the firmware's updatePID uses (Ta overwritten to 1.0; gains 12, 1, 2)",
            published=[THESIS_EQ102["a"], THESIS_EQ102["b"], THESIS_EQ102["c"]],
            unit="",
            recompute=lambda: list(S().FIRMWARE.coefficients),
            tolerance=Tolerance(abs=eq102_tolerance("b")),
            verdict="differs",
            cause="inconsistent-data",
            note="Section 5.4 says Eq. (102) is what the microcontroller runs; the listing computes "
                 "14.5, -15.5, 2 instead, because updatePID sets Ta = 1.0 and the stability gains are "
                 "12, 1, 2 (and setup() may replace them from EEPROM). At 5 ms these coefficients are "
                 "K_p = 12, K_i = 200, K_d = 0.01 in the Section 5.4 formulas.",
        ),
        Claim(
            id="twip.s54.firmware.r_minus_y",
            source=SOURCE,
            where="Apêndice XIII",
            quantity="the firmware's controller with e = setpoint - input stabilizes the corrected model "
                     "(every micro-step mode)",
            published="stable (the robot balances, Section 7.2)",
            unit="",
            recompute=lambda: _firmware_text("corrected", 1),
            compare=lambda _p, _r: _firmware_all_stable("corrected", 1),
            verdict="differs",
            cause="sign",
            note="With the model's sign conventions e = r - y is the wrong sign for this negative-gain "
                 "plant: unstable in every mode and on every plant version. Whether the hardware's IMU "
                 "axis and motor direction match the model's conventions is not in the thesis.",
        ),
        Claim(
            id="twip.s54.firmware.y_minus_r",
            source=SOURCE,
            where="Apêndice XIII",
            quantity="the firmware's controller with e = input - setpoint stabilizes the corrected model "
                     "(every micro-step mode)",
            published="stable (the robot balances, Section 7.2)",
            unit="",
            recompute=lambda: _firmware_text("corrected", -1),
            compare=lambda _p, _r: _firmware_all_stable("corrected", -1),
            verdict="reproduced",
            note="With the opposite error sign the firmware's gains (K_i = 200 at 5 ms, scaled to plant "
                 "units by 45/m for m micro-steps) stabilize every plant version in every mode except "
                 "full steps on Eq. (64). Its integrator is cancelled by the plant's zero at s = 0, so "
                 "the wheel speed can drift: the outer speed loop (Apêndice I) is what stops that.",
        ),
    ]
    return out


# ---------------------------------------------------------------- Chapter 7's figures
@lru_cache(maxsize=1)
def _appendix_ix() -> Any:
    return _studies().appendix_ix_loop()


_MEASURED = "Measured prototype data, which the thesis does not publish: it cannot be recomputed."


def _figure_claims() -> list[Claim]:
    S = _studies
    return [
        Claim(
            id="twip.fig43.engage_angle",
            source=SOURCE,
            where="Fig. 43",
            quantity="release angle (about 3 deg) inside the firmware's engage band |angle| < 5 deg",
            published=3.0,
            unit="deg",
            recompute=lambda: S().FIRMWARE.engage_angle,
            compare=lambda p, r: bool(p < r),
            verdict="reproduced",
            note="Apêndice XI starts balancing only once abs(currentAngle) < 5, so the robot must be "
                 "held nearer upright than 5 deg before the controller acts; 3 deg is.",
        ),
        Claim(
            id="twip.fig43.simulated_stable",
            source=SOURCE,
            where="Apêndice IX",
            quantity="largest |z| of Apêndice IX's closed loop (plant and PID both mapped with Tustin), "
                     "without its cancelled poles at z = 1 and z = -1",
            published="|z| < 1 (stable)",
            unit="",
            recompute=lambda: float(max(abs(p) for p in _appendix_ix().others)),
            compare=lambda _p, _r: bool(max(abs(p) for p in _appendix_ix().others) < 1.0),
            verdict="reproduced",
            note="Stable: mapping both blocks with Tustin maps the whole continuous loop, so its poles "
                 "are the Tustin images of Eq. (89)'s. The hardware holds its output (a ZOH), and that "
                 "loop is unstable (twip.s54.zoh_stable.published).",
        ),
        Claim(
            id="twip.fig43.simulated_settling",
            source=SOURCE,
            where="Fig. 43",
            quantity="settling time of the simulated curve (Apêndice IX), as MATLAB's stepinfo measures it",
            published="<= 0.5 s",
            unit="s",
            recompute=lambda: _appendix_ix().settling_time,
            compare=lambda _p, _r: bool(_appendix_ix().settling_time <= 0.5),
            verdict="reproduced",
            note="MATLAB R2021a's stepinfo: the error to the final value stays below 2 % of its peak. "
                 "The curve jumps at once to about 2.9 and decays to its final value within the 0.5 s; "
                 "it never approaches the reference 1 (twip.fig43.simulated_final_value).",
        ),
        Claim(
            id="twip.fig43.simulated_final_value",
            source=SOURCE,
            where="Fig. 43",
            quantity="final value of the simulated unit-step response (Apêndice IX), for an error below 2 %",
            published=1.0,
            unit="",
            recompute=lambda: _appendix_ix().final_value,
            tolerance=Tolerance(abs=0.02),
            verdict="differs",
            cause="method",
            note="The plant's zero at s = 0 cancels the PID's integrator, so the loop has no integral "
                 "action left: its DC gain is K_i|b|/(K_i|b| + a) = 0.0087 on Eq. (64), a 99 % "
                 "steady-state error for a step in the tilt reference.",
        ),
        Claim(
            id="twip.fig43.prototype_settling",
            source=SOURCE,
            where="Fig. 43",
            quantity="the prototype balances with small oscillations, settling within the required time",
            published="<= 0.5 s",
            unit="s",
            verdict="not-checkable",
            note=_MEASURED + " The model with the thesis's PID cannot explain it (the ZOH loop is unstable).",
        ),
        Claim(
            id="twip.fig43.prototype_overshoot",
            source=SOURCE,
            where="Fig. 43",
            quantity="the prototype overshoots more than designed (10 %), then settles",
            published="> 10 %",
            unit="%",
            verdict="not-checkable",
            note=_MEASURED,
        ),
        Claim(
            id="twip.fig44.disturbance",
            source=SOURCE,
            where="Fig. 44",
            quantity="after a push the robot soon returns to equilibrium",
            published="returns to equilibrium",
            unit="",
            verdict="not-checkable",
            note=_MEASURED + " The push is not quantified either.",
        ),
        Claim(
            id="twip.fig45.start_angle",
            source=SOURCE,
            where="Fig. 45",
            quantity="starting angle (close to 5 deg) at the edge of the firmware's engage band",
            published=5.0,
            unit="deg",
            recompute=lambda: S().FIRMWARE.engage_angle,
            compare=lambda p, r: bool(p <= r),
            verdict="reproduced",
            note="Consistent with Apêndice XI: the controller engages as the tilt drops below 5 deg.",
        ),
        Claim(
            id="twip.fig45.setpoint_period",
            source=SOURCE,
            where="Fig. 45",
            quantity="the set-point changes every 2 s (a programmed test routine)",
            published=2.0,
            unit="s",
            verdict="not-checkable",
            note="The routine is not in the listings: Apêndice XI changes the target angle only through "
                 "Bluetooth commands and the ramp class.",
        ),
        Claim(
            id="twip.fig45.overshoot",
            source=SOURCE,
            where="Fig. 45",
            quantity="each set-point step gives an unwanted overshoot, quickly corrected",
            published="overshoot, quickly corrected",
            unit="",
            verdict="not-checkable",
            note=_MEASURED + " On Eq. (64) the thesis's loop could not track a tilt step anyway "
                 "(twip.fig43.simulated_final_value).",
        ),
        Claim(
            id="twip.fig46.ramp",
            source=SOURCE,
            where="Fig. 46",
            quantity="with a ramped set-point the overshoot is smaller; the peaks come from the floor",
            published="smaller overshoot",
            unit="",
            verdict="not-checkable",
            note=_MEASURED + " The ramp itself is in the firmware (Apêndice XVII): 0.05 deg per 5 ms "
                 "period up to 5 deg.",
        ),
    ]


# ---------------------------------------------------------------- the propeller pendulum
@lru_cache(maxsize=1)
def _propeller() -> tuple[Any, Any]:
    S = _studies()
    choice = S.propeller_rate_choice()
    loop = S.discrete_pid_study(PROPELLER.transfer_function("printed"), S.PROPELLER_PID, choice.chosen, 30.0,
                                label="propeller")
    return choice, loop


def _propeller_claims() -> list[Claim]:
    S = _studies
    return [
        Claim(
            id="prop.s36.discrete.stable",
            source="teles2019",
            where="Section 3.6",
            quantity="largest |z| of the Section 3.6 PID run as a discrete PID (ZOH) at the chosen T = 20 ms",
            published="|z| < 1 (stable)",
            unit="",
            recompute=lambda: _propeller()[1].radius,
            compare=lambda _p, _r: bool(_propeller()[1].stable),
            verdict="reproduced",
            note="T is chosen from the continuous loop: at least 20 samples per 10-90 % rise time and a "
                 "sampling rate 20 times its bandwidth. The loop stays stable up to about 0.32 s.",
        ),
        Claim(
            id="prop.s36.discrete.overshoot",
            source="teles2019",
            where="Section 4.3",
            quantity="overshoot of the discrete PID at T = 20 ms (the report: 4.84 %, required below 40 %)",
            published="< 40 %",
            unit="%",
            recompute=lambda: _propeller()[1].metrics.overshoot_pct,
            compare=lambda _p, _r: S().PROPELLER_REQUIREMENTS.met_by(_propeller()[1].metrics)["overshoot_pct"],
            verdict="reproduced",
            note="Far inside the requirement, and close to the continuous loop's: sampling at 20 ms "
                 "changes little.",
        ),
        Claim(
            id="prop.s36.discrete.settling",
            source="teles2019",
            where="Section 4.3",
            quantity="2 % settling time of the discrete PID at T = 20 ms (the report: 3.97 s, required "
                     "up to 4 s)",
            published="<= 4.0 s",
            unit="s",
            recompute=lambda: _propeller()[1].metrics.settling_time,
            compare=lambda _p, _r: S().PROPELLER_REQUIREMENTS.met_by(_propeller()[1].metrics)["settling_time"],
            verdict="reproduced",
            note="Met, narrowly and by luck: the settling time is set by a lightly damped pole pair "
                 "that the PID's zeros almost cancel, so it jumps by half an oscillation period as the "
                 "sample time changes. By the same definition the continuous loop, and the discrete "
                 "one at 5 ms and 10 ms, take longer than 4 s.",
        ),
    ]


def claims() -> list[Claim]:
    out: list[Claim] = [_equation_claim(n) for n in _EQUATIONS]
    out += _eq102_claims()
    out += _section54_claims()
    out += _figure_claims()
    out += _propeller_claims()
    return out

