"""Views: everything that turns computed data into something a reader sees.

Tables (:mod:`coursekit.views.tables`), audit tables and the errata page
(:mod:`coursekit.views.audit`), figures and diagrams (:mod:`coursekit.views.figures`)
and the root-locus explorers, static (:mod:`coursekit.views.explorer_static`) and
live (:mod:`coursekit.views.explorer_live`). The top layer of the package: it may
import any other layer, and nothing below imports it.
"""
