"""Log one walking episode (a :class:`~cpgwalk.rollout.Rollout`) to Rerun, whole arrays at a time.

Every time-varying entity goes out with one ``send_columns`` call over the ``sim_time`` timeline (a duration, s),
so logging costs a few milliseconds however long the episode is. Entity layout (the blueprint and the tests rely
on these paths):

- ``/world``: ``ViewCoordinates.RIGHT_HAND_Z_UP`` (static); x forward, y left, z up, metres.
- ``/world/ground``: the floor, a thin box whose top face is the plane z = 0 (static).
- ``/world/robot/<link>``: the link's world pose per tick (``Transform3D``); its shapes from the model file's
  ``<visual>`` elements under ``/world/robot/<link>/visual/...`` (static, in the link frame). Links the model
  draws nothing for are not logged, nor any link of an episode run with ``record_links=False``.
- ``/world/torso``: the pelvis/torso pose per tick; ``/world/torso_position``: its position alone (no rotation),
  the anchor of the push arrows (:func:`~cpgwalk.viz.log_pushes`); ``/world/torso_path``: the path walked so far,
  one line strip per row every ``PATH_STEP_S`` (the path up to that time); ``/world/footsteps``: the sole centre
  at each touchdown so far.
- ``/world/camera_target``: what the 3D view's eye follows (see :mod:`cpgwalk.viz.camera`): the torso's
  smoothed ground position per tick, with an invisible box that sets the viewing distance.
- ``/world/sole_forces/<foot>``: the four sole forces of each foot as arrows from the sensor positions along the
  sole normal (``FORCE_ARROW_M_PER_N`` metres per newton).
- ``/plots/sole_forces/<foot>``: that foot's four sole forces (FSRs), N (one series per corner);
  ``/plots/foot_forces``: the sum of each foot's four, N (series left, right).
- ``/plots/cpg``: the Matsuoka outputs, series o1 .. o6 (dimensionless).
- ``/plots/ankles/<PLX|PRX|PLZ|PRZ>`` and ``/plots/hip/PCOHY``: each pattern column commanded vs measured, m
  (see :func:`measured_pattern`).
- ``/plots/perr``: Perr, the hip centre's lateral offset from the walking line, m (the fitness's lateral term).
- ``/plots/imu/gyro`` and ``/plots/imu/accel``: the torso IMU's last sample at each tick, torso frame, rad/s and
  m/s^2 (series x, y, z).
- ``/plots/joints/<kind>``: one joint kind of both legs (``hip_pitch``, ``knee``, ...; the side prefix ``l_`` /
  ``r_`` of the joint names stripped), target vs measured, degrees: series "left target", "left measured",
  "right target", "right measured".
- ``/events``: touchdowns and the episode's end (``TextLog``); ``/metrics``: the metrics table (static markdown).
- Pushes and terrain, when the rollout carries them: see :mod:`cpgwalk.viz.perturbation_log`.

Related signals share one entity (a multi-series ``Scalars``), which keeps the number of ``send_columns`` calls,
and so the logging time, small. The series' colours are fixed (``SERIES_COLORS``): left blue, right red, the
hip green; a command or target pale and thin, the measured signal saturated and thicker. The default
blueprint's plot titles say so, so the plots need no legend over their data.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..exceptions import InvalidParameterError
from ..rollout import COMMANDED_COLUMNS, FEET, SENSOR_CORNERS, Rollout
from ..sim import END_FALL, END_FALLING, END_NUMERICAL_FAILURE
from . import camera
from ._columns import arrow_columns, pose_columns, scalar_columns, translation_columns
from ._rerun import import_rerun, resolve_recording
from .entities import GROUND, PLOTS, ROBOT, SOLE_ARROWS, TIMELINE, TORSO, TORSO_PATH, TORSO_POSITION, WORLD
from .model_shapes import ModelShapes, VisualShape, load_model_shapes

#: Length of a sole-force arrow per newton of normal force, m/N: standing, each of the eight sensors carries
#: about a eighth of the 37.8 N body weight, a 4.7 cm arrow; a heel strike of 30 N, 30 cm.
FORCE_ARROW_M_PER_N = 0.01
#: Shaft radius of the sole-force arrows, m (the head scales with it).
FORCE_ARROW_RADIUS_M = 0.004
#: The torso path gets a new row (the path so far) every this many seconds of simulated time ...
PATH_STEP_S = 0.04
#: ... and holds at most this many vertices (the step grows for long episodes, so the file grows linearly).
PATH_MAX_VERTICES = 500
#: Foot colours (RGB) shared by arrows, footsteps and force plots: left blue, right red.
FOOT_COLORS = ((66, 133, 244), (219, 68, 55))
#: Series colours (RGB): ``FOOT_COLORS`` and the hip's green, each measured (saturated) and commanded (pale).
HIP_COLOR = (46, 160, 67)
PERR_COLOR = (150, 90, 210)
#: The IMU's axes (torso frame): x red, y green, z blue, as Rerun draws a frame's axes.
IMU_AXIS_COLORS = ((219, 68, 55), (46, 160, 67), (66, 133, 244))
#: Line widths of a command or target and of the measured signal, UI points.
COMMANDED_WIDTH, MEASURED_WIDTH = 1.5, 2.5
#: Joint kinds of the built-in model, as ``/plots/joints/<kind>`` names them (side prefix stripped), in the
#: order the blueprint shows them: sagittal (pitch), frontal (roll), transverse (yaw).
JOINT_KINDS = ("hip_pitch", "knee", "ankle_pitch", "hip_roll", "ankle_roll", "hip_yaw")
#: End reasons that are failures, logged at warning level.
_BAD_ENDS = {END_FALL: "WARN", END_FALLING: "WARN", END_NUMERICAL_FAILURE: "ERROR"}
_SIDES = {"l_": 0, "r_": 1, "left_": 0, "right_": 1}


def pale(rgb: tuple[int, int, int], amount: float = 0.55) -> tuple[int, int, int]:
    """``rgb`` mixed with white: the colour of a command or target beside its measured signal."""
    r, g, b = (round(c + (255 - c) * amount) for c in rgb)
    return (r, g, b)


def log_rollout(rollout: Rollout, rec: Any = None, *, model: str | Path | ModelShapes | None = None) -> None:
    """Log a whole episode: robot, ground, sole forces, CPG, tracking, footsteps, events and metrics.

    A rollout that carries applied pushes (a ``pushes`` attribute, (n, 5): time, duration, fx, fy, fz) has them
    drawn too (:func:`~cpgwalk.viz.log_pushes`), and uneven ground (``terrain``) as a mesh in place of the flat
    ground (:func:`~cpgwalk.viz.log_terrain`).

    Args:
        rollout: the episode, as :func:`cpgwalk.walk` returns it.
        rec: the ``rerun.RecordingStream`` to log to; None logs to the active recording.
        model: the URDF to draw the links from (or shapes already read with :func:`load_model_shapes`);
            None reads ``rollout.model_path``.

    Raises:
        InvalidParameterError: the rollout's arrays disagree in length or shape, or no recording is active.
        MissingFileError: the model file does not exist. ModelError: it is not a model the simulation can load.
        ImportError: rerun-sdk is not installed.
    """
    rr = import_rerun()
    rec = resolve_recording(rec)
    _check_shapes(rollout)
    shapes = model if isinstance(model, ModelShapes) else load_model_shapes(model or rollout.model_path)
    time = rr.TimeColumn(TIMELINE, duration=np.asarray(rollout.time, dtype=np.float64))

    rr.log(WORLD, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True, recording=rec)
    _log_ground(rr, rec, rollout)
    _log_links(rr, rec, rollout, shapes, time)
    _log_torso(rr, rec, rollout, time)
    _log_camera_target(rr, rec, rollout, shapes, time)
    _log_sole_forces(rr, rec, rollout, shapes, time)
    _log_series(rr, rec, rollout, time)
    _log_steps_and_events(rr, rec, rollout)
    rr.log(
        "/metrics", rr.TextDocument(metrics_markdown(rollout), media_type="text/markdown"), static=True, recording=rec
    )
    pushes = getattr(rollout, "pushes", None)
    if pushes is not None and np.size(pushes) and rollout.n_ticks:
        # Planned pushes after the episode's end never acted.
        pushes = np.asarray(pushes)[np.asarray(pushes)[:, 0] <= rollout.time[-1]]
    if pushes is not None and np.size(pushes):
        from .perturbation_log import log_pushes

        log_pushes(rec, rollout.time, pushes)
    terrain = getattr(rollout, "terrain", None)
    if terrain is not None:
        from .perturbation_log import log_terrain

        # The rollout's heights are (ny, nx), row-major over y; log_terrain takes heights[ix, iy].
        log_terrain(rec, np.asarray(terrain["heights"]).T, float(terrain["cell"]), terrain["origin"])


def _check_shapes(r: Rollout) -> None:
    t = r.n_ticks
    expected = {
        "oscillator": (t, 6),
        "commanded": (t, len(COMMANDED_COLUMNS)),
        "sole_forces": (t, len(FEET), len(SENSOR_CORNERS)),
        "ankle_positions": (t, len(FEET), 3),
        "torso_pose": (t, 7),
        "joint_targets": (t, len(r.joint_names)),
        "joint_angles": (t, len(r.joint_names)),
    }
    if _has_link_poses(r):
        expected["link_poses"] = (t, len(r.link_names), 7)
    if r.perr is not None:
        expected["perr"] = (t,)
    for name, shape in expected.items():
        got = np.shape(getattr(r, name))
        if got != shape:
            raise InvalidParameterError(f"rollout.{name} has shape {got}, expected {shape} (T = {t} ticks)")

    s = len(r.step_times)
    if len(r.step_feet) != s or np.shape(r.step_positions) != (s, 3):
        raise InvalidParameterError(
            f"rollout step events disagree: {s} step_times, {len(r.step_feet)} step_feet, "
            f"step_positions of shape {np.shape(r.step_positions)}"
        )


def _has_link_poses(r: Rollout) -> bool:
    """False when the episode ran with ``record_links=False`` (``link_poses`` of shape (0, 0, 7))."""
    return np.size(r.link_poses) > 0


def _log_ground(rr: Any, rec: Any, r: Rollout) -> None:
    xy = r.torso_pose[:, :2][np.all(np.isfinite(r.torso_pose[:, :2]), axis=1)]
    lo, hi = (xy.min(axis=0), xy.max(axis=0)) if len(xy) else (np.zeros(2), np.zeros(2))
    centre = (lo + hi) / 2
    half = (hi - lo) / 2 + 1.0  # past the edges of the view around the robot at either end of the walk
    ground = rr.Boxes3D(
        centers=[[centre[0], centre[1], -0.006]],
        half_sizes=[[half[0], half[1], 0.005]],
        colors=[(120, 124, 128)],
        fill_mode="solid",
    )
    # The top face sits 1 mm below z = 0, under the view's 10 cm grid lines (drawn on z = 0), which show scale
    # and, as the eye follows the robot, the motion.
    rr.log(GROUND, ground, static=True, recording=rec)


def _log_links(rr: Any, rec: Any, r: Rollout, shapes: ModelShapes, time: Any) -> None:
    if not _has_link_poses(r):
        return
    index = {name: i for i, name in enumerate(r.link_names)}
    for link, visuals in shapes.visuals.items():
        i = index.get(link)
        if i is None:  # drawn in the model but not simulated (e.g. merged by a fixed joint): nothing moves it
            continue
        rr.send_columns(
            f"{ROBOT}/{link}", indexes=[time], columns=pose_columns(rr, r.link_poses[:, i, :]), recording=rec
        )
        _log_visuals(rr, rec, f"{ROBOT}/{link}/visual", visuals)


def _log_visuals(rr: Any, rec: Any, entity: str, visuals: list[VisualShape]) -> None:
    by_kind: dict[str, list[VisualShape]] = {}
    for v in visuals:
        by_kind.setdefault(v.kind, []).append(v)
    for kind, vs in by_kind.items():
        centers = [v.xyz for v in vs]
        quats = [v.quat for v in vs]
        colors = [v.rgba for v in vs]
        if kind == "box":
            arch = rr.Boxes3D(
                half_sizes=[[s / 2 for s in v.size] for v in vs],
                centers=centers,
                quaternions=quats,
                colors=colors,
                fill_mode="solid",
            )
        elif kind == "cylinder":
            arch = rr.Cylinders3D(
                radii=[v.size[0] for v in vs],
                lengths=[v.size[1] for v in vs],
                centers=centers,
                quaternions=quats,
                colors=colors,
                fill_mode="solid",
            )
        elif kind == "sphere":
            arch = rr.Ellipsoids3D(
                half_sizes=[[v.size[0]] * 3 for v in vs],
                centers=centers,
                quaternions=quats,
                colors=colors,
                fill_mode="solid",
            )
        else:  # meshes: one entity each, placed by a static transform (scale included)
            for k, v in enumerate(vs):
                mesh = f"{entity}/mesh_{k}"
                rr.log(
                    mesh, rr.Transform3D(translation=v.xyz, quaternion=v.quat, scale=v.size), static=True, recording=rec
                )
                rr.log(mesh, rr.Asset3D(path=v.mesh_path), static=True, recording=rec)
            continue
        rr.log(f"{entity}/{kind}", arch, static=True, recording=rec)


def _log_torso(rr: Any, rec: Any, r: Rollout, time: Any) -> None:
    pose = r.torso_pose
    rr.send_columns(TORSO, indexes=[time], columns=pose_columns(rr, pose), recording=rec)
    rr.log(TORSO, rr.TransformAxes3D(0.08), static=True, recording=rec)
    rr.send_columns(TORSO_POSITION, indexes=[time], columns=translation_columns(rr, pose[:, :3]), recording=rec)
    rows, strips = torso_path_rows(r)
    if len(rows):
        cols = rr.LineStrips3D.columns(strips=strips).partition(np.ones(len(strips), dtype=np.int32))
        path_time = rr.TimeColumn(TIMELINE, duration=np.asarray(r.time, dtype=np.float64)[rows])
        rr.send_columns(TORSO_PATH, indexes=[path_time], columns=cols, recording=rec)
    rr.log(TORSO_PATH, rr.LineStrips3D.from_fields(colors=[(250, 200, 60)], radii=[0.002]), static=True, recording=rec)


def torso_path_rows(r: Rollout) -> tuple[NDArray[np.int64], list[NDArray[np.float64]]]:
    """The torso path as it grows: the ticks that get a row, and each row's strip (the path up to that tick).

    Vertices are taken every ``PATH_STEP_S`` (at most ``PATH_MAX_VERTICES`` of them) and a row is sent at each
    of those ticks and at the last, so the strip at time t ends at the torso's position at t (to within one
    step). Non-finite positions are left out.
    """
    pos = np.asarray(r.torso_pose[:, :3], dtype=np.float64)
    n = len(pos)
    if n == 0:
        return np.zeros(0, dtype=np.int64), []
    dt = float(np.median(np.diff(r.time))) if n > 1 else PATH_STEP_S
    step = max(1, round(PATH_STEP_S / dt) if dt > 0 else 1, -(-n // PATH_MAX_VERTICES))
    ticks = np.unique(np.append(np.arange(0, n, step), n - 1))
    vertices = pos[ticks]
    finite = np.all(np.isfinite(vertices), axis=1)
    strips = [vertices[: k + 1][finite[: k + 1]] for k in range(len(ticks))]
    return ticks.astype(np.int64), strips


def robot_height(r: Rollout, shapes: ModelShapes) -> float:
    """Height of the top of the robot's drawn shapes above the ground at the first tick, m.

    Each visual counts with its bounding sphere (a slight overestimate for boxes); a rollout without link poses
    falls back to twice the torso's height, and one without ticks to hsr9's standing height.
    """
    if r.n_ticks == 0:
        return camera.DEFAULT_ROBOT_HEIGHT_M
    top = 2.0 * float(r.torso_pose[0, 2]) if np.isfinite(r.torso_pose[0, 2]) else camera.DEFAULT_ROBOT_HEIGHT_M
    if _has_link_poses(r):
        index = {name: i for i, name in enumerate(r.link_names)}
        tops = []
        for link, visuals in shapes.visuals.items():
            i = index.get(link)
            if i is None:
                continue
            pose = r.link_poses[0, i]
            for v in visuals:
                centre = pose[:3] + quat_rotate(pose[3:], np.asarray(v.xyz))
                tops.append(centre[2] + _extent(v))
        if tops and np.isfinite(max(tops)):
            top = max(tops)
    return float(top) if top > 0 else camera.DEFAULT_ROBOT_HEIGHT_M


def _extent(v: VisualShape) -> float:
    """Radius of a visual's bounding sphere about its origin, m (0 for a mesh, whose size the file holds)."""
    if v.kind == "box":
        return 0.5 * float(np.linalg.norm(v.size))
    if v.kind == "cylinder":
        return float(np.hypot(v.size[0], v.size[1] / 2))
    if v.kind == "sphere":
        return float(v.size[0])
    return 0.0


