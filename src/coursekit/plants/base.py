"""The plant interface: what every machine of the course provides, and the registry.

A :class:`Plant` is one physical machine (the robot, the propeller pendulum, or a
plant a test defines). It knows

* its **parameters**, with provenance (:attr:`Plant.params`, an instance of the
  subclass's :attr:`Plant.params_type`, the default one unless the constructor is given one);
* its **symbolic model** (:meth:`Plant.symbolic_model`: the SymPy equations of motion);
* its **nonlinear right-hand side** ``x' = f(t, x, u)`` (:meth:`Plant.rhs`), with the
  state and input named in :attr:`Plant.state_names` and :attr:`Plant.input`;
* its **linear models**, one per named *version* (as published, corrected, ...):
  :meth:`Plant.transfer_function`, :meth:`Plant.state_space` and, bundled with the
  units and the explorer's starting design, :meth:`Plant.linear`;
* its **input and output** with units and the sign convention (:class:`Signal`,
  :attr:`Plant.sign_convention`), and its **default sample time**.

Everything downstream (the explorers, the sampled-data loop, the studies, the
claims) takes a :class:`Plant` or a :class:`LinearModel`, never a name string
with an ``if``. A new plant is one subclass registered with :func:`register`;
nothing else changes.

Each plant caches its own linear models (one cache per plant): the robot's come
from SymPy and take a while to build.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import control
import numpy as np

from coursekit import validators

__all__ = [
    "ExplorerPreset",
    "LinearModel",
    "Plant",
    "Signal",
    "all_plants",
    "get_plant",
    "register",
    "unregister",
]


@dataclass(frozen=True)
class Signal:
    """One input or output of a plant: its name, symbol, unit and meaning."""

    name: str
    symbol: str
    unit: str
    description: str


@dataclass(frozen=True)
class ExplorerPreset:
    """Where the root-locus explorer starts on one linear model, and its slider ranges.

    ``start`` gives the PID's ``pd_zero``, ``pi_zero`` and ``gain``; when it is
    ``None`` the explorer computes them with the Section 5.3 procedure of cintra2021
    (design pole from the requirements, angle and magnitude conditions) and the
    chosen ``pi_zero``. ``overshoot_range`` and ``settling_range`` are
    ``(min, max, step)`` of the requirement sliders; ``t_final`` the step
    response's length (s); ``source`` says where the starting values come from.
    """

    label: str
    overshoot_pct: float
    settling_time: float
    overshoot_range: tuple[float, float, float]
    settling_range: tuple[float, float, float]
    t_final: float
    source: str
    start: Mapping[str, float] | None = None
    pi_zero: float | None = None

    def __post_init__(self) -> None:
        validators.positive("overshoot_pct", self.overshoot_pct)
        validators.positive("settling_time", self.settling_time)
        validators.positive("t_final", self.t_final)
        if self.start is None and self.pi_zero is None:
            raise ValueError("pi_zero is required when start is None (the procedure needs a PI zero)")
        if self.start is not None:
            missing = {"pd_zero", "pi_zero", "gain"} - set(self.start)
            if missing:
                raise ValueError(f"start must give pd_zero, pi_zero and gain; missing {sorted(missing)}")


@dataclass(frozen=True, eq=False)
class LinearModel:
    """One linear model of a plant: a version's transfer function with its units.

    Compared by identity (a plant builds each of its models once).
    """

    plant: Plant
    version: str
    description: str
    tf: control.TransferFunction
    preset: ExplorerPreset | None = None

    @property
    def label(self) -> str:
        """The name a menu shows: the preset's label, or ``"<plant title>, <version>"``."""
        return self.preset.label if self.preset is not None else f"{self.plant.title}, {self.version}"

    @property
    def ss(self) -> control.StateSpace:
        """The same model as a state-space system (python-control's realization)."""
        return control.tf2ss(self.tf)

    @property
    def input(self) -> Signal:
        return self.plant.input

    @property
    def output(self) -> Signal:
        return self.plant.output

    @property
    def sample_time(self) -> float:
        return self.plant.default_sample_time

    def __repr__(self) -> str:
        return f"LinearModel({self.plant.key!r}, {self.version!r})"


