"""coursekit.views.explorer_static (static plotly explorers) and coursekit.sphinx_offline's plotly.js shipping."""

from __future__ import annotations

import json
import re
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from coursekit import sphinx_offline
from coursekit.design import explorer
from coursekit.numerics import siso_polynomials
from coursekit.plants import PROPELLER as PROPELLER_PLANT
from coursekit.plants import ROBOT
from coursekit.views import explorer_static as static

TWIP, TWIP_CORRECTED, PROPELLER = ROBOT.linear("published"), ROBOT.linear("corrected"), \
    PROPELLER_PLANT.linear("printed")
#: the four static explorers notebook 05 shows (their cells skip nbval's comparison)
CASES = [(TWIP, "pd_zero"), (TWIP, "pi_zero"), (TWIP, "gain"), (PROPELLER, "pd_zero")]
CASE_IDS = [f"{m.plant.key}-{m.version}-{vary}" for m, vary in CASES]


@pytest.fixture(scope="module")
def built() -> dict[tuple[object, str], static.StaticExplorer]:
    return {case: static.static_explorer(*case) for case in CASES}


def _payload(html: str, div_id: str) -> tuple[list, dict, list]:
    """``(data, layout, frames)`` exactly as the page's script passes them to plotly.js."""
    decoder = json.JSONDecoder()
    m = re.search(r'Plotly\.newPlot\(\s*"' + re.escape(div_id) + r'",\s*', html)
    assert m, "no Plotly.newPlot call for the figure"
    data, end = decoder.raw_decode(html, m.end())
    m2 = re.compile(r",\s*").match(html, end)
    layout, _ = decoder.raw_decode(html, m2.end())
    f = re.search(r"Plotly\.addFrames\('" + re.escape(div_id) + r"',\s*", html)
    assert f, "no Plotly.addFrames call"
    frames, _ = decoder.raw_decode(html, f.end())
    return data, layout, frames


def _same(stored: object, direct: np.ndarray) -> None:
    got = static.decode_array(stored)
    want = np.asarray(direct, dtype=float)
    assert got.shape == want.shape
    both_nan = np.isnan(got) & ~(np.abs(want) <= np.finfo(np.float32).max)  # inf, nan, or beyond float32
    ok = both_nan | np.isclose(got, want, rtol=6e-6, atol=1e-6 * max(1.0, float(np.nanmax(np.abs(
        np.where(np.isfinite(want), want, 0.0))))))
    assert ok.all(), f"{(~ok).sum()} values differ, e.g. {got[~ok][:3]} vs {want[~ok][:3]}"


@pytest.mark.parametrize("case", CASES, ids=CASE_IDS)
def test_every_frame_equals_a_direct_update(case, built):
    """Decode the HTML the book embeds and compare each frame with explorer.update."""
    se = built[case]
    assert se.model is case[0]
    html = se.to_html()
    data, layout, frames = _payload(html, se.div_id)
    assert len(frames) == len(se.values) == len(layout["sliders"][0]["steps"])
    plant = se.model.tf  # the direct update on the transfer function itself
    varying = static._VARYING[se.vary]
    for i, frame in enumerate(frames):
        state = explorer.update(plant, **se.update_kwargs(i))
        locus = static._branches(state.locus)
        expected = {
            "locus": (locus.real, locus.imag),
            "open-loop zeros": (state.open_loop_zeros.real, state.open_loop_zeros.imag),
            "closed-loop poles": (state.closed_loop_poles.real, state.closed_loop_poles.imag),
            "step response": (state.t, state.y),
        }
        assert frame["traces"] == [static.TRACES.index(t) for t in varying]
        for trace, name in zip(frame["data"], varying):
            _same(trace["x"], expected[name][0])
            _same(trace["y"], expected[name][1])
        step = layout["sliders"][0]["steps"][i]
        assert step["args"][0] == [frame["name"]]
        assert state_title_numbers(frame["layout"]["title"]["text"], state)
    # the figure's initial data is the active step's
    active = layout["sliders"][0]["active"]
    state = explorer.update(plant, **se.update_kwargs(active))
    _same(data[static.TRACES.index("step response")]["y"], state.y)
    assert layout["title"]["text"] == frames[active]["layout"]["title"]["text"]


def state_title_numbers(title: str, state: explorer.ExplorerState) -> bool:
    """The title shows the state's numbers."""
    if state.io_stable:
        return f"overshoot {state.overshoot_pct_measured:.3g} %" in title
    return "UNSTABLE" in title