def _log_camera_target(rr: Any, rec: Any, r: Rollout, shapes: ModelShapes, time: Any) -> None:
    positions = camera.follow_path(r.time, r.torso_pose[:, :2])
    rr.send_columns(camera.CAMERA_TARGET, indexes=[time], columns=translation_columns(rr, positions), recording=rec)
    height = robot_height(r, shapes)
    h = camera.target_half_size(height)
    # A fully transparent box: extent for the eye's distance and look target, and nothing drawn (a zero-width
    # wireframe still draws one-pixel lines). The blueprint makes it non-interactive, so it is never hovered.
    box = rr.Boxes3D(
        centers=[camera.look_target(height)], half_sizes=[[h, h, h]], colors=[(0, 0, 0, 0)], fill_mode="solid"
    )
    rr.log(camera.CAMERA_TARGET, box, static=True, recording=rec)


def _log_sole_forces(rr: Any, rec: Any, r: Rollout, shapes: ModelShapes, time: Any) -> None:
    arrows = sole_force_arrows(r, shapes)
    corner_colors = _corner_colors()
    for f, foot in enumerate(FEET):
        names = [f"{foot} {c.replace('_', '-')}" for c in SENSOR_CORNERS]
        _send_series(rr, rec, f"{PLOTS}/sole_forces/{foot}", time, r.sole_forces[:, f, :], names, corner_colors)
        if arrows is None:
            continue
        cols = arrow_columns(rr, arrows[0][:, f], arrows[1][:, f])
        rr.send_columns(f"{SOLE_ARROWS}/{foot}", indexes=[time], columns=cols, recording=rec)
        style = rr.Arrows3D.from_fields(colors=[FOOT_COLORS[f]], radii=[FORCE_ARROW_RADIUS_M])
        rr.log(f"{SOLE_ARROWS}/{foot}", style, static=True, recording=rec)
    totals = r.sole_forces.sum(axis=2)
    _send_series(rr, rec, f"{PLOTS}/foot_forces", time, totals, [f"{foot} foot" for foot in FEET], list(FOOT_COLORS))


