"""The Rerun entity paths and the timeline that the loggers and the blueprint share (their layout is documented
in :mod:`cpgwalk.viz.rollout_log`): one home, so the modules that log under them need not import each other."""

from __future__ import annotations

#: The episode timeline: simulated time, a duration in seconds.
TIMELINE = "sim_time"
WORLD = "/world"
ROBOT = "/world/robot"
TORSO = "/world/torso"
TORSO_POSITION = "/world/torso_position"
TORSO_PATH = "/world/torso_path"
GROUND = "/world/ground"
SOLE_ARROWS = "/world/sole_forces"
PLOTS = "/plots"
