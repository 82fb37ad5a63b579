"""Claims of chapter 10, balancing the robot: cintra2021 Sections 5.1, 5.3, 8.1 and Apêndice I, checked on the
course's designs (:mod:`coursekit.studies.balancing`) and on the twin.
"""

from __future__ import annotations

import math
from typing import Any

from coursekit.claims import Claim, Tolerance
from coursekit.design import redesign as rd
from coursekit.sim.twin import Push, Scenario
from coursekit.sources import cintra2021 as src
from coursekit.studies import balancing as bl

SOURCE = "cintra2021"
_MODES = (4, 8, 16)


def _holds(ok: bool, text: str) -> str:
    return ("holds: " if ok else "does not hold: ") + text


def _agrees(_p: Any, r: Any) -> bool:
    return isinstance(r, str) and r.startswith("holds")


def _statement(id_: str, where: str, quantity: str, published: str, recompute: Any, verdict: str, note: str,
               cause: str | None = None) -> Claim:
    return Claim(id=id_, source=SOURCE, where=where, quantity=quantity, published=published, unit="",
                 recompute=recompute, compare=_agrees, verdict=verdict, cause=cause, note=note)


def _mode(m: int) -> str:
    return "full step" if m == 1 else f"1/{m} step"


def _steady_state() -> float:
    d, _ = bl.rootlocus_design()
    return 100.0 * abs(rd.steady_state_error(bl.plant(), d.pid))


def _redesign_os() -> float:
    return bl.rootlocus_design()[1].overshoot_pct


def _redesign_ts() -> float:
    return bl.rootlocus_design()[1].settling_time


def _designs_balance() -> str:
    good = []
    for design in ("root-locus redesign", "cascade", "LQR"):
        modes = [m for m in _MODES if bl.comparison_row(design, m).balanced_5deg
                 and bl.comparison_row(design, m).largest_push > 0]
        if modes:
            good.append(f"{design} ({', '.join(_mode(m) for m in modes)})")
    return _holds(len(good) >= 2, "; ".join(good) or "none")


def _lqr_balances() -> str:
    rows = [f"{_mode(m)}: " + ("balances" if bl.comparison_row("LQR", m).balanced_5deg else "falls")
            for m in _MODES]
    return _holds(any(bl.comparison_row("LQR", m).balanced_5deg for m in _MODES), ", ".join(rows))


def _cascade_returns() -> str:
    rows = [f"{_mode(m)} {1000 * bl.comparison_row('cascade', m).drift:.0f} mm" for m in _MODES]
    ok = all(bl.comparison_row("cascade", m).drift < 0.05 for m in _MODES)
    return _holds(ok, "3 s after a 0.2 N s push the axle is within " + ", ".join(rows) + " of where it was")


def _without_p() -> str:
    law = bl.law_for("cascade", 8)
    law.outer_kp = 0.0
    p = Push(1.0, 0.1, 2.0)
    r = bl.run(Scenario(8.0, 0.0, push=p), bl.Hardware(microstep=8), bl.options_for("cascade"), law=law)
    moving = (not r.fell) and abs(float(r.position[-1] - r.position[-200])) > 0.01
    return _holds(r.fell or moving, "without the outer P term the robot " + (
        f"falls at {r.t[-1]:.1f} s" if r.fell else f"is still moving {abs(r.position[-1] - r.position[-200]):.2f} m/s"))


def claims() -> list[Claim]:
    return [
        Claim("twip.balance.s53.steady_state", SOURCE, "Section 5.3",
              "steady-state error to a tilt-reference step, below 2 % (the course's redesign)",
              src.SECTION_5_3_STEADY_STATE_ERROR.value, "%", "differs",
              "The plant's zero at s = 0 cancels the PID's integrator: e_ss = a/(a - b k_i) for every PID of this "
              "structure, never 0; with the design poles at P_d, 2 % would need a third pole beyond the 5 ms loop's "
              "Nyquist rate. What can be required instead: return upright after a disturbance, and stay in place "
              "(the cascade, LQR).", recompute=_steady_state,
              compare=lambda p, r: r < p, cause="model"),
        Claim("twip.balance.s53.redesign_overshoot", SOURCE, "Section 5.3",
              "overshoot of the root-locus redesign in the loop sampled at 5 ms (prefiltered reference)",
              src.SECTION_5_3_OVERSHOOT.value, "%", "reproduced",
              "Section 5.3's method on the corrected plant with a derivative filter, on the branch K b > 0, the "
              "design overshoot lowered until the sampled loop meets 10 %.", recompute=_redesign_os,
              compare=lambda p, r: r <= p),
        Claim("twip.balance.s53.redesign_settling", SOURCE, "Section 5.3",
              "2 % settling time of the root-locus redesign in the loop sampled at 5 ms",
              src.SECTION_5_3_SETTLING_TIME.value, "s", "reproduced",
              "Within the requirement.", recompute=_redesign_ts, compare=lambda p, r: r <= p),
        _statement("twip.balance.designs", "Section 8.1", "designs by the course's methods balance the robot",
                   "o pêndulo se equilibra", _designs_balance, "reproduced",
                   "A 5 deg release and a push, on the twin, inside the thesis's program; the modes the hardware "
                   "allows."),
        _statement("twip.balance.s81.lqr", "Section 8.1", "LQR control would work on this robot (future work)",
                   "controle LQR", _lqr_balances, "reproduced",
                   "Discrete LQR at 5 ms with a steady-state Kalman filter on the IMU and the step count."),
        _statement("twip.balance.api.returns", "Apêndice I",
                   "with the cascade the robot returns to its original position after a disturbance",
                   "retorna a posição original", _cascade_returns, "reproduced",
                   "The course's designed cascade: the outer PI on the speed integrates it into a position."),
        _statement("twip.balance.api.p_term", "Apêndice I",
                   "without the outer loop's P term the robot would keep moving",
                   "Sem a parte P, o pêndulo sempre se moveria", _without_p, "reproduced",
                   "With the outer integral alone the speed loop has no damping."),
    ]
