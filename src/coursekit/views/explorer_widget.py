"""The root-locus explorer in both hosts: an anywidget live, a static embed in the book.

One JavaScript module, :func:`coursekit.views.explorer_web.bundle` (the entry
``views/explorer_web/explorer.js`` with the modules it imports, as one ES module), draws
the explorer and computes everything a move needs in the browser. It runs in two hosts:

* **live** (JupyterLab, Notebook): :class:`RootLocusExplorer`, an
  :class:`anywidget.AnyWidget` whose ``_esm`` is that module's text (anywidget loads one
  module, from a blob URL, so the modules' relative imports could not resolve). Its synced traits are the
  explorer's state: the plant data (``plants``, from
  :func:`coursekit.views.explorer_web.plants_data`, the numbers come from coursekit and
  never from the JavaScript), the chosen ``plant_id``, the two zeros ``pd_zero`` and
  ``pi_zero``, the loop ``gain``, the requirements ``overshoot_pct`` and
  ``settling_time``, the ``sample_time`` of the zero-order-hold loop, and the
  ``message`` line the page shows. Dragging in the page updates them; setting them in
  Python moves the explorer. Values set in Python are validated (a ``ValueError`` names
  the parameter), so a notebook cell can continue from where the student dragged to:
  ``w.pd_zero``, ``w.params()``, ``w.pid_gains()``, ``w.update_kwargs()``.
* **static** (the built book, no kernel, offline): :func:`explorer_html` writes a
  ``<div class="ck-explorer">`` holding the plant data as a
  ``<script type="application/json">`` child, and a ``<script type="module">`` that
  imports ``mountStatic`` from the book's shipped copy of the module,
  ``../_static/coursekit-explorer.js`` (relative to a page in ``notebooks/``;
  :mod:`coursekit.sphinx_offline` writes the same bundle there once per site).

:func:`explorer` picks the host: the widget when a live kernel runs
(:func:`coursekit.views.live.live_kernel`, forced by the environment
variable ``COURSEKIT_LIVE_WIDGETS``), otherwise a :class:`StaticExplorer` whose
``_repr_html_`` is the static embed. So the same notebook cell shows the same explorer
in the book and in JupyterLab.
"""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any

import anywidget
import traitlets

from coursekit.design import rootlocus
from coursekit.views import explorer_web
from coursekit.views.embed import mount_script, script_json
from coursekit.views.explorer_web import check_param, plant_by_id
from coursekit.views.live import live_kernel

__all__ = ["ESM_PATH", "PARAMS", "STATIC_URL", "RootLocusExplorer", "StaticExplorer",
           "explorer", "explorer_html", "start_values"]

#: The entry of the browser module both hosts run (as :func:`~coursekit.views.explorer_web.bundle`).
ESM_PATH = Path(explorer_web.EXPLORER_JS).resolve()
#: Where a notebook page of the built book finds the shipped copy of the bundle.
STATIC_URL = "../_static/coursekit-explorer.js"

#: The explorer's numeric state (the controls of one position).
PARAMS = explorer_web.PARAMS


def _plants() -> list[dict[str, Any]]:
    return explorer_web.plants_data()


def start_values(plant: dict[str, Any], values: dict[str, Any]) -> dict[str, float]:
    """``plant``'s starting design with ``values`` (some of :data:`PARAMS`) put in, each checked."""
    unknown = sorted(set(values) - set(PARAMS))
    if unknown:
        raise ValueError(f"values must be among {PARAMS}, got {unknown}")
    start = {k: float(plant["defaults"][k]) for k in PARAMS}
    t_final = plant["defaults"].get("t_final")
    start.update({k: check_param(k, v, t_final) for k, v in values.items()})
    return start


class _Param(traitlets.Float):
    """A float trait checked by :func:`check_param` (a ``ValueError`` naming it), set in Python or by the page."""

    def validate(self, obj: Any, value: Any) -> float:
        return check_param(str(self.name), value)