def test_start_values_and_degenerate_steps(built):
    se = built[(TWIP, "pd_zero")]
    assert se.values[se.active] == pytest.approx(5.3277)
    assert 0.0 in se.values  # the zero cancels the PI pole
    a = -float(siso_polynomials(TWIP.tf)[1][-1])
    assert any(abs(v - round(np.sqrt(a), 4)) < 1e-9 for v in se.values)  # on the stable plant pole
    g = built[(TWIP, "gain")]
    assert 0.0 in g.values and g.values[g.active] == pytest.approx(1.7924)


@pytest.mark.parametrize("case", CASES, ids=CASE_IDS)
def test_html_is_offline_deterministic_and_small(case, built):
    se = built[case]
    html = se.to_html()
    assert not re.search(r"(?:https?:)?//[a-z0-9.-]+\.[a-z]{2,}", html, re.I), "external URL in the HTML"
    assert "<script src" not in html and "require(" not in html
    assert "application/vnd.plotly" not in html
    assert f'id="{se.div_id}"' in html and 'class="plotly-graph-div"' in html
    assert sphinx_offline.page_has_plotly_figure(html)
    assert static.static_explorer(*case).to_html() == html  # same bytes every run
    assert len(html) < 600_000


def test_display_object_is_html_not_the_plotly_mime_type():
    obj = static.static_explorer_html(TWIP, "gain")
    bundle = obj._repr_html_()
    assert bundle.lstrip().startswith("<div")
    assert not hasattr(obj, "_repr_mimebundle_") or "application/vnd.plotly.v1+json" not in (
        obj._repr_mimebundle_() or {})


def test_quantize_and_decode_round_trip():
    x = np.array([0.0, 1.23456789, -9.87654321e5, 3e-7, np.inf, -np.inf, np.nan])
    q = static.quantize(x)
    assert q.dtype == np.float32
    assert np.allclose(q[:4], [0.0, 1.23457, -9.87654e5, 3e-7], rtol=1e-6)
    assert np.isnan(q[4:]).all()
    back = static.decode_array(static.typed_array(x))
    assert np.allclose(back[:4], q[:4]) and np.isnan(back[4:]).all()


def test_validated_figure_draws_the_active_state():
    """The validated figure: its traces hold the active step's state, its axes show what matters."""
    se = static.static_explorer(PROPELLER, "gain")
    fig = se.as_figure()
    assert len(fig.data) == len(static.TRACES) and len(fig.frames) == len(se.values)
    idx = {name: i for i, name in enumerate(static.TRACES)}
    state = explorer.update(PROPELLER.tf, **se.update_kwargs(se.active))
    assert state.gain == pytest.approx(PROPELLER.preset.start["gain"])
    _same(fig.data[idx["step response"]].x, state.t)
    _same(fig.data[idx["step response"]].y, state.y)
    for name, points in (("open-loop poles", state.open_loop_poles),
                         ("open-loop zeros", state.open_loop_zeros),
                         ("closed-loop poles", state.closed_loop_poles),
                         ("design pole", [state.design_pole, state.design_pole.conjugate()])):
        pts = np.asarray(points, dtype=complex)
        _same(fig.data[idx[name]].x, pts.real)
        _same(fig.data[idx[name]].y, pts.imag)
    # the requirement region starts at sigma_max = -4/Ts and opens at the damping-ratio angle
    rx = np.asarray(fig.data[idx["region"]].x, dtype=float)
    ry = np.asarray(fig.data[idx["region"]].y, dtype=float)
    assert rx[0] == pytest.approx(-4.0 / PROPELLER.preset.settling_time, rel=1e-5)
    assert abs(ry[2] / rx[2]) == pytest.approx(np.tan(np.arccos(state.zeta_min)), rel=1e-5)
    # the locus axes contain every open-loop pole and zero and the design pole of every frame;
    # the response axis every stable frame's response
    xr, yr, sr = fig.layout.xaxis.range, fig.layout.yaxis.range, fig.layout.yaxis2.range
    states = [explorer.update(PROPELLER.tf, **se.update_kwargs(i)) for i in range(len(se.values))]
    pts = np.concatenate([np.r_[s.open_loop_poles, s.open_loop_zeros, s.design_pole] for s in states])
    assert xr[0] <= pts.real.min() and pts.real.max() <= xr[1]
    assert yr[0] <= pts.imag.min() and pts.imag.max() <= yr[1]
    ys = np.concatenate([s.y for s in states if s.io_stable])
    assert sr[0] <= min(ys.min(), 0.0) and max(ys.max(), 1.0) <= sr[1]
    assert tuple(fig.layout.xaxis2.range) == (0.0, PROPELLER.preset.t_final)


