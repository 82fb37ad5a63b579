"""The robot's state-space models, linearized in SymPy from the corrected Eqs. (43)-(44).

The stepper motors impose the wheels' rotation relative to the chassis, so the
input is kinematic. Two models follow from the same nonlinear tilt equation
(:func:`coursekit.models.twip_nonlinear.tilt_acceleration` ``("corrected", "chassis")``,
``theta'' = f(theta, theta', u)``), linearized at the upright by Jacobians:

**Wheel-acceleration input** (``input_="wheel-acceleration"``), four states
``x = (tilt theta, tilt rate theta', wheel angle phi, wheel rate phi')``, ``phi``
the wheel's angle relative to the chassis and ``u = phi''`` what the stepper is
commanded to do::

    theta' = theta'          phi' = phi'
    theta'' = a theta + b u   phi'' = u          a = df/dtheta, b = df/du at 0

(``df/dtheta'`` vanishes at the upright: the centripetal term is quadratic.)

**Wheel-rate input** (``input_="wheel-rate"``), three states, for the cascade and
the PID, whose input is ``v = phi'``. A step of wheel rate is an impulse of wheel
acceleration, and ``theta'' = a theta + b v'`` makes the *tilt rate jump* by ``b``
times the step: the tilt rate cannot be a state of a model driven by ``v``. The
continuous quantity is ``z = theta' - b phi'``, with ``z' = a theta``; it is the
robot's angular momentum about the wheels' contact line divided by the upright
moment of inertia about that line (:func:`contact_angular_momentum` checks this in
SymPy), and its rate is the gravity torque. So the states are ``(theta, z, phi)``::

    theta' = z + b v,   z' = a theta,   phi' = v

and the tilt rate is the output ``z + b v``.

Outputs (``outputs=``): ``"tilt"`` (the IMU's tilt) or ``"tilt-and-wheel-angle"``
(the tilt and the step count, which is the wheel angle relative to the chassis:
what the robot measures).

**Controllability and observability** (:func:`structure`). Both models are
controllable. With the tilt alone, the wheel angle (and in the four-state model
the wheel rate) is *not observable*: nothing in the tilt dynamics depends on
where the wheels are, or how fast they already turn; only the wheel *acceleration*
pushes on the chassis. Two robots that differ only in their wheel angle and
speed tilt identically under the same commands, so no tilt record can tell them
apart. Adding the step count makes every state observable.

:func:`check_transfer_function` checks that the models give the robot's plant:
``s`` times tilt/``u`` of the acceleration model (tilt over wheel rate) and
tilt/``v`` of the rate model equal
:func:`coursekit.models.twip.transfer_function` ``("corrected", "chassis")``
exactly, as rational functions of ``s``.

Bad input raises :class:`ValueError` naming the parameter.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import control
import numpy as np
import sympy as sp

from coursekit import validators
from coursekit.models import twip, twip_nonlinear
from coursekit.models.diskcache import disk_cached
from coursekit.models.lti import to_transfer_function
from coursekit.params import TwoWheeledPendulumParams, corrected_robot_params

__all__ = [
    "INPUTS",
    "OUTPUTS",
    "STATE_NAMES",
    "StructureReport",
    "SymbolicModel",
    "TransferFunctionCheck",
    "check_transfer_function",
    "contact_angular_momentum",
    "controllability_matrix",
    "corrected_params",
    "numeric_matrices",
    "observability_matrix",
    "state_space",
    "structure",
    "symbolic_model",
    "wheel_rate_transfer_function",
]

Input = Literal["wheel-acceleration", "wheel-rate"]
Outputs = Literal["tilt", "tilt-and-wheel-angle"]
INPUTS: tuple[str, ...] = ("wheel-acceleration", "wheel-rate")
OUTPUTS: tuple[str, ...] = ("tilt", "tilt-and-wheel-angle")

#: The states of each model, in order (python-control state names).
STATE_NAMES: dict[str, tuple[str, ...]] = {
    "wheel-acceleration": ("tilt", "tilt_rate", "wheel_angle", "wheel_rate"),
    "wheel-rate": ("tilt", "tilt_momentum", "wheel_angle"),
}
_INPUT_NAMES = {"wheel-acceleration": "wheel_acceleration", "wheel-rate": "wheel_rate"}
_OUTPUT_NAMES = {"tilt": ("tilt",), "tilt-and-wheel-angle": ("tilt", "wheel_angle")}

# the plain symbols of twip_nonlinear.tilt_acceleration, and the new states
theta, omega, u = sp.symbols("theta omega u", real=True)
phi, phi_dot, z, v = sp.symbols("phi phi_dot z v", real=True)
s = twip.s


@dataclass(frozen=True)
class SymbolicModel:
    """``x' = A x + B u``, ``y = C x + D u`` in the physical parameters (SymPy)."""

    input_: str
    states: tuple[sp.Symbol, ...]
    input_symbol: sp.Symbol
    A: sp.Matrix
    B: sp.Matrix
    a: sp.Expr          # df/dtheta at the upright, 1/s^2
    b: sp.Expr          # df/du at the upright (dimensionless)

    def C(self, outputs: Outputs = "tilt") -> sp.Matrix:
        """The output matrix: the tilt, or the tilt and the wheel angle."""
        _choice_outputs(outputs)
        n = len(self.states)
        rows = [[1] + [0] * (n - 1)]
        if outputs == "tilt-and-wheel-angle":
            rows.append([1 if st == phi else 0 for st in self.states])
        return sp.Matrix(rows)

    def transfer_function(self, outputs: Outputs = "tilt") -> sp.Matrix:
        """``C (sI - A)^-1 B`` as a matrix of rational functions of ``s`` (no feedthrough)."""
        n = len(self.states)
        resolvent = (s * sp.eye(n) - self.A).inv()
        return (self.C(outputs) * resolvent * self.B).applyfunc(sp.cancel)


