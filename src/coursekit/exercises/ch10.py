"""Chapter 10's checked coding exercises (see :mod:`coursekit.exercises`)."""

from __future__ import annotations

from coursekit.exercises import Exercise

#: Exercise ch10.ex2: the acceptable wheel angle of Bryson's rule is divided by this factor.
EX2_WHEEL_ANGLE_FACTOR = 4.0
#: Exercise ch10.ex1: the slower derivative filter's time constant, s.
EX1_FILTER_TAU = 0.02


def _slowest_lqr_pole(wheel_angle_divisor: float = EX2_WHEEL_ANGLE_FACTOR, weight_divisor: float = 1.0) -> float:
    """The largest |z| of the discrete LQR at 5 ms with Bryson's maxima, the wheel angle's divided by
    ``wheel_angle_divisor`` (and, for a likely mistake, its Q weight divided by ``weight_divisor``)."""
    import numpy as np

    from coursekit.design import lqr
    from coursekit.models import twip_statespace
    from coursekit.sources import cintra2021 as src
    from coursekit.studies import balancing_lqr as bq

    sys = twip_statespace.state_space()
    Q, R = bq.weights(dict(bq.MAXIMA, wheel_angle=bq.MAXIMA["wheel_angle"] / wheel_angle_divisor))
    k = sys.state_labels.index("wheel_angle")
    Q[k, k] /= weight_divisor
    design = lqr.dlqr_gains(sys, Q, R, src.SECTION_5_4_SAMPLE_TIME.value)
    return float(np.max(np.abs(design.poles)))


def _slowest_lqr_pole_tighter() -> float:
    return _slowest_lqr_pole()


def _slowest_lqr_mistakes() -> dict[str, float]:
    return {
        "Bryson's maxima unchanged (the chapter's LQR)": _slowest_lqr_pole(1.0),
        "the Q weight divided by 4 instead of the acceptable angle": _slowest_lqr_pole(1.0, EX2_WHEEL_ANGLE_FACTOR),
        "the acceptable angle multiplied by 4 (a looser rule, not a tighter one)": _slowest_lqr_pole(
            1.0 / EX2_WHEEL_ANGLE_FACTOR),
    }


def _zero(tau: float) -> float:
    from coursekit.design import redesign as rd
    from coursekit.sources import cintra2021 as src
    from coursekit.studies import balancing as bl

    design, _ = rd.redesign_for_sampled_loop(bl.plant(), src.SECTION_5_3_OVERSHOOT.value,
                                             src.SECTION_5_3_SETTLING_TIME.value, tau,
                                             src.SECTION_5_4_SAMPLE_TIME.value)
    return float(design.zeros[0])


def _zero_shift() -> float:
    """How far the redesign's zeros move (rad/s) when the filter goes from the chapter's tau to 20 ms."""
    from coursekit.studies import balancing as bl

    return _zero(EX1_FILTER_TAU) - _zero(bl.RL_TAU)


def _zero_shift_mistakes() -> dict[str, float]:
    from coursekit.studies import balancing as bl

    return {
        "the zero with tau = 20 ms itself, not its shift": _zero(EX1_FILTER_TAU),
        "the chapter's zero, tau = 10 ms": _zero(bl.RL_TAU),
        "the shift with its sign turned, 10 ms minus 20 ms": _zero(bl.RL_TAU) - _zero(EX1_FILTER_TAU),
    }


def _nyquist_z() -> float:
    from coursekit.studies import balancing as bl

    return float(bl.nyquist_count("thesis PID").closed_loop_unstable)


def _nyquist_mistakes() -> dict[str, float]:
    from coursekit.studies import balancing as bl

    c = bl.nyquist_count("thesis PID")
    return {
        "N alone: no encirclement read as a stable loop": float(c.encirclements),
        "Z = N - P, the sign of P turned": float(c.encirclements - c.open_loop_unstable),
        "the pole at s = 0 counted as a second unstable pole": float(c.closed_loop_unstable + 1),
    }


#: Exercise ch10.ex4: the loop's delay is multiplied by this factor.
EX4_DELAY_FACTOR = 2.0


