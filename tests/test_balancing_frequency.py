"""Chapter 10, the loop in the frequency domain: the four sensitivity functions, Bode's sensitivity
integral and the crossover window (studies.balancing_frequency)."""

from __future__ import annotations

import math

import control
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from coursekit.studies import balancing as bl  # noqa: E402
from coursekit.studies import balancing_frequency as bf  # noqa: E402

PI_P = math.pi * math.sqrt(42.10160418)


def _mag(sys, w):
    return np.abs(np.asarray(control.frequency_response(sys, w).complex).reshape(-1))


# ----------------------------------------------------------------------------- the four functions
@pytest.mark.parametrize("design", ["root-locus redesign", "firmware gains"])
def test_the_formulas_agree_with_python_controls_closed_loops(design: str) -> None:
    s = bf.sensitivities(design)
    C, G = bf.controller(design), bl.plant()
    np.testing.assert_allclose(s.S, _mag(control.feedback(1, C * G), s.w), rtol=1e-8)
    np.testing.assert_allclose(s.T, _mag(control.feedback(C * G, 1), s.w), rtol=1e-7)
    np.testing.assert_allclose(s.PS, _mag(control.feedback(G, C), s.w), rtol=1e-7)
    np.testing.assert_allclose(s.CS, _mag(control.feedback(C, G), s.w), rtol=1e-7)


def test_lqr_sensitivity_is_that_of_its_state_feedback_loop() -> None:
    s = bf.sensitivities("LQR")
    L = control.ss2tf(bl.loop_at_input("LQR", None))
    np.testing.assert_allclose(s.S, _mag(control.feedback(1, L), s.w), rtol=1e-6)
    # S + T = 1 holds for the complex values; magnitudes obey the triangle inequality
    assert np.all(s.S + s.T >= 1 - 1e-9)


def test_peaks_are_what_the_chapter_says() -> None:
    rl, fw, lqr = (bf.sensitivities(d) for d in bf.DESIGNS)
    assert rl.peak_s == pytest.approx(1.0, abs=1e-3) and rl.peak_s <= 1.0
    assert fw.peak_s == pytest.approx(1.0095, abs=1e-3) and fw.peak_s > 1.0
    assert rl.peak_t == pytest.approx(1.382, abs=2e-3)
    assert rl.peak_cs == pytest.approx(128.4, rel=2e-3)
    assert fw.peak_cs == pytest.approx(76.96, rel=2e-3)
    assert rl.peak_ps == pytest.approx(0.01816, rel=2e-3)
    lagged = [bf.sensitivities(d, lags=True).peak_s for d in bf.DESIGNS]
    assert lagged == pytest.approx([1.1817, 1.7021, 5.930], rel=2e-3)
    assert all(p > 1.0 for p in lagged)       # the waterbed: with the lags |S| must exceed 1


def test_pid_cs_grows_without_bound_at_low_frequency_and_lqr_does_not() -> None:
    rl, lqr = bf.sensitivities("root-locus redesign"), bf.sensitivities("LQR")
    assert rl.CS[0] > 10 * rl.peak_cs        # the integrator: 1/w
    assert lqr.CS[0] < 1e-1 * lqr.peak_cs
    assert rl.peaks == [float(f"{v:.6g}") for v in (rl.peak_s, rl.peak_t, rl.peak_ps, rl.peak_cs)]


def test_sensitivities_refuse_an_unknown_design() -> None:
    with pytest.raises(ValueError, match="design"):
        bf.sensitivities("cascade")
    with pytest.raises(ValueError, match="design"):
        bf.loop_with_lags("thesis PID")


def test_lags_must_be_positive() -> None:
    with pytest.raises(ValueError, match="gyro_delay"):
        bf.loop_with_lags("LQR", gyro_delay=0.0)
    with pytest.raises(ValueError, match="hold_delay"):
        bf.loop_with_lags("root-locus redesign", hold_delay=-1e-3)


@pytest.mark.parametrize("design", bf.DESIGNS)
def test_loops_with_lags_keep_the_unstable_pole_and_are_stable(design: str) -> None:
    L = bf.loop_with_lags(design)
    assert bf.relative_degree(L) >= 2 and bf.relative_degree(bf.loop(design)) == 1
    rhp = [p for p in control.poles(L) if p.real > 1e-6]
    assert len(rhp) == 1 and rhp[0].real == pytest.approx(bf.unstable_pole(), rel=1e-6)
    assert np.all(np.real(control.poles(control.feedback(L, 1))) < 0)


# ----------------------------------------------------------------------------- Bode's integral
def test_bode_integral_on_loops_with_known_answers() -> None:
    s = control.tf("s")
    k = 4.0
    assert bf.bode_integral(k / (s + 1)) == pytest.approx(-math.pi * k / 2, abs=1e-4)   # relative degree 1
    assert bf.bode_integral_rhs(k / (s + 1)) == pytest.approx(-math.pi * k / 2)
    L = 10.0 / ((s - 1) * (s + 3))                                                    # relative degree 2, p = 1
    assert bf.bode_integral(L) == pytest.approx(math.pi, abs=1e-4)
    assert bf.bode_integral_rhs(L) == pytest.approx(math.pi)
    assert bf.bode_integral(1.0 / ((s + 1) * (s + 2))) == pytest.approx(0.0, abs=1e-4)


