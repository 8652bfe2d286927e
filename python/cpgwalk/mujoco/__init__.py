"""The MuJoCo twin of cpgwalk's rapier world: the robot (:mod:`.model`) and the paper's closed loop on it
(:mod:`.episode`).

MuJoCo is an optional extra (``pip install "cpgwalk[mujoco]"``): importing this package does not import it; the
functions that need it do, and raise :class:`MujocoMissingError` when it is missing.
"""

from .episode import (
    SUPPORTED_PERTURBATIONS,
    UNSUPPORTED_PERTURBATIONS,
    Episode,
    Settings,
    derived,
    mujoco_episode,
    settings_of,
)
from .model import CONTACT_BITS, INSTALL_HINT, MujocoMissingError, MujocoRobot, build, import_mujoco, urdf_text

__all__ = [
    "CONTACT_BITS",
    "INSTALL_HINT",
    "SUPPORTED_PERTURBATIONS",
    "UNSUPPORTED_PERTURBATIONS",
    "Episode",
    "MujocoMissingError",
    "MujocoRobot",
    "Settings",
    "build",
    "derived",
    "import_mujoco",
    "mujoco_episode",
    "settings_of",
    "urdf_text",
]
