"""Pushes and terrain drawn into real recordings and read back: arrows on the ticks a push acts, the mesh."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

import cpgwalk
from cpgwalk import viz
from cpgwalk.rollout import Rollout
from cpgwalk.viz.perturbation_log import PUSH_ARROW_CLEARANCE_M, PUSH_ARROW_M_PER_N, terrain_mesh

rr = pytest.importorskip("rerun")
from rerun.chunk import RrdReader  # noqa: E402

#: Four pushes (start s, duration s, force N): the first two overlap, the third is shorter than a control tick,
#: the fourth comes after the episode's end.
PUSHES = np.array(
    [
        [0.5, 0.3, 0.0, 8.0, 0.0],
        [0.7, 0.2, -6.0, 0.0, 0.0],
        [1.2, 0.001, 0.0, 0.0, -3.0],
        [99.0, 0.1, 5.0, 0.0, 0.0],
    ]
)


@pytest.fixture(scope="module")
def rollout() -> Rollout:
    return cpgwalk.walk(cpgwalk.WalkParams.preset("walk"), steps=1, max_time=1.5, seed=0)


def _save(path: Path, log: Any) -> Path:
    rec = rr.RecordingStream("cpgwalk_test")
    rec.set_log_time_enabled(False)
    rec.save(path)
    log(rec)
    rec.disconnect()
    return path


def _timed(path: Path, entity: str, component: str) -> tuple[np.ndarray, list[Any]]:
    chunks = RrdReader(path).stream().filter(content=entity, is_static=False, components=component).to_chunks()
    rows: list[tuple[int, Any]] = []
    for chunk in chunks:
        batch = chunk.to_record_batch()
        rows += zip(
            batch.column("sim_time").cast("int64").to_pylist(), batch.column(component).to_pylist(), strict=True
        )
    rows.sort(key=lambda r: r[0])
    return np.array([t for t, _ in rows]) * 1e-9, [v for _, v in rows]


def _static(path: Path, entity: str, component: str) -> Any:
    chunks = RrdReader(path).stream().filter(content=entity, is_static=True, components=component).to_chunks()
    values = []
    for chunk in chunks:
        batch = chunk.to_record_batch()
        values += zip(
            batch.column("rerun.controls.RowId").to_pylist(), batch.column(component).to_pylist(), strict=True
        )
    assert values, f"no static {component} on {entity}"
    return max(values, key=lambda rv: rv[0])[1]  # the latest write (row ids grow with time) is what Rerun shows


def _active_at(path: Path, t: float) -> list[list[float]]:
    """The push vectors shown at time t (latest-at)."""
    times, rows = _timed(path, "/world/torso_position/pushes", "Arrows3D:vectors")
    k = int(np.searchsorted(times, t + 1e-9, side="right")) - 1
    return [] if k < 0 else (rows[k] or [])


def test_each_push_is_drawn_at_the_torso_while_it_acts(rollout: Rollout, tmp_path: Path) -> None:
    path = _save(
        tmp_path / "pushes.rrd", lambda rec: (viz.log_rollout(rollout, rec), viz.log_pushes(rec, rollout.time, PUSHES))
    )
    times, vectors = _timed(path, "/world/torso_position/pushes", "Arrows3D:vectors")
    _, origins = _timed(path, "/world/torso_position/pushes", "Arrows3D:origins")
    tick = rollout.time
    # Rows only where the set of acting pushes changes: the first ticks at or after 0.5 (push 1 on), 0.7 (push 2
    # on), 0.8 (push 1 off), 0.9 (push 2 off) and 1.2 s (push 3 on), and the tick after that (push 3 off, shorter
    # than a tick but drawn on one); the fourth push, after the episode, is never drawn.
    expected = [tick[np.searchsorted(tick, s - 1e-9)] for s in (0.5, 0.7, 0.8, 0.9, 1.2)]
    np.testing.assert_allclose(times, [*expected, expected[-1] + (tick[1] - tick[0])], atol=1e-6)
    assert [len(v or []) for v in vectors] == [1, 2, 1, 0, 1, 0]
    np.testing.assert_allclose(
        vectors[1], [PUSHES[0, 2:] * PUSH_ARROW_M_PER_N, PUSHES[1, 2:] * PUSH_ARROW_M_PER_N], atol=1e-6
    )
    # Each arrow points along its force and stops PUSH_ARROW_CLEARANCE_M short of the torso's origin.
    for o, v in zip(origins[1], vectors[1], strict=True):
        head = np.add(o, v)
        assert np.linalg.norm(head) == pytest.approx(PUSH_ARROW_CLEARANCE_M, rel=1e-5)
        assert np.dot(head, v) < 0  # the head is on the side the push comes from
    np.testing.assert_allclose(_active_at(path, 0.6), [[0.0, 0.08, 0.0]], atol=1e-7)
    assert _active_at(path, 1.1) == []
    assert _static(path, "/world/torso_position/pushes", "Arrows3D:show_labels") == [True]
    # The arrows hang under the torso's position, which log_rollout sends every tick.
    translations = _timed(path, "/world/torso_position", "Transform3D:translation")[1]
    np.testing.assert_allclose(np.array(translations).reshape(-1, 3), rollout.torso_pose[:, :3], atol=1e-6)
    _, texts = _timed(path, "/events/pushes", "TextLog:text")
    assert len(texts) == 4 and "8.0 N" in texts[0][0] and "not drawn" in texts[3][0]


def test_a_rollout_carrying_pushes_draws_them(rollout: Rollout, tmp_path: Path) -> None:
    class WithPushes:
        """A rollout with the ``pushes`` attribute the perturbation work will add."""

        pushes = PUSHES[:1]

        def __getattr__(self, name: str) -> Any:
            return getattr(rollout, name)

    path = _save(tmp_path / "carried.rrd", lambda rec: viz.log_rollout(WithPushes(), rec))  # type: ignore[arg-type]
    assert [len(v or []) for v in _timed(path, "/world/torso_position/pushes", "Arrows3D:vectors")[1]] == [1, 0]
    plain = _save(tmp_path / "plain.rrd", lambda rec: viz.log_rollout(rollout, rec))
    assert not RrdReader(plain).stream().filter(content="/world/torso_position/pushes").to_chunks()


@pytest.mark.parametrize(
    ("times", "pushes", "match"),
    [
        ([0.0, 0.1], np.zeros((2, 4)), r"shape \(2, 4\)"),
        ([0.0, 0.1], [[0.0, np.nan, 1, 0, 0]], r"pushes\[0\] is not finite"),
        ([0.0, 0.1], [[0.0, 0.1, 1, 0, 0], [0.0, -0.1, 1, 0, 0]], r"pushes\[1\] has a negative duration"),
        ([0.1, 0.1], [[0.0, 0.1, 1, 0, 0]], "increasing"),
    ],
)
def test_bad_pushes_are_refused(times: list[float], pushes: Any, match: str) -> None:
    rec = rr.RecordingStream("cpgwalk_test")
    rec.memory_recording()
    with pytest.raises(cpgwalk.InvalidParameterError, match=match):
        viz.log_pushes(rec, times, pushes)


def test_no_pushes_log_nothing(tmp_path: Path) -> None:
    path = _save(tmp_path / "none.rrd", lambda rec: viz.log_pushes(rec, [0.0, 0.1], np.zeros((0, 5))))
    assert not RrdReader(path).stream().filter(content="/world/torso_position/pushes").to_chunks()


def test_terrain_is_a_mesh_of_the_height_field_in_place_of_the_flat_ground(rollout: Rollout, tmp_path: Path) -> None:
    x, y = np.arange(6) * 0.05, np.arange(4) * 0.05
    heights = 0.01 * np.sin(x)[:, None] + 0.02 * y[None, :]  # rises along y: 2 cm per metre
    origin = (-0.1, -0.075)
    path = _save(
        tmp_path / "terrain.rrd",
        lambda rec: (viz.log_rollout(rollout, rec), viz.log_terrain(rec, heights, 0.05, origin)),
    )
    positions = np.array(_static(path, "/world/terrain", "Mesh3D:vertex_positions"))
    triangles = np.array(_static(path, "/world/terrain", "Mesh3D:triangle_indices"))
    normals = np.array(_static(path, "/world/terrain", "Mesh3D:vertex_normals"))
    assert positions.shape == (24, 3) and triangles.shape == (2 * 5 * 3, 3)
    np.testing.assert_allclose(positions[1 * 4 + 2], [origin[0] + 0.05, origin[1] + 0.10, heights[1, 2]], atol=1e-6)
    a, b, c = (positions[triangles[:, k]] for k in range(3))
    assert np.all(np.cross(b - a, c - a)[:, 2] > 0)  # counter-clockwise from above: the faces look up
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-6)
    assert np.all(normals[:, 1] < 0) and np.all(normals[:, 2] > 0.99)  # tilted away from the rise along y
    assert _static(path, "/world/ground", "Boxes3D:half_sizes") == []  # the flat floor is gone
    colors = np.array(_static(path, "/world/terrain", "Mesh3D:vertex_colors"))
    assert len(set(colors.tolist())) > 1  # coloured by height


def test_flat_terrain_and_bad_height_fields() -> None:
    _, triangles, normals, colors = terrain_mesh(np.zeros((2, 3)), 0.1, (0.0, 0.0))
    np.testing.assert_allclose(normals, np.tile([0.0, 0.0, 1.0], (6, 1)))
    assert len({tuple(c) for c in colors}) == 1 and triangles.max() == 5
    for heights, spacing, origin, match in [
        (np.zeros(3), 0.1, (0, 0), "expected \\(nx, ny\\)"),
        (np.zeros((1, 3)), 0.1, (0, 0), "nx, ny >= 2"),
        (np.full((2, 2), np.inf), 0.1, (0, 0), r"heights\[0, 0\] is not finite"),
        (np.zeros((2, 2)), 0.0, (0, 0), "spacing_m"),
        (np.zeros((2, 2)), 0.1, (0, 0, 0), "origin_xy"),
    ]:
        with pytest.raises(cpgwalk.InvalidParameterError, match=match):
            terrain_mesh(heights, spacing, origin)
