"""Chapter 10: the root-locus redesign, the balance laws and the designs on the twin (issue 11)."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
import sympy as sp

from coursekit.design import redesign as rd
from coursekit.design import rootlocus as rl
from coursekit.sim.firmware import Firmware
from coursekit.sim.laws import CascadeLaw, PIDLaw, StateFeedbackLaw, Units
from coursekit.sim.twin import Hardware, Scenario, run
from coursekit.studies import balancing as bl
from coursekit.studies import balancing_lqr as bq

G = bl.plant()
T = 0.005
s = control.tf("s")


def test_redesign_places_the_design_pole_on_the_stable_branch() -> None:
    d = rd.rootlocus_redesign(G, 10.0, 0.5, 0.01)
    assert d.gain < 0 and d.gain_sign == -1                      # K has the sign of b
    # the design pole is a closed-loop pole
    assert np.min(np.abs(d.poles - d.design_pole)) < 1e-6
    assert np.all(d.poles.real < 0)
    # the partial fractions give back K (s + z1)(s + z2) / (s (tau s + 1))
    z1, z2 = d.zeros
    C = d.gain * (s + z1) * (s + z2) / (s * (0.01 * s + 1))
    for w in (0.3j, 2j, 40j):
        assert complex(d.pid.transfer_function()(w)) == pytest.approx(complex(C(w)), rel=1e-10)
    # and the angle condition holds at P_d for the signed loop
    assert rl.on_locus(control.minreal(-1 * G * (s + z1) * (s + z2) / (s * (0.01 * s + 1)), verbose=False),
                       d.design_pole, 1, tol_deg=1e-6)


def test_a_pi_zero_near_the_origin_cannot_work_and_says_why() -> None:
    with pytest.raises(ValueError, match="pi_zero"):
        rd.rootlocus_redesign(G, 10.0, 0.5, 0.01, pi_zero=0.1)


def test_the_sampled_redesign_meets_the_requirements_and_the_first_pass_does_not() -> None:
    first = rd.sampled_check(G, rd.rootlocus_redesign(G, 10.0, 0.5, 0.01), T)
    assert first.stable and first.overshoot_pct > 10.0
    d, chk = bl.rootlocus_design()
    assert chk.stable and chk.overshoot_pct <= 10.0 and chk.settling_time <= 0.5
    # cross-check the sampled poles with python-control's feedback of the Tustin PID and the ZOH plant
    cl = control.feedback(d.pid.discrete(T) * control.sample_system(G, T, "zoh"), 1)
    assert np.max(np.abs(control.poles(cl))) == pytest.approx(1.0, abs=1e-6)   # the cancelled z = 1
    assert chk.radius < 0.97


def test_steady_state_error_symbolic_and_numeric_agree() -> None:
    a, b, ki = sp.symbols("a b k_i")
    assert sp.simplify(rd.steady_state_error_symbolic() - a / (a - b * ki)) == 0
    d, _ = bl.rootlocus_design()
    cl = control.minreal(control.feedback(d.pid.transfer_function() * G, 1), verbose=False)
    assert 1.0 - control.dcgain(cl) == pytest.approx(rd.steady_state_error(G, d.pid), rel=1e-6)
    assert rd.third_pole_for_error(G, d, 0.02) > math.pi / T         # beyond the 5 ms Nyquist rate
    with pytest.raises(ValueError, match="bound"):
        rd.third_pole_for_error(G, d, 0.0)


def test_pid_law_is_the_tustin_filtered_pid() -> None:
    pid = rd.FilteredPID(-50.0, -700.0, -0.8, 0.01)
    law = PIDLaw(pid.kp, pid.ki, pid.kd, pid.tau, Units(8), T)
    law.reset()
    errs = np.random.default_rng(3).normal(size=60)
    ours = np.array([law.output(e) for e in errs])
    _, ref = control.forced_response(pid.discrete(T), np.arange(60) * T, errs)
    assert ours == pytest.approx(np.asarray(ref).reshape(-1), rel=1e-9, abs=1e-9)


def test_units_convert_both_ways() -> None:
    u = Units(8, -1)
    assert u.rate_per_unit == pytest.approx(-25 * 2 * math.pi / 1600)
    assert u.to_speed(u.rate_per_unit * 7.0) == pytest.approx(7.0)
    with pytest.raises(ValueError, match="wiring_sign"):
        Units(8, 0)


@pytest.mark.parametrize(("kwargs", "name"), [
    (dict(tau=0.0), "tau"), (dict(sample_time=-1.0), "sample_time"), (dict(kp=math.nan), "kp")])
def test_pid_law_rejects_bad_input(kwargs: dict, name: str) -> None:
    args = dict(kp=-1.0, ki=-1.0, kd=-0.1, tau=0.01, units=Units(8), sample_time=T) | kwargs
    with pytest.raises(ValueError, match=name):
        PIDLaw(**args)


def test_state_feedback_law_rejects_bad_shapes_and_values() -> None:
    A, B, C = np.eye(4), np.ones(4), np.eye(4)[:3]
    with pytest.raises(ValueError, match="must be"):
        StateFeedbackLaw(A, B, C, np.ones(3), np.zeros((4, 3)), Units(8), T)
    with pytest.raises(ValueError, match="finite"):
        StateFeedbackLaw(A, B, C, np.array([1, 1, 1, math.inf]), np.zeros((4, 3)), Units(8), T)
    with pytest.raises(ValueError, match="sample_time"):
        StateFeedbackLaw(A, B, C, np.ones(4), np.zeros((4, 3)), Units(8), 0.0)


def test_cascade_law_rejects_bad_input() -> None:
    inner = PIDLaw(-1.0, -1.0, -0.1, 0.01, Units(8), T)
    with pytest.raises(ValueError, match="speed_filter"):
        CascadeLaw(inner, 0.5, 0.4, 0.04, 0.5, 0.0)


def test_a_law_replaces_the_cascade_and_the_listing_is_untouched_without_one() -> None:
    class Constant:
        def reset(self) -> None:
            self.n = 0

        def update(self, fw, dt):  # type: ignore[no-untyped-def]
            self.n += 1
            return 5.0

    law = Constant()
    fw = Firmware(law=law)
    fw.setup(0, 16384)
    fw.loop(0, 16384, 0, T)
    assert fw.balancing and law.n == 1 and fw.control_output == 5.0
    assert fw.speed_motor == [5.0, 5.0]                     # within MAX_ACCEL
    plain = Firmware()
    plain.setup(0, 16384)
    plain.loop(0, 16384, 0, T)
    assert plain.control_output == 0.0                      # upright, no error: the listing's PID gives 0


@pytest.mark.parametrize("design", ["root-locus redesign", "cascade", "LQR"])
def test_course_designs_balance_a_5_degree_release_and_the_thesis_pid_does_not(design: str) -> None:
    r = bl.run_design(design, 8, Scenario(4.0, 5.0))
    assert r.balanced
    assert not bl.run_design("thesis PID", 8, Scenario(4.0, 5.0)).balanced


def test_lqr_estimator_is_stable_and_the_design_meets_its_riccati_equation() -> None:
    est = bq.estimator(8)
    assert np.max(np.abs(est.poles)) < 1.0
    d = bq.lqr_design()
    assert d.riccati_residual() < 1e-8
    assert np.max(np.abs(d.poles)) < 1.0


def test_cascade_separation_is_as_designed() -> None:
    c = bl.cascade_design()
    assert c.outer_frequency == pytest.approx(abs(c.inner.design_pole) / bl.BANDWIDTH_SEPARATION)
    assert c.inner_bandwidth / c.outer_frequency > bl.BANDWIDTH_SEPARATION
    # the outer PI on g_eff/s: s^2 + g kp s + g ki has the designed frequency and damping
    g = bl.ground_acceleration_gain()
    wn = math.sqrt(g * c.outer_ki)
    assert wn == pytest.approx(c.outer_frequency) and g * c.outer_kp / (2 * wn) == pytest.approx(c.outer_damping)


def test_margins_read_from_the_frequency_response() -> None:
    m = bl.margins("root-locus redesign", None)
    L = bl.loop_at_input("root-locus redesign", None)
    assert abs(complex(L(1j * m.crossover))) == pytest.approx(1.0, rel=2e-3)
    assert 40.0 < m.phase_margin < 90.0 and m.peak_sensitivity >= 0.99
    with pytest.raises(ValueError, match="design"):
        bl.loop_at_input("no such design")


@pytest.mark.parametrize("design", ["root-locus redesign", "firmware gains"])
def test_the_continuous_gain_may_not_drop_below_the_dc_limit(design: str) -> None:
    """After the integrator cancels the plant's zero at s = 0, the closed loop's constant term is
    D(0) + k N(0) for a gain factor k: below k = -D(0)/N(0) the loop is unstable. The table used
    to say "none" there (no lower limit)."""
    L = control.minreal(bl.loop_at_input(design, None), tol=1e-9, verbose=False)
    num, den = (np.ravel(c) for c in (L.num[0][0], L.den[0][0]))
    k_dc = -den[-1] / num[-1]
    assert 0.0 < k_dc < 1.0
    m = bl.margins(design, None)
    assert m.lower_gain_margin == pytest.approx(k_dc, rel=1e-6)
    assert math.isinf(m.upper_gain_margin)
    poles = lambda k: control.poles(control.feedback(k * L, 1))  # noqa: E731
    assert np.all(poles(1.02 * k_dc).real < 0) and np.any(poles(0.98 * k_dc).real > 0)
    if design == "root-locus redesign":
        assert m.lower_gain_margin == pytest.approx(0.150, abs=5e-4)    # issue 20's reading
        assert bl.margins(design).lower_gain_margin == pytest.approx(0.1506, abs=5e-4)   # sampled at 5 ms


def test_margins_table_writes_none_only_where_nothing_limits() -> None:
    from coursekit.views.figures.balancing import margins_table

    rows = {n: (bl.margins(n, None), bl.margins(n)) for n in ("root-locus redesign", "LQR")}
    table = margins_table(rows)
    rl_row, lqr_row = table.rows
    assert rl_row[1] == "0.150" and rl_row[2] == "none"        # drops to 0.150; no upper limit
    assert lqr_row[1] != "none"


def test_lqr_can_be_told_to_drive() -> None:
    law = bq.lqr_law(Units(8))
    law.speed_reference = 5.0                               # rad/s of wheel, relative to the chassis
    r = run(Scenario(6.0, 0.0), Hardware(microstep=8), bl.options_for("LQR"), law=law)
    assert not r.fell
    speed = np.gradient(r.position, r.t)[-200:].mean()     # m/s over the last second
    R = bl.corrected_params().R
    assert speed == pytest.approx(5.0 * R, rel=0.1)        # R * wheel rate (the tilt is steady)


def test_what_chapter_4_states_about_sampled_loops() -> None:
    """Chapter 4: the thesis's PID is unstable in every sampled loop, but other designs are stable at 5 ms."""
    from coursekit.plants import ROBOT
    from coursekit.sim.poles import loop_poles
    from coursekit.sources import cintra2021 as src

    gains = src.EQS86_88_PID_GAINS.value
    for version in ("published", "corrected"):
        for T in (0.001, 0.005, 0.02):
            assert float(np.ravel(loop_poles(ROBOT.transfer_function(version), gains, T).radius)[0]) > 1.0
    assert bl.rootlocus_design()[1].stable


