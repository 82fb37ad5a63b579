"""The design studio in both hosts: an anywidget live, a static embed in the book.

One JavaScript module, :func:`coursekit.views.explorer_web.studio.bundle` (the entry
``views/explorer_web/studio.js`` with the modules it imports), draws the studio's four linked
views (root locus, Bode, Nyquist, step) and computes everything a move needs in the browser:

* **live** (JupyterLab): :class:`DesignStudio`, an :class:`anywidget.AnyWidget` whose ``_esm``
  is that module. Its synced traits: ``plants`` (with each plant's starting compensator and
  requirements, :func:`coursekit.views.explorer_web.studio.studio_plants`), ``plant_id``,
  ``compensator`` (``{gain, zeros, poles}``, :mod:`coursekit.design.compensator`),
  ``requirements``, ``sample_time`` and the ``message`` the page shows. Values set in Python are
  validated (a ``ValueError`` names the field). ``w.controller()`` is the compensator as a
  ``control.TransferFunction``; ``w.set_controller(tf)`` puts one (a transfer function, a
  :class:`~coursekit.design.compensator.Compensator` or its JSON) into the page.
* **static** (the built book, no kernel): :func:`studio_html` writes a ``<div class="ck-studio">``
  with the state as JSON and a module script importing ``mountStudioStatic`` from the book's copy
  of the bundle, ``../_static/coursekit-studio.js`` (:mod:`coursekit.sphinx_offline`).

:func:`design_studio` picks the host (the widget in a live kernel, else :class:`StaticStudio`).
"""

from __future__ import annotations

import html
from typing import Any

import anywidget
import control
import traitlets

from coursekit.design.compensator import Compensator
from coursekit.views.embed import mount_script, script_json
from coursekit.views.explorer_web import plant_by_id, studio
from coursekit.views.live import live_kernel

__all__ = ["STATIC_URL", "DesignStudio", "StaticStudio", "design_studio", "studio_html"]

#: Where a notebook page of the built book finds the shipped copy of the studio's bundle.
STATIC_URL = "../_static/coursekit-studio.js"


class DesignStudio(anywidget.AnyWidget):
    """The live studio: ``DesignStudio(plant_id=None, controller=None, requirements=None, sample_time=None)``."""

    _esm = studio.bundle()

    plants = traitlets.List(traitlets.Dict()).tag(sync=True)
    plant_id = traitlets.Unicode("").tag(sync=True)
    compensator = traitlets.Dict().tag(sync=True)
    requirements = traitlets.Dict().tag(sync=True)
    sample_time = traitlets.Float(0.005).tag(sync=True)
    message = traitlets.Unicode("").tag(sync=True)

    def __init__(self, plant_id: str | None = None, controller: Any = None,
                 requirements: dict[str, Any] | None = None, sample_time: float | None = None) -> None:
        state = studio.studio_state(plant_id, controller=controller, requirements=requirements, sample_time=sample_time)
        super().__init__(plants=state["plants"], plant_id=state["plant_id"], compensator=state["compensator"],
                         requirements=state["requirements"], sample_time=state["sample_time"])

    @traitlets.validate("compensator")
    def _check_compensator(self, proposal: Any) -> dict[str, Any]:
        return studio.as_compensator(proposal["value"]).to_json()

    @traitlets.validate("requirements")
    def _check_requirements(self, proposal: Any) -> dict[str, Any]:
        return studio.check_requirements(proposal["value"])

    @traitlets.validate("sample_time")
    def _check_sample_time(self, proposal: Any) -> float:
        plant = plant_by_id(self.plants, self.plant_id or None) if self.plants else None
        return studio.check_sample_time(plant, proposal["value"])

    @traitlets.validate("plant_id")
    def _check_plant_id(self, proposal: Any) -> str:
        return str(plant_by_id(self.plants, proposal["value"])["id"])

    @property
    def plant(self) -> dict[str, Any]:
        """The current plant version's data."""
        return plant_by_id(self.plants, self.plant_id)

    def controller(self) -> control.TransferFunction:
        """The compensator the page shows now, as a ``control.TransferFunction``."""
        return Compensator.from_json(self.compensator).tf

    def set_controller(self, controller: Any) -> None:
        """Put ``controller`` (a transfer function, a Compensator or its JSON) into the page."""
        self.compensator = studio.as_compensator(controller).to_json()

    def state(self) -> dict[str, Any]:
        """The state ``studioCompute`` takes: compensator, requirements, sample time."""
        return {"compensator": dict(self.compensator), "requirements": dict(self.requirements),
                "sample_time": float(self.sample_time)}

    def reference(self) -> dict[str, Any]:
        """What the page shows now, computed by Python (:func:`coursekit.views.explorer_web.studio.reference`)."""
        return studio.reference(self.plant, self.state())

    def reset(self, plant_id: str | None = None) -> None:
        """Back to the starting design of ``plant_id`` (default: the current plant)."""
        plant = plant_by_id(self.plants, plant_id or self.plant_id)
        with self.hold_sync():
            self.plant_id = plant["id"]
            self.compensator = plant["studio"]["compensator"]
            self.requirements = plant["studio"]["requirements"]
            self.sample_time = plant["defaults"]["sample_time"]




def studio_html(plant_id: str | None = None, *, controller: Any = None, requirements: dict[str, Any] | None = None,
                sample_time: float | None = None, url: str = STATIC_URL) -> str:
    """The static embed of the studio on ``plant_id`` (its JSON: :func:`~coursekit.views.explorer_web.studio.studio_state`)."""
    state = studio.studio_state(plant_id, controller=controller, requirements=requirements, sample_time=sample_time)
    plant = plant_by_id(state["plants"], state["plant_id"])
    pid = html.escape(str(plant["id"]), quote=True)
    label = html.escape(f"design studio: {plant.get('label', plant['id'])}", quote=True)
    return (f'<div class="ck-studio" data-plant="{pid}" role="group" aria-label="{label}">\n'
            f'<script type="application/json">{script_json(state)}</script>\n'
            '<p class="ck-studio-fallback">The design studio starts here: it runs in the browser, '
            "from this book's <code>_static/coursekit-studio.js</code>. In JupyterLab, run the cell "
            "to get it as a live widget.</p>\n"
            f"{mount_script('studio', url, what='The design studio', mount='mountStudioStatic')}\n</div>")


class StaticStudio:
    """The studio for a page without a kernel: its ``_repr_html_`` is :func:`studio_html`."""

    def __init__(self, plant_id: str | None = None, controller: Any = None,
                 requirements: dict[str, Any] | None = None, sample_time: float | None = None) -> None:
        studio.studio_state(plant_id, controller=controller, requirements=requirements, sample_time=sample_time)  # refuses bad input now
        self.args = (plant_id, controller, requirements, sample_time)

    def _repr_html_(self) -> str:
        plant_id, controller, requirements, sample_time = self.args
        return studio_html(plant_id, controller=controller, requirements=requirements, sample_time=sample_time)

    def __repr__(self) -> str:
        return f"design studio on {self.args[0] or 'the first plant'} (runs in the browser of the built book)"


def design_studio(plant_id: str | None = None, controller: Any = None, requirements: dict[str, Any] | None = None,
                  sample_time: float | None = None) -> DesignStudio | StaticStudio:
    """The studio: the live widget in a live kernel, else the static embed (the same cell in both)."""
    if live_kernel():
        return DesignStudio(plant_id, controller, requirements, sample_time)
    return StaticStudio(plant_id, controller, requirements, sample_time)
