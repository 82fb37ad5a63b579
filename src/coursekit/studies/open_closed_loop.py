"""Chapter 4's data from chapter 6: how the thesis's PID does on every version of the robot's plant.

Chapter 4 (the robot's open and closed loop) ends with the thesis's discrete PID
on each plant version at the thesis's sample time; the full study is chapter 6
(:mod:`coursekit.studies.discrete_pid`, :mod:`coursekit.studies.sample_time`).
:func:`coursekit.views.figures.discrete_pid.twip_discrete_summary_table` lays it out.
"""

from __future__ import annotations

from coursekit.design.discretization import THESIS_SAMPLE_TIME
from coursekit.plants import ROBOT
from coursekit.studies.discrete_pid import DiscreteLoopStudy, twip_thesis_loop

__all__ = ["twip_discrete_summary"]


def twip_discrete_summary(sample_time: float = THESIS_SAMPLE_TIME) -> dict[str, DiscreteLoopStudy]:
    """The thesis's PID (Eqs. (86)-(88)) at ``sample_time`` on every version of the robot's plant,
    by version, in the order of ``ROBOT.versions``."""
    return {version: twip_thesis_loop(version, sample_time) for version in ROBOT.versions}
