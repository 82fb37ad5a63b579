"""The sources' figures against their own code (issue 20, item 4).

:mod:`coursekit.studies.source_figures` runs each listing's plotting command on the system the
listing builds; :mod:`coursekit.claimsets.source_figures` compares what it draws with what the
thesis's text says, and indexes every figure of both sources' design chapters with the claims
that check it.
"""

from __future__ import annotations

import math
import re

import control
import numpy as np
import pytest

from coursekit.claimsets import source_figures as figs
from coursekit.claimsets.registry import default_registry
from coursekit.claimsets.rootlocus_results import zero_compensador_as_printed
from coursekit.sources import cintra2021 as src
from coursekit.studies import source_figures as sf
from coursekit.views import firmware_build as fb
from coursekit.views.figure_checks import figure_checks, figure_verdicts

SEED = fb.find_seed()
needs_seed = pytest.mark.skipif(SEED is None, reason=f"the thesis's text {fb.SEED_NAME} is not beside the "
                                                     "repository nor in $COURSEKIT_SEEDS")


# ---------------------------------------------------------------- the index is whole
def _figures(source: str) -> list[str]:
    return [f.where for f in figs.FIGURES if f.source == source]


def test_every_figure_of_the_thesis_design_chapter_is_indexed_once() -> None:
    listed = _figures("cintra2021")
    assert listed == [f"Fig. {n}" for n in (*range(19, 35), 43)]


def test_every_figure_of_the_report_sections_3_and_4_is_indexed_once() -> None:
    listed = _figures("teles2019")
    expected = [f"Fig. {n}" for n in range(3, 8)] + ["Figures 8-9"] + [f"Fig. {n}" for n in range(10, 18)]
    assert listed == expected


def test_every_listing_constant_of_the_thesis_is_in_the_index() -> None:
    constants = {name: getattr(src, name) for name in dir(src) if re.fullmatch(r"FIG\d+_LISTING", name)}
    indexed = {(f.where, f.command) for f in figs.FIGURES if f.command}
    assert len(constants) == 12
    for name, pub in constants.items():
        assert (pub.where, pub.value[1]) in indexed, name


def test_each_figure_with_a_command_has_a_check_and_each_diagram_none() -> None:
    for f in figs.FIGURES:
        if f.command:
            assert f.claim_ids, f.where
        if "no command" in f.listing:
            assert not f.claim_ids and not f.command, f.where


def test_every_indexed_claim_exists_and_its_verdict_agrees_with_the_text() -> None:
    reg = default_registry()
    ids = figs.figure_claim_ids()
    assert len(ids) >= 50
    results = {r.claim.id: r for r in reg.evaluate(prefix=ids) if r.claim.id in ids}
    assert set(results) == set(ids)
    assert [i for i, r in results.items() if not r.agrees] == []


def test_the_new_figure_claims_are_all_in_the_index() -> None:
    new = [c.id for c in figs.claims()]
    assert len(new) == 15
    assert set(new) <= set(figs.figure_claim_ids())


def test_the_verdicts_the_index_shows() -> None:
    v = figure_verdicts()
    assert v["cintra2021 Fig. 20"] == {"twip.figure.fig20.diverges": "reproduced", "twip.figure.fig20.rises": "differs"}
    assert v["cintra2021 Fig. 23"]["twip.figure.fig23.is_step"] == "differs"
    assert v["cintra2021 Fig. 28"]["twip.figure.fig28.as_listed"] == "differs"
    assert v["cintra2021 Fig. 33"]["twip.figure.fig33.hidden_pole"] == "differs"
    assert v["cintra2021 Fig. 30"] == {"twip.s532.pd_step": "differs"}
    assert v["cintra2021 Fig. 19"] == {}
    assert "impulse(gsmf, 'r')" in figure_checks().text


