"""The twin explorer's state: what a student can change, its checks, its JSON, and the Python run of it.

Chapter 7's explorer runs :func:`coursekit.sim.twin.run` in the reader's browser
(``twin.js``, :mod:`coursekit.views.twin_web`), so the static book needs no kernel. What the
page changes is one **state** (a plain dict, :data:`STATE_KEYS`):

``law``
    one of :data:`LAW_IDS`: the listing's stability PID with the speed loop off (chapter 7's
    runs), the listing as printed (speed loop on), the thesis's designed PID, and the three
    designs of chapter 10 (:mod:`coursekit.studies.balancing`: the root-locus redesign, the
    recommended cascade, the LQR with its estimator);
``gains``
    ``{name: value}`` for that law's gains (:func:`gains_of`): the firmware's ``(Kp, Ki, Kd)``
    in its own units, a PID law's gains in rad/s per rad, the cascade's inner PID and outer
    PI, or the LQR's four feedback gains;
``microstep``, ``wiring_sign``, ``noise``
    the A4988's mode (1, 2, 4, 8, 16), the motors' wiring (+1 or -1) and the IMU's noise
    (seed :data:`NOISE_SEED`, no bias);
``initial_tilt``, ``push_force``, ``push_start``, ``push_duration``, ``duration``
    the release tilt (deg), a push on the centre of mass (N, s, s; a force of 0 is no
    push) and the run's length (s, at most :data:`DURATION_MAX`).

:func:`check_state` refuses a bad state with a :class:`ValueError` naming the field (the
page shows the same message next to the field and keeps its last run); :func:`state_run`
is the Python run of a state and :func:`state_config` the JSON ``twin.js`` runs for it.
:func:`static_state` is the JSON the page starts from: :func:`explorer_data` (every law's
options and law config for each micro-step mode, the editable gains with the paths they
take in the config, a template config, the IMU's noise draws, the control ranges and the
robot's drawing sizes; every number from coursekit) and the default state
(:func:`default_state`: the listing released at Fig. 43's tilt in 1/4 step, as chapter 7
starts). The page builds its config from these alone (``configFor`` in ``twin_state.js``),
and the tests check that it is :func:`state_config`'s, so the JavaScript holds no number
of the robot, the firmware or a design.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
from dataclasses import dataclass
from typing import Any

import numpy as np

from coursekit import validators
from coursekit.sim.firmware import FirmwareOptions
from coursekit.sim.laws import KEPT_DIGITS, StateFeedbackLaw
from coursekit.sim.twin import FALLEN, MICROSTEPS, Hardware, Push, Scenario, TwinRun, corrected_params, run
from coursekit.sources import cintra2021 as src
from coursekit.studies import balancing as bl
from coursekit.studies import twin as st
from coursekit.views.twin_web import config

__all__ = ["DURATION_MAX", "LAWS", "LAW_IDS", "NOISE_SEED", "STATE_KEYS", "Law", "check_state", "default_state",
           "explorer_data", "gains_of", "state_arguments", "state_config", "state_run", "static_state"]

#: The longest run the page offers, s (the noise draws shipped cover it).
DURATION_MAX = 10.0
#: The seed of the IMU's noise when the page turns it on (``Hardware().seed``).
NOISE_SEED = Hardware().seed
#: The keys of a state, in the order the page shows them.
STATE_KEYS = ("law", "gains", "microstep", "wiring_sign", "noise", "initial_tilt", "push_force", "push_start",
              "push_duration", "duration")


@dataclass(frozen=True)
class Gain:
    """One editable gain: ``name`` (a key of ``state["gains"]``), its label and unit, and ``path``, where
    it goes in the config (``("options", "stability_gains", 0)``, ``("law", "inner", "kp")`` ...)."""

    name: str
    label: str
    unit: str
    path: tuple[str | int, ...]


@dataclass(frozen=True)
class Law:
    """One entry of the law menu: ``id``, its label and a line about it, the design of
    :mod:`coursekit.studies.balancing` it runs (``None``: the listing's own cascade, with
    :data:`coursekit.studies.twin.CONFIGS`' options ``listing``), and its gains."""

    id: str
    label: str
    note: str
    design: str | None
    listing: str | None
    gains: tuple[Gain, ...]


_FW = "speed units per degree"
_PID = ("rad/s per rad", "1/s", "s")


def _triple(prefix: str, what: str, path: tuple[str | int, ...], units: tuple[str, str, str],
            indexed: bool) -> tuple[Gain, ...]:
    names = ("kp", "ki", "kd")
    return tuple(Gain(f"{prefix}{n}", f"{what} {n[0].upper()}{n[1:]}", u,
                      (*path, i) if indexed else (*path, n)) for i, (n, u) in enumerate(zip(names, units)))


_LISTING_GAINS = _triple("", "stability", ("options", "stability_gains"), (_FW, _FW + " per s", _FW + " s"), True)
#: The law menu, in the page's order.
LAWS: tuple[Law, ...] = (
    Law("listing", "The listing's stability PID (speed loop off)",
        "Apêndice XI's dPID on the tilt estimate, speedStatus off as in most of this chapter's runs; engages "
        "within the listing's angle", None, "stability", _LISTING_GAINS),
    Law("listing-cascade", "The listing as printed (speed loop on)",
        "Apêndice XI's cascade: the speed dPID sets the stability dPID's target angle", None, "cascade",
        _LISTING_GAINS + _triple("speed_", "speed", ("options", "speed_gains"),
                                 ("deg per speed unit",) * 3, True)),
    Law("thesis-pid", "The thesis's designed PID",
        "Eqs. (86)-(88)'s gains as a PID law on the tilt (rad), with a derivative filter", "thesis PID", None,
        _triple("", "PID", ("law",), _PID, False)),
    Law("root-locus", "Root-locus redesign (chapter 10)",
        "Section 5.3's method redone for the sampled loop, with a derivative filter", "root-locus redesign", None,
        _triple("", "PID", ("law",), _PID, False)),
    Law("cascade", "Cascade, the course's recommended design (chapter 10)",
        "the root-locus PID on the tilt inside an outer PI on the ground speed", "cascade", None,
        _triple("", "inner PID", ("law", "inner"), _PID, False)
        + (Gain("outer_kp", "outer PI Kp", "rad per m/s", ("law", "outer_kp")),
           Gain("outer_ki", "outer PI Ki", "rad per m", ("law", "outer_ki")))),
    Law("lqr", "State feedback with an estimator (chapter 10)",
        "u = -K x on the estimated tilt, tilt rate, wheel angle and wheel rate", "LQR", None,
        tuple(Gain(f"k_{n}", f"K, {w}", u, ("law", "K", i)) for i, (n, w, u) in enumerate(
            (("tilt", "tilt", "1/s² per rad"), ("rate", "tilt rate", "1/s per rad/s"),
             ("wheel", "wheel angle", "1/s² per rad"), ("wheel_rate", "wheel rate", "1/s per rad/s"))))),
)
#: The ``law`` values of a state.
LAW_IDS = tuple(law.id for law in LAWS)


def law_by_id(law_id: str) -> Law:
    """The :class:`Law` of ``law_id`` (ValueError naming ``law`` if there is none)."""
    validators.choice("law", law_id, LAW_IDS)
    return LAWS[LAW_IDS.index(law_id)]


def _options(law: Law) -> FirmwareOptions:
    return st.CONFIGS[law.listing] if law.design is None else bl.options_for(law.design)


def _base_law(law: Law, microstep: int) -> Any:
    return None if law.design is None else bl.law_for(law.design, microstep)


def _get(obj: Any, path: tuple[str | int, ...]) -> Any:
    for key in path:
        obj = obj[key] if isinstance(key, int) else getattr(obj, key)
    return obj


def _put(obj: Any, path: tuple[str | int, ...], value: float) -> Any:
    """A copy of ``obj`` with ``value`` at ``path`` (dataclasses replaced, sequences copied)."""
    key, rest = path[0], path[1:]
    new = value if not rest else _put(_get(obj, (key,)), rest, value)
    if isinstance(key, int):
        if isinstance(obj, np.ndarray):
            out = obj.copy()
            out[key] = new
            return out
        items = list(obj)
        items[key] = new
        return type(obj)(items)
    return dataclasses.replace(obj, **{str(key): new})


def gains_of(law_id: str, microstep: int = 8) -> dict[str, float]:
    """The starting gains of ``law_id`` (as the design gives them; the LQR's as its law keeps them)."""
    law = law_by_id(law_id)
    objects = {"options": _options(law), "law": _base_law(law, microstep)}
    return {g.name: float(_get(objects[g.path[0]], g.path[1:])) for g in law.gains}


def default_state() -> dict[str, Any]:
    """Where the page starts: the listing's stability PID released at Fig. 43's tilt in 1/4 step, no push."""
    return {"law": "listing", "gains": gains_of("listing"), "microstep": 4, "wiring_sign": Hardware().wiring_sign,
            "noise": False, "initial_tilt": float(src.FIG43_RELEASE_ANGLE.value), "push_force": 0.0,
            "push_start": 2.0, "push_duration": st.PUSH_DURATION, "duration": 5.0}


def _real(name: str, value: Any) -> float:
    return validators.real(name, value)


def check_state(state: Any) -> dict[str, Any]:
    """``state`` checked and completed (missing keys from :func:`default_state`, missing gains from the law's).

    Raises :class:`ValueError` naming the first bad field: an unknown key or law, a gain that is
    not a finite number (``gains.kp``), a micro-step mode the A4988 does not have, a wiring sign
    other than +-1, a tilt of :data:`~coursekit.sim.twin.FALLEN` degrees or more, a push that
    starts before 0, lasts 0 s or ends after the run, a run shorter than one loop period or
    longer than :data:`DURATION_MAX`.
    """
    if not isinstance(state, dict):
        raise ValueError(f"state must be a dict, got {type(state).__name__}")
    unknown = sorted(set(state) - set(STATE_KEYS))
    if unknown:
        raise ValueError(f"state has unknown keys {unknown}; the keys are {list(STATE_KEYS)}")
    s = {**default_state(), **state}
    law = law_by_id(s["law"])
    names = [g.name for g in law.gains]
    given = state.get("gains", {})
    if not isinstance(given, dict):
        raise ValueError(f"gains must be a dict of {names}, got {type(given).__name__}")
    extra = sorted(set(given) - set(names))
    if extra:
        raise ValueError(f"gains has {extra}, which the law {law.id!r} does not have (its gains: {names})")
    microstep = s["microstep"]
    if isinstance(microstep, bool) or microstep not in MICROSTEPS:
        raise ValueError(f"microstep must be one of {MICROSTEPS}, got {microstep!r}")
    defaults = gains_of(law.id, int(microstep))
    gains = {n: _real(f"gains.{n}", given.get(n, defaults[n])) for n in names}
    wiring = validators.sign("wiring_sign", s["wiring_sign"])
    if not isinstance(s["noise"], bool):
        raise ValueError(f"noise must be True or False, got {s['noise']!r}")
    tilt = _real("initial_tilt", s["initial_tilt"])
    if abs(tilt) >= FALLEN:
        raise ValueError(f"initial_tilt must lie within ±{FALLEN:g} degrees (the floor), got {tilt}")
    force = _real("push_force", s["push_force"])
    start = validators.nonnegative("push_start", _real("push_start", s["push_start"]))
    length = validators.positive("push_duration", _real("push_duration", s["push_duration"]))
    duration = validators.positive("duration", _real("duration", s["duration"]))
    period = Hardware().loop_period
    if round(duration / period) < 1 or duration > DURATION_MAX:
        raise ValueError(f"duration must lie between one loop period ({period:g} s) and {DURATION_MAX:g} s, "
                         f"got {duration}")
    if force != 0 and start + length > duration:
        raise ValueError(f"push_start + push_duration must be at most the run's duration ({duration:g} s): "
                         f"the push would end at {start + length:g} s")
    return {"law": law.id, "gains": gains, "microstep": int(microstep), "wiring_sign": wiring,
            "noise": s["noise"], "initial_tilt": tilt, "push_force": force, "push_start": start,
            "push_duration": length, "duration": duration}


def state_arguments(state: Any) -> tuple[Scenario, Hardware, FirmwareOptions, Any]:
    """``(scenario, hardware, options, law)`` of a state, for :func:`coursekit.sim.twin.run` (a new law each call)."""
    s = check_state(state)
    law = law_by_id(s["law"])
    objects = {"options": _options(law), "law": _base_law(law, s["microstep"])}
    for g in law.gains:
        objects[g.path[0]] = _put(objects[g.path[0]], g.path[1:], s["gains"][g.name])
    push = Push(s["push_start"], s["push_duration"], s["push_force"]) if s["push_force"] != 0 else None
    scenario = Scenario(s["duration"], s["initial_tilt"], push=push)
    hardware = Hardware(microstep=s["microstep"], wiring_sign=s["wiring_sign"], noise=s["noise"], seed=NOISE_SEED)
    return scenario, hardware, objects["options"], objects["law"]


def state_config(state: Any) -> dict[str, Any]:
    """The JSON ``twin.js`` runs for ``state`` (:func:`coursekit.views.twin_web.config`): what the page builds."""
    scenario, hardware, options, law = state_arguments(state)
    return config(scenario, hardware, options, law)


def state_run(state: Any) -> TwinRun:
    """The Python run of ``state``: :func:`coursekit.sim.twin.run`, what the page's run is checked against."""
    scenario, hardware, options, law = state_arguments(state)
    return run(scenario, hardware, options, law=law)


def _range(lo: float, hi: float, step: float) -> dict[str, float]:
    return {"min": float(lo), "max": float(hi), "step": float(step)}


def _gain_range(value: float) -> dict[str, float]:
    """A slider from 0 to three times the starting gain (either sign; 0 to 1 for a zero gain)."""
    if value == 0:
        return _range(0.0, 1.0, 0.01)
    lo, hi = sorted((0.0, float(f"{3.0 * value:.3g}")))
    return _range(lo, hi, float(f"{abs(value) / 100.0:.3g}"))


def _drop(cfg: dict[str, Any], *keys: str) -> dict[str, Any]:
    return {k: v for k, v in cfg.items() if k not in keys}


@functools.lru_cache(maxsize=1)
def _data() -> dict[str, Any]:
    start = default_state()
    template = config(Scenario(start["duration"], start["initial_tilt"]), Hardware(microstep=start["microstep"]))
    laws = []
    for law in LAWS:
        opts = config(Scenario(start["duration"]), Hardware(), _options(law), None)["options"]
        per_mode = {str(m): config(Scenario(start["duration"]), Hardware(microstep=m), _options(law),
                                   _base_law(law, m))["law"] for m in MICROSTEPS}
        gains = []
        for g in law.gains:
            value = gains_of(law.id, start["microstep"])[g.name]
            kept = KEPT_DIGITS if isinstance(_base_law(law, start["microstep"]), StateFeedbackLaw) else None
            gains.append({"name": g.name, "label": g.label, "unit": g.unit, "path": list(g.path),
                          "default": value, "digits": kept, **_gain_range(value)})
        laws.append({"id": law.id, "label": law.label, "note": law.note, "options": opts, "law": per_mode,
                     "gains": gains})
    noisy = Hardware(noise=True, seed=NOISE_SEED)
    draws = config(Scenario(DURATION_MAX), noisy)["imu"]["draws"]
    p = corrected_params()
    period = Hardware().loop_period
    fallen = float(FALLEN)
    return {
        "laws": laws,
        "template": _drop(template, "law", "options"),
        "draws": draws,
        "microsteps": list(MICROSTEPS),
        "ranges": {"initial_tilt": _range(-15.0, 15.0, 0.1), "push_force": _range(-5.0, 5.0, 0.1),
                   "push_start": _range(0.0, DURATION_MAX, 0.05), "push_duration": _range(period, 1.0, period),
                   "duration": _range(0.5, DURATION_MAX, 0.5)},
        "limits": {"duration_max": DURATION_MAX, "fallen": fallen, "loop_period": period},
        "drawing": {"R": float(p.R), "H": float(p.H), "L": float(p.L), "l": float(p.l)},
    }


def explorer_data() -> dict[str, Any]:
    """Everything the page needs besides the state (see the module docstring); a fresh copy each call."""
    return copy.deepcopy(_data())


def static_state(**values: Any) -> dict[str, Any]:
    """The JSON ``mountStatic`` reads: ``{"data": explorer_data(), **state, "message": ""}`` with ``values``
    (keys of :data:`STATE_KEYS`; missing ones from :func:`default_state`, missing gains the law's) checked."""
    return {"data": explorer_data(), **check_state(values), "message": ""}
