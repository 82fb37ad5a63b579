"""Chapter 7's twin explorer in both hosts: an anywidget live, a static embed in the book; no kernel needed.

One JavaScript module, :func:`coursekit.views.twin_web.bundle` (the entry
``views/twin_web/twin_explorer.js`` with ``twin.js``, the firmware twin, and the explorer's
state, views and page modules), reruns :func:`coursekit.sim.twin.run` in the browser at every
change: the law, its gains, the micro-step mode, the wiring, the IMU's noise, the release tilt,
a push and the run's length (:mod:`coursekit.views.twin_web.state`). It runs in two hosts:

* **live** (JupyterLab): :class:`TwinExplorer`, an :class:`anywidget.AnyWidget` whose ``_esm``
  is that module's text. Its synced traits are the state (``law``, ``gains``, ``microstep``,
  ``wiring_sign``, ``noise``, ``initial_tilt``, ``push_force``, ``push_start``,
  ``push_duration``, ``duration``), the ``data`` the page builds its config from
  (:func:`coursekit.views.twin_web.state.explorer_data`) and the page's ``message``. Moving a
  control updates them; setting them in Python moves the page. A value set in Python is
  checked against the whole state (a :class:`ValueError` names the field, and nothing
  changes); :meth:`TwinExplorer.update` sets several at once. :meth:`TwinExplorer.run` is the
  Python run of what the page shows, for cross-checks, and :meth:`TwinExplorer.describe` adds
  what only Python computes (the torque and grip the run needs).
* **static** (the built book, offline): :func:`twin_explorer_html` writes a
  ``<div class="ck-twin">`` holding :func:`coursekit.views.twin_web.state.static_state` as a
  ``<script type="application/json">`` child and a ``<script type="module">`` that imports
  ``mountStatic`` from ``../_static/coursekit-twin.js`` (written once per site by
  :mod:`coursekit.sphinx_offline`).

:func:`twin_explorer` picks the host (:func:`coursekit.views.live.live_kernel`), so one notebook
cell shows the same explorer in JupyterLab and in the book.
"""

from __future__ import annotations

import html
from typing import Any

import anywidget
import traitlets

from coursekit.sim.twin import TwinRun
from coursekit.views import twin_web
from coursekit.views.embed import mount_script, script_json
from coursekit.views.live import live_kernel
from coursekit.views.twin_web import state as ts

__all__ = ["STATIC_URL", "StaticTwinExplorer", "TwinExplorer", "twin_explorer", "twin_explorer_html"]

#: Where a notebook page of the built book finds the shipped copy of the bundle.
STATIC_URL = "../_static/coursekit-twin.js"


class StateError(traitlets.TraitError, ValueError):
    """A refused value (a :class:`ValueError` naming the field; traitlets undoes a held change on it)."""


def _checked(widget: TwinExplorer, name: str, value: Any) -> dict[str, Any]:
    """The state with ``value`` for trait ``name``, checked (gains back to the law's when the law changes)."""
    current = {k: getattr(widget, k) for k in ts.STATE_KEYS}
    current[name] = value
    if name == "law" and value in ts.LAW_IDS and set(current["gains"]) != {g.name for g in ts.law_by_id(value).gains}:
        current["gains"] = {}
    try:
        return ts.check_state(current)
    except ValueError as exc:
        raise StateError(str(exc)) from None


