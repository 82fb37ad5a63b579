"""The closing sections' study (coursekit.studies.closing_loops) and claims (coursekit.claimsets.closing_loops).

Every number is checked against a computation that does not go through the
package's loop: closed-loop poles from ``control.feedback`` of ``control.sample_system``
with the PID's ``(a, b, c)`` written out here, runs from a difference equation
written out here (the held plant's recursion plus the free motion of the
continuous plant), the held plant's ``z = 1`` value in closed form.
"""

from __future__ import annotations

import dataclasses
import math

import control
import numpy as np
import pytest

from coursekit.claimsets import closing_loops as claimset
from coursekit.claimsets.registry import default_registry
from coursekit.plants import PROPELLER, ROBOT
from coursekit.sources import cintra2021, teles2019
from coursekit.studies import closing_loops as cl
from coursekit.studies.discrete_pid import PROPELLER_PID, THESIS_PID

T_ROBOT = 0.005
T_PROP = 0.02


def _abc(gains: tuple[float, float, float], T: float) -> tuple[float, float, float]:
    kp, ki, kd = gains
    return kp + ki * T / 2 + kd / T, -kp + ki * T / 2 - 2 * kd / T, kd / T


def _closed_loop_poles(G: control.TransferFunction, gains: tuple[float, float, float], T: float) -> np.ndarray:
    a, b, c = _abc(gains, T)
    C = control.tf([a, b, c], [1.0, -1.0, 0.0], T)
    Gd = control.sample_system(G, T, "zoh")
    return np.asarray(control.poles(control.feedback(C * Gd, 1)), dtype=complex)


def _same_poles(ours: np.ndarray, theirs: np.ndarray, tol: float = 1e-6) -> bool:
    ours, theirs = list(np.asarray(ours, dtype=complex)), list(np.asarray(theirs, dtype=complex))
    if len(ours) != len(theirs):
        return False
    for p in ours:
        i = int(np.argmin([abs(p - q) for q in theirs]))
        if abs(p - theirs[i]) > tol * max(1.0, abs(p)):
            return False
        theirs.pop(i)
    return True


def _robot_run(version: str, n: int, tilt0: float, rate0: float) -> np.ndarray:
    """Tilt (rad) of the sampled loop with the thesis's PID, reference 0, from tilt0/rate0 (wheels at rest)."""
    G = ROBOT.transfer_function(version)
    b, a0 = float(G.num[0][0][0]), float(G.den[0][0][2])
    w = math.sqrt(-a0)
    t = np.arange(n) * T_ROBOT
    free = tilt0 * np.cosh(w * t) + rate0 / w * np.sinh(w * t)
    Gd = control.sample_system(G, T_ROBOT, "zoh")
    num, den = np.asarray(Gd.num[0][0], float), np.asarray(Gd.den[0][0], float)
    num, den = num / den[0], den / den[0]
    n1, n0 = (num if num.size == 2 else num[-2:])
    _, d1, d0 = den
    a, bb, c = _abc(THESIS_PID, T_ROBOT)
    y, zs, u, e = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    for k in range(n):
        if k >= 1:
            zs[k] = -d1 * (zs[k - 1]) - d0 * (zs[k - 2] if k >= 2 else 0.0) + n1 * u[k - 1] \
                + n0 * (u[k - 2] if k >= 2 else 0.0)
        y[k] = free[k] + zs[k]
        e[k] = -y[k]
        u[k] = (u[k - 1] if k else 0.0) + a * e[k] + bb * (e[k - 1] if k else 0.0) \
            + c * (e[k - 2] if k >= 2 else 0.0)
    assert abs(b) > 0
    return y


