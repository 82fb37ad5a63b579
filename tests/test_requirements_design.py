"""Chapter 5's worked design from requirements (coursekit.studies.requirements_design)."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

from coursekit.claimsets import course_requirements as cr
from coursekit.design import rootlocus as rl
from coursekit.design import specs
from coursekit.exercises import ch05
from coursekit.models import formulas
from coursekit.studies import requirements_design as rd
from coursekit.views.figures.requirements_design import locus_branches, worked_design_figure


@pytest.fixture(scope="module")
def d() -> rd.WorkedDesign:
    return rd.worked_design()


def test_the_design_puts_both_poles_of_the_tilt_loop_on_the_design_pole(d):
    Pd = specs.design_pole(5.0, 1.0)
    assert d.design_pole == pytest.approx(Pd)
    assert d.gain < 0 and d.rules_sign == +1
    visible = d.poles[np.abs(d.poles) > 1e-9]
    assert sorted(visible, key=lambda p: p.imag) == pytest.approx([Pd.conjugate(), Pd], abs=1e-6)
    assert abs(d.hidden_pole) < 1e-9
    # the angle condition holds at P_d with the two zeros and the 180 deg rule
    L = d.plant * control.tf([1.0, 2 * d.zero, d.zero**2], [1.0, 0.0])
    assert rl.on_locus(L, Pd, gain_sign=+1, tol_deg=1e-6)
    assert rl.locus_gain(L, Pd) == pytest.approx(d.gain, rel=1e-9)      # signed: K < 0


def test_gains_and_characteristic_polynomial_agree(d):
    kp, ki, kd = d.gains
    assert (kp, ki, kd) == pytest.approx((2 * d.gain * d.zero, d.gain * d.zero**2, d.gain))
    char = np.array([1 + d.b * kd, d.b * kp, d.b * ki - d.a])
    assert np.all(char > 0)                                  # the negative gain keeps all three positive
    assert char / char[0] == pytest.approx([1.0, -2 * d.design_pole.real, abs(d.design_pole) ** 2], rel=1e-9)


def test_step_metrics_match_step_info_and_the_closed_forms(d):
    assert d.feedthrough == pytest.approx(d.b * d.gains[2] / (1 + d.b * d.gains[2]), abs=1e-6)
    L0 = d.dc_loop_gain
    assert d.final_value == pytest.approx(L0 / (1 + L0), rel=1e-9)
    assert d.final_value > 1.5 and d.steady_state_error < -0.5      # requirement 3 fails
    info = cr.step_info_metrics()
    assert d.overshoot_final_pct == pytest.approx(info["overshoot"], abs=0.01)
    assert d.overshoot_final_pct > 5.0                              # requirement 1 fails, narrowly
    assert d.settling_final == pytest.approx(info["settling"], abs=1e-3)
    assert d.settling_final < 1.0                                   # requirement 2 met


def test_the_sampled_loop_is_stable_as_seen_from_the_tilt(d):
    assert d.sampled_radius == pytest.approx(max(abs(p) for p in cr.sampled_poles_scipy() if abs(p - 1) > 1e-6),
                                             abs=1e-6)
    assert d.sampled_radius < 1.0
    assert np.min(np.abs(d.sampled_poles - 1.0)) < 1e-6             # the hidden pole at z = 1
    fast = float(np.min(d.sampled_poles.real))
    assert fast < 0 and fast == pytest.approx(-d.b * d.gains[2], abs=0.03)
    by_hand = cr.sampled_metrics_by_hand()
    assert by_hand["overshoot"] == pytest.approx(d.sampled_overshoot_final_pct, abs=0.01)
    assert by_hand["final"] == pytest.approx(d.sampled_final_value, rel=1e-4)


def test_noise_gain_and_integral_gain_needed(d):
    h = d.requirements.sample_time
    kp, ki, kd = d.gains
    assert d.noise_gain == pytest.approx(abs(kp + 2 * kd / h), rel=1e-9)   # the Tustin integral is 0 at z = -1
    assert d.noise_gain < d.thesis_noise_gain
    ki2 = rd.steady_state_error_needs()
    assert ki2 == pytest.approx(cr.ki_for_error(), rel=1e-6)
    assert ki2 > 10 * abs(ki)


def test_the_thesis_sign_does_not_survive_the_hold():
    """With K > 0 the continuous loop needs |b K_d| > 1, which puts the fast sampled pole outside."""
    from coursekit.plants import ROBOT
    from coursekit.sources import cintra2021

    G = ROBOT.linear("published").tf
    gains = tuple(cintra2021.EQS86_88_PID_GAINS.value)
    zp = control.poles(control.feedback(rd.discrete_pid(gains, 0.005) * control.sample_system(G, 0.005), 1))
    assert max(abs(zp)) > 1.0


def test_claims_formula_and_exercise(d):
    results = [c.evaluate() for c in cr.claims()]
    assert results and all(r.agrees for r in results), [(r.claim.id, r.error) for r in results if not r.agrees]
    assert all(c.id.startswith("course.ch5.req.") for c in cr.claims())
    assert formulas.agrees("double_zero_location")
    theta = math.radians(d.angle_needed)
    sigma, omega = -d.design_pole.real, d.design_pole.imag
    assert d.zero == pytest.approx(sigma + omega / math.tan(theta / 2), rel=1e-12)
    ex = next(e for e in ch05.EXERCISES if e.id == "ch5.ex3")
    answer = ex.answer()
    assert answer == pytest.approx(rd.design_for(rd.Requirements(2.0, 1.0, 0.0, 0.005)).zero)
    wrong = ex.mistakes()
    assert len(wrong) >= 3
    assert all(not math.isclose(v, answer, rel_tol=ex.rel_tol) for v in wrong.values())


def test_a_tighter_overshoot_meets_the_overshoot():
    tight = rd.design_for(rd.Requirements(2.0, 1.0, 0.0, 0.005))
    assert tight.overshoot_final_pct < 5.0 and tight.settling_final < 1.0


def test_the_figure_draws_the_locus_and_both_steps(d):
    import matplotlib

    matplotlib.use("Agg")
    fig = worked_design_figure(d)
    left, right = fig.axes
    gains, loci = locus_branches(d)
    assert gains[0] == 0 and gains[-1] == pytest.approx(4 * d.gain)
    # at K the locus passes through the design pole
    k = np.argmin(np.abs(gains - d.gain))
    assert np.min(np.abs(loci[k] - d.design_pole)) < 0.2
    labels = [ln.get_label() for ln in right.get_lines()]
    assert "continuous" in labels and any(lab.startswith("sampled") for lab in labels)
    for ax in fig.axes:
        for text in [ax.title, ax.xaxis.label, ax.yaxis.label]:
            assert text.get_fontsize() >= 9
    import matplotlib.pyplot as plt

    plt.close(fig)


@pytest.mark.parametrize("bad", [
    dict(overshoot_pct=0.0), dict(overshoot_pct=100.0), dict(settling_time=0.0),
    dict(steady_state_error=-0.1), dict(sample_time=0.0), dict(overshoot_pct=float("nan")),
])
def test_bad_requirements_raise_naming_the_parameter(bad):
    kw = dict(overshoot_pct=5.0, settling_time=1.0, steady_state_error=0.0, sample_time=0.005) | bad
    name = next(iter(bad))
    with pytest.raises(ValueError, match=name.split("_")[0]):
        rd.Requirements(**kw)


def test_bad_arguments_raise():
    with pytest.raises(ValueError, match="requirements"):
        rd.design_for((5.0, 1.0))            # type: ignore[arg-type]
    with pytest.raises(ValueError, match="error"):
        rd.steady_state_error_needs(error=0.0)
    with pytest.raises(ValueError, match="t_final"):
        rd.design_for(rd.REQUIREMENTS, t_final=-1.0)


def test_the_figure_reads_on_a_phone(d):
    """Issue 22: one column, no text under 9 CSS px on a phone, no collisions (the locus's legend
    sits above its axes, clear of the requirement region), the step's action on its time axis."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from coursekit.views.figure_log import figure_problems, measure

    fig = worked_design_figure(d)
    try:
        assert fig.get_size_inches()[0] <= 4.8
        assert figure_problems(measure(fig)) == []
    finally:
        plt.close(fig)
