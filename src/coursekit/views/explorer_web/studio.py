"""The design studio: its JSON state, its requirements' starting values, and its Python reference.

The studio is the root-locus explorer grown to any compensator and four linked views: the root
locus over the compensator's gain, Bode magnitude and phase with the margins, the Nyquist plot
with the encirclement count, and the step response, continuous and sampled. One ES module,
:func:`bundle` (the entry ``studio.js`` beside this file with the modules it imports:
``studio_loop.js``, ``studio_views.js``, ``studio_ui.js``, ``compensator.js``, ``frequency.js``,
``freqviews.js`` and the explorer's ``numerics.js``, ``loop.js``, ``canvas.js``, ``views.js``,
``model.js``, ``ui.js``), runs it in the
static book (``mountStudioStatic(el)`` on the JSON of :func:`studio_state`) and in JupyterLab
(:class:`coursekit.views.studio_widget.DesignStudio`).

**State.** ``{plants, plant_id, compensator, requirements, sample_time, message}``:

* ``plants``: :func:`coursekit.views.explorer_web.plant_data` of every model, each with a
  ``studio`` entry: the starting compensator (the explorer's starting PID as a
  :class:`~coursekit.design.compensator.Compensator`'s JSON) and the starting requirements
  (:func:`default_requirements`);
* ``compensator``: ``{gain, zeros, poles}`` (:mod:`coursekit.design.compensator`);
* ``requirements``: ``{overshoot_pct, settling_time, pm_min_deg, wc_min, wc_max}``; a bound
  set to ``None`` is not asked.

:func:`reference` computes what the JavaScript ``studioCompute(plant, state)`` returns with
python-control and coursekit: the closed-loop poles from NumPy's roots, the step response from
``control.step_response``, the margins from :func:`coursekit.design.frequency.loop_margins`
(``control.stability_margins``), the encirclements from
:func:`coursekit.design.frequency.nyquist_count` (``control.nyquist_response``), the sampled
loop from :func:`coursekit.views.explorer_web.sampled_loop` for a PID (cintra2021 Section
5.4's difference equation) and from ``control.sample_system`` (zero-order hold for the plant,
Tustin's rule for the compensator) otherwise; the browser tests check the two agree.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import control
import numpy as np

from coursekit import metrics, validators
from coursekit.design import frequency
from coursekit.design.compensator import Compensator
from coursekit.design.explorer import FINAL_NEAR_ZERO
from coursekit.design.specs import damping_ratio, design_pole
from coursekit.numerics import cancel_common_roots
from coursekit.views.explorer_web import jsmodules, plant_by_id, plants_data, sampled_loop

__all__ = ["REQUIREMENTS", "SAMPLES_PER_CROSSOVER", "STUDIO_JS", "as_compensator", "bundle",
           "check_requirements", "check_sample_time", "default_requirements", "reference",
           "sampled_compensator_loop", "second_order_margin", "state_of", "studio_plants", "studio_state"]

#: The studio's entry ES module.
STUDIO_JS = Path(__file__).with_name("studio.js")
#: The requirement fields, in the order the page shows them.
REQUIREMENTS = ("overshoot_pct", "settling_time", "pm_min_deg", "wc_min", "wc_max")
#: The starting upper bound on the crossover: the sampling frequency over this many (a loop
#: sampled ten times per crossover period or more behaves nearly as the continuous one).
SAMPLES_PER_CROSSOVER = 10.0
#: The 2 % settling band of the requirements, as the explorer uses it.
BAND = 0.02
#: Points of the continuous step response (the JavaScript's STUDIO_SAMPLES).
N_SAMPLES = 401


def bundle() -> str:
    """The studio as one ES module (:func:`coursekit.views.explorer_web.jsmodules.bundle` of :data:`STUDIO_JS`)."""
    return jsmodules.bundle(STUDIO_JS)


def second_order_margin(zeta: float) -> tuple[float, float]:
    """Phase margin (deg) and crossover over natural frequency of the loop ``wn^2/(s (s + 2 zeta wn))``.

    The loop whose closed loop is the ideal second-order system of damping ``zeta``:
    ``|L(j wc)| = 1`` gives ``wc/wn = sqrt(sqrt(1 + 4 zeta^4) - 2 zeta^2)`` and the phase
    margin is ``atan(2 zeta wn / wc)`` (the usual textbook pair, e.g. Ogata's or Nise's).
    """
    z = validators.positive("zeta", validators.finite_number("zeta", zeta))
    ratio = math.sqrt(math.sqrt(1.0 + 4.0 * z**4) - 2.0 * z**2)
    return math.degrees(math.atan2(2.0 * z, ratio)), ratio


def default_requirements(overshoot_pct: float, settling_time: float, sample_time: float) -> dict[str, float]:
    """The requirements the studio starts with, from an overshoot, a settling time and a sample time.

    The overshoot and the settling time are the explorer's (the chapter's); the frequency-domain
    bounds are what they mean for the ideal second-order loop (:func:`second_order_margin`): the
    phase margin of that loop at the damping the overshoot asks for, and its crossover at the
    natural frequency ``4/(zeta Ts)`` as the lower bound on the crossover; the upper bound is the
    sampling frequency ``2 pi/T`` over :data:`SAMPLES_PER_CROSSOVER`.
    """
    zeta, pole = damping_ratio(overshoot_pct), design_pole(overshoot_pct, settling_time)
    T = validators.sample_time(sample_time)
    pm, ratio = second_order_margin(zeta)
    wn = abs(pole)
    return {"overshoot_pct": float(overshoot_pct), "settling_time": float(settling_time),
            "pm_min_deg": pm, "wc_min": wn * ratio, "wc_max": 2.0 * math.pi / T / SAMPLES_PER_CROSSOVER}


def studio_plants() -> list[dict[str, Any]]:
    """:func:`~coursekit.views.explorer_web.plants_data` with each plant's ``studio`` start."""
    out = []
    for p in plants_data():
        d = p["defaults"]
        comp = Compensator.pid(d["pd_zero"], d["pi_zero"], d["gain"])
        p = dict(p)
        p["studio"] = {"compensator": comp.to_json(),
                       "requirements": default_requirements(d["overshoot_pct"], d["settling_time"], d["sample_time"])}
        out.append(p)
    return out