# --------------------------------------------------------------------------- chapter 3
class TestChapter03:
    def test_poles_match_control_feedback(self) -> None:
        d = cl.chapter03()
        for v in cl.ROBOT_VERSIONS:
            theirs = _closed_loop_poles(ROBOT.transfer_function(v), THESIS_PID, T_ROBOT)
            assert _same_poles(d.loops[v].poles, theirs)
            moving = [p for p in theirs if abs(p - 1.0) > 1e-6]
            assert d.loops[v].radius == pytest.approx(max(abs(p) for p in moving), rel=1e-9)
            assert not d.loops[v].stable
        assert d.loops["published"].radius == pytest.approx(1.6278, abs=1e-4)
        assert d.loops["corrected"].radius == pytest.approx(1.0881, abs=1e-4)

    def test_open_loop_growth(self) -> None:
        d = cl.chapter03()
        for v in cl.ROBOT_VERSIONS:
            a0 = float(ROBOT.transfer_function(v).den[0][0][2])
            assert d.open_loop_growth[v] == pytest.approx(math.exp(math.sqrt(-a0) * T_ROBOT), rel=1e-12)
        assert d.open_loop_growth["published"] == pytest.approx(1.049, abs=5e-4)
        assert d.open_loop_growth["corrected"] == pytest.approx(1.033, abs=5e-4)

    def test_release_run_against_a_difference_equation(self) -> None:
        d = cl.chapter03()
        tilt0 = math.radians(cintra2021.FIG43_RELEASE_ANGLE.value)
        for v in cl.ROBOT_VERSIONS:
            run = d.released[v]
            ours = np.radians(run.tilt_deg[:30])
            theirs = _robot_run(v, 30, tilt0, 0.0)
            np.testing.assert_allclose(ours, theirs, rtol=1e-7, atol=1e-12)
            assert run.tilt_deg[0] == pytest.approx(cintra2021.FIG43_RELEASE_ANGLE.value, rel=1e-12)
            past = np.flatnonzero(np.abs(np.degrees(_robot_run(v, run.t.size, tilt0, 0.0))) > 40.0)
            assert run.fall_time == pytest.approx(run.t[past[0]])
        assert d.released["published"].fall_time == pytest.approx(0.020)
        assert d.released["corrected"].fall_time == pytest.approx(0.120)

    def test_uncontrolled_is_the_free_fall(self) -> None:
        d = cl.chapter03()
        for v in cl.ROBOT_VERSIONS:
            a0 = float(ROBOT.transfer_function(v).den[0][0][2])
            run = d.uncontrolled[v]
            expected = cintra2021.FIG43_RELEASE_ANGLE.value * np.cosh(math.sqrt(-a0) * run.t)
            np.testing.assert_allclose(run.tilt_deg, expected, rtol=1e-9)
            assert not run.falls  # 0.3 s is not enough to fall past 40 deg without control
            assert d.released[v].fall_time < 0.3


# --------------------------------------------------------------------------- chapter 4
class TestChapter04:
    def test_proportional_radius_against_roots(self) -> None:
        d = cl.chapter04()
        for v in cl.ROBOT_VERSIONS:
            Gd = control.sample_system(ROBOT.transfer_function(v), T_ROBOT, "zoh")
            num, den = np.asarray(Gd.num[0][0], float), np.asarray(Gd.den[0][0], float)
            for i in (0, 100, 400, 401, 600, d.gains.size - 1):
                K = d.gains[i]
                roots = np.roots(np.polyadd(den, K * num))
                assert d.p_radius[v][i] == pytest.approx(max(abs(roots)), rel=1e-7)
            assert np.all(d.p_radius[v] > 1.0)
            assert d.min_p_radius(v) == pytest.approx(1.0, abs=2e-3)

    def test_den_at_one_in_closed_form(self) -> None:
        d = cl.chapter04()
        for v in cl.ROBOT_VERSIONS:
            a0 = float(ROBOT.transfer_function(v).den[0][0][2])
            expected = 2.0 * (1.0 - math.cosh(math.sqrt(-a0) * T_ROBOT))
            assert d.zoh_den_at_one[v] == pytest.approx(expected, rel=1e-8)
            assert d.zoh_den_at_one[v] < 0.0

    def test_push_run_against_a_difference_equation(self) -> None:
        d = cl.chapter04()
        rate0 = math.radians(cl.PUSH_TILT_RATE_DEG)
        for v in cl.ROBOT_VERSIONS:
            theirs = _robot_run(v, 40, 0.0, rate0)
            np.testing.assert_allclose(np.radians(d.pushed[v].tilt_deg[:40]), theirs, rtol=1e-7, atol=1e-12)
            assert d.pushed[v].falls
        assert d.pushed["published"].fall_time < d.pushed["corrected"].fall_time


