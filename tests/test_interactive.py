"""coursekit.interactive (static plotly explorers) and coursekit.sphinx_offline's plotly.js shipping."""

from __future__ import annotations

import json
import re
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from coursekit import explorer, interactive, sphinx_offline
from coursekit.explorer import PLANT_NAMES

TWIP, TWIP_CORRECTED, PROPELLER = PLANT_NAMES
CASES = [(TWIP, "pd_zero"), (TWIP, "pi_zero"), (TWIP, "gain"), (PROPELLER, "pd_zero")]


@pytest.fixture(scope="module")
def built() -> dict[tuple[str, str], interactive.StaticExplorer]:
    return {case: interactive.static_explorer(*case) for case in CASES}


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
    got = interactive.decode_array(stored)
    want = np.asarray(direct, dtype=float)
    assert got.shape == want.shape
    both_nan = np.isnan(got) & ~(np.abs(want) <= np.finfo(np.float32).max)  # inf, nan, or beyond float32
    ok = both_nan | np.isclose(got, want, rtol=6e-6, atol=1e-6 * max(1.0, float(np.nanmax(np.abs(
        np.where(np.isfinite(want), want, 0.0))))))
    assert ok.all(), f"{(~ok).sum()} values differ, e.g. {got[~ok][:3]} vs {want[~ok][:3]}"


@pytest.mark.parametrize("case", CASES)
def test_every_frame_equals_a_direct_update(case, built):
    """Decode the HTML the book embeds and compare each frame with explorer.update."""
    se = built[case]
    html = se.to_html()
    data, layout, frames = _payload(html, se.div_id)
    assert len(frames) == len(se.values) == len(layout["sliders"][0]["steps"])
    plant = explorer.plant_choices()[se.plant_name]
    varying = interactive._VARYING[se.vary]
    for i, frame in enumerate(frames):
        state = explorer.update(plant, **se.update_kwargs(i))
        locus = interactive._branches(state.locus)
        expected = {
            "locus": (locus.real, locus.imag),
            "open-loop zeros": (state.open_loop_zeros.real, state.open_loop_zeros.imag),
            "closed-loop poles": (state.closed_loop_poles.real, state.closed_loop_poles.imag),
            "step response": (state.t, state.y),
        }
        assert frame["traces"] == [interactive.TRACES.index(t) for t in varying]
        for trace, name in zip(frame["data"], varying):
            _same(trace["x"], expected[name][0])
            _same(trace["y"], expected[name][1])
        step = layout["sliders"][0]["steps"][i]
        assert step["args"][0] == [frame["name"]]
        assert state_title_numbers(frame["layout"]["title"]["text"], state)
    # the figure's initial data is the active step's
    active = layout["sliders"][0]["active"]
    state = explorer.update(plant, **se.update_kwargs(active))
    _same(data[interactive.TRACES.index("step response")]["y"], state.y)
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
    a = -float(explorer.plant_choices()[TWIP].den[0][0][-1])
    assert any(abs(v - round(np.sqrt(a), 4)) < 1e-9 for v in se.values)  # on the stable plant pole
    g = built[(TWIP, "gain")]
    assert 0.0 in g.values and g.values[g.active] == pytest.approx(1.7924)


@pytest.mark.parametrize("case", CASES)
def test_html_is_offline_deterministic_and_small(case, built):
    se = built[case]
    html = se.to_html()
    assert not re.search(r"(?:https?:)?//[a-z0-9.-]+\.[a-z]{2,}", html, re.I), "external URL in the HTML"
    assert "<script src" not in html and "require(" not in html
    assert "application/vnd.plotly" not in html
    assert f'id="{se.div_id}"' in html and 'class="plotly-graph-div"' in html
    assert sphinx_offline.page_has_plotly_figure(html)
    assert interactive.static_explorer(*case).to_html() == html  # same bytes every run
    assert len(html) < 600_000


def test_display_object_is_html_not_the_plotly_mime_type():
    obj = interactive.static_explorer_html(TWIP, "gain")
    bundle = obj._repr_html_()
    assert bundle.lstrip().startswith("<div")
    assert not hasattr(obj, "_repr_mimebundle_") or "application/vnd.plotly.v1+json" not in (
        obj._repr_mimebundle_() or {})


def test_quantize_and_decode_round_trip():
    x = np.array([0.0, 1.23456789, -9.87654321e5, 3e-7, np.inf, -np.inf, np.nan])
    q = interactive.quantize(x)
    assert q.dtype == np.float32
    assert np.allclose(q[:4], [0.0, 1.23457, -9.87654e5, 3e-7], rtol=1e-6)
    assert np.isnan(q[4:]).all()
    back = interactive.decode_array(interactive.typed_array(x))
    assert np.allclose(back[:4], q[:4]) and np.isnan(back[4:]).all()


def test_validated_figure_builds():
    fig = interactive.static_explorer(PROPELLER, "gain").as_figure()
    assert len(fig.data) == len(interactive.TRACES) and len(fig.frames) > 2


def test_bad_arguments():
    with pytest.raises(ValueError, match="vary"):
        interactive.static_explorer(TWIP, "k")
    with pytest.raises(ValueError, match="plant_name"):
        interactive.static_explorer("plant")
    with pytest.raises(ValueError, match="values"):
        interactive.static_explorer(TWIP, "gain", values=[1.0])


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
    figure_html = interactive.static_explorer(TWIP, "gain").to_html()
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
