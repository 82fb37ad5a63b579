"""A third plant, defined only here, runs through the explorer, the sampled-data loop and a claim.

Issue 9, item 1: "a new plant is one module in plants/ plus its source numbers;
nothing else changes". The pendulum on a cart below (made-up numbers) is a
:class:`coursekit.plants.Plant` subclass written in this file and registered for
this module's tests only (the fixture unregisters it). Nothing under ``src/``
knows about it (the last test checks that), yet

(a) the explorers offer its linear models (:func:`coursekit.design.explorer.models`);
(b) :func:`~coursekit.design.explorer.default_ranges`, ``state_for`` and ``update``
    run on them, and the closed-loop poles are the roots of the characteristic
    polynomial written out by hand below;
(c) the browser explorer offers its models (one plant dict each), its Python reference is a
    direct update, and the live widget switches between them;
(d) the sampled-data loop (:func:`coursekit.sim.loops.sampled_data_loop`) with the
    explorer's PID at the plant's default sample time settles at the closed loop's
    DC gain, and at a long sample time its instability is detected;
(e) a claim about it, under a source key registered here, evaluates to the verdict
    asserted, and a wrong assertion is caught.

The plant: a pendulum of length ``l`` on a cart whose acceleration ``a`` is the
input, with viscous friction ``c`` at the pivot::

    theta'' = (g/l) sin(theta) + (a/l) cos(theta) - c theta'

(``theta`` from the upright, positive leaning backwards, away from a positive cart
acceleration). Linearized at the upright: ``G(s) = (1/l) / (s^2 + c s - g/l)``,
one pole in the right half-plane.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import control
import numpy as np
import pytest
import sympy as sp

import coursekit
from coursekit.claims import Claim, Registry, Tolerance, register_source
from coursekit.design import explorer
from coursekit.design.pid import PID, pid_coefficients
from coursekit.numerics import siso_polynomials
from coursekit.plants import ExplorerPreset, LinearModel, Plant, Signal, get_plant, register, unregister
from coursekit.sim.loops import sampled_data_loop
from coursekit.views import explorer_web, explorer_widget

#: Names only this file uses: the last test checks that no file under src/ mentions them.
KEY = "cart-pendulum-testbench"
SOURCE = "testbench2026"
CLAIM_PREFIX = "cartbench"
CITATION = "A made-up pendulum on a cart, invented for coursekit's test suite (tests/test_third_plant.py)"


@dataclass(frozen=True)
class CartPendulumParams:
    """Made-up numbers."""

    g: float = 9.81   # m/s^2
    l: float = 0.5    # m, pivot to the bob
    c: float = 0.2    # 1/s, pivot friction per unit inertia


class CartPendulum(Plant):
    key = KEY
    title = "pendulum on a cart (test bench)"
    source = SOURCE
    input = Signal("cart_acceleration", "a", "m/s^2", "acceleration imposed on the cart")
    output = Signal("angle", r"\theta", "rad", "angle of the pendulum from the upright")
    state_names = ("angle", "angular_rate")
    sign_convention = "positive angle leans the pendulum backwards, away from a positive cart acceleration"
    default_sample_time = 0.01
    default_version = "damped"
    params_type = CartPendulumParams

    @property
    def versions(self) -> Mapping[str, str]:
        return {"damped": "with the pivot friction c", "undamped": "without pivot friction (c = 0)"}

    def symbolic_model(self) -> sp.Eq:
        t = sp.symbols("t")
        g, l, c = sp.symbols("g l c", positive=True)
        theta, a = sp.Function("theta")(t), sp.Function("a")(t)
        return sp.Eq(theta.diff(t, 2), g / l * sp.sin(theta) + a / l * sp.cos(theta) - c * theta.diff(t))

    def rhs(self, t: float, x: np.ndarray, u: float) -> np.ndarray:
        p = self._params
        return np.array([x[1], p.g / p.l * math.sin(x[0]) + u / p.l * math.cos(x[0]) - p.c * x[1]])

    def _build_transfer_function(self, version: str) -> control.TransferFunction:
        p = self._params
        c = p.c if version == "damped" else 0.0
        return control.tf([1.0 / p.l], [1.0, c, -p.g / p.l])

    def explorer_preset(self, version: str) -> ExplorerPreset | None:
        common = {"overshoot_pct": 10.0, "settling_time": 1.0, "overshoot_range": (1.0, 30.0, 0.5),
                  "settling_range": (0.2, 3.0, 0.05), "t_final": 6.0}
        if version == "damped":
            return ExplorerPreset(label="test bench: cart pendulum, damped", **common,
                                  source="cintra2021's procedure on the test bench's pendulum",
                                  pi_zero=0.5)
        return ExplorerPreset(label="test bench: cart pendulum, undamped", **common,
                              source="a PID picked by hand for the test bench",
                              start={"pd_zero": 8.0, "pi_zero": 0.5, "gain": 4.0})


@pytest.fixture(scope="module")
def plant():
    bench = register(CartPendulum())
    register_source(SOURCE, CITATION)
    yield bench
    unregister(KEY)


def _characteristic(p: CartPendulumParams, damped: bool, gain: float, pd_zero: float,
                    pi_zero: float) -> np.ndarray:
    """``s (s^2 + c s - g/l) + K (1/l) (s + z_PD)(s + z_PI)``, expanded by hand."""
    c, b0, a0 = (p.c if damped else 0.0), 1.0 / p.l, -p.g / p.l
    return np.array([1.0, c + gain * b0, a0 + gain * b0 * (pd_zero + pi_zero),
                     gain * b0 * pd_zero * pi_zero])


def _same_roots(a: np.ndarray, b: np.ndarray, tol: float = 1e-9) -> bool:
    a, b = np.sort_complex(np.asarray(a, dtype=complex)), np.sort_complex(np.asarray(b, dtype=complex))
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= tol * np.maximum(1.0, np.abs(b))))


# ------------------------------------------------------------------ the plant itself


def test_the_plant_is_consistent(plant):
    assert get_plant(KEY) is plant
    p = plant.params
    num, den = siso_polynomials(plant.transfer_function("damped"))
    assert np.allclose(num, [1.0 / p.l]) and np.allclose(den, [1.0, p.c, -p.g / p.l])
    # the linear model is the symbolic model linearized at the upright
    eq = plant.symbolic_model()
    t = sp.symbols("t")
    theta, a = sp.Function("theta")(t), sp.Function("a")(t)
    x, v, u = sp.symbols("x v u")
    f = eq.rhs.subs(theta.diff(t), v).subs({theta: x, a: u})
    grad = [sp.diff(f, s).subs({x: 0, v: 0, u: 0}) for s in (x, v, u)]
    values = {sp.Symbol("g", positive=True): p.g, sp.Symbol("l", positive=True): p.l,
              sp.Symbol("c", positive=True): p.c}
    d_theta, d_rate, d_input = (float(gr.subs(values)) for gr in grad)
    assert (d_theta, d_rate, d_input) == pytest.approx((-den[2], -den[1], num[0]))
    # and the numeric right-hand side agrees with it near the upright
    h = 1e-6
    assert plant.rhs(0.0, np.array([h, 0.0]), 0.0)[1] / h == pytest.approx(d_theta, rel=1e-6)
    assert plant.rhs(0.0, np.array([0.0, 0.0]), 1.0)[1] == pytest.approx(d_input)


# ------------------------------------------------------------------ (a) the explorers offer it


def test_it_appears_in_the_explorer_models(plant):
    offered = explorer.models()
    damped, undamped = plant.linear("damped"), plant.linear("undamped")
    assert offered[-2:] == [damped, undamped]
    assert [m.label for m in offered[-2:]] == ["test bench: cart pendulum, damped",
                                               "test bench: cart pendulum, undamped"]
    # unregistered, a plant is no longer offered
    other = CartPendulum()
    other.key = KEY + "-other"
    register(other)
    assert other.linear("damped") in explorer.models()
    unregister(other.key)
    assert all(m.plant is not other for m in explorer.models())


# ------------------------------------------------------------------ (b) ranges, state, update


def test_default_ranges_follow_the_preset(plant):
    damped, undamped = plant.linear("damped"), plant.linear("undamped")
    d = explorer.default_ranges(damped)
    # no starting design in the preset: cintra2021's procedure on this plant
    proc = explorer.thesis_procedure(damped.tf, overshoot_pct=10.0, settling_time=1.0, pi_zero=0.5)
    # exact, not rounded to a slider step (the explorer's typed inputs keep them)
    assert d.pd_zero.value == proc["pd_zero"] and d.gain.value == proc["gain"]
    assert d.pi_zero.value == 0.5 and d.t_final == 6.0 and d.model is damped
    assert (d.settling_time.min, d.settling_time.max, d.settling_time.step) == (0.2, 3.0, 0.05)
    # each range contains the degenerate positions
    for pole in np.roots(siso_polynomials(damped.tf)[1]).real:
        assert d.pd_zero.min <= -pole <= d.pd_zero.max
    assert d.pi_zero.min <= 0.0 <= d.pi_zero.max and d.gain.min == 0.0
    u = explorer.default_ranges(undamped)
    assert (u.pd_zero.value, u.pi_zero.value, u.gain.value) == (8.0, 0.5, 4.0)


@pytest.mark.parametrize("version", ["damped", "undamped"])
def test_closed_loop_poles_are_the_roots_written_by_hand(plant, version):
    model = plant.linear(version)
    s = explorer.state_for(model)
    char = _characteristic(plant.params, version == "damped", s.gain, s.pd_zero, s.pi_zero)
    assert _same_roots(s.closed_loop_poles, np.roots(char))
    assert s.stable and s.final_value == pytest.approx(1.0, rel=1e-12)  # the PI pole: T(0) = 1
    # update on the model and on its transfer function give the same state
    again = explorer.update(model.tf, **explorer.default_ranges(model).values())
    assert np.array_equal(again.closed_loop_poles, s.closed_loop_poles)
    assert np.array_equal(again.y, s.y) and np.array_equal(again.locus, s.locus, equal_nan=True)
    # a gain too small to hold the pendulum up: the unstable root written by hand, and the state says so
    weak = explorer.state_for(model, gain=0.5)
    char = _characteristic(plant.params, version == "damped", 0.5, weak.pd_zero, weak.pi_zero)
    assert np.roots(char).real.max() > 0
    assert _same_roots(weak.closed_loop_poles, np.roots(char))
    assert not weak.io_stable and any("unstable" in f for f in weak.flags)


# ------------------------------------------------------------------ (c) the browser explorer


def test_browser_explorer_offers_it_and_its_numbers_are_direct_updates(plant):
    model = plant.linear("damped")
    data = explorer_web.plant_data(model)
    assert data["id"] == f"{KEY}-damped"
    num, den = siso_polynomials(model.tf)
    assert data["num"] == [float(c) for c in num] and data["den"] == [float(c) for c in den]
    assert data["defaults"]["sample_time"] == plant.default_sample_time
    assert f"{KEY}-undamped" in [p["id"] for p in explorer_web.plants_data()]
    ref = explorer_web.reference(data, data["defaults"])
    state = explorer.update(model.tf, **explorer.default_ranges(model).values())
    poles = np.array([complex(*p) for p in ref["closed_loop_poles"]])
    assert _same_roots(poles, state.closed_loop_poles)
    html = explorer_widget.explorer_html(f"{KEY}-damped")
    assert f'data-plant="{KEY}-damped"' in html


def test_live_explorer_switches_between_its_models(plant):
    w = explorer_widget.RootLocusExplorer(f"{KEY}-damped")
    undamped = explorer_web.plant_data(plant.linear("undamped"))
    w.reset(f"{KEY}-undamped")
    assert w.plant_id == f"{KEY}-undamped" and w.plant == undamped
    assert {k: getattr(w, k) for k in explorer_widget.PARAMS} == {
        k: undamped["defaults"][k] for k in explorer_widget.PARAMS}


# ------------------------------------------------------------------ (d) the sampled-data loop


def _discrete_loop_poles(model: LinearModel, gains: tuple[float, float, float], T: float) -> np.ndarray:
    """The sampled loop's poles from python-control: ZOH plant, the discrete PID ``(a z^2 + b z + c)/(z^2 - z)``."""
    a, b, c = pid_coefficients(*gains, T)
    loop = control.tf([a, b, c], [1.0, -1.0, 0.0], T) * control.sample_system(model.tf, T, "zoh")
    return control.poles(control.feedback(loop, 1))