# --------------------------------------------------------------------------- chapter 5
class TestChapter05:
    def test_programme(self) -> None:
        steps = cl.setpoint_programme(2.0, 1.0)
        ramps = cl.setpoint_programme(2.0, 1.0, ramp_rate=10.0)
        t = np.array([0.0, 0.05, 0.1, 1.9, 2.0, 2.05, 2.2, 4.0, 4.05])
        np.testing.assert_allclose(steps(t), [1, 1, 1, 1, 0, 0, 0, 1, 1])
        np.testing.assert_allclose(ramps(t), [0, 0.5, 1, 1, 1, 0.5, 0, 0, 0.5], atol=1e-9)

    def test_runs(self) -> None:
        d = cl.chapter05()
        assert d.ramp_rate == pytest.approx(10.0)  # 0.05 deg per 5 ms (Apêndice XI)
        period = cintra2021.FIG45_SETPOINT_PERIOD.value
        for v in cl.ROBOT_VERSIONS:
            assert d.steps[v].falls and d.steps[v].fall_time < period
            assert d.ramps[v].fall_time > d.steps[v].fall_time  # a ramp only delays the fall
            assert d.loops[v].metrics.settling_time == math.inf
        assert d.continuous.stable and d.continuous.y[0] == pytest.approx(2.9, abs=0.1)


# --------------------------------------------------------------------------- chapters 11 and 12
def _step_samples(G: control.TransferFunction, gains: tuple[float, float, float], n: int) -> np.ndarray:
    a, b, c = _abc(gains, T_PROP)
    C = control.tf([a, b, c], [1.0, -1.0, 0.0], T_PROP)
    closed = control.feedback(C * control.sample_system(G, T_PROP, "zoh"), 1)
    t = np.arange(n) * T_PROP
    return np.asarray(control.forced_response(closed, T=t, U=np.ones_like(t)).outputs, float).reshape(-1)


class TestPropeller:
    def test_sample_time_is_the_plants_default(self) -> None:
        assert cl.PROPELLER_SAMPLE_TIME == PROPELLER.default_sample_time == T_PROP

    def test_chapter09_against_control(self) -> None:
        d = cl.chapter09()
        assert d.reference_deg == teles2019.SECTION_3_3_REFERENCE.value
        for v in cl.PROPELLER_VERSIONS:
            G = PROPELLER.transfer_function(v)
            st = d.loops[v].study
            assert _same_poles(st.poles, _closed_loop_poles(G, PROPELLER_PID, T_PROP))
            assert st.stable and st.radius < 1.0
            y = _step_samples(G, PROPELLER_PID, st.response.t.size)
            np.testing.assert_allclose(st.response.y, y, rtol=1e-6, atol=1e-9)
            assert st.metrics.overshoot_pct == pytest.approx(100 * (y.max() - 1.0), rel=1e-6)
            outside = np.flatnonzero(np.abs(y - 1.0) > 0.02)
            t_out = st.response.t[outside[-1]]
            assert t_out <= st.metrics.settling_time <= t_out + T_PROP
        assert d.loops["printed"].study.metrics.overshoot_pct == pytest.approx(3.46, abs=0.01)
        assert d.loops["identified"].study.metrics.overshoot_pct == pytest.approx(4.51, abs=0.01)
        assert d.loops["printed"].study.metrics.settling_time == pytest.approx(3.72, abs=0.01)
        assert d.loops["identified"].study.metrics.settling_time == pytest.approx(4.74, abs=0.01)
        assert d.loops["printed"].meets and not d.loops["identified"].meets

    def test_chapter10_pi(self) -> None:
        d = cl.chapter10()
        assert cl.REPORT_ZN_PI_GAINS == (*teles2019.SECTION_3_3_PI.value, 0.0)
        for v in cl.PROPELLER_VERSIONS:
            G = PROPELLER.transfer_function(v)
            loop = d.loops[("zn-pi", v)]
            assert _same_poles(loop.study.poles, _closed_loop_poles(G, cl.REPORT_ZN_PI_GAINS, T_PROP))
            y = _step_samples(G, cl.REPORT_ZN_PI_GAINS, loop.study.response.t.size)
            n = max(1, int(0.05 * y.size))
            assert loop.final_value == pytest.approx(float(np.mean(y[-n:])), abs=1e-6)
            assert loop.final_value == pytest.approx(1.0, abs=0.005)
            assert loop.study.metrics.overshoot_pct == pytest.approx(0.0, abs=1e-9)
            assert loop.study.metrics.settling_time == pytest.approx(348.6, abs=1.0)
            assert d.loops[("pp-pid", v)].study.metrics == cl.chapter09().loops[v].study.metrics


