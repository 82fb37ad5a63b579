"""cintra2021's two-wheeled inverted pendulum (the robot) as a :class:`~coursekit.plants.base.Plant`.

Input: the wheels' angular rate, rad/s (what the stepper motors impose); output:
the chassis tilt, rad, positive when the chassis leans in the direction in which
a positive wheel rate drives the robot. The linear model is the thesis's
``Theta_p(s) / (s Theta_r(s))`` in four named versions (:data:`VERSIONS`), each
changing one more modelling choice than the one before:

``published``
    Eq. (64) as printed: the sign of Eq. (58) as printed, the wheel rate relative
    to the ground, J_p from Eq. (62);
``sign-corrected``
    Eq. (58)'s sign corrected; otherwise as the thesis;
``hardware-input``
    and the input is the wheel rate relative to the chassis (what a stepper imposes);
``corrected``
    and J_p of a uniform rectangle.

The nonlinear right-hand side (:meth:`RobotPlant.rhs`) is the corrected model
(Eq. (58)'s sign corrected, J_p of a uniform rectangle) with the wheel's angular *acceleration* relative to the chassis as its input
(state: tilt and tilt rate), from :func:`coursekit.models.twip_nonlinear.tilt_acceleration`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import control
import numpy as np
import sympy as sp

from coursekit.models import twip, twip_nonlinear
from coursekit.models.lti import coefficients
from coursekit.params import ChassisInertiaFormula, TwoWheeledPendulumParams
from coursekit.plants.base import ExplorerPreset, Plant, Signal, register
from coursekit.sources import cintra2021 as cintra

__all__ = ["ROBOT", "RobotPlant", "VERSIONS", "VersionChoice"]


@dataclass(frozen=True)
class VersionChoice:
    """The modelling choices that make one version of the robot's linear model."""

    form: twip.Form
    input_reference: twip.InputReference
    chassis_inertia: ChassisInertiaFormula
    description: str


#: The named versions of the robot's plant. Each changes one more thing than the one before.
VERSIONS: dict[str, VersionChoice] = {
    "published": VersionChoice(
        "published", "ground", "eq62-as-printed",
        "Eq. (64) as printed: the sign of Eq. (58) as printed, the wheel rate relative to the "
        "ground, J_p from Eq. (62)"),
    "sign-corrected": VersionChoice(
        "corrected", "ground", "eq62-as-printed",
        "Eq. (58)'s sign corrected; otherwise as the thesis"),
    "hardware-input": VersionChoice(
        "corrected", "chassis", "eq62-as-printed",
        "sign corrected, and the input is the wheel rate relative to the chassis (what the "
        "stepper imposes)"),
    "corrected": VersionChoice(
        "corrected", "chassis", "uniform-rectangle",
        "sign corrected, chassis-relative input, and J_p of a uniform rectangle"),
}

#: cintra2021 Section 5.3 as printed: requirements, PD zero Eq. (74), PI zero Eq. (80),
#: loop gain Eq. (82).
_THESIS_DESIGN = {"overshoot_pct": cintra.SECTION_5_3_OVERSHOOT.value,
                  "settling_time": cintra.SECTION_5_3_SETTLING_TIME.value,
                  "pd_zero": cintra.EQ74_PD_ZERO.value, "pi_zero": cintra.EQ80_PI_ZERO.value,
                  "gain": cintra.EQ82_PID_GAIN.value}