@pytest.mark.parametrize("design", bf.DESIGNS)
def test_bode_integral_of_the_designs(design: str) -> None:
    bare, lagged = bf.loop(design), bf.loop_with_lags(design)
    assert bf.bode_integral(bare) == pytest.approx(bf.bode_integral_rhs(bare), abs=1e-3)
    assert bf.bode_integral(bare) < 0                       # relative degree 1: the -pi/2 kappa term wins
    assert bf.bode_integral(lagged) == pytest.approx(PI_P, abs=1e-3)
    assert bf.bode_integral_rhs(lagged) == pytest.approx(PI_P, rel=1e-6)


def test_waterbed_areas_add_up_to_pi_p() -> None:
    reduction, amplification = bf.waterbed_areas(bf.loop_with_lags("root-locus redesign"))
    assert reduction < 0 < amplification
    assert reduction + amplification == pytest.approx(PI_P, abs=0.02)


def test_bode_integral_refuses_what_it_cannot_integrate() -> None:
    with pytest.raises(ValueError, match="unstable"):
        bf.bode_integral(bl.reduced_loop("thesis PID"))
    with pytest.raises(ValueError, match="L must be"):
        bf.bode_integral(control.sample_system(bf.loop("root-locus redesign"), 0.005))
    with pytest.raises(ValueError, match="strictly proper"):
        bf.bode_integral_rhs(control.tf([1.0, 1.0], [1.0, 2.0]))


# ----------------------------------------------------------------------------- the window
def test_the_window_from_the_pole_and_the_delays() -> None:
    win = bf.crossover_window()
    assert win.pole == pytest.approx(math.sqrt(42.10160418), rel=1e-6)
    assert win.low == pytest.approx(2 * win.pole)
    assert win.delay == pytest.approx(0.0025 + 0.0134)
    assert win.high == pytest.approx(1 / 0.0159)
    assert win.where(win.low - 1) == "below" and win.where(win.high + 1) == "above"
    assert win.where(math.sqrt(win.low * win.high)) == "inside"
    assert bf.crossover_window(budget=0.5).high == pytest.approx(win.high / 2)
    assert bf.crossover_window(factor=3.0).low == pytest.approx(3 * win.pole)


@pytest.mark.parametrize("kwargs, name", [({"delay": 0.0}, "delay"), ({"budget": -1.0}, "budget"),
                                          ({"factor": 0.0}, "factor")])
def test_the_window_refuses_bad_input(kwargs: dict, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        bf.crossover_window(**kwargs)


def test_every_design_crosses_inside_the_window_as_python_control_finds() -> None:
    win = bf.crossover_window()
    for design, wc in bf.crossovers().items():
        assert win.where(wc) == "inside"
        wc_pc = float(np.atleast_1d(control.stability_margins(bf.loop(design))[4])[0])
        assert wc == pytest.approx(wc_pc, rel=1e-3), design


def test_exercise_4_halves_the_upper_edge() -> None:
    from coursekit.exercises import ch10

    (ex,) = [e for e in ch10.EXERCISES if e.id == "ch10.ex4"]
    assert ex.answer() == pytest.approx(bf.crossover_window().high / 2)
    mistakes = ex.mistakes()
    assert all(not math.isclose(v, ex.answer(), rel_tol=ex.rel_tol) for v in mistakes.values())


# ----------------------------------------------------------------------------- formulas, claims, figures
def test_the_displayed_formulas_agree_with_their_derivations() -> None:
    from coursekit.models import formulas

    assert formulas.agrees("four_sensitivities") and formulas.agrees("bode_sensitivity_integral")
    assert r"\operatorname{Re} p_k" in formulas.latex("bode_sensitivity_integral")


def test_the_chapters_frequency_claims_agree() -> None:
    from coursekit.claimsets import course_frequency

    claims = course_frequency.claims()
    assert len(claims) == 18
    for claim in claims:
        assert claim.id.startswith("course.ch10.") and claim.verdict == "reproduced"
        r = claim.recompute()
        if claim.compare is not None:
            assert claim.compare(claim.published, r), claim.id
        else:
            pub, rec = np.atleast_1d(claim.published), np.atleast_1d(r)
            assert all(claim.tolerance.allows(a, b) for a, b in zip(pub, rec)), (claim.id, pub, rec)


def test_figures_draw() -> None:
    from coursekit.views.figures.balancing import crossover_window_figure, sensitivity_figure

    fig = sensitivity_figure({d: (bf.sensitivities(d), bf.sensitivities(d, True)) for d in bf.DESIGNS})
    assert len(fig.axes) == 4 and len(fig.axes[0].lines) == 2 * len(bf.DESIGNS) + 1
    plt.close(fig)
    fig = crossover_window_figure(bf.crossover_window(), bf.crossovers())
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert any(t.startswith("LQR:") for t in texts) and any("2 p" in t for t in texts)
    plt.close(fig)


def test_the_sensitivity_and_window_figures_are_legible_and_clear() -> None:
    from coursekit.views.figure_log import figure_problems, measure
    from coursekit.views.figures.balancing import crossover_window_figure, sensitivity_figure

    fig = sensitivity_figure({d: (bf.sensitivities(d), bf.sensitivities(d, True)) for d in bf.DESIGNS})
    assert figure_problems(measure(fig)) == []
    plt.close(fig)
    fig = crossover_window_figure(bf.crossover_window(), bf.crossovers())
    assert figure_problems(measure(fig)) == []
    plt.close(fig)
