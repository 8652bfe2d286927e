"""The default Rerun layouts: the walking robot beside its signals, and the optimizer's fitness curves."""

from __future__ import annotations

from typing import Any

from ._rerun import import_rerun
from .rollout_log import PLOTS, TIMELINE, TORSO, WORLD


def make_blueprint(*, track_robot: bool = True) -> Any:
    """The layout for a logged episode.

    The 3D scene of ``/world`` (its eye following ``/world/torso`` when ``track_robot``) with the events log and
    the metrics under it, beside time series: sole forces, CPG outputs, and tabs of ankle and hip tracking,
    Perr and joints. The time panel shows the ``sim_time`` timeline.

    Args:
        track_robot: keep the 3D view's eye on the torso as the episode plays.

    Returns:
        A ``rerun.blueprint.Blueprint``.
    """
    rrb = import_rerun().blueprint
    eye = rrb.EyeControls3D(tracking_entity=TORSO) if track_robot else None
    scene = rrb.Vertical(
        rrb.Spatial3DView(origin=WORLD, name="robot", eye_controls=eye),
        rrb.Horizontal(
            rrb.TextLogView(origin="/events", name="events"),
            rrb.TextDocumentView(origin="/metrics", name="metrics"),
        ),
        row_shares=[3, 1],
    )
    signals = rrb.Vertical(
        rrb.TimeSeriesView(origin=f"{PLOTS}/sole_forces", name="sole forces (N)"),
        rrb.TimeSeriesView(origin=f"{PLOTS}/cpg", name="CPG outputs o1..o6"),
        rrb.Tabs(
            rrb.TimeSeriesView(origin=f"{PLOTS}/ankles", name="ankles: commanded vs measured (m)"),
            rrb.TimeSeriesView(origin=f"{PLOTS}/hip", name="hip lateral PCOHY (m)"),
            rrb.TimeSeriesView(origin=f"{PLOTS}/perr", name="lateral error Perr (m)"),
            rrb.TimeSeriesView(origin=f"{PLOTS}/joints", name="joints: target vs measured (rad)"),
        ),
    )
    return rrb.Blueprint(
        rrb.Horizontal(scene, signals, column_shares=[3, 2]),
        rrb.TimePanel(timeline=TIMELINE),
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
            rrb.Spatial3DView(origin=WORLD, name="best gait", eye_controls=rrb.EyeControls3D(tracking_entity=TORSO)),
        ),
        rrb.TimePanel(timeline=GENERATION_TIMELINE),
    )