@needs_seed
def test_every_command_is_printed_in_its_appendix() -> None:
    """Each statement of a command the index quotes is in the thesis's text, in its appendix."""
    text = SEED.read_text(encoding="utf-8")
    heads = list(re.finditer(r"^(?:#+ +|\*\*)A[N]?P[ÊE]NDICE ([IVXL]+)\b", text, re.M))
    sections = {m.group(1): text[m.end():(heads[i + 1].start() if i + 1 < len(heads) else len(text))]
                for i, m in enumerate(heads)}

    def squash(s: str) -> str:
        return re.sub(r"\s+", "", s)

    for f in figs.FIGURES:
        if not f.command:
            continue
        numerals = re.findall(r"\b([IVXL]+)\b", f.listing)
        assert numerals, f.where
        appendix = "".join(squash(sections[n]) for n in numerals)
        for statement in f.command.split(";"):
            assert squash(statement) in appendix, (f.where, statement)


@needs_seed
def test_every_quotation_is_printed_in_the_thesis() -> None:
    text = re.sub(r"\s+", " ", SEED.read_text(encoding="utf-8")).replace("$", "")
    text = re.sub(r"\\theta_p", "θp", text).replace("K_{PD}", "K_PD")
    for f in figs.FIGURES:
        if f.source == "cintra2021" and f.text:
            assert re.sub(r"\s+", " ", f.text).replace(" ", "") in text.replace(" ", ""), f.where


# ---------------------------------------------------------------- what the commands draw
def test_rlocus_of_the_closed_loop_is_the_open_loop_locus_from_gain_one() -> None:
    """The roots rlocus(feedback(X, 1)) draws at gain k are X's roots at gain 1 + k."""
    L = sf.listing()
    gains = np.array([0.0, 0.3, 2.0, 40.0])
    for X in (L.gs, L.gspd):
        plotted = sf.roots_at_gains(sf.feedback_unity(X), gains)
        direct = sf.roots_at_gains(X, 1.0 + gains)
        for a, b in zip(plotted, direct):
            np.testing.assert_allclose(np.sort_complex(a), np.sort_complex(b), rtol=1e-9, atol=1e-9)


def test_the_listing_cancels_nothing() -> None:
    """MATLAB's products keep s/s: the plotted PID loop has a pole at the origin that a zero hides.
    A listing built with minreal would not, and the hidden-pole claim would change verdict."""
    L = sf.listing()
    assert sf.pole_zero_pairs_at_origin(L.gpidgs) == 1
    assert sf.pole_zero_pairs_at_origin(L.gspid) == 1
    assert sf.pole_zero_pairs_at_origin(control.minreal(L.gpidgs, verbose=False)) == 0
    assert len(control.poles(L.gpidgs)) == 3


def test_the_listing_reproduces_the_printed_design() -> None:
    L = sf.listing()
    assert L.zcd == pytest.approx(src.EQ74_PD_ZERO.value, abs=5e-5)
    assert L.kcd == pytest.approx(src.EQ77_PD_GAIN.value, abs=5e-5)
    assert L.k == pytest.approx(src.EQ82_PID_GAIN.value, abs=5e-5)
    assert L.design_pole == pytest.approx(src.EQ69_DESIGN_POLE.value, abs=5e-4)


def test_figure_20_leaves_the_listings_axis_when_the_formula_says() -> None:
    c = sf.curve(sf.listing().gs)
    b, a = src.EQ64_PLANT.value                     # b s / (s^2 + a): a < 0
    w = math.sqrt(-a)
    expected = math.asinh(90.0 * w / abs(b)) / w    # |b| sinh(w t) / w = 90
    assert c.time_beyond(-90.0) == pytest.approx(expected, abs=1e-3)
    assert c.y_end == pytest.approx(b / w * math.sinh(w), rel=1e-3)
    assert c.diverges and not c.rises


def test_figure_23_impulse_and_step_are_different_curves() -> None:
    L = sf.listing()
    step, impulse = sf.curve(L.gsmf, "step"), sf.curve(L.gsmf, "impulse")
    assert not sf.same_curve(step, impulse)
    assert sf.same_curve(step, sf.curve(L.gsmf, "step"))
    assert impulse.y_end / step.y_end == pytest.approx(9.99, rel=0.01)   # the unstable pole, +9.991


def test_figure_24_starts_at_the_printed_factors_of_eq_65() -> None:
    start = sf.locus_summary(sf.listing().gsmf).start
    np.testing.assert_allclose([r.real for r in start], src.EQ65_FACTORS.value, atol=5e-4)
    assert sf.locus_summary(sf.listing().gsmf).always_unstable


