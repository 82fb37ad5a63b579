"""Views: everything that turns computed data into something a reader sees.

Tables (:mod:`coursekit.views.tables`), audit tables and the errata page
(:mod:`coursekit.views.audit`), figures and diagrams (:mod:`coursekit.views.figures`)
the root-locus explorer (:mod:`coursekit.views.explorer_web`, the browser module and its
plant data; :mod:`coursekit.views.explorer_widget`, the same module as a JupyterLab widget
or embedded in the static book) and whether a live kernel runs (:mod:`coursekit.views.live`).
The top layer of the package: it may
import any other layer, and nothing below imports it.
"""