def _corner_colors() -> list[tuple[int, int, int]]:
    """Colours of the four sensor corners (``SENSOR_CORNERS`` order), the same on both feet: the sole's left
    edge teal, its right edge orange; front dark, back pale."""
    palette = {"left": (0, 150, 136), "right": (245, 124, 0)}
    colors = []
    for c in SENSOR_CORNERS:
        base = palette["left" if c.endswith("left") else "right"]
        colors.append(base if c.startswith("front") else pale(base, 0.5))
    return colors


def sole_force_arrows(r: Rollout, shapes: ModelShapes) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
    """World-frame arrows of the eight sole forces: origins and vectors, each (T, 2, 4, 3), m.

    Origins are the sensors' contact points carried by the foot links' poses; vectors point along the sole
    normal (the foot link's z axis), ``FORCE_ARROW_M_PER_N`` metres per newton. None when the rollout lacks the
    foot links.
    """
    if not _has_link_poses(r):
        return None
    index = {name: i for i, name in enumerate(r.link_names)}
    if any(s.link not in index for s in shapes.soles):
        return None
    n, c = r.n_ticks, len(SENSOR_CORNERS)
    origins = np.empty((n, len(FEET), c, 3))
    vectors = np.empty((n, len(FEET), c, 3))
    for f, sole in enumerate(shapes.soles):
        pose = r.link_poses[:, index[sole.link], :]
        quat = np.broadcast_to(pose[:, None, 3:], (n, c, 4))
        origins[:, f] = pose[:, None, :3] + quat_rotate(quat, np.broadcast_to(sole.positions, (n, c, 3)))
        normal = quat_rotate(pose[:, 3:], np.broadcast_to([0.0, 0.0, 1.0], (n, 3)))
        vectors[:, f] = normal[:, None, :] * (r.sole_forces[:, f, :, None] * FORCE_ARROW_M_PER_N)
    return origins, vectors