# --------------------------------------------------------------------------- validation
class TestValidation:
    def test_bad_version(self) -> None:
        with pytest.raises(ValueError, match="version"):
            cl.tilt_run("nope", "x", 0.1)

    def test_bad_programme(self) -> None:
        with pytest.raises(ValueError, match="period"):
            cl.setpoint_programme(period=0.0)
        with pytest.raises(ValueError, match="ramp_rate"):
            cl.setpoint_programme(ramp_rate=-1.0)

    def test_bad_sweep(self) -> None:
        with pytest.raises(ValueError, match="n_gains"):
            cl.chapter04(n_gains=1)

    def test_bad_t_final(self) -> None:
        with pytest.raises(ValueError, match="t_final"):
            cl.tilt_run("published", "x", -1.0)


# --------------------------------------------------------------------------- the claims
@pytest.fixture(scope="module")
def results() -> dict:
    return {c.id: c.evaluate() for c in claimset.claims()}


class TestClaims:
    def test_registered_after_discrete_loop(self) -> None:
        from coursekit.claimsets import MODULES, closing_loops, discrete_loop
        assert MODULES.index(closing_loops) == MODULES.index(discrete_loop) + 1
        ids = {c.id for c in default_registry()}
        assert {c.id for c in claimset.claims()} <= ids

    def test_ids_and_verdicts(self, results) -> None:
        assert all(r.agrees for r in results.values())
        assert all(cid.startswith(("twip.closing.", "prop.closing.")) for cid in results)
        assert len(results) == 21
        verdicts = {cid: r.computed_verdict for cid, r in results.items()}
        assert verdicts["twip.closing.04.p_sampled.published"] == "reproduced"
        assert verdicts["twip.closing.03.fig43_release.corrected"] == "differs"
        assert verdicts["prop.closing.09.fig14.meets.identified"] == "differs"
        assert verdicts["prop.closing.10.fig13.final_value.identified"] == "reproduced"

    def test_no_duplicate_of_existing_claims(self) -> None:
        others = [c for c in default_registry() if not c.id.startswith(("twip.closing.", "prop.closing."))]
        ours = claimset.claims()
        keys = {(c.where, c.quantity) for c in others}
        assert not [c.id for c in ours if (c.where, c.quantity) in keys]

    @pytest.mark.parametrize("cid", ["prop.closing.09.fig14.overshoot.identified",
                                     "prop.closing.09.fig14.settling.printed",
                                     "prop.closing.10.fig13.settling.printed"])
    def test_verdict_flips_with_the_published_number(self, results, cid: str) -> None:
        r = results[cid]
        assert r.computed_verdict == "differs"
        flipped = dataclasses.replace(r.claim, published=float(r.recomputed), verdict="reproduced", cause=None)
        assert flipped.evaluate().computed_verdict == "reproduced"

    def test_bool_and_final_value_claims_flip(self, results) -> None:
        for cid, new in (("twip.closing.04.p_sampled.corrected", False),
                         ("prop.closing.10.fig13.final_value.printed", 0.5),
                         ("prop.closing.09.fig14.meets.identified", False)):
            c = results[cid].claim
            before = results[cid].computed_verdict
            after = dataclasses.replace(c, published=new, verdict="differs" if before == "reproduced"
                                        else "reproduced", cause="method" if before == "reproduced" else None)
            assert after.evaluate().computed_verdict != before

    def test_numbers_in_the_notes_are_the_computed_ones(self) -> None:
        d3, d9 = cl.chapter03(), cl.chapter09()
        assert "1.63" in claimset._WHY["published"][1] and f"{d3.loops['published'].radius:.2f}" == "1.63"
        assert "1.09" in claimset._WHY["corrected"][1] and f"{d3.loops['corrected'].radius:.2f}" == "1.09"
        for v in cl.ROBOT_VERSIONS:
            assert f"{d3.open_loop_growth[v]:.3f}" in claimset._LEFT_ALONE[v]
        notes = {c.id: c.note for c in claimset.claims()}
        for v in cl.PROPELLER_VERSIONS:
            m = d9.loops[v].study.metrics
            assert f"{m.overshoot_pct:.2f} %" in notes[f"prop.closing.09.fig14.overshoot.{v}"]
            assert f"{m.settling_time:.2f} s" in notes[f"prop.closing.09.fig14.settling.{v}"]