class TwinExplorer(anywidget.AnyWidget):
    """The live twin explorer: the bundle as a widget, its state as synced traits (see the module docstring).

    ``TwinExplorer(**values)``: the state starts at
    :func:`coursekit.views.twin_web.state.default_state` with ``values`` (keys of
    :data:`~coursekit.views.twin_web.state.STATE_KEYS`) put in and checked.
    """

    _esm = twin_web.bundle()

    data = traitlets.Dict().tag(sync=True)
    law = traitlets.Unicode("listing").tag(sync=True)
    gains = traitlets.Dict().tag(sync=True)
    microstep = traitlets.Int(4).tag(sync=True)
    wiring_sign = traitlets.Int(-1).tag(sync=True)
    noise = traitlets.Bool(False).tag(sync=True)
    initial_tilt = traitlets.Float(0.0).tag(sync=True)
    push_force = traitlets.Float(0.0).tag(sync=True)
    push_start = traitlets.Float(0.0).tag(sync=True)
    push_duration = traitlets.Float(0.1).tag(sync=True)
    duration = traitlets.Float(5.0).tag(sync=True)
    message = traitlets.Unicode("").tag(sync=True)

    def __init__(self, **values: Any) -> None:
        start = ts.static_state(**values)
        super().__init__(**start)

    @traitlets.validate(*ts.STATE_KEYS)
    def _check(self, proposal: Any) -> Any:
        name = proposal["trait"].name
        if not self.data:                      # during __init__, before the state is complete
            return proposal["value"]
        return _checked(self, name, proposal["value"])[name]

    _keep_gains = False     # set while the page's state or update(gains=...) arrives with the law

    @traitlets.observe("law")
    def _law_changed(self, change: Any) -> None:
        # a law set alone starts at its own gains; with its gains (from the page, or update) it keeps them
        names = {g.name for g in ts.law_by_id(change["new"]).gains}
        if not self._keep_gains or set(self.gains) != names:
            self.gains = ts.gains_of(change["new"], self.microstep)

    def set_state(self, sync_data: dict[str, Any]) -> None:
        """What the page sends (its whole state after a move), checked together."""
        self._keep_gains = "gains" in sync_data
        try:
            super().set_state(sync_data)
        finally:
            self._keep_gains = False

    def state(self) -> dict[str, Any]:
        """The current state (what the page runs), as :func:`~coursekit.views.twin_web.state.check_state` returns it."""
        return ts.check_state({k: getattr(self, k) for k in ts.STATE_KEYS})

    def update(self, **values: Any) -> None:
        """Set several traits at once (checked together: a push and a longer run in one step)."""
        state = ts.check_state({**self.state(), **({"gains": {}} if "law" in values and "gains" not in values
                                                     else {}), **values})
        self._keep_gains = True
        try:
            with self.hold_trait_notifications(), self.hold_sync():
                for k in ts.STATE_KEYS:
                    if getattr(self, k) != state[k]:
                        setattr(self, k, state[k])
        finally:
            self._keep_gains = False

    def reset(self, law: str | None = None) -> None:
        """Back to the starting state (with ``law``: that law, its starting gains)."""
        self.update(**ts.default_state(), **({"law": law, "gains": ts.gains_of(law)} if law else {}))

    def config(self) -> dict[str, Any]:
        """The JSON ``twin.js`` runs for the current state (:func:`~coursekit.views.twin_web.state.state_config`)."""
        return ts.state_config(self.state())

    def run(self) -> TwinRun:
        """The Python run of what the page shows: :func:`coursekit.sim.twin.run` of the current state."""
        return ts.state_run(self.state())

    def reference(self) -> dict[str, Any]:
        """:meth:`run` with the keys the page's run has (:func:`coursekit.views.twin_web.reference`)."""
        return twin_web.reference(self.run())

    def describe(self) -> str:
        """The run in words with what the page does not compute: the torque and the grip it needs."""
        from coursekit.views.twin_widget import describe

        return describe(self.run())





def twin_explorer_html(*, url: str = STATIC_URL, **values: Any) -> str:
    """The static embed of the twin explorer, starting at ``values`` (see the module docstring).

    The JSON child is :func:`coursekit.views.twin_web.state.static_state` of ``values``; ``url``: where
    the page imports the module from.
    """
    state = ts.static_state(**values)
    return ('<div class="ck-twin" role="group" aria-label="firmware twin explorer: the robot on its firmware, '
            'rerun in the browser">\n'
            f'<script type="application/json">{script_json(state)}</script>\n'
            '<p class="ck-twin-fallback">The twin explorer starts here: it runs the firmware twin in the '
            "browser, from this book's <code>_static/coursekit-twin.js</code>. In JupyterLab, run the cell "
            "to get it as a live widget.</p>\n"
            f"{mount_script('twin', html.escape(url, quote=True), what='The twin explorer')}\n</div>")


class StaticTwinExplorer:
    """The twin explorer for a page without a kernel: its ``_repr_html_`` is :func:`twin_explorer_html`."""

    def __init__(self, **values: Any) -> None:
        self.values = dict(values)
        ts.check_state(self.values)              # refuses a bad start here, not in the page

    def _repr_html_(self) -> str:
        return twin_explorer_html(**self.values)

    def __repr__(self) -> str:
        state = ts.check_state(self.values)
        return f"firmware twin explorer ({state['law']}, 1/{state['microstep']} step; runs in the browser of the built book)"


def twin_explorer(**values: Any) -> TwinExplorer | StaticTwinExplorer:
    """The twin explorer starting at ``values``: the live widget in a live kernel, else the static embed."""
    if live_kernel():
        return TwinExplorer(**values)
    return StaticTwinExplorer(**values)