def _log_series(rr: Any, rec: Any, r: Rollout, time: Any) -> None:
    names = [f"o{k + 1}" for k in range(r.oscillator.shape[1])]
    _send_series(rr, rec, f"{PLOTS}/cpg", time, r.oscillator, names, _cpg_colors(len(names)), [2.0] * len(names))
    measured = measured_pattern(r)
    for k, column in enumerate(COMMANDED_COLUMNS):
        values = np.stack([r.commanded[:, k], measured[:, k]], axis=1)
        color = pattern_color(column)
        entity = f"{PLOTS}/hip/{column}" if column == "PCOHY" else f"{PLOTS}/ankles/{column}"
        _send_series(
            rr,
            rec,
            entity,
            time,
            values,
            [f"{column} commanded", f"{column} measured"],
            [pale(color), color],
            [COMMANDED_WIDTH, MEASURED_WIDTH],
        )
    if r.perr is not None:
        _send_series(rr, rec, f"{PLOTS}/perr", time, r.perr, ["Perr"], [PERR_COLOR], [MEASURED_WIDTH])
    for name, unit in (("gyro", "rad/s"), ("accel", "m/s^2")):
        values = getattr(r, f"imu_{name}", None)
        if values is not None and np.shape(values) == (r.n_ticks, 3):
            labels = [f"{name} {axis}, {unit}" for axis in "xyz"]
            colors, widths = list(IMU_AXIS_COLORS), [MEASURED_WIDTH] * 3
            _send_series(rr, rec, f"{PLOTS}/imu/{name}", time, values, labels, colors, widths)
    for kind, joints in joint_groups(r.joint_names):
        cols, names, colors, widths = [], [], [], []
        for side, j in joints:
            color = FOOT_COLORS[side] if side is not None else HIP_COLOR
            label = "" if side is None else f"{FEET[side]} "
            cols += [np.degrees(r.joint_targets[:, j]), np.degrees(r.joint_angles[:, j])]
            names += [f"{label}target", f"{label}measured"]
            colors += [pale(color), color]
            widths += [COMMANDED_WIDTH, MEASURED_WIDTH]
        _send_series(rr, rec, f"{PLOTS}/joints/{kind}", time, np.stack(cols, axis=1), names, colors, widths)