def test_poles_text() -> None:
    assert cl.poles_text([0.5 - 0.2j, 1e-9, 0.5 + 0.2j, -1.25]) == "-1.2500, 0.5000 ± 0.2000j, 0.0000"
    assert cl.poles_text(cl.chapter03().loops["published"].poles, 3) == "1.628, 1.000, 0.961 ± 0.046j"
    with pytest.raises(ValueError, match="digits"):
        cl.poles_text([1.0], digits=-1)


def test_published_figures() -> None:
    f43, f14 = cl.FIGURES["fig43"], cl.FIGURES["figure14"]
    assert f43.numbers["release_angle_deg"] == cintra2021.FIG43_RELEASE_ANGLE.value
    assert f14.numbers == {"overshoot_pct": teles2019.SECTION_4_3_OVERSHOOT.value,
                           "settling_time": teles2019.SECTION_4_3_SETTLING_TIME.value,
                           "reference_deg": teles2019.SECTION_3_3_REFERENCE.value}
    assert f"{teles2019.SECTION_4_3_OVERSHOOT.value:g} %" in f14.description
    assert f14.summary().startswith("**The report's Figure 14** (Section 4.3).")
    assert "cannot be recomputed" in f43.summary() and "cannot be recomputed" not in f14.summary()
    assert all(not cl.FIGURES[k].recoverable and cl.FIGURES[k].why for k in ("fig43", "fig44", "fig45", "fig46"))


# ---------------------------------------------------------------- chapter 3's sampled-loop primer
def test_growth_per_sample_is_the_zoh_plants_pole():
    import math

    import control

    from coursekit.plants import ROBOT
    from coursekit.studies.sampling import growth_per_sample, held_samples

    G = ROBOT.transfer_function("corrected")
    p = float(max(control.poles(G).real))
    zoh = max(abs(control.poles(control.sample_system(G, 0.005, "zoh"))))
    assert growth_per_sample(p, 0.005) == pytest.approx(zoh, rel=1e-12)
    assert growth_per_sample(-p, 0.005) < 1 < growth_per_sample(p, 0.005)
    t, y = held_samples(p, 0.05, 0.5)
    assert len(t) == 11 and t[-1] == pytest.approx(0.5)
    assert y == pytest.approx([math.exp(p * tk) for tk in t], rel=1e-12)


@pytest.mark.parametrize("call, name", [
    (lambda f: f.growth_per_sample(6.5, 0.0), "sample_time"),
    (lambda f: f.growth_per_sample(float("nan"), 0.005), "pole"),
    (lambda f: f.held_samples(6.5, 0.05, 0.01), "t_end"),
    (lambda f: f.held_samples(6.5, -0.05, 1.0), "sample_time"),
])
def test_the_primer_refuses_bad_input(call, name):
    from coursekit.studies import sampling as f

    with pytest.raises(ValueError, match=name):
        call(f)


def test_the_primer_figure_shows_the_growth_per_sample():
    import matplotlib

    matplotlib.use("Agg")
    from coursekit.views.figures.closing_loops import hold_primer_figure

    fig = hold_primer_figure(6.49, 0.05, 0.5)
    assert "z = e^(pT) = 1.383" in fig.axes[0].get_title()
