"""Draw what perturbs a walk: pushes on the torso and a terrain height field.

Ready for the perturbation work: :func:`~cpgwalk.viz.log_rollout` calls :func:`log_pushes` when its rollout
carries a ``pushes`` attribute; :func:`log_terrain` is called by whoever holds the height field. Entities:

- ``/world/torso_position/pushes``: the pushes acting at each time, as arrows pointing at the torso along the
  force, ``PUSH_ARROW_M_PER_N`` metres per newton, their heads ``PUSH_ARROW_CLEARANCE_M`` short of the torso's
  origin (the centre of hip) so the torso's box does not hide them, labelled with the force;
  ``/world/torso_position`` is the torso's position without its rotation, logged by ``log_rollout``, so the
  arrows keep their world direction however the torso tilts.
- ``/events/pushes``: one text line per push at its start (force, direction, duration).
- ``/world/terrain``: the height field as a shaded triangle mesh (static), coloured by height; it replaces the
  flat ``/world/ground`` (which would hide the terrain below z = 0).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import InvalidParameterError
from ._rerun import import_rerun, resolve_recording
from .entities import GROUND, TIMELINE, TORSO_POSITION, WORLD

PUSHES = f"{TORSO_POSITION}/pushes"
PUSH_EVENTS = "/events/pushes"
TERRAIN = f"{WORLD}/terrain"
#: Length of a push arrow per newton, m/N (the sole-force arrows' scale: a 10 N push, 10 cm).
PUSH_ARROW_M_PER_N = 0.01
PUSH_ARROW_RADIUS_M = 0.004
#: Distance from the torso's origin to a push arrow's head, m: outside the hsr9 torso box (0.15 m wide).
PUSH_ARROW_CLEARANCE_M = 0.1
PUSH_COLOR = (230, 50, 200)
#: Terrain colours at its lowest and highest point (RGB), linear in between.
TERRAIN_LOW_RGB, TERRAIN_HIGH_RGB = (96, 112, 88), (196, 184, 140)
#: Columns of a push row: start time s, duration s, force x, y, z N (world frame).
PUSH_COLUMNS = ("time_s", "duration_s", "fx", "fy", "fz")


def log_pushes(rec: Any, times: ArrayLike, pushes: ArrayLike) -> None:
    """Draw each push as an arrow at the torso on the ticks it acts.

    A push acts on the ticks t with ``start <= t < start + duration`` (at least the first tick at or after its
    start, so a push shorter than a control period still shows). One row is sent at each tick where the set of
    acting pushes changes, holding the arrows of all that act then, or none (latest-at keeps it until the next
    change). Each push's start is also a line of ``/events/pushes``.

    Args:
        rec: the ``rerun.RecordingStream`` to log to; None logs to the active recording.
        times: the episode's tick times (``Rollout.time``), s, increasing.
        pushes: (n, 5) rows of [time_s, duration_s, fx, fy, fz]: start, duration, world-frame force, N.

    Raises:
        InvalidParameterError: ``pushes`` is not (n, 5), holds non-finite values or negative durations, or
            ``times`` is not an increasing 1-D array.
    """
    rr = import_rerun()
    rec = resolve_recording(rec)
    t = np.asarray(times, dtype=np.float64)
    p = np.asarray(pushes, dtype=np.float64)
    if p.size == 0:
        p = p.reshape(0, len(PUSH_COLUMNS))
    if p.ndim != 2 or p.shape[1] != len(PUSH_COLUMNS):
        raise InvalidParameterError(f"pushes has shape {p.shape}, expected (n, 5): {', '.join(PUSH_COLUMNS)}")
    if not np.all(np.isfinite(p)):
        row = int(np.argwhere(~np.isfinite(p))[0, 0])
        raise InvalidParameterError(f"pushes[{row}] is not finite: {p[row].tolist()}")
    if np.any(p[:, 1] < 0):
        row = int(np.argmax(p[:, 1] < 0))
        raise InvalidParameterError(f"pushes[{row}] has a negative duration: {p[row, 1]} s")
    if t.ndim != 1 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise InvalidParameterError("times must be the episode's tick times: finite, 1-D and increasing")
    if len(p) == 0 or len(t) == 0:
        return

    first, stop = push_ticks(t, p)
    shown = first < len(t)
    changes = np.unique(np.concatenate([first[shown], stop[shown][stop[shown] < len(t)]]))
    vectors = p[:, 2:] * PUSH_ARROW_M_PER_N
    norms = np.linalg.norm(p[:, 2:], axis=1, keepdims=True)
    heads = -np.divide(p[:, 2:], norms, out=np.zeros_like(p[:, 2:]), where=norms > 0) * PUSH_ARROW_CLEARANCE_M
    origins = heads - vectors
    labels = [f"{np.linalg.norm(f):.1f} N" for f in p[:, 2:]]
    if len(changes):
        acting = [np.flatnonzero((first <= c) & (c < stop)) for c in changes]
        k = np.concatenate([np.zeros(0, dtype=np.int64), *acting])
        cols = rr.Arrows3D.columns(vectors=vectors[k], origins=origins[k], labels=[labels[i] for i in k])
        index = rr.TimeColumn(TIMELINE, duration=t[changes])
        lengths = np.asarray([len(a) for a in acting])
        rr.send_columns(PUSHES, indexes=[index], columns=cols.partition(lengths), recording=rec)
        style = rr.Arrows3D.from_fields(colors=[PUSH_COLOR], radii=[PUSH_ARROW_RADIUS_M], show_labels=True)
        rr.log(PUSHES, style, static=True, recording=rec)

    texts = [
        f"push {k + 1}: {np.linalg.norm(row[2:]):.1f} N along ({row[2]:.1f}, {row[3]:.1f}, {row[4]:.1f}) N "
        f"for {row[1]:.3f} s" + ("" if shown[k] else " (after the episode ended: not drawn)")
        for k, row in enumerate(p)
    ]
    rr.send_columns(
        PUSH_EVENTS,
        indexes=[rr.TimeColumn(TIMELINE, duration=p[:, 0])],
        columns=rr.TextLog.columns(text=texts, level=["INFO"] * len(p)),
        recording=rec,
    )


def push_ticks(times: NDArray[np.float64], pushes: NDArray[np.float64]) -> tuple[NDArray[np.int64], ...]:
    """Each push's first tick and the tick after its last, as indices into ``times`` (``len(times)`` if none).

    The first tick is the first at or after the start; the push acts until the first tick at or after
    ``start + duration``, and on at least one tick.
    """
    first = np.searchsorted(times, pushes[:, 0], side="left")
    stop = np.searchsorted(times, pushes[:, 0] + pushes[:, 1], side="left")
    return first.astype(np.int64), np.maximum(stop, first + 1).astype(np.int64)


def log_terrain(rec: Any, heights: ArrayLike, spacing_m: float, origin_xy: ArrayLike) -> None:
    """Draw a height field as a static shaded mesh at ``/world/terrain``, in place of the flat ground.

    Grid point (i, j) sits at x = origin_x + i * spacing_m, y = origin_y + j * spacing_m, z = heights[i, j]
    (the first index runs along x, the walking direction). Each grid cell is two triangles; normals come from
    the height gradient and colours from the height (``TERRAIN_LOW_RGB`` at the lowest point to
    ``TERRAIN_HIGH_RGB`` at the highest). The flat ``/world/ground`` of :func:`~cpgwalk.viz.log_rollout` is
    emptied (it would hide whatever lies below z = 0), so call this after ``log_rollout``.

    Args:
        rec: the ``rerun.RecordingStream`` to log to; None logs to the active recording.
        heights: (nx, ny) heights, m, nx and ny at least 2.
        spacing_m: grid spacing, m, > 0.
        origin_xy: world (x, y) of grid point (0, 0), m.

    Raises:
        InvalidParameterError: heights not 2-D of at least 2 x 2 or not finite, spacing not positive and
            finite, origin not two finite numbers.
    """
    rr = import_rerun()
    rec = resolve_recording(rec)
    positions, triangles, normals, colors = terrain_mesh(heights, spacing_m, origin_xy)
    mesh = rr.Mesh3D(
        vertex_positions=positions, triangle_indices=triangles, vertex_normals=normals, vertex_colors=colors
    )
    rr.log(TERRAIN, mesh, static=True, recording=rec)
    rr.log(GROUND, rr.Boxes3D(half_sizes=np.zeros((0, 3))), static=True, recording=rec)


def terrain_mesh(
    heights: ArrayLike, spacing_m: float, origin_xy: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.uint32], NDArray[np.float64], NDArray[np.uint8]]:
    """The mesh :func:`log_terrain` draws: vertex positions (nx*ny, 3), triangles (2 (nx-1)(ny-1), 3), unit
    normals (nx*ny, 3) and colours (nx*ny, 3); vertex i * ny + j is grid point (i, j). Triangles wind
    counter-clockwise seen from above, so their fronts face up."""
    h = np.asarray(heights, dtype=np.float64)
    if h.ndim != 2 or h.shape[0] < 2 or h.shape[1] < 2:
        raise InvalidParameterError(f"heights has shape {h.shape}, expected (nx, ny) with nx, ny >= 2")
    if not np.all(np.isfinite(h)):
        i, j = np.argwhere(~np.isfinite(h))[0]
        raise InvalidParameterError(f"heights[{i}, {j}] is not finite: {h[i, j]}")
    spacing = float(spacing_m)
    if not np.isfinite(spacing) or spacing <= 0:
        raise InvalidParameterError(f"invalid parameter `spacing_m` = {spacing_m}: must be > 0 and finite")
    origin = np.asarray(origin_xy, dtype=np.float64)
    if origin.shape != (2,) or not np.all(np.isfinite(origin)):
        raise InvalidParameterError(f"invalid parameter `origin_xy` = {origin_xy!r}: must be two finite numbers")
    nx, ny = h.shape
    gx, gy = np.meshgrid(np.arange(nx) * spacing, np.arange(ny) * spacing, indexing="ij")
    positions = np.stack([gx + origin[0], gy + origin[1], h], axis=-1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(nx - 1), np.arange(ny - 1), indexing="ij")
    v00 = (i * ny + j).ravel()
    v10, v01, v11 = v00 + ny, v00 + 1, v00 + ny + 1
    triangles = np.concatenate([np.stack([v00, v10, v11], 1), np.stack([v00, v11, v01], 1)]).astype(np.uint32)
    dhdx, dhdy = np.gradient(h, spacing)
    normals = np.stack([-dhdx, -dhdy, np.ones_like(h)], axis=-1).reshape(-1, 3)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    span = float(np.ptp(h))
    level = ((h - h.min()) / span if span > 0 else np.zeros_like(h)).reshape(-1, 1)
    lo, hi = np.asarray(TERRAIN_LOW_RGB, dtype=np.float64), np.asarray(TERRAIN_HIGH_RGB, dtype=np.float64)
    colors = np.round(lo + (hi - lo) * level).astype(np.uint8)
    return positions, triangles, normals, colors
