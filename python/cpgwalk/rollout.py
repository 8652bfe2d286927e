"""The record of one simulated walking episode (defined in Rust: ``crates/py_cpg/src/rollout.rs``).

Frames: world frame x forward (the walking direction at the start), y left, z up; poses are
``[x, y, z, qx, qy, qz, qw]`` (metres, unit quaternion). Pelvis frame: the torso/pelvis link's frame.
"""

from ._core import COMMANDED_COLUMNS, FEET, SENSOR_CORNERS, Metrics, Rollout

__all__ = ["COMMANDED_COLUMNS", "FEET", "SENSOR_CORNERS", "Metrics", "Rollout"]