def pattern_color(column: str) -> tuple[int, int, int]:
    """The measured colour of a pattern column: left ankle blue, right ankle red, the hip (PCOHY) green."""
    if column.startswith("PL"):
        return FOOT_COLORS[0]
    if column.startswith("PR"):
        return FOOT_COLORS[1]
    return HIP_COLOR


def _cpg_colors(n: int) -> list[tuple[int, int, int]]:
    """o1..o6 in pairs that drive one trajectory each: o1, o2 (x) blue; o3, o4 (z) orange; o5, o6 (hip) green."""
    pairs = [(25, 75, 185), (150, 195, 255), (200, 95, 0), (255, 200, 130), (20, 120, 45), (150, 225, 160)]
    return [pairs[k % len(pairs)] for k in range(n)]


def joint_groups(names: list[str]) -> list[tuple[str, list[tuple[int | None, int]]]]:
    """The joints grouped by kind: ``[(kind, [(side, index), ...]), ...]``, side 0 left, 1 right, None neither.

    The kind is the joint name without its side prefix (``l_``, ``r_``, ``left_``, ``right_``):
    ``l_hip_pitch`` and ``r_hip_pitch`` make ``hip_pitch``. Kinds come in ``JOINT_KINDS`` order, then any others
    in the order of ``names``; within a kind the left joint comes first.
    """
    groups: dict[str, list[tuple[int | None, int]]] = {}
    for j, name in enumerate(names):
        side, kind = None, name
        for prefix, s in _SIDES.items():
            if name.startswith(prefix) and len(name) > len(prefix):
                side, kind = s, name[len(prefix) :]
                break
        groups.setdefault(kind, []).append((side, j))
    order = [k for k in JOINT_KINDS if k in groups] + [k for k in groups if k not in JOINT_KINDS]
    return [(k, sorted(groups[k], key=lambda sj: (sj[0] is None, sj[0] or 0))) for k in order]