def _lqr_noise_run(perturb: bool) -> np.ndarray:
    """The chapter's noisy LQR run (1/8 step, seed 1), with every matrix of the law moved by one ulp
    when ``perturb``: what another processor's LAPACK may give."""
    law = bq.lqr_law(Units(8))
    if perturb:
        ulp = lambda a: np.nextafter(a, np.inf)  # noqa: E731
        law = StateFeedbackLaw(ulp(law.A), ulp(law.B), law.C, ulp(law.K), ulp(law.L), Units(8), T)
    out = run(Scenario(3.0, 0.0), Hardware(microstep=8, noise=True, bias=True, seed=1),
              bl.options_for("LQR"), law=law)
    return np.asarray(out.command)


def test_a_state_feedback_run_is_the_same_on_every_machine() -> None:
    """A one-ulp difference in the design's matrices (LAPACK's last bits differ between processors)
    gives the same run, bit for bit: the law keeps 10 significant digits and sums in a fixed order.
    Without that, chapter 10's command noise for LQR read 0.72 on one machine and 0.40 on another."""
    a, b = _lqr_noise_run(False), _lqr_noise_run(True)
    assert a.size > 100 and np.array_equal(a, b)


def test_state_feedback_law_keeps_ten_significant_digits_and_sums_in_order() -> None:
    from coursekit.sim import laws

    assert laws._kept(np.array([1.23456789012345, -4.84e-06, 0.0]))[0] == 1.234567890
    assert laws._kept([1.000526])[0] == 1.000526                     # short decimals unchanged
    assert laws._dot([1e16, 1.0, -1e16], [1.0, 1.0, 1.0]) == 0.0     # left to right, as the C loop
    assert math.isinf(laws._kept([math.inf])[0])