@lru_cache(maxsize=64)
def _coefficients(form: str, input_reference: str,
                  params: TwoWheeledPendulumParams) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Numeric coefficients of the robot's plant (the one cache of the robot's linear models)."""
    expr = twip.transfer_function(form=form, input_reference=input_reference, input_quantity="wheel-rate")
    num, den = coefficients(expr, twip.s, twip.numeric_values(params))
    return tuple(num.tolist()), tuple(den.tolist())


class RobotPlant(Plant):
    key = "robot"
    title = "two-wheeled inverted pendulum (cintra2021)"
    source = "cintra2021"
    input = Signal("wheel_rate", r"\dot\theta_r", "rad/s",
                   "angular rate of the wheels imposed by the stepper motors")
    output = Signal("tilt", r"\theta_p", "rad", "tilt of the chassis from the upright")
    state_names = ("tilt", "tilt_rate")
    sign_convention = ("positive tilt leans the chassis towards the direction a positive wheel rate "
                       "drives the robot; the thesis's plant has a negative high-frequency gain, so a "
                       "stabilizing PID with e = r - y needs negative gains (or e = y - r)")
    default_sample_time = cintra.SECTION_5_4_SAMPLE_TIME.value  # cintra2021 Section 5.4: T_a = 5 ms
    default_version = "published"
    params_type = TwoWheeledPendulumParams

    @property
    def versions(self) -> Mapping[str, str]:
        return {k: v.description for k, v in VERSIONS.items()}

    def _corrected_params(self) -> TwoWheeledPendulumParams:
        fields = {k: getattr(self._params, k) for k in ("g", "m_p", "R", "m_r", "H", "L", "l")}
        return TwoWheeledPendulumParams(**fields, chassis_inertia=VERSIONS["corrected"].chassis_inertia)

    def choices(self, version: str) -> VersionChoice:
        """The modelling choices of ``version``."""
        return VERSIONS[self.check_version(version)]

    def symbolic_model(self, form: twip.Form = "corrected") -> tuple[sp.Eq, sp.Eq]:
        """Eqs. (43)-(44): the nonlinear equations of motion (``form`` as printed or corrected)."""
        return twip.equations_of_motion(form)

    def rhs(self, t: float, x: np.ndarray, u: float) -> np.ndarray:
        """``[tilt', tilt_rate']`` with ``u`` the wheel angular acceleration relative to the chassis."""
        f = _compiled_tilt_acceleration(self._corrected_params())
        return np.array([x[1], f(x[0], x[1], u)], dtype=float)

    def transfer_function(self, version: str | None = "published", *,  # type: ignore[override]
                          form: twip.Form | None = None,
                          input_reference: twip.InputReference | None = None,
                          chassis_inertia: ChassisInertiaFormula | None = None,
                          params: TwoWheeledPendulumParams | None = None) -> control.TransferFunction:
        """The plant ``Theta_p(s) / (s Theta_r(s))`` of ``version``, or with choices overridden.

        ``version`` names a row of :data:`VERSIONS`; any keyword given overrides that
        row's choice (``version=None`` needs all three). ``params`` replaces the
        physical parameters (its own ``chassis_inertia`` is replaced by the chosen one).
        """
        if form is None and input_reference is None and chassis_inertia is None and params is None:
            if version is None:
                raise ValueError("with version=None, give form, input_reference and chassis_inertia")
            return self.linear(version).tf
        if version is not None:
            base: VersionChoice | None = self.choices(version)
        else:
            base = None
            if None in (form, input_reference, chassis_inertia):
                raise ValueError("with version=None, give form, input_reference and chassis_inertia")
        form = form or base.form  # type: ignore[union-attr]
        input_reference = input_reference or base.input_reference  # type: ignore[union-attr]
        chassis_inertia = chassis_inertia or base.chassis_inertia  # type: ignore[union-attr]
        return self._tf(form, input_reference, chassis_inertia, params or self._params)

    def _tf(self, form: str, input_reference: str, chassis_inertia: str,
            params: TwoWheeledPendulumParams) -> control.TransferFunction:
        fields = {k: getattr(params, k) for k in ("g", "m_p", "R", "m_r", "H", "L", "l")}
        p = TwoWheeledPendulumParams(**fields, chassis_inertia=chassis_inertia)  # type: ignore[arg-type]
        num, den = _coefficients(form, input_reference, p)
        return control.tf(list(num), list(den))

    def _build_transfer_function(self, version: str) -> control.TransferFunction:
        c = VERSIONS[version]
        return self._tf(c.form, c.input_reference, c.chassis_inertia, self._params)

    def explorer_preset(self, version: str) -> ExplorerPreset | None:
        spec = {k: _THESIS_DESIGN[k] for k in ("overshoot_pct", "settling_time")}
        ranges: dict[str, Any] = {"overshoot_range": (1.0, 30.0, 0.5), "settling_range": (0.1, 2.0, 0.05),
                                  "t_final": 2.0}
        if version == "published":
            return ExplorerPreset(
                label="cintra2021 Eq. (64) (published)", **spec, **ranges,
                source="cintra2021 Section 5.3 as printed: Eqs. (74), (80) and (82)",
                start={k: _THESIS_DESIGN[k] for k in ("pd_zero", "pi_zero", "gain")})
        if version == "corrected":
            return ExplorerPreset(
                label="cintra2021 corrected", **spec, **ranges,
                source=("cintra2021's procedure and requirements (10 % overshoot, 0.5 s) "
                        "applied to the corrected plant"),
                pi_zero=_THESIS_DESIGN["pi_zero"])
        return None


@lru_cache(maxsize=8)
def _compiled_tilt_acceleration(params: TwoWheeledPendulumParams) -> Any:
    th, w, u = sp.symbols("theta omega u", real=True)
    expr = twip_nonlinear.tilt_acceleration("corrected", "chassis").subs(twip.numeric_values(params))
    return sp.lambdify((th, w, u), expr, "math")


#: The robot, registered as ``"robot"``.
ROBOT = register(RobotPlant())