def _send_series(
    rr: Any,
    rec: Any,
    entity: str,
    time: Any,
    values: NDArray[np.float64],
    names: list[str],
    colors: list[tuple[int, int, int]] | None = None,
    widths: list[float] | None = None,
) -> None:
    """One entity holding several named series: a (T, N) array in one ``send_columns`` call."""
    rr.send_columns(entity, indexes=[time], columns=scalar_columns(rr, values), recording=rec)
    rr.log(entity, rr.SeriesLines(names=names, colors=colors, widths=widths), static=True, recording=rec)


def _log_steps_and_events(rr: Any, rec: Any, r: Rollout) -> None:
    s = len(r.step_times)
    if s:
        # Row k holds every footstep up to the k-th touchdown, so the viewer shows the trail grown so far.
        pos = np.concatenate([r.step_positions[: k + 1] for k in range(s)])
        colors = np.concatenate([np.asarray(FOOT_COLORS, dtype=np.uint8)[r.step_feet[: k + 1]] for k in range(s)])
        cols = rr.Points3D.columns(positions=pos, colors=colors).partition(np.arange(1, s + 1))
        steps_time = rr.TimeColumn(TIMELINE, duration=np.asarray(r.step_times, dtype=np.float64))
        rr.send_columns(f"{WORLD}/footsteps", indexes=[steps_time], columns=cols, recording=rec)
        rr.log(f"{WORLD}/footsteps", rr.Points3D.from_fields(radii=[0.01]), static=True, recording=rec)
    texts = [
        f"step {k + 1}: {FEET[int(foot)]} foot touchdown at x = {p[0]:.3f} m, y = {p[1]:.3f} m"
        for k, (foot, p) in enumerate(zip(r.step_feet, r.step_positions, strict=True))
    ]
    levels = ["INFO"] * s
    if not _has_link_poses(r):
        texts.insert(0, "link poses not recorded (record_links=False): the robot's links are not drawn")
        levels.insert(0, "WARN")
    texts.append(f"episode ended: {r.end_reason} after {s} steps at t = {r.time[-1]:.3f} s" if r.n_ticks else "empty")
    levels.append(_BAD_ENDS.get(r.end_reason, "INFO"))
    t_end = r.time[-1] if r.n_ticks else 0.0
    t_start = [r.time[0]] if r.n_ticks and not _has_link_poses(r) else []
    times = np.concatenate([t_start, np.asarray(r.step_times, dtype=np.float64), [t_end]])
    rr.send_columns(
        "/events",
        indexes=[rr.TimeColumn(TIMELINE, duration=times)],
        columns=rr.TextLog.columns(text=texts, level=levels),
        recording=rec,
    )


