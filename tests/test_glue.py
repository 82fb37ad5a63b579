"""coursekit.views.glue: MyST-NB's glue when installed, a plain stand-in when not (issue 22, item 1)."""

from __future__ import annotations

import pytest

from coursekit.views import glue as glue_mod


def test_with_myst_nb_it_is_myst_nbs_glue(monkeypatch: pytest.MonkeyPatch) -> None:
    calls = []
    monkeypatch.setattr(glue_mod, "_myst_glue", lambda name, value, display=True: calls.append((name, value, display)))
    glue_mod.glue("k", 1.5, display=False)
    assert calls == [("k", 1.5, False)]


def test_without_myst_nb_it_displays_only_what_is_asked(monkeypatch: pytest.MonkeyPatch) -> None:
    shown = []
    monkeypatch.setattr(glue_mod, "_myst_glue", None)
    monkeypatch.setattr("IPython.display.display", lambda value: shown.append(value))
    glue_mod.glue("hidden", 2.0, display=False)
    glue_mod.glue("shown", 3.0)
    assert shown == [3.0]


@pytest.mark.parametrize("name", ["", None, 3])
def test_a_bad_name_is_refused(name: object) -> None:
    with pytest.raises(ValueError, match="name must be a non-empty string"):
        glue_mod.glue(name, 1.0)  # type: ignore[arg-type]


def test_every_chapter_imports_glue_from_the_package_after_its_version_check() -> None:
    """A downloaded chapter must not need MyST-NB: its first code cell checks coursekit and then
    imports glue from it, never from myst_nb."""
    import json
    from pathlib import Path

    for path in sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("*.ipynb")):
        cells = [c for c in json.loads(path.read_text())["cells"] if c["cell_type"] == "code"]
        text = "".join("".join(c["source"]) for c in cells)
        assert "myst_nb" not in text, path.name
        first = "".join(cells[0]["source"])
        assert "from coursekit.views.glue import glue" in first and "expect_version" in first, path.name
        assert first.index("from coursekit.views.glue import glue") > first.index("expect_version"), path.name