def test_sampled_loop_settles_at_the_closed_loop_dc_gain(plant):
    model = plant.linear("damped")
    s = explorer.state_for(model)
    T = model.sample_time
    assert T == plant.default_sample_time == 0.01
    assert np.max(np.abs(_discrete_loop_poles(model, s.pid_gains, T))) < 1.0
    run = sampled_data_loop(model.tf, PID(*s.pid_gains, sample_time=T), T, t_final=15.0)
    assert run.t[1] - run.t[0] == pytest.approx(T)
    assert run.y[-1] == pytest.approx(s.final_value, abs=1e-4)
    # the same loop with gains instead of a PID object
    assert np.array_equal(sampled_data_loop(model.tf, s.pid_gains, T, t_final=15.0).y, run.y)


def test_sampled_loop_instability_is_detected(plant):
    model = plant.linear("damped")
    s = explorer.state_for(model)
    T = 0.2  # twenty times the default: the same PID no longer holds the pendulum
    radius = np.max(np.abs(_discrete_loop_poles(model, s.pid_gains, T)))
    assert radius > 1.0
    run = sampled_data_loop(model.tf, s.pid_gains, T, t_final=10.0)
    # the output grows like radius^k (after the transient, within a factor of ten)
    k = np.arange(run.t.size)
    late = k > k[-1] // 2
    growth = np.abs(run.y[late]) / radius ** k[late]
    assert np.abs(run.y[-1]) > 1e3 and growth.max() / growth.min() < 10.0


