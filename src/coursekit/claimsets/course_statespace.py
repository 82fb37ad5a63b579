"""The course's own statements (source ``course2026``) of chapter 8 (state space, pole placement and LQR).

Same contract as :mod:`coursekit.claimsets.course`: each number, word or law the chapter states
about a result is a claim recomputed independently of the code that produced what the page shows.
What the page shows comes from :mod:`coursekit.studies.state_space`; each recomputation takes
another route: SymPy where the study used python-control, python-control where the study solved
by hand, SciPy's own sampling and Riccati solver for the discrete LQR, an ODE solver between the
samples for the sampled loops.
"""

from __future__ import annotations

import math
from functools import lru_cache

import control
import numpy as np
import sympy as sp
from scipy import integrate, linalg, signal

from coursekit.claims import Claim, Tolerance
from coursekit.design import lqr
from coursekit.models import propeller as pm
from coursekit.studies import state_space as st

_COURSE = "course2026"


def _claim(name: str, where: str, quantity: str, published: object, unit: str, note: str,
           recompute: object, tolerance: Tolerance | None = None, compare: object = None) -> Claim:
    return Claim(id=f"course.ch8.{name}", source=_COURSE, where=f"Chapter 8, {where}", quantity=quantity,
                 published=published, unit=unit, verdict="reproduced", note=note,
                 recompute=recompute, tolerance=tolerance, compare=compare)  # type: ignore[arg-type]


# ----------------------------------------------------------------------- independent routes
def _sympy_denominator() -> list[float]:
    """``det(sI - A)`` of the SymPy model with the identified values, monic coefficients."""
    A, _, _, _ = pm.state_space(0)
    poly = sp.Poly((pm.s * sp.eye(2) - A).det().subs(pm.numeric_values()), pm.s)
    c = [float(x) for x in poly.all_coeffs()]
    return [x / c[0] for x in c]


def _ctrb_rank(sys: control.StateSpace) -> int:
    return int(np.linalg.matrix_rank(control.ctrb(sys.A, sys.B)))


def _scipy_dlqr_poles() -> np.ndarray:
    """The robot's discrete LQR by SciPy: ``cont2discrete`` (zero-order hold), ``solve_discrete_are``."""
    sys = st.robot_system()
    d = st.robot_lqr()
    Ad, Bd, *_ = signal.cont2discrete((sys.A, sys.B, sys.C, sys.D), st.ROBOT_SAMPLE_TIME, method="zoh")
    Q, R = d.Q, d.R
    P = linalg.solve_discrete_are(Ad, Bd, Q, R)
    K = np.linalg.solve(R + Bd.T @ P @ Bd, Bd.T @ P @ Ad)
    return np.linalg.eigvals(Ad - Bd @ K)


