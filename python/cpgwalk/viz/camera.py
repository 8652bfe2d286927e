"""Where the 3D view's eye sits: beside the robot, a little ahead of it, following it as it walks.

Rerun 0.41's eye (``rrb.EyeControls3D``) follows a tracked entity like this (``re_view_spatial`` ``eye.rs``):
when tracking starts it keeps the blueprint's viewing *direction* (``look_target - position``), sets the
distance to 1.5 times the radius of the bounding sphere of the tracked entity's own geometry (its children do
not count), and from then on keeps the eye at that distance and direction from the centre of that geometry
as it moves. An entity without geometry (``/world/torso`` carries only a transform) gives a radius near zero,
which put the eye inside the robot.

So the logger adds ``/world/camera_target``: an entity that follows the torso's horizontal position, smoothed
over about two gait cycles so the view glides instead of swaying with each step, and whose geometry is a box sized to
make the tracking distance :func:`view_distance` and centred a little below the robot's middle (the look
target, :func:`look_target`). The box
is fully transparent: it has extent for the eye, and nothing to see.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

#: The tracked entity that carries the eye.
CAMERA_TARGET = "/world/camera_target"
#: Degrees the eye sits ahead of the robot's side (0 = straight from the side), and above the horizontal.
VIEW_AZIMUTH_AHEAD_DEG = 20.0
VIEW_ELEVATION_DEG = 20.0
#: The viewer's default vertical field of view (Rerun ``Eye::DEFAULT_FOV_Y``), deg.
VIEWER_FOV_Y_DEG = 55.0
#: Fraction of the view's height the standing robot fills.
ROBOT_VIEW_FRACTION = 0.42
#: Height of the look target as a fraction of the robot's: a little below its middle, so the view shows more
#: ground (footsteps, terrain) than sky.
LOOK_HEIGHT_FRACTION = 0.4
#: Window of each of the two moving averages of the torso's position that the eye follows, s (about one
#: gait cycle).
FOLLOW_SMOOTHING_S = 1.0
#: The tracking distance is this multiple of the tracked geometry's bounding-sphere radius (Rerun's rule).
TRACKING_RADIUS_FACTOR = 1.5
#: Height of the built-in hsr9 standing (feet on the ground to the top of its head), m: the blueprint's
#: fallback eye before tracking starts.
DEFAULT_ROBOT_HEIGHT_M = 0.49


def view_direction() -> NDArray[np.float64]:
    """Unit vector from the look target to the eye: to the robot's right (-y), a little ahead (+x), above.

    From -y the walking direction +x runs left to right across the screen.
    """
    a, e = math.radians(VIEW_AZIMUTH_AHEAD_DEG), math.radians(VIEW_ELEVATION_DEG)
    return np.array([math.sin(a) * math.cos(e), -math.cos(a) * math.cos(e), math.sin(e)])


def view_distance(robot_height_m: float) -> float:
    """Eye-to-target distance at which a robot this tall fills ``ROBOT_VIEW_FRACTION`` of the view's height, m."""
    visible_height_per_m = 2.0 * math.tan(math.radians(VIEWER_FOV_Y_DEG) / 2.0)
    return robot_height_m / ROBOT_VIEW_FRACTION / visible_height_per_m


def target_half_size(robot_height_m: float) -> float:
    """Half edge of the cube whose bounding sphere makes Rerun track at :func:`view_distance`, m."""
    return view_distance(robot_height_m) / TRACKING_RADIUS_FACTOR / math.sqrt(3.0)


def look_target(robot_height_m: float) -> NDArray[np.float64]:
    """The look target in the camera target's frame: ``LOOK_HEIGHT_FRACTION`` of the way up the robot, m."""
    return np.array([0.0, 0.0, LOOK_HEIGHT_FRACTION * robot_height_m])


def follow_path(time: NDArray[np.float64], xy: NDArray[np.float64]) -> NDArray[np.float64]:
    """The camera target's positions (T, 3): ``xy`` (T, 2) smoothed, on the ground (z = 0).

    Two passes of a centred moving average over ``FOLLOW_SMOOTHING_S`` (a triangular window twice as long; the
    recording is replayed, so the future is known): the sway of a gait cycle of 0.6 to 1.2 s drops to under 5 %
    while a steady walk is followed exactly. The windows shrink at both ends, so the first and last positions
    stay the torso's. Non-finite rows (a numerical failure) hold the last finite position.
    """
    xy = np.array(xy, dtype=np.float64)
    n = len(xy)
    out = np.zeros((n, 3))
    if n == 0:
        return out
    finite = np.all(np.isfinite(xy), axis=1)
    if not finite.any():
        return out
    last = np.maximum.accumulate(np.where(finite, np.arange(n), -1))
    xy = xy[np.where(last < 0, int(np.argmax(finite)), last)]
    dt = float(np.median(np.diff(time))) if n > 1 else 0.0
    half = round(FOLLOW_SMOOTHING_S / dt / 2) if dt > 0 else 0
    out[:, :2] = _moving_average(_moving_average(xy, half), half)
    return out


def _moving_average(v: NDArray[np.float64], half: int) -> NDArray[np.float64]:
    """Centred moving average over 2 * half + 1 rows, the window shrinking symmetrically at the ends."""
    n = len(v)
    k = np.arange(n)
    w = np.minimum(np.minimum(k, n - 1 - k), half)
    csum = np.vstack([np.zeros((1, v.shape[1])), np.cumsum(v, axis=0)])
    return (csum[k + w + 1] - csum[k - w]) / (2 * w + 1)[:, None]