def _window_top(delay: float) -> float:
    from coursekit.studies import balancing_frequency as bf

    return bf.crossover_window(delay=delay).high


def _doubled_delay_top() -> float:
    """The largest crossover the 1 rad budget allows with the loop's delay doubled, rad/s."""
    from coursekit.studies import balancing_frequency as bf

    return _window_top(EX4_DELAY_FACTOR * bf.loop_delay())


def _doubled_delay_mistakes() -> dict[str, float]:
    import math

    from coursekit.studies import balancing_frequency as bf

    top = _doubled_delay_top()
    return {
        "the chapter's upper edge, the delay not doubled": _window_top(bf.loop_delay()),
        "the upper edge doubled instead of halved": 4.0 * top,
        "only the gyro's delay doubled": _window_top(bf.loop_delay(2 * bf.GYRO_DELAY, bf.HOLD_DELAY)),
        "the hold's half period left out": _window_top(2 * bf.GYRO_DELAY),
        "in hertz, not rad/s": top / (2 * math.pi),
    }


#: Chapter 10's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch10.ex1",
        question="Redo the root-locus redesign for the sampled loop with a derivative filter of tau = 20 ms "
                 "instead of the chapter's 10 ms. How far do the redesign's zeros move, z(20 ms) - z(10 ms), "
                 "the zeros being at s = -z (in rad/s; negative if they move towards the origin)?",
        answer=_zero_shift,
        hint="Run the redesign twice, with tau = 0.01 and 0.02 (rd.redesign_for_sampled_loop(G, OS, TS, tau, T) "
             "returns the design first; its .zeros are the zeros' distances from the origin), and subtract. "
             "The slower filter lags more at the design pole, and the design lowers its overshoot target until "
             "the sampled loop meets the requirements, so the zeros must move.",
        kind="design",
        rel_tol=1e-3,
        unit=" rad/s",
        mistakes=_zero_shift_mistakes,
    ),
    Exercise(
        id="ch10.ex2",
        question="Divide the acceptable wheel angle of Bryson's rule by 4 and redo the discrete LQR at 5 ms: "
                 "what is the largest |z| of the closed-loop poles (the slowest pole)?",
        answer=_slowest_lqr_pole_tighter,
        hint="Bryson's rule weighs each state by 1/max^2, so dividing the acceptable angle by 4 multiplies its "
             "weight by 16: build Q = diag(1/max^2) with bq.MAXIMA's wheel_angle divided by 4, R = 1/max_accel^2, "
             "call lqr.dlqr_gains(twip_statespace.state_space(), Q, R, T) and take np.max(np.abs(design.poles)).",
        kind="change-parameter",
        rel_tol=1e-4,
        mistakes=_slowest_lqr_mistakes,
    ),
    Exercise(
        id="ch10.ex3",
        question="Apply the Nyquist criterion to the thesis's PID (Eqs. (86)-(88), with the chapter's derivative "
                 "filter) on the course's plant: with the loop bl.reduced_loop(\"thesis PID\"), count the "
                 "clockwise encirclements N of -1 and the open loop's poles P in the right half-plane. How many "
                 "closed-loop poles are in the right half-plane?",
        answer=_nyquist_z,
        hint="control.nyquist_response(L).count is N (clockwise, as the criterion counts); P is the number of "
             "poles of L with a positive real part; the criterion says Z = N + P. A curve that does not go round "
             "-1 is not a stable loop when the open loop is unstable.",
        kind="compute",
        abs_tol=1e-9,
        mistakes=_nyquist_mistakes,
    ),
    Exercise(
        id="ch10.ex4",
        question="Double the loop's delay (the gyro filter's and the hold's half period together) and keep the "
                 "1 rad phase budget: what is the largest crossover frequency the budget allows, in rad/s?",
        answer=_doubled_delay_top,
        hint="A delay tau costs w tau rad of phase at w, so the budget caps the crossover at budget / tau: "
             "bf.crossover_window(delay=2 * bf.loop_delay()).high, or 1 / (2 (T/2 + the gyro's delay)).",
        kind="change-parameter",
        rel_tol=1e-4,
        unit=" rad/s",
        mistakes=_doubled_delay_mistakes,
    ),
]
