"""Chapter 5's checked coding exercises (see :mod:`coursekit.exercises`)."""

from __future__ import annotations

from coursekit.exercises import Exercise

#: Exercise ch5.ex1: the tighter overshoot requirement (%); the settling time stays at the thesis's.
EX1_OVERSHOOT_PCT = 5.0
#: Exercise ch5.ex2: where the PI zero is moved (its location is s = -EX2_PI_ZERO).
EX2_PI_ZERO = 1.0
#: Exercise ch5.ex3: the worked design's overshoot requirement, tightened (%).
EX3_OVERSHOOT_PCT = 2.0


def _requirements() -> tuple[float, float]:
    from coursekit.sources import cintra2021 as src

    return float(src.SECTION_5_3_OVERSHOOT.value), float(src.SECTION_5_3_SETTLING_TIME.value)


def _pd_zero(overshoot_pct: float, settling_time: float) -> float:
    from coursekit.design import rootlocus as rl
    from coursekit.design import specs
    from coursekit.plants import ROBOT

    G = ROBOT.linear("published").tf
    Pd = specs.design_pole(overshoot_pct, settling_time)
    rules = rl.rule_sign(G, controller_gain=+1.0)
    return float(rl.zero_for_angle(Pd, rl.angle_deficiency(G, Pd, gain_sign=rules)))


def _pd_zero_tighter() -> float:
    _, ts = _requirements()
    return _pd_zero(EX1_OVERSHOOT_PCT, ts)


def _kp_with_moved_pi_zero() -> float:
    from coursekit.design import rootlocus as rl
    from coursekit.design import specs
    from coursekit.plants import ROBOT

    os_, ts = _requirements()
    G = ROBOT.linear("published").tf
    zc = _pd_zero(os_, ts)
    K = rl.gain_for_point(G * rl.pid_from_zeros(zc, EX2_PI_ZERO, 1.0), specs.design_pole(os_, ts))
    return float(rl.pid_gains(zc, EX2_PI_ZERO, K)[0])


def _pd_zero_mistakes() -> dict[str, float]:
    from coursekit.design import rootlocus as rl
    from coursekit.design import specs
    from coursekit.plants import ROBOT

    os_, ts = _requirements()
    G = ROBOT.linear("published").tf
    Pd = specs.design_pole(EX1_OVERSHOOT_PCT, ts)
    negative_rules = rl.angle_deficiency(G, Pd, gain_sign=-rl.rule_sign(G, controller_gain=+1.0))
    return {
        "the thesis's 10 % requirement, not tightened": _pd_zero(os_, ts),
        "the design pole's real part": -Pd.real,
        "the negative-feedback angle rule with its sign flipped to allow a zero":
            float(rl.zero_for_angle(Pd, -negative_rules)),
    }


def _kp_mistakes() -> dict[str, float]:
    from coursekit.design import rootlocus as rl
    from coursekit.design import specs
    from coursekit.plants import ROBOT
    from coursekit.sources import cintra2021 as src

    os_, ts = _requirements()
    G = ROBOT.linear("published").tf
    zc = _pd_zero(os_, ts)
    Pd = specs.design_pole(os_, ts)
    K = rl.gain_for_point(G * rl.pid_from_zeros(zc, EX2_PI_ZERO, 1.0), Pd)
    thesis_zi = float(src.EQ80_PI_ZERO.value)
    K_thesis = rl.gain_for_point(G * rl.pid_from_zeros(zc, thesis_zi, 1.0), Pd)
    return {
        "the thesis's PI zero at s = -0.1, not moved": float(rl.pid_gains(zc, thesis_zi, K_thesis)[0]),
        "the loop gain K instead of K_p": float(K),
        "K z_c, the PI zero left out of K_p = K (z_c + z_i)": float(K * zc),
    }


def _worked_tighter():
    from coursekit.studies import requirements_design as rd

    r = rd.REQUIREMENTS
    return rd.design_for(rd.Requirements(EX3_OVERSHOOT_PCT, r.settling_time, r.steady_state_error,
                                         r.sample_time), n_samples=2)


def _double_zero_tighter() -> float:
    return float(_worked_tighter().zero)


def _double_zero_mistakes() -> dict[str, float]:
    import control

    from coursekit.design import rootlocus as rl
    from coursekit.studies import requirements_design as rd

    d = _worked_tighter()
    Pd, G = d.design_pole, d.plant
    r = rd.REQUIREMENTS
    out = {
        "the 5 % design's zero, not redone": float(rd.worked_design().zero),
        "the thesis's 10 % overshoot instead of 2 %": float(rd.design_for(
            rd.Requirements(10.0, r.settling_time, r.steady_state_error, r.sample_time), n_samples=2).zero),
        "the design pole's real part": float(-Pd.real),
        "one zero supplying the whole angle": float(rl.zero_for_angle(Pd, d.angle_needed)),
    }
    wrong_angles = {
        "the 0 deg rules (K > 0) instead of the 180 deg rules":
            (G * control.tf([1.0], [1.0, 0.0]), -1),
        "the PI's pole at s = 0 left out of the loop": (G, +1),
    }
    for name, (loop, rules) in wrong_angles.items():
        try:
            out[name] = float(rl.zero_for_angle(Pd, rl.angle_deficiency(loop, Pd, gain_sign=rules) / 2.0))
        except ValueError:
            pass                              # no real zero gives that angle: not an answer one can hand in
    return out


#: Chapter 5's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch5.ex1",
        question="Tighten the overshoot requirement to 5 % (settling time still 0.5 s) and redo the PD design: "
                 "where must the PD zero z_c go (the zero is at s = -z_c)?",
        answer=_pd_zero_tighter,
        hint="Recompute P_d with specs.design_pole(5.0, 0.5), then the angle deficiency with the same gain-sign "
             "rule (rl.rule_sign) and rl.zero_for_angle; a tighter overshoot lowers P_d's angle, so the zero moves.",
        kind="design",
        rel_tol=1e-4,
        mistakes=_pd_zero_mistakes,
    ),
    Exercise(
        id="ch5.ex2",
        question="Move the PI zero from s = -0.1 to s = -1 (keep the thesis's PD zero and design pole): "
                 "what proportional gain K_p does the design give?",
        answer=_kp_with_moved_pi_zero,
        hint="Recompute K = rl.gain_for_point(G * rl.pid_from_zeros(z_c, 1.0, 1.0), P_d), then "
             "rl.pid_gains(z_c, 1.0, K); K_p = K (z_c + z_i).",
        kind="change-parameter",
        rel_tol=1e-4,
        mistakes=_kp_mistakes,
    ),
    Exercise(
        id="ch5.ex3",
        question="Redo the chapter's worked design (corrected plant, settling time 1 s, K < 0, a double zero) "
                 "for an overshoot of at most 2 %: where must the double zero z go (both zeros at s = -z)?",
        answer=_double_zero_tighter,
        hint="P_d = specs.design_pole(2.0, 1.0); the angle G(s)/s lacks there with rl.angle_deficiency "
             "(gain_sign=+1, the 180 deg rules for K < 0); each zero supplies half: rl.zero_for_angle(P_d, theta/2).",
        kind="design",
        rel_tol=1e-4,
        mistakes=_double_zero_mistakes,
    ),
]
