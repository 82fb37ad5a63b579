"""The browser root-locus explorer: its plant data, built from coursekit, and its Python reference.

One ES module, :func:`bundle` (the entry ``explorer.js`` beside this file,
:data:`EXPLORER_JS`, with the modules it imports: ``numerics.js``, ``loop.js``, ``model.js``,
``canvas.js``, ``views.js``, ``ui.js``, written as one module by :mod:`coursekit.views.explorer_web.jsmodules`), runs the
explorer in the reader's browser: in the static book without a kernel
(``mountStatic(el)`` reads the JSON of :func:`static_state`) and in JupyterLab as an
anywidget (its default export). Every host loads that one text: the book's
``_static/coursekit-explorer.js`` (:mod:`coursekit.sphinx_offline`), the widget's ``_esm``
(:mod:`coursekit.views.explorer_widget`), the slide decks (:mod:`coursekit.slides`), the
browser tests and the benchmark. It computes everything one move needs (the loop of
cintra2021's PID ``C(s) = K (s + z_PD)(s + z_PI)/s`` around the plant, the root locus,
the closed-loop poles, the angle deficiency at the design pole, the continuous and the
zero-order-hold sampled step responses and their metrics) with the algorithms of
:func:`coursekit.design.explorer.update` and of :mod:`coursekit.sim` (companion-matrix
eigenvalues, the same adaptive locus grid, the exact matrix-exponential step response).

The JavaScript holds no published number. What it knows of a plant comes from
:func:`plant_data`, one dict per linear model of :func:`coursekit.design.explorer.models`
(the robot as published and corrected, the propeller):

``{id, plant, label, title, num, den, defaults, ranges}``: ``num``/``den`` the model's
transfer-function coefficients (highest power first), ``defaults`` the starting design
of :func:`coursekit.design.explorer.default_ranges` (exact, never rounded to a slider
step) with the plant's sample time and the response's length, ``ranges`` the
slider limits and steps.

:func:`reference` computes, for one plant dict and one position of the controls, the
same keys as the JavaScript ``compute(plant, params)`` with the Python code
(:func:`coursekit.design.explorer.update` and :func:`sampled_loop`, the sampled loop of
:mod:`coursekit.sim`); the browser test checks the two
agree and the benchmark times both.
"""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace
from typing import Any

import control
import numpy as np

from coursekit import validators
from coursekit.design import explorer
from coursekit.numerics import siso_polynomials
from coursekit.plants import LinearModel
from coursekit.views.explorer_web import jsmodules

__all__ = ["EXPLORER_JS", "PARAMS", "TRAITS", "bundle", "check_param", "plant_by_id", "plant_data",
           "plants_data", "reference", "sampled_loop", "static_state"]

#: The entry ES module; it imports the others of this folder (:func:`bundle` makes them one).
EXPLORER_JS = Path(__file__).with_name("explorer.js")
#: The controls of one position, in the order ``compute(plant, params)`` takes them.
PARAMS = ("pd_zero", "pi_zero", "gain", "overshoot_pct", "settling_time", "sample_time")
#: The widget's traits (anywidget model names) besides ``plants`` and ``plant_id``.
TRAITS = PARAMS + ("message",)
#: The sampled loop's slider spans a decade either side of the plant's sample time.
SAMPLE_TIME_DECADE = 10.0


def bundle() -> str:
    """The explorer as the one ES module every host loads: :data:`EXPLORER_JS` and its imports.

    :func:`coursekit.views.explorer_web.jsmodules.bundle` (the modules in dependency order,
    their import lines removed, the entry's exports kept), after its checks: raises
    :class:`ValueError` naming what is wrong (a duplicate top-level name, a name used but
    not imported, an import of a name not exported).
    """
    return jsmodules.bundle(EXPLORER_JS)


def _range(rng: explorer.SliderRange) -> dict[str, float]:
    return {"min": float(rng.min), "max": float(rng.max), "step": float(rng.step)}