def _choice_input(input_: str) -> str:
    return validators.choice("input_", input_, INPUTS)


def _choice_outputs(outputs: str) -> str:
    return validators.choice("outputs", outputs, OUTPUTS)


@lru_cache(maxsize=None)
@disk_cached
def symbolic_model(input_: Input = "wheel-acceleration") -> SymbolicModel:
    """The linear model at the upright, derived by Jacobians of the corrected nonlinear model."""
    _choice_input(input_)
    f = twip_nonlinear.tilt_acceleration("corrected", "chassis")
    upright = {theta: 0, omega: 0, u: 0}
    # the four-state model: x = (theta, theta', phi, phi'), u = phi''
    x4 = sp.Matrix([theta, omega, phi, phi_dot])
    rhs4 = sp.Matrix([omega, f, phi_dot, u])
    A4 = rhs4.jacobian(x4).subs(upright).applyfunc(sp.simplify)
    B4 = rhs4.jacobian([u]).subs(upright).applyfunc(sp.simplify)
    a, b = A4[1, 0], B4[1, 0]
    if input_ == "wheel-acceleration":
        return SymbolicModel(input_, tuple(x4), u, A4, B4, a, b)
    # the rate model: z = theta' - b phi' (continuous under a step of v = phi');
    # theta' = z + b v, z' = theta'' - b phi'' = (a theta + b u) - b u = a theta, phi' = v
    x3 = sp.Matrix([theta, z, phi])
    lin_tilt_acc = A4[1, :] * x4 + B4[1, :] * sp.Matrix([u])
    z_rate = sp.expand(lin_tilt_acc[0] - b * u)           # (theta' - b phi')' with phi'' = u
    rhs3 = sp.Matrix([z + b * v, z_rate, v])
    A3 = rhs3.jacobian(x3).applyfunc(sp.simplify)
    B3 = rhs3.jacobian([v]).applyfunc(sp.simplify)
    return SymbolicModel(input_, tuple(x3), v, A3, B3, a, b)


def contact_angular_momentum() -> dict[str, sp.Expr]:
    """The linearized angular momentum ``L`` about the wheels' contact line (clockwise
    positive) and its ratio to the rate model's state ``z = theta' - b phi'``.

    ``L = J_p theta' + m_p (R + l)(x' + l theta') + 2 J_r theta_r' + 2 m_r R x'`` with
    ``theta_r = phi + theta`` and ``x = R theta_r`` (rolling without slip), to first
    order. Returns ``L``, ``ratio = L / z`` (a constant: the upright moment of inertia
    about the contact line) and ``gravity_torque_check = ratio * a - m_p g l`` (0:
    ``L' = m_p g l theta`` is the torque of gravity, the other forces act at the contact).
    """
    P = twip
    model = symbolic_model("wheel-rate")
    theta_r_dot = phi_dot + omega
    x_dot = P.R * theta_r_dot
    L = (P.J_p * omega + P.m_p * (P.R + P.l) * (x_dot + P.l * omega)
         + 2 * P.J_r * theta_r_dot + 2 * P.m_r * P.R * x_dot)
    z_of = omega - model.b * phi_dot
    ratio = sp.cancel(L / z_of)
    return {"L": sp.expand(L), "ratio": ratio,
            "gravity_torque_check": sp.simplify(ratio * model.a - P.m_p * P.g * P.l)}