def test_figure_28_as_listed_and_as_drawn() -> None:
    L = sf.listing()
    plotted = sf.feedback_unity(L.gspd)
    assert sf.plotted_locus_gain(plotted, L.design_pole) == pytest.approx(L.kcd - 1.0, rel=1e-9)
    centre, radius, dev = sf.circle_fit(sf.complex_branch(plotted))
    assert dev < 1e-9 and centre < 0 < radius
    printed = zero_compensador_as_printed(L.gs, L.design_pole)
    assert printed == pytest.approx(353.2, abs=0.1)
    bad = sf.listing(printed)
    assert not sf.on_plotted_locus(sf.feedback_unity(bad.gspd), bad.design_pole)


def test_figure_29_drawn_from_k_pd_up_never_enters_the_right_half_plane() -> None:
    summary = sf.locus_summary(sf.listing().gspdmf)
    assert summary.never_unstable
    assert max(summary.start, key=lambda c: c.imag) == pytest.approx(sf.listing().design_pole, abs=1e-9)


def test_figure_31_departs_little_from_figure_28() -> None:
    d = sf.fig31_departure()
    assert 0.02 < d < figs.SIMILAR_FRACTION


def test_figure_33_starts_at_eq_89_poles_and_at_the_origin() -> None:
    L = sf.listing()
    with_origin = sf.locus_summary(L.gpidgs).start
    assert sum(abs(r) < 1e-9 for r in with_origin) == 1
    printed = np.roots([1.0, *src.EQ89_CLOSED_LOOP.value[1:]])
    got = sf.locus_summary(L.gpidgs, drop_origin=True).start
    np.testing.assert_allclose(np.sort_complex(np.array(got)), np.sort_complex(printed), rtol=1e-3)


def test_the_red_line_of_figure_26() -> None:
    pd = sf.listing().design_pole
    assert sf.red_line_height(pd, src.SECTION_5_3_OVERSHOOT.value) == pytest.approx(pd.imag, rel=1e-12)
    assert sf.pole_line_overshoot(pd) == pytest.approx(src.SECTION_5_3_OVERSHOOT.value, rel=1e-9)


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize("call, name", [
    (lambda: sf.curve(sf.listing().gs, "ramp"), "kind"),
    (lambda: sf.curve(sf.listing().gs, t_end=0.0), "t_end"),
    (lambda: sf.curve(sf.listing().gs, t_end=math.nan), "t_end"),
    (lambda: sf.curve(sf.listing().gs, samples=3), "samples"),
    (lambda: sf.roots_at_gains(sf.listing().gs, np.array([])), "gains"),
    (lambda: sf.roots_at_gains(sf.listing().gs, np.array([-1.0])), "gains"),
    (lambda: sf.listing(math.nan), "zcd"),
    (lambda: sf.listing("5"), "zcd"),
    (lambda: sf.circle_fit(np.array([1j, 2j])), "points"),
    (lambda: sf.pole_line_overshoot(1 + 1j), "design_pole"),
    (lambda: sf.locus_summary(sf.listing().gs, drop_origin=True), "drop_origin"),
    (lambda: sf.curve(sf.listing().gs).time_beyond(math.inf), "level"),
])
def test_bad_input_names_the_parameter(call, name) -> None:
    with pytest.raises(ValueError, match=name):
        call()


def test_a_point_on_no_locus_has_no_gain() -> None:
    L = sf.listing()
    assert math.isnan(sf.plotted_locus_gain(L.gs, complex(-1.0, 1.0)))
    assert not sf.on_plotted_locus(L.gs, complex(-1.0, 1.0))


def test_the_errata_list_names_every_figure_once() -> None:
    text = figure_checks().text
    items = [line for line in text.splitlines() if line.startswith("- **")]
    assert len(items) == sum(1 for f in figs.FIGURES if f.claim_ids)
    assert "`twip.figure.fig23.is_step` differs" in text
    tail = text.rsplit("nothing to check: ", 1)[1]
    assert "cintra2021 Fig. 19, Fig. 22, Fig. 25, Fig. 27, Fig. 32" in tail
    assert "teles2019 Fig. 4, Fig. 6, Fig. 16" in tail
