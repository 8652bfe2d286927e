"""The default Rerun layouts: the walking robot beside its signals, and the optimizer's fitness curves."""

from __future__ import annotations

from typing import Any

from . import camera
from ._rerun import import_rerun
from .entities import PLOTS, TIMELINE, WORLD
from .rollout_log import JOINT_KINDS

#: Spacing of the 3D view's grid on the ground, m.
GRID_SPACING_M = 0.1
#: The series colour key, said once per page of plots (the plots show no legend over their data).
PATTERN_KEY = "pale: commanded"
JOINT_KEY = "deg, pale: target"
#: CPG pairs: the two outputs of each pair and the trajectories their difference drives (eqs. 4-8).
CPG_PAIRS = (
    ("o1", "o2", "ankle x: PLX, PRX (eqs. 4-5)"),
    ("o3", "o4", "ankle z: PLZ, PRZ (eqs. 6-7)"),
    ("o5", "o6", "hip lateral: PCOHY (eq. 8)"),
)


def make_blueprint(*, track_robot: bool = True) -> Any:
    """The layout for a logged episode.

    Left, the 3D scene of ``/world`` seen from the robot's right side and a little ahead, following it as it
    walks (:mod:`cpgwalk.viz.camera`), over the events log and the metrics. Right, tabs of plots, one quantity
    per axis: "gait" (sole force per foot; PLX, PRX; PLZ, PRZ; PCOHY and Perr, each commanded vs measured),
    "CPG" (o1..o6 in the pairs that drive one trajectory each), "joints" (one joint kind of both legs per plot,
    target vs measured, degrees) and "sole sensors" (the four FSRs of each foot). The titles carry the colour
    keys, so no legend covers the data. The side panels start collapsed, and the time panel shows the
    ``sim_time`` timeline.

    Args:
        track_robot: keep the 3D view's eye on the robot as the episode plays; False: a fixed eye on the
            robot's start.

    Returns:
        A ``rerun.blueprint.Blueprint``.
    """
    rrb = import_rerun().blueprint
    scene = rrb.Vertical(
        robot_view(track_robot=track_robot),
        rrb.Horizontal(
            rrb.TextLogView(origin="/events", name="events"),
            rrb.TextDocumentView(origin="/metrics", name="metrics"),
        ),
        row_shares=[3, 1],
    )
    signals = rrb.Tabs(
        _gait_page(rrb), _cpg_page(rrb), _joints_page(rrb), _sensors_page(rrb), _imu_page(rrb), active_tab=0
    )
    return rrb.Blueprint(
        rrb.Horizontal(scene, signals, column_shares=[1, 1]),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(timeline=TIMELINE, state="collapsed"),
    )


def robot_view(*, track_robot: bool = True, name: str = "robot: side view following it") -> Any:
    """The 3D view of ``/world``: the eye beside the robot and a little ahead, tracking ``/world/camera_target``.

    The eye looks along ``-camera.view_direction()``; once the camera target is found, Rerun keeps that
    direction, moves the eye to :func:`cpgwalk.viz.camera.view_distance` from the target (set by the size of
    its invisible box) and follows it. Until then, and with ``track_robot=False``, the eye stands where it
    would for hsr9 at its start.
    """
    rrb = import_rerun().blueprint
    target = camera.look_target(camera.DEFAULT_ROBOT_HEIGHT_M)
    eye = target + camera.view_distance(camera.DEFAULT_ROBOT_HEIGHT_M) * camera.view_direction()
    controls = rrb.EyeControls3D(
        kind=rrb.Eye3DKind.Orbital,
        position=eye.tolist(),
        look_target=target.tolist(),
        eye_up=[0.0, 0.0, 1.0],
        tracking_entity=camera.CAMERA_TARGET if track_robot else None,
    )
    grid = rrb.LineGrid3D(visible=True, spacing=GRID_SPACING_M, color=[200, 200, 200, 90])
    return rrb.Spatial3DView(
        origin=WORLD,
        name=name,
        eye_controls=controls,
        line_grid=grid,
        overrides={camera.CAMERA_TARGET: rrb.EntityBehavior(interactive=False)},
    )