# ------------------------------------------------------------------ (e) a claim about it


def _unstable_pole(plant: CartPendulum) -> float:
    return float(np.roots(siso_polynomials(plant.transfer_function("damped"))[1]).real.max())


def _sampled_final_value(plant: CartPendulum) -> float:
    model = plant.linear("damped")
    gains = explorer.state_for(model).pid_gains
    return float(sampled_data_loop(model.tf, gains, model.sample_time, t_final=15.0).y[-1])


def _claim(plant: CartPendulum, id_: str, published: float, verdict: str, recompute,
           tolerance: Tolerance, cause: str | None = None) -> Claim:
    return Claim(id=f"{CLAIM_PREFIX}.{id_}", source=SOURCE, where="Section 2",
                 quantity=id_.replace("_", " "), published=published, unit="", verdict=verdict,
                 note="made-up numbers of the test bench", recompute=lambda: recompute(plant),
                 tolerance=tolerance, cause=cause)


def test_claims_about_the_plant_evaluate_to_their_verdicts(plant):
    p = plant.params
    by_hand = -p.c / 2 + math.sqrt(p.c ** 2 / 4 + p.g / p.l)  # = 4.33058
    registry = Registry([
        _claim(plant, "unstable_pole", round(by_hand, 4), "reproduced", _unstable_pole,
               Tolerance(abs=5e-5)),
        _claim(plant, "sampled_final_value", 1.0, "reproduced", _sampled_final_value,
               Tolerance(abs=1e-3)),
        # a published value that is wrong, and the book says so
        _claim(plant, "unstable_pole_misprinted", 3.4306, "differs", _unstable_pole,
               Tolerance(abs=5e-5), cause="typo"),
    ])
    results = registry.evaluate(source=SOURCE)
    assert [r.claim.id for r in results] == [f"{CLAIM_PREFIX}.unstable_pole",
                                             f"{CLAIM_PREFIX}.sampled_final_value",
                                             f"{CLAIM_PREFIX}.unstable_pole_misprinted"]
    assert [r.computed_verdict for r in results] == ["reproduced", "reproduced", "differs"]
    assert all(r.agrees for r in results)
    assert results[0].recomputed == pytest.approx(by_hand, rel=1e-12)
    assert results[1].recomputed == pytest.approx(explorer.state_for(plant.linear("damped")).final_value,
                                                  abs=1e-3)


def test_a_wrong_verdict_is_detected(plant):
    wrong = Registry([
        # asserted reproduced, but the number is off
        _claim(plant, "unstable_pole", 4.5306, "reproduced", _unstable_pole, Tolerance(abs=5e-5)),
        # asserted differs, but it is right
        _claim(plant, "sampled_final_value", 1.0, "differs", _sampled_final_value,
               Tolerance(abs=1e-3), cause="arithmetic"),
    ])
    results = wrong.evaluate()
    assert [r.computed_verdict for r in results] == ["differs", "reproduced"]
    assert not any(r.agrees for r in results)


# ------------------------------------------------------------------ nothing under src/ knows it


def test_no_file_under_src_mentions_the_test_plant():
    src = Path(coursekit.__file__).resolve().parent
    assert src.name == "coursekit" and src.parent.name == "src"
    names = (KEY, SOURCE, CLAIM_PREFIX, "CartPendulum", "cart pendulum", "test_third_plant")
    found = []
    for path in src.rglob("*"):
        if path.is_file() and "__pycache__" not in path.parts:
            text = path.read_text(encoding="utf-8", errors="replace").lower()
            found += [f"{path.relative_to(src)}: {n}" for n in names if n.lower() in text]
    assert not found