def as_compensator(controller: Any) -> Compensator:
    """``controller`` (a SISO ``control.TransferFunction``, a Compensator or its JSON) as a Compensator."""
    if isinstance(controller, Compensator):
        return controller
    if isinstance(controller, control.TransferFunction):
        return Compensator.from_tf(controller)
    if isinstance(controller, dict):
        return Compensator.from_json(controller)
    raise ValueError("controller must be a control.TransferFunction, a Compensator or its JSON dict, "
                     f"got {type(controller).__name__}")


def check_sample_time(plant: dict[str, Any] | None, value: Any) -> float:
    """``value`` as the studio's sample time: positive, finite, at most the plant's response length."""
    T = validators.sample_time(validators.finite_number("sample_time", value))
    t_final = plant["defaults"].get("t_final") if plant else None
    if t_final is not None and T > t_final:
        raise ValueError(f"sample_time must lie in (0, {t_final:g}] s (at most the response's length), got {T}")
    return T


def studio_state(plant_id: str | None = None, *, controller: Any = None,
                 requirements: dict[str, Any] | None = None, sample_time: float | None = None) -> dict[str, Any]:
    """The JSON ``mountStudioStatic`` reads: every plant, the chosen one (default: the first) and its start.

    ``controller`` (a transfer function, a Compensator or its JSON), ``requirements`` (some of
    :data:`REQUIREMENTS`) and ``sample_time`` replace the plant's start; each is checked.
    """
    plants = studio_plants()
    chosen = plant_by_id(plants, plant_id)
    state = {"plants": plants, "plant_id": chosen["id"], "compensator": chosen["studio"]["compensator"],
             "requirements": dict(chosen["studio"]["requirements"]),
             "sample_time": chosen["defaults"]["sample_time"], "message": ""}
    if controller is not None:
        state["compensator"] = as_compensator(controller).to_json()
    if requirements is not None:
        state["requirements"] = check_requirements({**state["requirements"], **requirements})
    if sample_time is not None:
        state["sample_time"] = check_sample_time(chosen, sample_time)
    return state