def _plot(rrb: Any, origin: str, name: str, **kwargs: Any) -> Any:
    return rrb.TimeSeriesView(origin=origin, name=name, plot_legend=rrb.PlotLegend(visible=False), **kwargs)


def _gait_page(rrb: Any) -> Any:
    return rrb.Vertical(
        _plot(rrb, f"{PLOTS}/foot_forces", "sole force per foot (sum of its 4 FSRs), N: left blue, right red"),
        rrb.Horizontal(
            _plot(rrb, f"{PLOTS}/ankles/PLX", "left ankle x (PLX), m"),
            _plot(rrb, f"{PLOTS}/ankles/PRX", "right ankle x (PRX), m"),
        ),
        rrb.Horizontal(
            _plot(rrb, f"{PLOTS}/ankles/PLZ", "left ankle z (PLZ, hip to ankle), m"),
            _plot(rrb, f"{PLOTS}/ankles/PRZ", "right ankle z (PRZ, hip to ankle), m"),
        ),
        rrb.Horizontal(
            _plot(rrb, f"{PLOTS}/hip/PCOHY", "hip lateral (PCOHY), m"),
            _plot(rrb, f"{PLOTS}/perr", "lateral error Perr, m"),
        ),
        name=f"gait ({PATTERN_KEY})",
    )


def _cpg_page(rrb: Any) -> Any:
    rr = import_rerun()
    n = 2 * len(CPG_PAIRS)
    views = []
    for k, (a, b, drives) in enumerate(CPG_PAIRS):
        shown = [i // 2 == k for i in range(n)]
        views.append(
            _plot(
                rrb,
                f"{PLOTS}/cpg",
                f"CPG {a} (dark), {b} (pale): {drives}",
                overrides={f"{PLOTS}/cpg": rr.SeriesLines.from_fields(visible_series=shown)},
            )
        )
    return rrb.Vertical(*views, name="CPG")


def _joints_page(rrb: Any) -> Any:
    def view(kind: str) -> Any:
        return _plot(rrb, f"{PLOTS}/joints/{kind}", kind.replace("_", " ") + ", deg: left blue, right red")

    half = (len(JOINT_KINDS) + 1) // 2
    return rrb.Horizontal(
        rrb.Vertical(*(view(k) for k in JOINT_KINDS[:half])),
        rrb.Vertical(*(view(k) for k in JOINT_KINDS[half:])),
        name=f"joints ({JOINT_KEY})",
    )


def _sensors_page(rrb: Any) -> Any:
    key = "sole's left edge teal, right edge orange; front dark, back pale"
    return rrb.Vertical(
        _plot(rrb, f"{PLOTS}/sole_forces/left", f"left foot FSRs, N: {key}"),
        _plot(rrb, f"{PLOTS}/sole_forces/right", f"right foot FSRs, N: {key}"),
        name="sole FSRs",
    )


def _imu_page(rrb: Any) -> Any:
    key = "torso frame: x red, y green, z blue"
    return rrb.Vertical(
        _plot(rrb, f"{PLOTS}/imu/gyro", f"torso gyro ({key}), rad/s"),
        _plot(rrb, f"{PLOTS}/imu/accel", f"torso accelerometer, specific force ({key}), m/s^2"),
        name="IMU",
    )


def make_optimization_blueprint() -> Any:
    """The layout for an optimization: fitness curves on the ``generation`` timeline, and the best gait's episode.

    Returns:
        A ``rerun.blueprint.Blueprint``.
    """
    from .optimization_log import GENERATION_TIMELINE, OPTIMIZATION

    rrb = import_rerun().blueprint
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.TimeSeriesView(origin=f"{OPTIMIZATION}/fitness", name="fitness (eq. 15, lower is better)"),
                rrb.TimeSeriesView(origin=f"{OPTIMIZATION}/nfev", name="objective evaluations"),
                rrb.TimeSeriesView(origin=f"{OPTIMIZATION}/wall_time_s", name="wall time (s)"),
            ),
            robot_view(name="best gait"),
        ),
        rrb.TimePanel(timeline=GENERATION_TIMELINE),
    )
