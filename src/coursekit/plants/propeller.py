"""teles2019's propeller-driven pendulum as a :class:`~coursekit.plants.base.Plant`.

Input: the motor voltage, V; output: the arm's angle from the vertical, rad,
positive in the direction the propeller's thrust pushes it. Linear versions:

``printed``
    ``G(s) = 1.3088 / (s^2 + 0.632 s + 9.998)``, exactly as Section 3.1 prints it
    and as the report's designs use it;
``identified``
    the same form computed from the identified ``omega_n``, ``zeta`` and the
    report's ``K``: ``K/J / (s^2 + 2 zeta omega_n s + omega_n^2)``.

The nonlinear right-hand side is ``J theta'' = K V - c theta' - m g L sin(theta)``
(:func:`coursekit.models.propeller.equation_of_motion`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import control
import numpy as np
import sympy as sp

from coursekit.models import propeller as model
from coursekit.params import TELES2019_PRINTED_PLANT, PropellerPendulumParams
from coursekit.plants.base import ExplorerPreset, Plant, Signal, register
from coursekit.sources import teles2019 as teles

__all__ = ["PROPELLER", "PropellerPlant", "VERSIONS"]

VERSIONS: dict[str, str] = {
    "printed": "G(s) = 1.3088 / (s^2 + 0.632 s + 9.998) as teles2019 Section 3.1 prints it",
    "identified": "K/J / (s^2 + 2 zeta omega_n s + omega_n^2) from the identified parameters",
}

#: teles2019 Section 4.1: what its rltool PID achieved (overshoot 5.7 %, settling 2.98 s);
#: the report's requirements are overshoot below 40 % and settling within 4 s. The report
#: prints no gains (claim prop.s34.gains).
_REPORT_RESULT = {"overshoot_pct": teles.SECTION_4_1_OVERSHOOT.value,
                  "settling_time": teles.SECTION_4_1_SETTLING_TIME.value}
#: A PID found with the explorer (a coarse grid over the two zeros and K) whose step
#: response has teles2019's reported overshoot and settling time, both measured against
#: the final value as MATLAB does: 5.68 % and 2.97 s. It is one of many (the two
#: numbers do not determine three gains); cintra2021's procedure itself fails on this
#: plant (it puts the PD zero in the right half-plane).
_EXPLORER_MATCH = {"pd_zero": 3.4, "pi_zero": 2.5, "gain": 2.0}


class PropellerPlant(Plant):
    key = "propeller"
    title = "propeller-driven pendulum (teles2019)"
    source = "teles2019"
    input = Signal("voltage", "V", "V", "voltage applied to the propeller's motor")
    output = Signal("angle", r"\theta", "rad", "angle of the arm from the vertical")
    state_names = ("angle", "angular_rate")
    sign_convention = "positive angle in the direction the propeller's thrust pushes the arm"
    default_sample_time = 0.02  # the rate chapter 6 chooses for this plant (20 ms)
    default_version = "printed"
    params_type = PropellerPendulumParams

    @property
    def versions(self) -> Mapping[str, str]:
        return dict(VERSIONS)

    def symbolic_model(self) -> sp.Eq:
        """``J theta'' = K V - c theta' - m g L sin(theta)``."""
        return model.equation_of_motion()

    def rhs(self, t: float, x: np.ndarray, u: float) -> np.ndarray:
        p = self._params
        return np.array([x[1], p.K / p.J * u - p.c / p.J * x[1]
                         - p.gravity_stiffness / p.J * math.sin(x[0])], dtype=float)

    def transfer_function(self, version: str | None = "printed", *,  # type: ignore[override]
                          params: PropellerPendulumParams | None = None) -> control.TransferFunction:
        """``theta(s) / V(s)`` (rad per volt) of ``version``; ``params`` (identified version only)."""
        if params is None:
            return self.linear(version).tf
        if self.check_version(version) != "identified":
            raise ValueError("params applies to version='identified' only (the printed plant is fixed)")
        return control.tf([params.numerator], list(params.denominator))

    def _build_transfer_function(self, version: str) -> control.TransferFunction:
        if version == "printed":
            p = TELES2019_PRINTED_PLANT
            return control.tf([p.b0], [1.0, p.a1, p.a0])
        q = self._params
        return control.tf([q.numerator], list(q.denominator))

    def explorer_preset(self, version: str) -> ExplorerPreset | None:
        if version != "printed":
            return None
        return ExplorerPreset(
            label="teles2019 G(s) as printed", **_REPORT_RESULT,
            overshoot_range=(1.0, 40.0, 0.1), settling_range=(0.5, 6.0, 0.02), t_final=6.0,
            source=("a PID found with this explorer that reproduces the overshoot (5.7 %) and "
                    "settling time (2.98 s) teles2019 reports from rltool (the report prints no gains)"),
            start=dict(_EXPLORER_MATCH))


#: The propeller pendulum, registered as ``"propeller"``.
PROPELLER = register(PropellerPlant())