def plant_data(model: LinearModel) -> dict[str, Any]:
    """The explorer's dict for one linear model (all numbers from coursekit, as plain floats)."""
    d = explorer.default_ranges(model)
    num, den = siso_polynomials(model.tf)
    T = float(model.sample_time)
    defaults = {k: float(v) for k, v in d.values().items()}
    defaults["sample_time"] = T
    ranges = {name: _range(getattr(d, name))
              for name in ("pd_zero", "pi_zero", "gain", "overshoot_pct", "settling_time")}
    ranges["sample_time"] = {"min": T / SAMPLE_TIME_DECADE, "max": T * SAMPLE_TIME_DECADE,
                             "step": T / SAMPLE_TIME_DECADE}
    return {
        "id": f"{model.plant.key}-{model.version}",
        "plant": model.plant.key,
        "label": f"{model.plant.key.capitalize()}, {model.version}",
        "title": f"{model.plant.title}: {model.label}",
        "num": [float(c) for c in num],
        "den": [float(c) for c in den],
        "defaults": defaults,
        "ranges": ranges,
        "source": d.source,
    }


def plants_data() -> list[dict[str, Any]]:
    """:func:`plant_data` of every model the explorer offers, in menu order."""
    return [plant_data(m) for m in explorer.models()]


def plant_by_id(plants: list[dict[str, Any]], plant_id: str | None) -> dict[str, Any]:
    """The plant dict of ``plants`` whose ``id`` is ``plant_id`` (the first for ``None``)."""
    if not plants:
        raise ValueError("plants must list at least one plant version, got none")
    if plant_id is None:
        return plants[0]
    ids = [p["id"] for p in plants]
    validators.choice("plant_id", plant_id, ids)
    return plants[ids.index(plant_id)]


def check_param(name: str, value: object, t_final: float | None = None) -> float:
    """``value`` as a valid float for the explorer's parameter ``name`` (else ValueError naming it).

    The rules the page applies to a typed value: every parameter is a finite number (so
    ``1e400``, which overflows to infinity, is refused), the sample time and the settling
    time are positive, the overshoot lies in (0, 100) %, and with ``t_final`` (the
    response's length, s) the sample time is at most ``t_final``.
    The zeros and the gain may take any sign, and ``gain = 0`` is allowed (the page says
    that there is then no feedback, as :func:`coursekit.design.explorer.update` flags it).
    """
    v = validators.finite_number(name, value)
    if name in ("settling_time", "sample_time"):
        validators.positive(name, v)
    if name == "overshoot_pct" and not 0.0 < v < 100.0:
        raise ValueError(f"overshoot_pct must lie strictly between 0 and 100 (%), got {v}")
    if name == "sample_time" and t_final is not None and v > t_final:
        raise ValueError(f"sample_time must lie in (0, {t_final:g}] s (at most the response's "
                         f"length t_final), got {v}")
    return v


def static_state(plant_id: str | None = None) -> dict[str, Any]:
    """The JSON ``mountStatic`` reads: every plant, the chosen one (default: the first) and its starting traits."""
    plants = plants_data()
    chosen = plant_by_id(plants, plant_id)
    return {"plants": plants, "plant_id": chosen["id"],
            **{k: chosen["defaults"][k] for k in PARAMS}, "message": ""}


def _model(plant: dict[str, Any]) -> Any:
    """The :class:`~coursekit.plants.LinearModel` of a plant dict, or its ``num/den`` as a system."""
    if not isinstance(plant, dict):
        raise ValueError(f"plant must be a plant dict (plant_data), got {type(plant).__name__}")
    for m in explorer.models():
        if plant.get("id") == f"{m.plant.key}-{m.version}":
            return m
    try:
        return SimpleNamespace(tf=control.tf(plant["num"], plant["den"]))
    except KeyError as exc:
        raise ValueError(f"plant must have {exc.args[0]!r} (num and den)") from exc