class RootLocusExplorer(anywidget.AnyWidget):
    """The live explorer: the bundle of :data:`ESM_PATH` as a widget, its state as synced traits.

    ``RootLocusExplorer(plant_id=None, **values)``: ``plant_id`` is one of the ``id``
    of :func:`coursekit.views.explorer_web.plants_data` (default: the first, the
    robot as published); the other traits start at that plant's ``defaults``
    unless given in ``values`` (e.g. ``**other.params()``, or the thesis's controller
    on another plant version).
    """

    _esm = explorer_web.bundle()

    plants = traitlets.List(traitlets.Dict()).tag(sync=True)
    plant_id = traitlets.Unicode("").tag(sync=True)
    pd_zero = _Param(0.0).tag(sync=True)
    pi_zero = _Param(0.0).tag(sync=True)
    gain = _Param(1.0).tag(sync=True)
    overshoot_pct = _Param(10.0).tag(sync=True)
    settling_time = _Param(1.0).tag(sync=True)
    sample_time = _Param(0.005).tag(sync=True)
    message = traitlets.Unicode("").tag(sync=True)

    def __init__(self, plant_id: str | None = None, **values: Any) -> None:
        plants = _plants()
        plant = plant_by_id(plants, plant_id)
        super().__init__(plants=plants, plant_id=plant["id"], **start_values(plant, values))

    @traitlets.validate("sample_time")
    def _check_sample_time(self, proposal: Any) -> float:
        # at most the response's length (the page refuses a longer one the same way)
        plant = plant_by_id(self.plants, self.plant_id or None) if self.plants else None
        t_final = plant["defaults"].get("t_final") if plant else None
        return check_param("sample_time", proposal["value"], t_final)

    @traitlets.validate("plant_id")
    def _check_plant_id(self, proposal: Any) -> str:
        return str(plant_by_id(self.plants, proposal["value"])["id"])

    @property
    def plant(self) -> dict[str, Any]:
        """The current plant version's data (one dict of :func:`~coursekit.views.explorer_web.plants_data`)."""
        return plant_by_id(self.plants, self.plant_id)

    def params(self) -> dict[str, float]:
        """The current zeros, gain, requirements and sample time (``explorer(plant_id, **w.params())`` starts there)."""
        return {k: float(getattr(self, k)) for k in PARAMS}

    def update_kwargs(self) -> dict[str, float]:
        """The current position as the keyword arguments of :func:`coursekit.design.explorer.update`."""
        out = {k: v for k, v in self.params().items() if k != "sample_time"}
        out["t_final"] = float(self.plant["defaults"]["t_final"])
        return out

    def pid_gains(self) -> tuple[float, float, float]:
        """``(Kp, Ki, Kd)`` of ``C(s) = K (s + z_PD)(s + z_PI)/s`` at the current position."""
        return rootlocus.pid_gains(self.pd_zero, self.pi_zero, self.gain)

    def reference(self) -> dict[str, Any]:
        """What the page shows now, computed by Python (:func:`coursekit.views.explorer_web.reference`)."""
        return explorer_web.reference(self.plant, self.params())

    def reset(self, plant_id: str | None = None) -> None:
        """Back to the starting design of ``plant_id`` (default: the current plant)."""
        plant = plant_by_id(self.plants, plant_id or self.plant_id)
        with self.hold_sync():  # one message to the page, with every trait
            self.plant_id = plant["id"]
            for k in PARAMS:
                setattr(self, k, plant["defaults"][k])





def explorer_html(plant_id: str | None = None, *, url: str = STATIC_URL, **values: Any) -> str:
    """The static embed of the explorer on ``plant_id`` (see the module docstring).

    The JSON child holds every plant version (so the page can switch plant), the
    chosen ``plant_id`` and the starting values (the plant's defaults, with ``values``
    put in): ``{"plants": [...], "plant_id": ..., "pd_zero": ..., ...}``. ``url``:
    where the page imports the module from.
    """
    state = explorer_web.static_state(plant_id)
    plant = plant_by_id(state["plants"], state["plant_id"])
    state.update(start_values(plant, values))
    pid = html.escape(str(plant["id"]), quote=True)
    label = html.escape(f"root-locus explorer: {plant.get('label', plant['id'])}", quote=True)
    return (f'<div class="ck-explorer" data-plant="{pid}" role="group" aria-label="{label}">\n'
            f'<script type="application/json">{script_json(state)}</script>\n'
            '<p class="ck-explorer-fallback">The root-locus explorer starts here: it runs in '
            "the browser, from this book's <code>_static/coursekit-explorer.js</code>. In "
            "JupyterLab, run the cell to get it as a live widget.</p>\n"
            f"{mount_script('explorer', url, what='The explorer')}\n</div>")


class StaticExplorer:
    """The explorer for a page without a kernel: its ``_repr_html_`` is :func:`explorer_html`."""

    def __init__(self, plant_id: str | None = None, **values: Any) -> None:
        plant = plant_by_id(_plants(), plant_id)
        self.plant_id = str(plant["id"])
        self.values = {k: check_param(k, v) for k, v in values.items()}
        start_values(plant, self.values)  # refuses unknown names

    def _repr_html_(self) -> str:
        return explorer_html(self.plant_id, **self.values)

    def __repr__(self) -> str:
        return f"root-locus explorer on {self.plant_id} (runs in the browser of the built book)"


def explorer(plant_id: str | None = None, **values: Any) -> RootLocusExplorer | StaticExplorer:
    """The explorer on ``plant_id`` starting at ``values``: the live widget in a live kernel, else the static embed."""
    if live_kernel():
        return RootLocusExplorer(plant_id, **values)
    return StaticExplorer(plant_id, **values)