# ---------------------------------------------------------------- the Nyquist count (chapter 10, 10.2)
def test_the_nyquist_count_matches_the_closed_loop_poles_for_every_pid_design() -> None:
    """Z = N + P from python-control's encirclement count equals the closed loop's right-half-plane
    poles, counted directly; the balancing designs go round -1 once counter-clockwise."""
    for design in bl.PID_DESIGNS:
        c = bl.nyquist_count(design)
        assert c.open_loop_unstable == 1                                   # the fall
        assert c.closed_loop_unstable == len(bl.closed_loop_unstable_poles(design))
        L = bl.reduced_loop(design)
        assert not np.any(np.isclose(control.poles(L), 0.0))               # the pole at s = 0 is cancelled
    assert bl.nyquist_count("root-locus redesign").encirclements == -1
    thesis = bl.nyquist_count("thesis PID")
    assert (thesis.encirclements, thesis.closed_loop_unstable) == (0, 1)
    (pole,) = bl.closed_loop_unstable_poles("thesis PID")
    L = bl.reduced_loop("thesis PID")
    assert abs(complex(1 + L(pole))) < 1e-6 * abs(pole)                      # a root of 1 + L


def test_the_nyquist_count_refuses_a_loop_it_cannot_reduce() -> None:
    with pytest.raises(ValueError, match="design"):
        bl.reduced_loop("LQR")
    with pytest.raises(ValueError, match="design"):
        bl.nyquist_count("no such design")