def measured_pattern(r: Rollout) -> NDArray[np.float64]:
    """The measured counterpart of each commanded column (T, 5): PLX, PRX, PLZ, PRZ, PCOHY, m.

    The generator's targets in the pelvis frame (origin at the centre of hip) are left ankle
    (PLX, +h + PCOHY, -PLZ) and right ankle (PRX, -h + PCOHY, -PRZ), h the hip joints' lateral offset
    (``cpg_core`` ``GaitCommand::ankle_positions``). Inverting that on the measured ankle positions:
    PLX, PRX = the ankles' x; PLZ, PRZ = minus their z; PCOHY = the mean of their y (the lateral distance from
    the centre of hip to the middle of both ankles, positive when the hip is toward the right foot).
    """
    a = np.asarray(r.ankle_positions, dtype=np.float64)
    return np.stack([a[:, 0, 0], a[:, 1, 0], -a[:, 0, 2], -a[:, 1, 2], a[:, :, 1].mean(axis=1)], axis=1)


def metrics_markdown(r: Rollout) -> str:
    """The episode's metrics and set-up as a markdown table (the ``/metrics`` document)."""
    lines = [
        "# Episode",
        "",
        f"- end reason: **{r.end_reason}**",
        f"- ticks: {r.n_ticks}, simulated time: {r.time[-1] if r.n_ticks else 0.0:.3f} s",
        f"- model: `{r.model_path}`",
    ]
    if r.params is not None:
        lines.append(f"- params: `{r.params!r}`")
    lines += ["", "| metric | value |", "|---|---|"]
    for key, value in r.metrics.to_dict().items():
        lines.append(f"| {key} | {_fmt(value)} |")
    return "\n".join(lines) + "\n"


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def quat_rotate(q: NDArray[np.float64], v: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rotate vectors ``v`` (..., 3) by unit quaternions ``q`` (..., 4) given as [qx, qy, qz, qw]."""
    q = np.asarray(q, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    vx, vy, vz = v[..., 0], v[..., 1], v[..., 2]
    # v' = v + w t + u x t with t = 2 u x v (u the vector part): two cross products, written out (np.cross is slow)
    tx, ty, tz = 2 * (y * vz - z * vy), 2 * (z * vx - x * vz), 2 * (x * vy - y * vx)
    return np.stack(
        [vx + w * tx + (y * tz - z * ty), vy + w * ty + (z * tx - x * tz), vz + w * tz + (x * ty - y * tx)], axis=-1
    )
