"""Chapter 8's checked coding exercises (see :mod:`coursekit.exercises`)."""

from __future__ import annotations

from coursekit.exercises import Exercise

#: Exercise ch8.ex1: R is multiplied by this factor (the acceptable voltage divided by 4).
EX1_R_FACTOR = 16.0
#: Exercise ch8.ex2: the new settling time, s (the overshoot stays the chapter's).
EX2_SETTLING_TIME = 1.0


def _riccati_gain(r_factor: float = EX1_R_FACTOR) -> tuple[float, float]:
    from coursekit.studies import state_space as st

    Q, R = st.bryson_weights()
    return st.riccati_by_hand(Q, R * r_factor).K


def _riccati_mistakes() -> dict[str, tuple[float, float]]:
    import numpy as np

    from coursekit.studies import state_space as st

    Q, R = st.bryson_weights()
    R4 = R * EX1_R_FACTOR
    sol = st.riccati_by_hand(Q, R4)
    B = st.propeller_system().B
    other = next(P for P in sol.solutions if not np.all(np.linalg.eigvalsh(P) > 0))
    negative = (np.linalg.inv(R4) @ B.T @ other).reshape(-1)
    without_r = (B.T @ sol.P).reshape(-1)
    return {
        "R unchanged (the chapter's gain)": _riccati_gain(1.0),
        "R divided by 16 (the acceptable voltage multiplied by 4, not divided)": _riccati_gain(1.0 / EX1_R_FACTOR),
        "R multiplied by 4 (the weight divided like the voltage, not its square)": _riccati_gain(4.0),
        "the root of the Riccati equation that is not positive definite": (float(negative[0]), float(negative[1])),
        "K = B'P, R^-1 forgotten": (float(without_r[0]), float(without_r[1])),
    }


def _placed_gain(settling_time: float = EX2_SETTLING_TIME) -> tuple[float, float]:
    from coursekit.studies import state_space as st

    return st.pole_placement(st.OVERSHOOT_PCT, settling_time).K_hand


def _placed_mistakes() -> dict[str, tuple[float, float]]:
    from coursekit.design.pole_placement import design_poles
    from coursekit.design.state_feedback import ackermann, companion_form
    from coursekit.plants import PROPELLER
    from coursekit.studies import state_space as st

    k1, k2 = _placed_gain()
    A, B, _ = companion_form(PROPELLER.transfer_function("printed"))
    printed = ackermann(A, B, design_poles(st.OVERSHOOT_PCT, EX2_SETTLING_TIME))
    return {
        "the chapter's 2 s design": _placed_gain(st.SETTLING_TIME),
        "k1 and k2 swapped (the rate's gain first)": (k2, k1),
        "the sign of u = -K x turned": (-k1, -k2),
        "on G(s) as the report prints it, not the identified plant": (float(printed[0]), float(printed[1])),
        "the settling time doubled instead of halved": _placed_gain(2 * st.SETTLING_TIME),
    }


#: Chapter 8's exercises, in the order the chapter asks them.
EXERCISES: list[Exercise] = [
    Exercise(
        id="ch8.ex1",
        question="Divide the acceptable voltage of Bryson's rule for the propeller by 4 and solve "
                 "the Riccati equation by hand in SymPy, as the chapter does: what is K = (k1, k2)?",
        answer=_riccati_gain,
        hint="Bryson's R is 1/V_max^2, so a quarter of the voltage makes R 16 times larger: build "
             "Q, R = st.bryson_weights() and multiply R by 16; write P = [[p11, p12], [p12, p22]], solve the "
             "three entries of A'P + PA - P B R^-1 B'P + Q = 0, keep the root whose eigenvalues are both "
             "positive, and take K = R^-1 B'P (st.riccati_by_hand(Q, 16 * R) checks you).",
        kind="change-parameter",
        rel_tol=1e-6,
        unit=" (V/rad, V s/rad)",
        mistakes=_riccati_mistakes,
    ),
    Exercise(
        id="ch8.ex2",
        question="Place the propeller's closed-loop poles for the chapter's 10 % overshoot but a 1 s settling time "
                 "(x = [angle, rate], the identified plant): what is K = (k1, k2)?",
        answer=_placed_gain,
        hint="design_poles(10, 1) gives the pair; the desired polynomial is (s - p1)(s - p2) = s^2 + q1 s + q0; "
             "match it with det(sI - A + BK) = s^2 + (a1 + b0 k2) s + (a0 + b0 k1), so k1 = (q0 - a0)/b0 "
             "and k2 = (q1 - a1)/b0; control.place(A, B, poles) must agree.",
        kind="design",
        rel_tol=1e-6,
        unit=" (V/rad, V s/rad)",
        mistakes=_placed_mistakes,
    ),
]