#: The course's corrected robot (one definition: :func:`coursekit.params.corrected_robot_params`).
corrected_params = corrected_robot_params


def _params(params: TwoWheeledPendulumParams | None) -> TwoWheeledPendulumParams:
    if params is None:
        return corrected_params()
    if not isinstance(params, TwoWheeledPendulumParams):
        raise ValueError(f"params must be TwoWheeledPendulumParams or None, got {type(params).__name__}")
    return params


def numeric_matrices(params: TwoWheeledPendulumParams | None = None,
                     input_: Input = "wheel-acceleration",
                     outputs: Outputs = "tilt") -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(A, B, C, D)`` as floats for ``params`` (default: :func:`corrected_params`)."""
    model = symbolic_model(_choice_input(input_))
    values = twip.numeric_values(_params(params))

    def num(M: sp.Matrix) -> np.ndarray:
        return np.array(M.subs(values).evalf(), dtype=float)

    C = num(model.C(_choice_outputs(outputs)))
    return num(model.A), num(model.B), C, np.zeros((C.shape[0], 1))


def state_space(params: TwoWheeledPendulumParams | None = None,
                input_: Input = "wheel-acceleration",
                outputs: Outputs = "tilt") -> control.StateSpace:
    """The robot's linear model as a :class:`control.StateSpace` with named states,
    input and outputs (see the module docstring; default parameters: the corrected robot)."""
    A, B, C, D = numeric_matrices(params, input_, outputs)
    return control.ss(A, B, C, D, states=list(STATE_NAMES[input_]),
                      inputs=[_INPUT_NAMES[input_]], outputs=list(_OUTPUT_NAMES[outputs]),
                      name=f"robot ({input_} input)")


# ----------------------------------------------------------------------- the check
@dataclass(frozen=True)
class TransferFunctionCheck:
    """Tilt over wheel rate from a state-space model, beside the robot's transfer function."""

    input_: str
    from_state_space: sp.Expr      # tilt / wheel rate, physical parameters
    reference: sp.Expr             # twip.transfer_function("corrected", "chassis", compact=False)
    symbolic_difference: sp.Expr   # cancel(from_state_space - reference): 0 if they agree
    max_coefficient_gap: float     # numeric, after minreal, monic denominators

    @property
    def equal(self) -> bool:
        return self.symbolic_difference == 0


@lru_cache(maxsize=None)
@disk_cached
def _symbolic_wheel_rate_tf(input_: str) -> sp.Expr:
    tf = symbolic_model(input_).transfer_function("tilt")[0, 0]
    if input_ == "wheel-acceleration":
        tf = tf * s                # tilt / (s U) = tilt / (wheel rate)
    return sp.factor(sp.cancel(tf))


def wheel_rate_transfer_function(params: TwoWheeledPendulumParams | None = None,
                                 input_: Input = "wheel-acceleration") -> control.TransferFunction:
    """Tilt over wheel rate computed numerically from the state-space model with
    python-control (``s`` times tilt/``u`` for the acceleration model), minimal, monic."""
    sys = control.ss2tf(state_space(params, input_, "tilt"))
    if input_ == "wheel-acceleration":
        sys = control.tf([1.0, 0.0], [1.0]) * sys
    sys = control.minreal(sys, verbose=False)
    # minreal leaves round-off where it cancelled (a leading -9e-16 s^2): drop leading
    # coefficients below 1e-12 of the largest
    num, den = (_trim_leading(np.asarray(c[0][0], dtype=float)) for c in control.tfdata(sys))
    return control.tf(num / den[0], den / den[0])


def _trim_leading(c: np.ndarray) -> np.ndarray:
    big = float(np.max(np.abs(c))) if c.size else 0.0
    keep = np.flatnonzero(np.abs(c) > 1e-12 * big)
    return c[keep[0]:] if keep.size else np.zeros(1)


