"""The course's plants behind one interface (:mod:`coursekit.plants.base`).

``ROBOT`` (cintra2021's two-wheeled inverted pendulum) and ``PROPELLER``
(teles2019's propeller pendulum) are registered on import; a new plant is one
module with a :class:`Plant` subclass and a :func:`register` call.
"""

from coursekit.plants import base
from coursekit.plants.base import (
    ExplorerPreset,
    LinearModel,
    Plant,
    Signal,
    all_plants,
    get_plant,
    register,
    unregister,
)
from coursekit.plants.robot import ROBOT
from coursekit.plants.propeller import PROPELLER

__all__ = ["PROPELLER", "ROBOT", *base.__all__]
