"""The record of one simulated walking episode: whole arrays over control ticks, as the Rust core returns them.

Frames: world frame x forward (the walking direction at the start), y left, z up; poses are
``[x, y, z, qx, qy, qz, qw]`` (metres, unit quaternion). Pelvis frame: the torso/pelvis link's frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

#: Column names of :attr:`Rollout.commanded` (the pattern generator's eqs. 4-8 outputs, metres).
COMMANDED_COLUMNS = ("PLX", "PRX", "PLZ", "PRZ", "PCOHY")
#: Corner order of the four sole sensors of each foot in :attr:`Rollout.sole_forces`.
SENSOR_CORNERS = ("front_left", "front_right", "back_left", "back_right")
#: Foot order in :attr:`Rollout.sole_forces` and :attr:`Rollout.ankle_positions`.
FEET = ("left", "right")


@dataclass(frozen=True)
class Rollout:
    """One episode, T control ticks (row k is the state after tick k).

    Attributes:
        time: (T,) simulated time of each tick, s.
        oscillator: (T, 6) Matsuoka outputs o1..o6 (dimensionless).
        commanded: (T, 5) PLX, PRX, PLZ, PRZ, PCOHY of eqs. 4-8, m (see COMMANDED_COLUMNS).
        joint_names: the 12 leg joints, in the column order of the joint arrays.
        joint_targets: (T, 12) servo targets from the leg IK, rad.
        joint_angles: (T, 12) measured joint angles, rad.
        sole_forces: (T, 2, 4) normal force of each sole sensor, N (FEET x SENSOR_CORNERS).
        ankle_positions: (T, 2, 3) measured ankle-joint positions in the pelvis frame (FK of the measured
            joints), m; compare with the commanded ones.
        torso_pose: (T, 7) pelvis/torso pose in the world frame.
        link_names: the L links of the model, in the order of ``link_poses``.
        link_poses: (T, L, 7) every link's pose in the world frame.
        step_times: (S,) times of the detected touchdowns, s.
        step_feet: (S,) which foot touched down (0 left, 1 right).
        step_positions: (S, 3) where that foot's sole centre was at touchdown (world frame), m.
        end_reason: why the episode ended: "steps", "fall", "time_limit" or "numerical_failure"; with early
            ends (``EpisodeOptions.early_stop``) also "stalled" or "falling".
        metrics: scalar metrics (steps, T1, distance, T1_over_d, mean_speed, perr_sum, heading_drift, ...).
        model_path: the URDF the episode used.
        params: the walking parameters of the episode (a ``cpgwalk.WalkParams`` for simulated episodes).
        perr: (T,) lateral position error Perr of each tick: the hip centre's signed lateral offset from the
            walking line (the line through its start position along the initial heading), m, + left.
    """

    time: NDArray[np.float64]
    oscillator: NDArray[np.float64]
    commanded: NDArray[np.float64]
    joint_names: list[str]
    joint_targets: NDArray[np.float64]
    joint_angles: NDArray[np.float64]
    sole_forces: NDArray[np.float64]
    ankle_positions: NDArray[np.float64]
    torso_pose: NDArray[np.float64]
    link_names: list[str]
    link_poses: NDArray[np.float64]
    step_times: NDArray[np.float64]
    step_feet: NDArray[np.int64]
    step_positions: NDArray[np.float64]
    end_reason: str
    metrics: dict[str, float]
    model_path: str
    params: Any = field(default=None)
    perr: NDArray[np.float64] | None = field(default=None)

    @property
    def n_ticks(self) -> int:
        """Number of control ticks T."""
        return int(self.time.shape[0])