def _params(plant: dict[str, Any], params: dict[str, Any]) -> dict[str, float]:
    if not isinstance(params, dict):
        raise ValueError(f"params must be a dict, got {type(params).__name__}")
    out: dict[str, float] = {}
    for name in PARAMS:
        if name not in params:
            raise ValueError(f"{name} is missing from params")
        out[name] = check_param(name, params[name])
    t_final = params.get("t_final", plant.get("defaults", {}).get("t_final"))
    out["t_final"] = validators.positive("t_final", validators.finite_number("t_final", t_final))
    if out["sample_time"] > out["t_final"]:
        raise ValueError(f"sample_time must be at most t_final = {out['t_final']} s, "
                         f"got {out['sample_time']}")
    return out


def _xy(points: Any) -> list[list[float]]:
    return [[float(np.real(z)), float(np.imag(z))] for z in np.ravel(np.asarray(points, dtype=complex))]


def sampled_loop(system: Any, pid_gains: Any, sample_time: float, t_final: float) -> dict[str, Any]:
    """The explorer's PID as cintra2021 Section 5.4's discrete PID in the zero-order-hold loop.

    The loop of :func:`coursekit.sim.loops.sampled_data_loop` (the unit reference step,
    samples up to ``t_final``), run by :func:`coursekit.sim.loops.sweep` (the same
    difference equations without limits, which lets an unstable loop overflow to inf/nan
    instead of raising; the output is clipped to +/- 1e6 for drawing), and the largest
    gain-dependent ``|z|`` of :func:`coursekit.sim.poles.loop_poles`:
    ``{sample_time, t, y, radius, stable}``.
    """
    from coursekit.sim.loops import sweep
    from coursekit.sim.poles import loop_poles

    T = validators.sample_time(sample_time)
    res = sweep(system, [tuple(pid_gains)], T, t_final)
    radius = float(np.ravel(loop_poles(system, tuple(pid_gains), T).radius)[0])
    y = np.clip(np.asarray(res.y[0], dtype=float), -1e6, 1e6)
    return {"sample_time": T, "t": [float(v) for v in res.t], "y": [float(v) for v in y],
            "radius": radius, "stable": bool(radius < 1.0)}


def reference(plant: dict[str, Any], params: dict[str, Any]) -> dict[str, Any]:
    """What ``compute(plant, params)`` returns, computed by coursekit in Python.

    :func:`coursekit.design.explorer.update` at the position (``t_final`` from the plant's
    defaults unless ``params`` gives it) and the sampled loop of
    :func:`sampled_loop` at ``params["sample_time"]``.
    Raises :class:`ValueError` naming the parameter for bad input (a missing or non-finite
    number, ``sample_time <= 0`` or longer than the response).
    """
    model = _model(plant)
    p = _params(plant, params)
    st = explorer.update(model.tf if not isinstance(model, LinearModel) else model,
                         p["pd_zero"], p["pi_zero"], p["gain"], p["overshoot_pct"],
                         p["settling_time"], t_final=p["t_final"])
    sv = sampled_loop(model.tf, st.pid_gains, p["sample_time"], p["t_final"])
    return {
        "pd_zero": st.pd_zero, "pi_zero": st.pi_zero, "gain": st.gain,
        "gain_sign": st.gain_sign, "rules_sign": st.rules_sign, "pid_gains": list(st.pid_gains),
        "closed_loop_poles": _xy(st.closed_loop_poles), "hidden_poles": _xy(st.hidden_poles),
        "open_loop_poles": _xy(st.open_loop_poles), "open_loop_zeros": _xy(st.open_loop_zeros),
        "locus": {"gains": [float(g) for g in st.locus_gains],
                  "branches": [_xy(st.locus[:, j]) for j in range(st.locus.shape[1])]},
        "design_pole": [st.design_pole.real, st.design_pole.imag],
        "zeta_min": st.zeta_min, "sigma_max": st.sigma_max,
        "angle_deficiency_deg": st.angle_deficiency_deg,
        "stable": st.stable, "io_stable": st.io_stable, "poles_in_region": st.poles_in_region,
        "final_value": st.final_value, "overshoot_pct": st.overshoot_pct_measured,
        "settling_time": st.settling_time_measured, "steady_state_error": st.steady_state_error,
        "t": [float(v) for v in st.t], "y": [float(v) for v in st.y],
        "sampled": sv,
        "flags": list(st.flags),
    }