class Plant(ABC):
    """A machine of the course (see the module docstring). Subclasses set the class attributes."""

    #: registry key, e.g. ``"robot"``
    key: str
    #: what a reader calls it
    title: str
    #: bibliography key of the source it comes from
    source: str
    input: Signal
    output: Signal
    #: names of the nonlinear model's state variables, in order
    state_names: tuple[str, ...]
    #: how the signs of input and output are chosen (in words)
    sign_convention: str
    #: sample time the source's digital controller uses (s)
    default_sample_time: float
    default_version: str
    #: the parameters' class (a dataclass of :mod:`coursekit.params`); called with no
    #: arguments it gives the default parameters
    params_type: type[Any]

    def __init__(self, params: Any = None) -> None:
        """A plant with ``params`` (default ``params_type()``)."""
        self._models: dict[str, LinearModel] = {}
        self._params = self.params_type() if params is None else params

    @property
    def params(self) -> Any:
        """The physical parameters (an instance of :attr:`params_type`)."""
        return self._params

    # ------------------------------------------------------------ what a subclass provides
    @property
    @abstractmethod
    def versions(self) -> Mapping[str, str]:
        """The named linear versions, ``name -> description``, in teaching order."""

    @abstractmethod
    def symbolic_model(self) -> Any:
        """The SymPy equations of motion."""

    @abstractmethod
    def rhs(self, t: float, x: np.ndarray, u: float) -> np.ndarray:
        """The nonlinear right-hand side ``x' = f(t, x, u)`` (state in :attr:`state_names`)."""

    @abstractmethod
    def _build_transfer_function(self, version: str) -> control.TransferFunction:
        """The linear model of ``version`` (called once per version; the base class caches it)."""

    def explorer_preset(self, version: str) -> ExplorerPreset | None:
        """Where the root-locus explorer starts on ``version`` (``None``: not offered there)."""
        return None

    # ------------------------------------------------------------ what every plant offers
    def check_version(self, version: object) -> str:
        """``version`` if it names one of :attr:`versions`; else ValueError naming ``version``."""
        return str(validators.choice("version", version, tuple(self.versions)))

    def linear(self, version: str | None = None) -> LinearModel:
        """The :class:`LinearModel` of ``version`` (default :attr:`default_version`), built once."""
        v = self.check_version(self.default_version if version is None else version)
        model = self._models.get(v)
        if model is None:
            model = LinearModel(self, v, self.versions[v], self._build_transfer_function(v),
                                self.explorer_preset(v))
            self._models[v] = model
        return model

    def transfer_function(self, version: str | None = None) -> control.TransferFunction:
        """The transfer function (input -> output) of ``version``."""
        return self.linear(version).tf

    def state_space(self, version: str | None = None) -> control.StateSpace:
        """The state-space form of ``version``'s transfer function."""
        return self.linear(version).ss

    def models(self) -> list[LinearModel]:
        """Every version's linear model, in the order of :attr:`versions`."""
        return [self.linear(v) for v in self.versions]

    def explorer_models(self) -> list[LinearModel]:
        """The linear models the root-locus explorer offers (those with a preset)."""
        return [m for v in self.versions if self.explorer_preset(v) is not None
                for m in (self.linear(v),)]

    def simulate(self, x0: Any, u: Callable[[float, np.ndarray], float] | float, t_final: float,
                 n: int = 1001) -> tuple[np.ndarray, np.ndarray]:
        """Integrate :meth:`rhs` from ``x0`` with input ``u(t, x)`` (or a constant) for ``t_final`` s.

        Returns ``(t, x)`` with ``x`` of shape ``(len(state_names), n)``; SciPy's
        ``solve_ivp``, tolerances 1e-9.
        """
        from scipy.integrate import solve_ivp

        t_final = validators.positive("t_final", t_final)
        n = validators.integer("n", n, minimum=2)
        x0 = np.asarray(x0, dtype=float).reshape(-1)
        if x0.size != len(self.state_names) or not np.all(np.isfinite(x0)):
            raise ValueError(f"x0 must be {len(self.state_names)} finite numbers "
                             f"({', '.join(self.state_names)}), got {x0.tolist()}")
        if callable(u):
            law = u
        else:
            u0 = validators.real("u", u)
            law = lambda _t, _x: u0  # noqa: E731
        tt = np.linspace(0.0, t_final, n)
        sol = solve_ivp(lambda t, x: self.rhs(t, x, law(t, x)), (0.0, t_final), x0, t_eval=tt,
                        rtol=1e-9, atol=1e-12)
        if not sol.success:
            raise RuntimeError(f"{self.title}: integration failed: {sol.message}")
        return sol.t, sol.y

    def __repr__(self) -> str:
        return f"<Plant {self.key!r}: {self.title}>"


# ------------------------------------------------------------------ the registry
_REGISTRY: dict[str, Plant] = {}


def register(plant: Plant) -> Plant:
    """Add ``plant`` to the registry under ``plant.key`` (a key may be registered once)."""
    if not isinstance(plant, Plant):
        raise ValueError(f"plant must be a Plant, got {type(plant).__name__}")
    key = plant.key
    if not isinstance(key, str) or not key.strip():
        raise ValueError(f"plant.key must be a non-empty string, got {key!r}")
    if key in _REGISTRY and _REGISTRY[key] is not plant:
        raise ValueError(f"a plant is already registered as {key!r}")
    _REGISTRY[key] = plant
    return plant


def unregister(key: str) -> None:
    """Remove a plant from the registry (tests that register their own plant call this)."""
    _REGISTRY.pop(key, None)


def get_plant(key: str) -> Plant:
    """The registered plant called ``key``."""
    try:
        return _REGISTRY[key]
    except KeyError:
        raise ValueError(f"plant must be one of {tuple(_REGISTRY)}, got {key!r}") from None


def all_plants() -> Iterator[Plant]:
    """Every registered plant, in registration order."""
    return iter(tuple(_REGISTRY.values()))