def _coefficients(tf: control.TransferFunction) -> tuple[np.ndarray, np.ndarray]:
    num, den = (np.trim_zeros(np.asarray(c[0][0], dtype=float), "f") for c in control.tfdata(tf))
    return num / den[0], den / den[0]


def check_transfer_function(input_: Input = "wheel-acceleration",
                            params: TwoWheeledPendulumParams | None = None) -> TransferFunctionCheck:
    """Compare tilt over wheel rate of the state-space model with the robot's transfer function,
    symbolically (rational functions of ``s``) and numerically (python-control, ``minreal``)."""
    _choice_input(input_)
    ours = _symbolic_wheel_rate_tf(input_)
    reference = twip.transfer_function("corrected", "chassis", "wheel-rate", compact=False)
    diff = sp.cancel(sp.together(ours - reference))
    p = _params(params)
    numeric = _coefficients(wheel_rate_transfer_function(p, input_))
    expected = _coefficients(to_transfer_function(reference, s, twip.numeric_values(p)))
    gaps = [np.max(np.abs(x - y)) if x.shape == y.shape else np.inf for x, y in zip(numeric, expected)]
    return TransferFunctionCheck(input_, ours, reference, diff, float(max(gaps)))


# ------------------------------------------------------------- controllability, observability
def controllability_matrix(A: sp.Matrix | np.ndarray, B: sp.Matrix | np.ndarray) -> sp.Matrix:
    """``[B, AB, ..., A^(n-1) B]`` (SymPy; numeric arrays are converted)."""
    A, B = sp.Matrix(A), sp.Matrix(B)
    cols = [B]
    for _ in range(A.shape[0] - 1):
        cols.append(A * cols[-1])
    return sp.Matrix.hstack(*cols)


def observability_matrix(A: sp.Matrix | np.ndarray, C: sp.Matrix | np.ndarray) -> sp.Matrix:
    """``[C; CA; ...; C A^(n-1)]`` (SymPy; numeric arrays are converted)."""
    A, C = sp.Matrix(A), sp.Matrix(C)
    rows = [C]
    for _ in range(A.shape[0] - 1):
        rows.append(rows[-1] * A)
    return sp.Matrix.vstack(*rows)


@dataclass(frozen=True)
class StructureReport:
    """Ranks of one model, symbolic (for any positive parameters) and numeric."""

    input_: str
    states: tuple[str, ...]
    controllability_rank: int
    observability_rank: dict[str, int]              # outputs -> rank
    unobservable_states: dict[str, tuple[str, ...]]  # outputs -> states spanning the unobservable subspace
    numeric_controllability_rank: int
    numeric_observability_rank: dict[str, int]

    @property
    def n(self) -> int:
        return len(self.states)


def _unobservable(O: sp.Matrix, names: tuple[str, ...]) -> tuple[str, ...]:
    """The states spanning the null space of ``O``, if it is spanned by coordinate axes."""
    basis = O.nullspace()
    axes = tuple(name for i, name in enumerate(names) if all(entry == 0 for entry in O[:, i]))
    if len(axes) != len(basis):
        raise AssertionError("the unobservable subspace is not spanned by states of the model")
    return axes


@lru_cache(maxsize=None)
def structure(input_: Input = "wheel-acceleration",
              params: TwoWheeledPendulumParams | None = None) -> StructureReport:
    """Controllability and observability of ``input_``'s model (see the module docstring)."""
    model = symbolic_model(_choice_input(input_))
    names = STATE_NAMES[input_]
    sys = {o: state_space(params, input_, o) for o in OUTPUTS}  # type: ignore[arg-type]
    ctrb_rank = controllability_matrix(model.A, model.B).applyfunc(sp.simplify).rank(simplify=True)
    obs = {o: observability_matrix(model.A, model.C(o)).applyfunc(sp.simplify) for o in OUTPUTS}  # type: ignore[arg-type]
    first = sys["tilt"]
    return StructureReport(
        input_=input_, states=names,
        controllability_rank=int(ctrb_rank),
        observability_rank={o: int(M.rank(simplify=True)) for o, M in obs.items()},
        unobservable_states={o: _unobservable(M, names) for o, M in obs.items()},
        numeric_controllability_rank=int(np.linalg.matrix_rank(control.ctrb(first.A, first.B))),
        numeric_observability_rank={o: int(np.linalg.matrix_rank(control.obsv(m.A, m.C)))
                                    for o, m in sys.items()},
    )