def state_of(state: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """The plant dict and the ``studioCompute`` state of a :func:`studio_state` (for :func:`reference`)."""
    plant = plant_by_id(state["plants"], state["plant_id"])
    return plant, {k: state[k] for k in ("compensator", "requirements", "sample_time")}


def check_requirements(req: Any) -> dict[str, float | None]:
    """``req`` checked as the page checks it (ValueError naming the field)."""
    if not isinstance(req, dict):
        raise ValueError(f"requirements must be a dict, got {type(req).__name__}")
    unknown = sorted(set(req) - set(REQUIREMENTS))
    if unknown:
        raise ValueError(f"requirements has unknown fields {unknown}; allowed: {list(REQUIREMENTS)}")
    out: dict[str, float | None] = {}
    for name in ("overshoot_pct", "settling_time"):
        if req.get(name) is None:
            raise ValueError(f"requirements.{name} is missing")
        out[name] = validators.finite_number(name, req[name])
    if not 0.0 < out["overshoot_pct"] < 100.0:
        raise ValueError(f"overshoot_pct must lie strictly between 0 and 100 (%), got {out['overshoot_pct']}")
    validators.positive("settling_time", out["settling_time"])
    for name in ("pm_min_deg", "wc_min", "wc_max"):
        out[name] = None if req.get(name) is None else validators.finite_number(name, req[name])
    if out["pm_min_deg"] is not None and not 0.0 <= out["pm_min_deg"] < 180.0:
        raise ValueError(f"pm_min_deg must lie in [0, 180) degrees, got {out['pm_min_deg']}")
    for name in ("wc_min", "wc_max"):
        if out[name] is not None:
            validators.positive(name, out[name])
    if out["wc_min"] is not None and out["wc_max"] is not None and not out["wc_min"] < out["wc_max"]:
        raise ValueError(f"wc_min must be below wc_max, got {out['wc_min']} and {out['wc_max']} rad/s")
    return out


def _xy(points: Any) -> list[list[float]]:
    return [[float(np.real(z)), float(np.imag(z))] for z in np.ravel(np.asarray(points, dtype=complex))]


def _poly(tf: control.TransferFunction) -> tuple[np.ndarray, np.ndarray]:
    return (np.trim_zeros(np.asarray(tf.num[0][0], dtype=float), "f"),
            np.trim_zeros(np.asarray(tf.den[0][0], dtype=float), "f"))


def sampled_compensator_loop(plant: control.TransferFunction, compensator: Compensator,
                             sample_time: float, t_final: float) -> dict[str, Any]:
    """The unit step through the zero-order-hold loop with the compensator sampled by Tustin's rule.

    ``control.sample_system`` (``"zoh"`` for the plant, ``"tustin"`` for the compensator), the
    loop ``C(z) G(z)`` closed by ``control.feedback``, its step from ``control.step_response`` at
    ``t = k T`` up to ``t_final``; the poles from the loop's polynomials with the roots common to
    its numerator and denominator taken out as hidden (:func:`coursekit.numerics.cancel_common_roots`):
    ``{sample_time, t, y, poles, hidden, radius, stable}``.
    """
    T = validators.sample_time(sample_time)
    validators.positive("t_final", t_final)
    gz = control.sample_system(plant, T, method="zoh")
    cz = control.sample_system(compensator.tf, T, method="tustin")
    lz = cz * gz
    n = int(math.floor(t_final / T + 1e-9)) + 1
    t = np.arange(n) * T
    y = np.asarray(control.step_response(control.feedback(lz, 1), T=t).outputs, dtype=float).ravel()
    num, den = _poly(lz)
    num_r, den_r, hidden = cancel_common_roots(num, den)
    poles = np.roots(np.polyadd(den_r, num_r))
    radius = float(np.max(np.abs(poles))) if poles.size else 0.0
    return {"sample_time": T, "t": [float(v) for v in t], "y": [float(v) for v in np.clip(y, -1e6, 1e6)],
            "poles": _xy(poles), "hidden": _xy(hidden), "radius": radius, "stable": bool(radius < 1.0)}


def _checks(res: dict[str, Any], req: dict[str, Any]) -> dict[str, bool | None]:
    """Which requirement holds (True/False), or cannot be measured (None): the page's rules."""
    out: dict[str, bool | None] = {"stable": res["stable"], "region": res["poles_in_region"]}
    os_ = res["overshoot_pct"]
    fv = res["final_value"]
    returns_to_zero = math.isfinite(fv) and abs(fv) < FINAL_NEAR_ZERO   # the explorer's rule
    out["overshoot"] = None if math.isnan(os_) or returns_to_zero else bool(os_ <= req["overshoot_pct"])
    ts = res["settling_time"]
    out["settling"] = None if math.isnan(ts) else bool(ts <= req["settling_time"])
    s = res["sampled"]
    if s is not None:
        out["sampled stable"] = s["stable"]
        out["sampled overshoot"] = None if math.isnan(s["overshoot_pct"]) else bool(s["overshoot_pct"] <= req["overshoot_pct"])
    m = res["margins"]
    if req["pm_min_deg"] is not None:
        pm = m["pm_deg"] if m else math.nan
        out["phase margin"] = None if not math.isfinite(pm) else bool(pm >= req["pm_min_deg"])
    if req["wc_min"] is not None or req["wc_max"] is not None:
        wc = m["wgc"] if m else math.nan
        out["crossover"] = None if not math.isfinite(wc) else bool(
            (req["wc_min"] is None or wc >= req["wc_min"]) and (req["wc_max"] is None or wc <= req["wc_max"]))
    return out


def reference(plant: dict[str, Any], state: dict[str, Any]) -> dict[str, Any]:
    """What ``studioCompute(plant, state)`` returns, computed in Python (see the module docstring).

    Raises :class:`ValueError` naming the field for bad input, as the page does.
    """
    if not isinstance(plant, dict) or "num" not in plant or "den" not in plant:
        raise ValueError("plant must be a plant dict with num and den (plant_data)")
    if not isinstance(state, dict):
        raise ValueError(f"state must be a dict, got {type(state).__name__}")
    G = control.tf(plant["num"], plant["den"])
    comp = Compensator.from_json(state.get("compensator"))
    req = check_requirements(state.get("requirements"))
    t_final = validators.positive("t_final", validators.finite_number(
        "t_final", state.get("t_final", plant.get("defaults", {}).get("t_final"))))
    T = validators.sample_time(validators.finite_number("sample_time", state.get("sample_time")))
    if T > t_final:
        raise ValueError(f"sample_time must lie in (0, {t_final:g}] s (at most the response's length), got {T}")
    K = comp.gain
    unit = Compensator(1.0, comp.zeros, comp.poles)
    unit_num, unit_den = _poly(unit.tf)
    loop_num = np.polymul(unit_num, np.asarray(plant["num"], dtype=float))
    loop_den = np.polymul(unit_den, np.asarray(plant["den"], dtype=float))
    if len(np.trim_zeros(loop_num, "f")) > len(np.trim_zeros(loop_den, "f")):
        raise ValueError("the compensator makes the loop improper: add a pole (a derivative filter)")
    closed = np.roots(np.polyadd(loop_den, K * loop_num))
    num_r, den_r, hidden = cancel_common_roots(loop_num, loop_den)
    cl_num, cl_den = K * num_r, np.polyadd(den_r, K * num_r)
    io_poles = np.roots(cl_den)
    io_stable = bool(np.all(io_poles.real < 0))
    stable = io_stable and bool(np.all(np.real(hidden) < 0))
    zeta, pole = damping_ratio(req["overshoot_pct"]), design_pole(req["overshoot_pct"], req["settling_time"])
    sigma = pole.real
    in_region = io_stable and io_poles.size > 0 and bool(np.all(
        (io_poles.real <= sigma + 1e-12) & (-io_poles.real / np.abs(io_poles) >= zeta - 1e-12)))
    t = np.linspace(0.0, t_final, N_SAMPLES)
    y = np.asarray(control.step_response(control.tf(cl_num, cl_den), T=t).outputs, dtype=float).ravel()
    final_value = os_ = ess = math.nan
    ts = math.inf
    if io_stable:
        final_value = float(np.polyval(cl_num, 0) / np.polyval(cl_den, 0))
        os_ = metrics.overshoot_pct(t, y, 1.0)
        ts = metrics.settling_time(t, y, 1.0, threshold=BAND)
        ess = metrics.steady_state_error(t, y, 1.0)
    margins = nyq = None
    if K != 0:
        L = control.tf(K * num_r, den_r)
        margins = frequency.loop_margins(L)
        nyq = frequency.nyquist_count(L)
    pid = comp.as_pid()
    if pid is not None:
        sampled = dict(sampled_loop(G, (pid["kp"], pid["ki"], pid["kd"]), T, t_final), method="pid")
    else:
        sampled = dict(sampled_compensator_loop(G, comp, T, t_final), method="tustin")
    sampled["overshoot_pct"] = sampled["settling_time"] = math.nan
    ys = np.asarray(sampled["y"])
    if sampled["stable"] and np.all(np.isfinite(ys)):
        ts_ = np.asarray(sampled["t"])
        sampled["overshoot_pct"] = metrics.overshoot_pct(ts_, ys, 1.0)
        sampled["settling_time"] = metrics.settling_time(ts_, ys, 1.0, threshold=BAND)
    res = {
        "gain": K, "closed_loop_poles": _xy(closed), "hidden_poles": _xy(hidden),
        "open_loop_poles": _xy(np.roots(loop_den)), "open_loop_zeros": _xy(np.roots(loop_num)),
        "design_pole": [pole.real, pole.imag], "zeta_min": zeta, "sigma_max": sigma,
        "stable": stable, "io_stable": io_stable, "poles_in_region": in_region,
        "final_value": final_value, "overshoot_pct": os_, "settling_time": ts, "steady_state_error": ess,
        "t": [float(v) for v in t], "y": [float(v) for v in y],
        "margins": margins, "nyquist": nyq, "sampled": sampled, "requirements": req,
    }
    res["checks"] = _checks(res, req)
    return res
