"""cpgwalk: biped walking with an evolutionary optimized Matsuoka CPG (Park et al.), simulated in rapier3d.

Units: SI inside (m, s, rad, N); the paper's amplitudes AX, AY, AZ are in centimetres at the API edges
(see "Parameters and units" in docs/guide/units.md).
"""

from ._core import __version__
from .exceptions import (
    CpgwalkError,
    FileError,
    InvalidParameterError,
    MissingExtraError,
    MissingFileError,
    ModelError,
    ParameterTypeError,
    SimulationError,
    UnreachableError,
    ViewerConnectionError,
)

# --- oscillator ---
# isort: split
from .oscillator import WEIGHT_VARIANTS, MatsuokaNetwork, paper_weights

# --- generator ---
# isort: split
from .generator import GAIT_PRESETS, GaitPreset, GaitTrajectory, PatternGenerator

# --- feedback ---
# isort: split
from .feedback import derived_forces, feedback

# --- ik ---
from .ik import LEG_JOINT_NAMES, LegGeometry, leg_fk, leg_ik, leg_joint_limits

# --- analysis ---
# isort: split
from . import analysis

# --- qea ---
from .qea import QEA, History, QeaResult, qea_minimize

# --- sim ---
# isort: split
from .controller import Controller
from .rollout import COMMANDED_COLUMNS, Metrics, Rollout
from .sim import (
    PERTURBATIONS,
    PHYSICS_PROFILES,
    PRESETS,
    EpisodeOptions,
    Model,
    Observation,
    Simulation,
    WalkParams,
    walk,
    walk_many,
)

# --- optimize ---
# isort: split
from .optimize import (
    DEFAULT_BOUNDS,
    DEFAULT_NAMES,
    PARAM_NAMES,
    GenerationRecord,
    OptimizeResult,
    optimize,
    walking_objective,
)

__all__ = [  # noqa: RUF022  (grouped by concept, not sorted)
    "__version__",
    # --- errors ---
    "CpgwalkError",
    "FileError",
    "InvalidParameterError",
    "MissingExtraError",
    "MissingFileError",
    "ModelError",
    "ParameterTypeError",
    "SimulationError",
    "UnreachableError",
    "ViewerConnectionError",
    # --- oscillator ---
    "WEIGHT_VARIANTS",
    "MatsuokaNetwork",
    "paper_weights",
    # --- generator ---
    "COMMANDED_COLUMNS",
    "GAIT_PRESETS",
    "GaitPreset",
    "GaitTrajectory",
    "PatternGenerator",
    # --- feedback ---
    "derived_forces",
    "feedback",
    # --- ik ---
    "LEG_JOINT_NAMES",
    "LegGeometry",
    "leg_fk",
    "leg_ik",
    "leg_joint_limits",
    # --- analysis ---
    "analysis",
    # --- qea ---
    "QEA",
    "History",
    "QeaResult",
    "qea_minimize",
    # --- sim ---
    "Metrics",
    "PERTURBATIONS",
    "PHYSICS_PROFILES",
    "PRESETS",
    "Rollout",
    "EpisodeOptions",
    "Model",
    "Observation",
    "Simulation",
    "Controller",
    "WalkParams",
    "walk",
    "walk_many",
    # --- optimize ---
    "DEFAULT_BOUNDS",
    "DEFAULT_NAMES",
    "PARAM_NAMES",
    "GenerationRecord",
    "OptimizeResult",
    "optimize",
    "walking_objective",
]

# The Gymnasium environments (cpgwalk/CPGWalk-v0, cpgwalk/JointWalk-v0) register when `cpgwalk.envs` is imported,
# as Gymnasium documents for third-party environments: `gymnasium.make("cpgwalk.envs:cpgwalk/CPGWalk-v0")`, or
# `import cpgwalk.envs; gymnasium.register_envs(cpgwalk.envs)`. `import cpgwalk` imports no optional dependency.
