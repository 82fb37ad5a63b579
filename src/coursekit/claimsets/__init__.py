"""The claims of each chapter, one module per topic.

Each module exposes ``claims() -> list[Claim]``; :func:`all_claims` collects
them in book order (:data:`MODULES`), and
:func:`coursekit.claimsets.registry.default_registry` holds them as the
course's one registry. Add a module here when a chapter adds claims.
"""

from __future__ import annotations

import dataclasses

from coursekit.claims import Claim
from coursekit.claimsets import (
    balancing,
    closing_loops,
    course,
    course_estimation,
    course_firmware,
    course_frequency,
    course_identification,
    course_requirements,
    course_statespace,
    discrete_loop,
    discrete_pid,
    firmware_build,
    parameters,
    pid_theory,
    plausibility_propeller,
    plausibility_robot,
    propeller_model,
    propeller_results,
    propeller_tuning,
    rootlocus_design,
    rootlocus_results,
    source_figures,
    twin,
    twip_model,
    vector_labels,
)

#: The chapters' claim modules, in book order.
MODULES = (parameters, plausibility_robot, twip_model, pid_theory, rootlocus_design, rootlocus_results, discrete_pid,
           discrete_loop, closing_loops, twin, balancing, firmware_build, plausibility_propeller, propeller_model, propeller_tuning, propeller_results,
           source_figures, course, course_identification, course_requirements, course_firmware,
           course_statespace, course_estimation, course_frequency)


def all_claims() -> list[Claim]:
    out: list[Claim] = []
    for module in MODULES:
        out.extend(module.claims())
    named = vector_labels.LABELS
    unknown = set(named) - {c.id for c in out}
    if unknown:
        raise ValueError(f"vector_labels.LABELS names claims that do not exist: {sorted(unknown)}")
    return [dataclasses.replace(c, labels=named[c.id]) if c.id in named and not c.labels else c for c in out]