def test_bad_arguments():
    with pytest.raises(ValueError, match="vary"):
        static.static_explorer(TWIP, "k")
    with pytest.raises(ValueError, match="model"):
        static.static_explorer("teles2019 G(s) as printed")  # a name is not a model
    with pytest.raises(ValueError, match="model"):
        static.static_explorer(PROPELLER_PLANT.linear("identified"))  # no explorer preset
    with pytest.raises(ValueError, match="values"):
        static.static_explorer(TWIP, "gain", values=[1.0])


# ------------------------------------------------------------------ the Sphinx extension


def _context(body: str) -> dict:
    from sphinx.builders.html._assets import _JavaScript

    return {"body": body, "script_files": [_JavaScript("_static/doctools.js"),
                                           _JavaScript("_static/doctools.js")]}


def _app(bundle: Path) -> SimpleNamespace:
    return SimpleNamespace(**{sphinx_offline._BUNDLE_ATTR: bundle})


def test_plotly_js_only_on_pages_with_a_figure(tmp_path):
    bundle = tmp_path / "plotly-basic.min.js"
    bundle.write_text("/** plotly.js (basic - minified) v4.1.1 */")
    app = _app(bundle)
    figure_html = static.static_explorer(TWIP, "gain").to_html()
    pages = {
        "with": _context("<p>text</p>" + figure_html),
        "without": _context("<p>no figure</p>"),
        "mentions": _context("<pre>fig.to_html() writes class=&quot;plotly-graph-div&quot;</pre>"),
    }
    for name, ctx in pages.items():
        sphinx_offline._add_plotly_script(app, name, "page.html", ctx, None)
        sphinx_offline._dedupe_scripts(app, name, "page.html", ctx, None)
    names = {k: [str(js.filename) for js in v["script_files"]] for k, v in pages.items()}
    assert names["with"] == ["_static/doctools.js", "_static/plotly/plotly-basic.min.js"]
    assert names["without"] == names["mentions"] == ["_static/doctools.js"]
    # a second call (another extension re-emitting the event) adds nothing
    sphinx_offline._add_plotly_script(app, "with", "page.html", pages["with"], None)
    assert [str(js.filename) for js in pages["with"]["script_files"]].count(
        "_static/plotly/plotly-basic.min.js") == 1
    # the script is synchronous (no defer/async), so Plotly exists when the figure's script runs
    js = pages["with"]["script_files"][-1]
    assert "defer" not in js.attributes and "async" not in js.attributes


def test_bundle_choice(tmp_path):
    assert sphinx_offline.plotly_bundle(tmp_path) == sphinx_offline.plotly_python_bundle()
    basic = tmp_path / "node_modules" / "plotly.js-basic-dist-min" / "plotly-basic.min.js"
    basic.parent.mkdir(parents=True)
    basic.write_text("/**\n* plotly.js (basic - minified) v4.1.1\n*/")
    assert sphinx_offline.plotly_bundle(tmp_path) == basic
    assert sphinx_offline.plotly_js_version(basic) == "4.1.1"
    own = tmp_path / "vendor" / "p.js"
    own.parent.mkdir()
    own.write_text("/** plotly.js v4.1.1 */")
    assert sphinx_offline.plotly_bundle(tmp_path, "vendor/p.js") == own
    with pytest.raises(RuntimeError, match="coursekit_plotly_js"):
        sphinx_offline.plotly_bundle(tmp_path, "missing.js")
    assert sphinx_offline.plotly_static_path(basic) == "_static/plotly/plotly-basic.min.js"
    full = sphinx_offline.plotly_python_bundle()
    from plotly.offline import get_plotlyjs_version

    assert sphinx_offline.plotly_js_version(full) == get_plotlyjs_version()


def test_copy_plotly(tmp_path):
    src = tmp_path / "pkg"
    src.mkdir()
    (src / "plotly-basic.min.js").write_text("x")
    (src / "LICENSE").write_text("MIT")
    target = sphinx_offline.copy_plotly(src / "plotly-basic.min.js", tmp_path / "_static")
    assert target.read_text() == "x"
    assert (tmp_path / "_static" / "plotly" / "LICENSE").read_text() == "MIT"