def test_the_nyquist_figure_titles_carry_the_count() -> None:
    import matplotlib

    matplotlib.use("Agg")
    from coursekit.views.figures.balancing import nyquist_count_figure

    fig = nyquist_count_figure({d: (bl.reduced_loop(d), bl.nyquist_count(d)) for d in ("root-locus redesign", "thesis PID")})
    titles = [ax.get_title() for ax in fig.axes]
    assert "P = 1, N = -1, Z = N + P = 0" in titles[0] and "Z = N + P = 1" in titles[1]


# ----------------------------------------------------------------------------- figures on a phone (issue 22)
def _problems(fig) -> list[str]:
    from coursekit.views.figure_log import problems_of

    return problems_of(fig)


def test_the_redesign_figure_is_legible_and_clear() -> None:
    import matplotlib

    matplotlib.use("Agg")
    from coursekit.sources import cintra2021 as src
    from coursekit.views.figures.balancing import redesign_figure

    design, check = bl.rootlocus_design()
    fig = redesign_figure(design, check, bl.plant(), src.SECTION_5_3_OVERSHOOT.value, src.SECTION_5_3_SETTLING_TIME.value)
    assert _problems(fig) == []


def test_the_nyquist_count_figure_is_legible_and_clear() -> None:
    import matplotlib

    matplotlib.use("Agg")
    from coursekit.views.figures.balancing import nyquist_count_figure

    fig = nyquist_count_figure({d: (bl.reduced_loop(d), bl.nyquist_count(d)) for d in ("root-locus redesign", "thesis PID")})
    assert _problems(fig) == []


def test_the_frequency_figure_is_legible_and_clear() -> None:
    import matplotlib

    matplotlib.use("Agg")
    from coursekit.views.figures.balancing import frequency_figure

    fig = frequency_figure({n: bl.loop_at_input(n) for n in ("root-locus redesign", "firmware gains", "LQR")})
    assert len(fig.axes) == 3
    assert _problems(fig) == []