def _held_ode_run(sys: control.StateSpace, K: np.ndarray, v: float, x0: np.ndarray, T: float,
                  t_final: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``u[k] = v - K x(t_k)`` held on ``[t_k, t_k + T)``, the plant integrated by an ODE solver
    (no matrix exponential): the states at the samples and the commands."""
    A, B = np.asarray(sys.A, dtype=float), np.asarray(sys.B, dtype=float).reshape(-1)
    n = int(math.floor(t_final / T + 1e-9))
    x = np.asarray(x0, dtype=float)
    X, U = [x], []
    for _ in range(n):
        u = v - float(K @ x)
        U.append(u)
        sol = integrate.solve_ivp(lambda _t, z, u=u: A @ z + B * u, (0.0, T), x, rtol=1e-11, atol=1e-13,
                                  method="DOP853")
        x = sol.y[:, -1]
        X.append(x)
    U.append(v - float(K @ x))
    return np.arange(n + 1) * T, np.array(X), np.array(U)


@lru_cache(maxsize=1)
def _propeller_discrete_ode() -> tuple[float, float]:
    """Overshoot (%) and 2 % settling time of the sampled discrete design, from the ODE route."""
    loops = st.propeller_loops()
    sys = st.propeller_system()
    t, X, _ = _held_ode_run(sys, np.array(loops.K_discrete), loops.nbar_discrete, np.zeros(2),
                            loops.sample_time, float(loops.discrete.t[-1]))
    y = X[:, 0]
    overshoot = 100.0 * (float(np.max(y)) - 1.0)
    outside = np.flatnonzero(np.abs(y - 1.0) > 0.02)
    return overshoot, float(t[outside[-1] + 1])


def _robot_closed_loop() -> control.StateSpace:
    """The robot's sampled closed loop, built from python-control's own sampling, outputs
    ``(tilt, wheel angle, wheel acceleration command)``."""
    d = st.robot_lqr()
    sysd = control.sample_system(st.robot_system(), st.ROBOT_SAMPLE_TIME, method="zoh")
    K = d.K
    C = np.vstack([np.eye(4)[0], np.eye(4)[2], -K[0]])
    return control.ss(sysd.A - sysd.B @ K, sysd.B, C, np.zeros((3, 1)), st.ROBOT_SAMPLE_TIME)


@lru_cache(maxsize=1)
def _robot_initial() -> tuple[np.ndarray, np.ndarray]:
    rel = st.robot_release()
    x0 = np.array([math.radians(rel.tilt_deg), 0.0, 0.0, 0.0])
    resp = control.initial_response(_robot_closed_loop(), rel.run.t, x0)
    return np.asarray(resp.time), np.asarray(resp.outputs)


def _robot_settling() -> float:
    t, y = _robot_initial()
    band = 0.02 * math.radians(st.robot_release().tilt_deg)
    outside = np.flatnonzero(np.abs(y[0]) > band)
    return float(t[outside[-1] + 1])


# ----------------------------------------------------------------------- the claims
def claims() -> list[Claim]:
    tfc = st.transfer_function_check()
    mc_sym = st.propeller_controllability_symbolic()
    robot = st.robot_system()
    two = st.two_pendulums()
    pp = st.pole_placement()
    ric = st.riccati_by_hand()
    sweep = st.r_sweep()
    d = st.robot_lqr()
    loops = st.propeller_loops()
    rel = st.robot_release()
    sys = st.propeller_system()
    m = st.PROPELLER_MAXIMA
    ol_upper = complex(max(np.roots(tfc.reference_denominator), key=lambda p: p.imag))
    return [
        _claim("model.denominator", "sec-ss-model",
               "the denominator s^2 + a1 s + a0 of C (sI - A)^-1 B for the propeller (control.ss2tf)",
               [float(x) for x in tfc.denominator], "", "The state-space model and the identified transfer "
               "function are the same model: det(sI - A) of the SymPy matrices gives the same coefficients.",
               _sympy_denominator, Tolerance(abs=1e-9)),
        _claim("ctrb.propeller_rank", "sec-ss-ctrb", "rank of the propeller's controllability matrix [B, AB]",
               int(mc_sym.rank()), "", "In SymPy, det [B, AB] = -(K/J)^2, non-zero for any thrust: rank 2 "
               "(controllable); control.ctrb on the numbers agrees.", lambda: _ctrb_rank(sys),
               Tolerance(abs=0.0)),
        _claim("ctrb.robot_rank", "sec-ss-ctrb", "rank of the robot's controllability matrix [B, AB, A^2 B, A^3 B]",
               int(np.linalg.matrix_rank(st.controllability_by_hand(robot))), "",
               "Built column by column; the orthogonalised Krylov basis of lqr.uncontrollable_directions "
               "finds no direction the wheel acceleration cannot move.",
               lambda: robot.nstates - len(lqr.uncontrollable_directions(robot)), Tolerance(abs=0.0)),
        _claim("ctrb.two_pendulums", "sec-ss-ctrb",
               "uncontrollable directions of two identical pendulums on one voltage",
               len(lqr.uncontrollable_directions(two)), "",
               "The differences of the two angles and of the two rates: 4 - rank ctrb = 2.",
               lambda: two.nstates - _ctrb_rank(two), Tolerance(abs=0.0)),
        _claim("placement.gain", "sec-ss-placement",
               "K = [k1, k2] placing the propeller's poles for 10 % overshoot and a 2 s settling time",
               list(pp.K_hand), "V/rad, V s/rad", "Matched by hand in SymPy; control.place gives the same gains.",
               lambda: np.atleast_2d(control.place(sys.A, sys.B, list(pp.poles)))[0].tolist(),
               Tolerance(rel=1e-9, abs=1e-12)),
        _claim("placement.ackermann", "sec-ss-placement", "K by Ackermann's formula, written out",
               list(pp.K_ackermann), "V/rad, V s/rad", "control.acker gives the same gains.",
               lambda: np.atleast_2d(control.acker(sys.A, sys.B, list(pp.poles)))[0].tolist(),
               Tolerance(rel=1e-9, abs=1e-12)),
        _claim("placement.nbar", "sec-ss-placement", "reference gain Nbar for zero steady-state error",
               pp.nbar, "V/rad", "One over the DC gain of the loop with Nbar = 1 (control.dcgain).",
               lambda: 1.0 / float(control.dcgain(control.ss(sys.A - sys.B @ np.array([pp.K_hand]), sys.B,
                                                             sys.C, 0))), Tolerance(rel=1e-9)),
        _claim("lqr.gain", "sec-ss-lqr", "the propeller's LQR gain K = R^-1 B'P from the Riccati equation "
               "solved in SymPy (Bryson's weights)", list(ric.K), "V/rad, V s/rad",
               "control.lqr (a Schur-vector solver) gives the same gains.",
               lambda: np.atleast_2d(control.lqr(sys.A, sys.B, *st.bryson_weights())[0])[0].tolist(),
               Tolerance(rel=1e-7)),
        _claim("lqr.definite", "sec-ss-lqr", "the Riccati equation's real symmetric solutions, and how many "
               "of them are positive definite", [len(ric.solutions), 1], "",
               "SymPy finds two real symmetric roots; only one is positive definite, and it is the P of "
               "control.lqr.", lambda: [len(ric.solutions), int(np.allclose(control.lqr(
                   sys.A, sys.B, *st.bryson_weights())[1], ric.P, rtol=1e-7))], Tolerance(abs=0.0)),
        _claim("lqr.expensive_control", "sec-ss-lqr",
               "the upper closed-loop pole at the largest R of the sweep (expensive control)",
               complex(sweep[-1, 0]), "1/s", "As R grows the LQR spends less and less: the poles of this "
               "stable plant go back towards its open-loop poles (the poles of G(s)).",
               lambda: ol_upper, Tolerance(abs=0.02)),
        _claim("lqr.cheap_control", "sec-ss-lqr",
               "the slow closed-loop pole at the smallest R of the sweep (cheap control)",
               float(max(sweep[0].real)), "1/s", "As R shrinks one pole runs off to the left and the other "
               "settles on the zero of sqrt(q1) + sqrt(q2) s, at -x_rate,max / x_angle,max.",
               lambda: -m["angular_rate"] / m["angle"], Tolerance(rel=0.01)),
        _claim("dlqr.radius", "sec-ss-dlqr", "the largest |z| of the robot's discrete LQR at 5 ms",
               float(np.max(np.abs(d.poles))), "", "SciPy's zero-order hold (cont2discrete) and DARE solver "
               "give the same closed-loop poles.", lambda: float(np.max(np.abs(_scipy_dlqr_poles()))),
               Tolerance(abs=1e-9)),
        _claim("dlqr.inside_unit_circle", "sec-ss-dlqr", "every closed-loop pole of the robot's discrete LQR "
               "is inside the unit circle", bool(np.all(np.abs(d.poles) < 1.0)), "",
               "The state-feedback loop is stable: all four poles, from SciPy's route, have |z| < 1.",
               lambda: bool(np.all(np.abs(_scipy_dlqr_poles()) < 1.0)), compare=lambda p, r: p is r),
        _claim("closing.propeller_overshoot", "sec-ss-closing",
               "overshoot of the propeller's discrete pole-placement loop at 20 ms, at the samples",
               loops.metrics["discrete"].overshoot_pct, "%", "The plant integrated by an ODE solver between "
               "samples, with the command held, gives the same overshoot.",
               lambda: _propeller_discrete_ode()[0], Tolerance(abs=1e-4)),
        _claim("closing.propeller_settling", "sec-ss-closing",
               "2 % settling time of the propeller's discrete pole-placement loop at 20 ms",
               loops.metrics["discrete"].settling_time, "s", "From the ODE route, to within one sample "
               "(the samples' metric is read at the sample after the last one outside the band).",
               lambda: _propeller_discrete_ode()[1], Tolerance(abs=loops.sample_time + 1e-9)),
        _claim("closing.propeller_emulated_final", "sec-ss-closing",
               "final value of the emulated loop (continuous K and Nbar held at 20 ms): its fixed point",
               loops.emulated_final, "rad per rad", "A held constant input leaves the plant's equilibria "
               "where they are, so the continuous loop's DC gain (control.dcgain, 1 by the choice of Nbar) "
               "is the sampled loop's final value too.",
               lambda: float(control.dcgain(control.ss(sys.A - sys.B @ np.array([pp.K_hand]), sys.B * pp.nbar,
                                                       sys.C, 0))), Tolerance(abs=1e-9)),
        _claim("closing.robot_peak_acceleration", "sec-ss-closing",
               "the largest wheel acceleration the robot's discrete LQR asks for after a 5 deg release",
               rel.peak_acceleration, "rad/s^2", "control.initial_response of the sampled closed loop gives the "
               "same first command, K times the initial state; it is above Bryson's acceptable maximum.",
               lambda: float(np.max(np.abs(_robot_initial()[1][2]))), Tolerance(rel=1e-9)),
        _claim("closing.robot_settling", "sec-ss-closing",
               "time for the robot's tilt to stay within 2 % of the 5 deg release",
               rel.settling_time, "s", "From control.initial_response of the sampled closed loop.",
               _robot_settling, Tolerance(abs=1e-9)),
        _claim("closing.robot_wheel_peak", "sec-ss-closing",
               "the largest wheel angle (relative to the chassis) after the 5 deg release",
               rel.wheel_peak, "rad", "From control.initial_response of the sampled closed loop.",
               lambda: float(np.max(np.abs(_robot_initial()[1][1]))), Tolerance(rel=1e-9)),
    ]
