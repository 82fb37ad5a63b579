"""coursekit.design.explorer: every slider position gives a valid state; the numbers match python-control and coursekit.metrics."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

from coursekit import metrics
from coursekit.sources import cintra2021 as cintra
from coursekit.design import explorer, specs
from coursekit.design import rootlocus as rl
from coursekit.design.explorer_locus import in_region, requirement_region
from coursekit.plants import PROPELLER as PROPELLER_PLANT
from coursekit.plants import ROBOT
from coursekit.numerics import siso_polynomials

TWIP, TWIP_CORRECTED, PROPELLER = ROBOT.linear("published"), ROBOT.linear("corrected"), \
    PROPELLER_PLANT.linear("printed")
MODELS = (TWIP, TWIP_CORRECTED, PROPELLER)
IDS = [m.label for m in MODELS]


@pytest.fixture(scope="module")
def plants():
    """Each explorer model's transfer function, by model."""
    return {m: m.tf for m in MODELS}


def _close_as_sets(a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    """Every root of ``a`` has one of ``b`` within ``tol`` (relative to max(1, |root|)) and vice versa."""
    fa, fb = a[np.isfinite(a)], b[np.isfinite(b)]
    if fa.size != fb.size:
        return False
    for x, y in ((fa, fb), (fb, fa)):
        for r in x:
            if np.min(np.abs(y - r)) > tol * max(1.0, abs(r)):
                return False
    return True


# ------------------------------------------------------------------ plants and ranges


def test_models_are_the_plants_explorer_models(plants):
    assert explorer.models()[:3] == list(MODELS)
    assert [m.label for m in MODELS] == ["cintra2021 Eq. (64) (published)", "cintra2021 corrected",
                                         "teles2019 G(s) as printed"]
    for G in plants.values():
        assert G.issiso()
    assert np.allclose(siso_polynomials(plants[TWIP])[0], [-0.84006398, 0.0], atol=1e-6)
    assert np.allclose(siso_polynomials(plants[PROPELLER])[1], [1.0, 0.632, 9.998])


def test_defaults_follow_the_model_preset():
    for m in MODELS:
        d = explorer.default_ranges(m)
        p = m.preset
        assert d.model is m and d.model.label == m.label and d.source == p.source
        assert d.t_final == p.t_final
        assert (d.overshoot_pct.min, d.overshoot_pct.max, d.overshoot_pct.step) == p.overshoot_range
        assert (d.settling_time.min, d.settling_time.max, d.settling_time.step) == p.settling_range
        assert (d.overshoot_pct.value, d.settling_time.value) == (p.overshoot_pct, p.settling_time)
        if p.start is not None:
            assert [d.pd_zero.value, d.pi_zero.value, d.gain.value] == [
                round(p.start[k], 4) for k in ("pd_zero", "pi_zero", "gain")]
        assert explorer.default_ranges(m) is d  # built once per model


def test_defaults_start_at_the_thesis_design():
    d = explorer.default_ranges(TWIP)
    assert d.pd_zero.value == cintra.EQ74_PD_ZERO.value
    assert d.pi_zero.value == cintra.EQ80_PI_ZERO.value
    assert d.gain.value == cintra.EQ82_PID_GAIN.value
    assert d.overshoot_pct.value == 10.0 and d.settling_time.value == 0.5


@pytest.mark.parametrize("name", MODELS, ids=IDS)
def test_default_ranges_contain_the_degenerate_positions(name, plants):
    d = explorer.default_ranges(name)
    poles = np.roots(siso_polynomials(plants[name])[1])
    for p in poles[np.abs(poles.imag) < 1e-12]:
        assert d.pd_zero.min <= -p.real <= d.pd_zero.max  # a PD zero on a real plant pole
    assert d.pd_zero.min <= 0.0 <= d.pd_zero.max
    assert d.pi_zero.min <= 0.0 <= d.pi_zero.max
    assert d.gain.min == 0.0
    for rng in (d.pd_zero, d.pi_zero, d.gain, d.overshoot_pct, d.settling_time):
        assert rng.min <= rng.value <= rng.max


def test_corrected_plant_starts_at_the_procedure_redone(plants):
    d = explorer.default_ranges(TWIP_CORRECTED)
    again = explorer.thesis_procedure(plants[TWIP_CORRECTED], overshoot_pct=10.0, settling_time=0.5,
                                      pi_zero=0.1)
    assert d.pd_zero.value == pytest.approx(again["pd_zero"], abs=1e-4)
    assert d.gain.value == pytest.approx(again["gain"], abs=1e-4)


def test_propeller_default_reproduces_the_reported_numbers():
    s = explorer.state_for(PROPELLER)
    assert s.stable
    assert s.overshoot_pct_final == pytest.approx(5.7, abs=0.1)
    assert s.settling_time_final == pytest.approx(2.98, abs=0.05)


def test_thesis_procedure_reproduces_section_53(plants):
    d = explorer.thesis_procedure(plants[TWIP], overshoot_pct=10.0, settling_time=0.5, pi_zero=0.1)
    assert d["pd_zero"] == pytest.approx(5.3277, abs=1e-4)
    assert d["gain"] == pytest.approx(1.7924, abs=1e-4)


# ------------------------------------------------------------------ every slider position


def _grid(G: control.TransferFunction) -> list[dict[str, float]]:
    num, den = siso_polynomials(G)
    poles = np.roots(den)
    real = [float(-p.real) for p in poles if abs(p.imag) < 1e-12]
    singular = [float(-den[0] / num[0])] if num.size == den.size else []
    zeros = [0.0, 5.3277, 8.0, -3.0, *real]  # 8.0: right under the design pole -8 +- j10.9
    gains = [0.0, 1e-9, 1.7924, 1e4, -2.0, *singular]
    out = []
    for z in zeros:
        for zi in (0.0, 0.1, z):
            for k in gains:
                out.append({"pd_zero": z, "pi_zero": zi, "gain": k})
    return out


@pytest.mark.parametrize("name", MODELS, ids=IDS)
def test_every_slider_position_gives_a_state(name, plants):
    G = plants[name]
    for kw in _grid(G):
        s = explorer.update(G, overshoot_pct=10.0, settling_time=0.5, t_final=2.0, n_gains=40,
                            n_samples=101, **kw)
        assert isinstance(s, explorer.ExplorerState)
        assert s.locus.shape == (s.locus_gains.size, 3)
        assert np.all(np.isfinite(s.locus) | np.isinf(s.locus.real))  # finite, or a pole at infinity
        assert s.t.shape == s.y.shape == (101,)
        for x in (s.overshoot_pct_measured, s.settling_time_measured, s.steady_state_error,
                  s.final_value, s.angle_deficiency_deg, s.overshoot_pct_final, s.settling_time_final):
            assert isinstance(x, float)
        if s.io_stable:
            assert np.all(np.isfinite(s.y))
            assert math.isfinite(s.overshoot_pct_measured) and math.isfinite(s.final_value)
        else:
            assert math.isnan(s.overshoot_pct_measured) and math.isinf(s.settling_time_measured)
            assert any("unstable" in f or "improper" in f for f in s.flags)
        assert isinstance(s.summary(), str)


def test_degenerate_positions_are_flagged(plants):
    G = plants[TWIP]
    base = {"overshoot_pct": 10.0, "settling_time": 0.5, "t_final": 2.0}
    num, den = siso_polynomials(G)
    a = float(-den[-1])
    # a PD zero on the plant's unstable pole: the step response looks stable, the loop is not
    s = explorer.update(G, pd_zero=-math.sqrt(a), pi_zero=0.1, gain=1.0, **base)
    assert s.io_stable and not s.stable
    assert np.any(np.isclose(s.hidden_poles, math.sqrt(a)))
    assert any("unstable" in f for f in s.flags)
    # the thesis's own loop: the PI pole cancels the plant zero at s = 0 (marginal hidden pole)
    s = explorer.update(G, pd_zero=5.3277, pi_zero=0.1, gain=1.7924, **base)
    assert s.io_stable and not s.stable and np.any(s.hidden_poles == 0)
    assert any("marginal" in f for f in s.flags)
    # gain 0: no feedback, output 0
    s = explorer.update(G, pd_zero=5.3277, pi_zero=0.1, gain=0.0, **base)
    assert np.all(s.y == 0) and any("K = 0" in f for f in s.flags)
    # the gain where the leading coefficient vanishes: improper, no response
    b = -float(num[0])
    s = explorer.update(G, pd_zero=5.3277, pi_zero=0.1, gain=1.0 / b, **base)
    assert np.all(np.isnan(s.y)) and any("improper" in f for f in s.flags)
    # an unstable loop (a gain below 1/b)
    s = explorer.update(G, pd_zero=5.3277, pi_zero=0.1, gain=0.5, **base)
    assert not s.io_stable and max(s.closed_loop_poles.real) > 0


def test_design_pole_on_an_open_loop_pole_gives_nan_deficiency():
    pole = complex(specs.design_pole(10.0, 0.5))
    G = control.tf([1.0], np.poly([pole, pole.conjugate()]).real)
    s = explorer.update(G, pd_zero=1.0, pi_zero=0.1, gain=1.0, overshoot_pct=10.0, settling_time=0.5)
    assert math.isnan(s.angle_deficiency_deg)
    assert any("angle deficiency undefined" in f for f in s.flags)


def test_unstable_response_overflow_never_raises(plants):
    G = plants[TWIP]
    s = explorer.update(G, pd_zero=5.3277, pi_zero=0.1, gain=0.5, overshoot_pct=10.0,
                        settling_time=0.5, t_final=200.0)
    assert not s.io_stable
    assert any("overflow" in f for f in s.flags)


# ------------------------------------------------------------------ programmer errors


@pytest.mark.parametrize("param", ["pd_zero", "pi_zero", "gain", "overshoot_pct", "settling_time",
                                   "t_final"])
def test_nan_raises_naming_the_parameter(param, plants):
    kw = {"pd_zero": 5.3277, "pi_zero": 0.1, "gain": 1.7924, "overshoot_pct": 10.0,
          "settling_time": 0.5, "t_final": 1.0, param: float("nan")}
    with pytest.raises(ValueError, match=param):
        explorer.update(plants[TWIP], **kw)


def test_bad_inputs_raise(plants):
    G = plants[TWIP]
    kw = {"pd_zero": 5.3277, "pi_zero": 0.1, "gain": 1.7924, "overshoot_pct": 10.0, "settling_time": 0.5}
    mimo = control.ss(np.eye(2), np.eye(2), np.eye(2), np.zeros((2, 2)))
    with pytest.raises(ValueError, match="plant"):
        explorer.update(mimo, **kw)
    with pytest.raises(ValueError, match="plant"):
        explorer.update("G", **kw)
    with pytest.raises(ValueError, match="gain_sign"):
        explorer.update(G, gain_sign=0, **kw)
    with pytest.raises(ValueError, match="settling_time"):
        explorer.update(G, **{**kw, "settling_time": 0.0})
    with pytest.raises(ValueError, match="overshoot_pct"):
        explorer.update(G, **{**kw, "overshoot_pct": 0.0})
    with pytest.raises(ValueError, match="pd_zero"):
        explorer.update(G, **{**kw, "pd_zero": math.inf})
    with pytest.raises(ValueError, match="model"):
        explorer.default_ranges("cintra2021 corrected")  # a name is not a model
    with pytest.raises(ValueError, match="model"):
        explorer.default_ranges(ROBOT.linear("sign-corrected"))  # a model without a preset
    with pytest.raises(ValueError, match="model"):
        explorer.state_for([TWIP])


# ------------------------------------------------------------------ agreement with python-control


@pytest.mark.parametrize("name", MODELS, ids=IDS)
@pytest.mark.parametrize("gain_sign", [1, -1])
@pytest.mark.parametrize("zeros", [(5.3277, 0.1), (0.0, 0.1), (2.0, 2.0), (-3.0, 0.5)])
def test_locus_equals_root_locus_map(name, gain_sign, zeros, plants):
    G = plants[name]
    s = explorer.update(G, pd_zero=zeros[0], pi_zero=zeros[1], gain=gain_sign * 1.5,
                        overshoot_pct=10.0, settling_time=0.5, gain_sign=gain_sign)
    assert s.locus_gains[0] == 0.0 and np.all(np.sign(s.locus_gains[1:]) == gain_sign)
    ref = control.root_locus_map(control.tf(s.loop_num, s.loop_den), s.locus_gains).loci
    assert ref.shape == s.locus.shape
    for mine, theirs in zip(s.locus, ref):
        assert _close_as_sets(mine, theirs, 1e-6)
    # and the loop is the controller times the plant, as python-control builds it
    L_num, L_den = control.tfdata(rl.pid_from_zeros(zeros[0], zeros[1], 1.0) * G)
    assert np.allclose(np.polymul(L_num[0][0], [1.0]), s.loop_num)
    assert np.allclose(L_den[0][0], s.loop_den)
    # a LinearModel gives the same state as its transfer function
    same = explorer.update(name, pd_zero=zeros[0], pi_zero=zeros[1], gain=gain_sign * 1.5,
                           overshoot_pct=10.0, settling_time=0.5, gain_sign=gain_sign)
    assert np.array_equal(same.locus, s.locus, equal_nan=True) and np.array_equal(same.y, s.y)


def test_closed_loop_poles_and_response_match_python_control(plants):
    G = plants[TWIP]
    s = explorer.update(G, pd_zero=5.3277, pi_zero=0.1, gain=1.7924, overshoot_pct=10.0,
                        settling_time=0.5, t_final=2.0)
    C = rl.pid(*rl.pid_gains(5.3277, 0.1, 1.7924))
    T = rl.closed_loop(G, C)  # cancels the common factor s, as explorer does
    assert _close_as_sets(np.roots(s.cl_den), control.poles(T), 1e-8)
    assert _close_as_sets(s.closed_loop_poles[np.abs(s.closed_loop_poles) > 1e-9], control.poles(T), 1e-8)
    y_ref = np.squeeze(control.step_response(T, s.t).outputs)
    assert np.max(np.abs(s.y - y_ref)) < 1e-9
    assert s.final_value == pytest.approx(float(control.dcgain(T)), rel=1e-12)


@pytest.mark.parametrize("name", MODELS, ids=IDS)
def test_step_response_matches_python_control(name, plants):
    s = explorer.state_for(name)
    T = control.tf(s.cl_num, s.cl_den)
    y_ref = np.squeeze(control.step_response(T, s.t).outputs)
    assert np.max(np.abs(s.y - y_ref)) < 1e-8 * max(1.0, np.max(np.abs(y_ref)))


@pytest.mark.parametrize("name", MODELS, ids=IDS)
def test_metrics_equal_coursekit_metrics(name):
    s = explorer.state_for(name)
    m = metrics.step_metrics(s.t, s.y, 1.0)
    assert s.overshoot_pct_measured == m.overshoot_pct
    assert s.settling_time_measured == m.settling_time
    assert s.steady_state_error == m.steady_state_error
    assert s.overshoot_pct_final == metrics.overshoot_pct(s.t, s.y, s.final_value)
    assert s.settling_time_final == metrics.settling_time(s.t, s.y, s.final_value)


def test_thesis_loop_numbers_match_the_thesis():
    s = explorer.state_for(TWIP)
    assert s.y[0] == pytest.approx(cintra.EQ89_CLOSED_LOOP.value[0], abs=1e-3)
    assert s.overshoot_pct_measured == pytest.approx(197.7, abs=0.1)
    assert s.steady_state_error_exact == pytest.approx(0.9913, abs=1e-4)
    assert s.settling_time_final == pytest.approx(1.19, abs=0.01)
    assert s.angle_deficiency_deg == pytest.approx(0.34, abs=0.01)
    assert s.rules_sign == -1 == rl.rule_sign(TWIP.tf)
    assert s.pid_gains == pytest.approx((9.7289, 0.9549, 1.7924), abs=1e-3)


def test_requirement_region():
    zeta, sigma = requirement_region(10.0, 0.5)
    assert sigma == pytest.approx(-8.0)
    pd = specs.design_pole(10.0, 0.5)
    inside = in_region(np.array([pd, pd.conjugate(), pd - 1.0, -20.0 + 0j]), zeta, sigma)
    outside = in_region(np.array([pd + 0.5, pd + 2j, 1.0 + 0j, np.inf + 0j]), zeta, sigma)
    assert inside.all() and not outside.any()


def test_the_overshoot_is_not_a_percentage_of_the_reference_when_the_response_returns_to_zero():
    """The thesis's design on the published robot: the plant's zero at s = 0 takes the tilt back to
    T(0) = 0.0087, so "198 %" against the reference means nothing: the summary gives the peak, as the
    browser explorer's status line does; a response that settles on its reference keeps its percentage."""
    G = explorer.models()[0].tf
    state = explorer.update(G, pd_zero=cintra.EQ74_PD_ZERO.value, pi_zero=0.1, gain=cintra.EQ82_PID_GAIN.value,
                            overshoot_pct=10.0, settling_time=0.5, t_final=2.0)
    assert abs(state.final_value) < explorer.FINAL_NEAR_ZERO
    text = state.overshoot_text()
    assert text.startswith("returns to 0: OS not defined, peak ") and "%" not in text
    assert float(text.rsplit(" ", 1)[1]) == pytest.approx(float(np.max(np.abs(state.y))), rel=1e-3)
    assert text in state.summary()
    prop = explorer.update(explorer.models()[2].tf, pd_zero=11.8 / 2, pi_zero=17.0 / 11.8, gain=2.0,
                           overshoot_pct=10.0, settling_time=4.0, t_final=6.0)
    assert abs(prop.final_value) >= explorer.FINAL_NEAR_ZERO and math.isfinite(prop.overshoot_pct_measured)
    assert prop.overshoot_text().startswith("OS ") and prop.overshoot_text().endswith("%")
