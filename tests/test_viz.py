"""A real simulated episode logged to Rerun and read back: entities, rows per tick, values, and the geometry."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np
import pytest

import cpgwalk
from cpgwalk import viz
from cpgwalk.rollout import COMMANDED_COLUMNS, Rollout
from cpgwalk.viz.rollout_log import FORCE_ARROW_M_PER_N, metrics_markdown, sole_force_arrows

rr = pytest.importorskip("rerun")
from rerun.chunk import RrdReader  # noqa: E402

#: A small episode: a couple of steps, a few seconds at most.
STEPS, MAX_TIME_S = 2, 3.0


@pytest.fixture(scope="module")
def rollout() -> Rollout:
    return cpgwalk.walk(cpgwalk.WalkParams.preset("walk"), steps=STEPS, max_time=MAX_TIME_S, seed=0)


@pytest.fixture(scope="module")
def recording(rollout: Rollout, tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("viz") / "walk.rrd"
    rec = rr.RecordingStream("cpgwalk_test")
    rec.set_log_time_enabled(False)
    rec.save(path, default_blueprint=viz.make_blueprint())
    viz.log_rollout(rollout, rec)
    rec.disconnect()
    return path


def _rows(path: Path, *, static: bool) -> Counter[str]:
    rows: Counter[str] = Counter()
    for chunk in RrdReader(path).store().stream().filter(is_static=static).to_chunks():
        rows[chunk.entity_path] += chunk.num_rows
    return rows


def _column(path: Path, entity: str, component: str) -> list[object]:
    chunks = RrdReader(path).stream().filter(content=entity, is_static=False, components=component).to_chunks()
    values: list[tuple[float, object]] = []
    for chunk in chunks:
        batch = chunk.to_record_batch()
        times = batch.column("sim_time").cast("int64").to_pylist()  # durations, ns
        values += zip(times, batch.column(component).to_pylist(), strict=True)
    return [v for _, v in sorted(values, key=lambda tv: tv[0])]


def test_rollout_is_small_and_real(rollout: Rollout) -> None:
    assert rollout.n_ticks > 10
    assert rollout.time[-1] <= MAX_TIME_S + 1e-9
    assert rollout.model_path == "builtin:hsr9"


def test_recording_holds_every_entity_with_one_row_per_tick(rollout: Rollout, recording: Path) -> None:
    t = rollout.n_ticks
    rows = _rows(recording, static=False)
    shapes = viz.load_model_shapes(rollout.model_path)
    links = sorted(set(shapes.visuals) & set(rollout.link_names))
    assert len(links) == len(shapes.visuals) >= 14  # every drawn link of hsr9 is simulated
    for link in links:
        assert rows[f"/world/robot/{link}"] == t, link
    per_tick = ["/world/torso", "/plots/cpg", "/plots/ankles/x", "/plots/ankles/z", "/plots/hip/PCOHY"]
    per_tick += [f"/{kind}/sole_forces/{foot}" for kind in ("world", "plots") for foot in ("left", "right")]
    per_tick += ["/plots/joints/target", "/plots/joints/measured", "/plots/perr"]
    for entity in per_tick:
        assert rows[entity] == t, entity
    s = len(rollout.step_times)
    assert rows["/events"] == s + 1  # every touchdown and the end of the episode
    assert rows.get("/world/footsteps", 0) == s
    static = _rows(recording, static=True)
    for entity in ("/world", "/world/ground", "/world/torso_path", "/metrics", "/world/robot/head/visual/sphere"):
        assert static[entity] >= 1, entity
    assert RrdReader(recording).blueprints(), "the default blueprint travels with the file"


def test_logged_values_are_the_rollout_arrays(rollout: Rollout, recording: Path) -> None:
    np.testing.assert_array_equal(np.array(_column(recording, "/plots/cpg", "Scalars:scalars")), rollout.oscillator)
    forces = np.array(_column(recording, "/plots/sole_forces/right", "Scalars:scalars"))
    np.testing.assert_array_equal(forces, rollout.sole_forces[:, 1, :])
    i = rollout.link_names.index("l_foot")
    translation = np.array(_column(recording, "/world/robot/l_foot", "Transform3D:translation")).reshape(-1, 3)
    np.testing.assert_allclose(translation, rollout.link_poses[:, i, :3], rtol=0, atol=1e-6)  # stored as f32
    events = _column(recording, "/events", "TextLog:text")
    assert rollout.end_reason in str(events[-1])


def test_sole_force_arrows_start_on_the_ground_and_push_up(rollout: Rollout) -> None:
    arrows = sole_force_arrows(rollout, viz.load_model_shapes(rollout.model_path))
    assert arrows is not None
    origins, vectors = arrows
    loaded = rollout.sole_forces > 2.0  # N: a sensor clearly in contact
    assert loaded.any()
    # A loaded sensor's contact point (sensor sphere carried by the foot link pose) is on the floor z = 0.
    np.testing.assert_allclose(origins[loaded][:, 2], 0.0, atol=3e-3)
    # Its arrow points up, the force's length at FORCE_ARROW_M_PER_N.
    assert np.all(vectors[loaded][:, 2] > 0)
    np.testing.assert_allclose(
        np.linalg.norm(vectors, axis=-1), np.abs(rollout.sole_forces) * FORCE_ARROW_M_PER_N, rtol=1e-9, atol=1e-12
    )


def test_measured_pattern_inverts_the_generator_convention(rollout: Rollout) -> None:
    measured = viz.measured_pattern(rollout)
    assert measured.shape == rollout.commanded.shape
    # Standing on both feet at the start, the measured ankle heights are near the commanded Zc (m).
    np.testing.assert_allclose(measured[0, 2:4], rollout.commanded[0, 2:4], atol=0.01)
    # Each measured column follows its command with the same sign, behind it by the servo lag. Measured on this
    # episode: best lags 4-9 ticks (32-72 ms), correlations 0.87-0.997 there; a flipped sign would give < 0.
    max_lag = 20  # ticks: 160 ms at the 8 ms control period
    for k, name in enumerate(COMMANDED_COLUMNS):
        c, m = rollout.commanded[:, k], measured[:, k]
        assert np.ptp(c) > 1e-3, name  # the walk preset moves every column, PCOHY included
        best = max(np.corrcoef(c[: len(c) - lag], m[lag:])[0, 1] for lag in range(max_lag + 1))
        assert best > 0.8, name


def test_rollouts_without_link_poses_log_everything_else(rollout: Rollout, tmp_path: Path) -> None:
    # walk_many's default (record_links=False): link_poses has shape (0, 0, 7).
    bare = rollout.replace(link_poses=np.zeros((0, 0, 7)))
    path = tmp_path / "bare.rrd"
    rec = rr.RecordingStream("cpgwalk_test")
    rec.save(path)
    viz.log_rollout(bare, rec)
    rec.disconnect()
    rows = _rows(path, static=False)
    assert not any(e.startswith(("/world/robot/", "/world/sole_forces/")) for e in rows)
    assert rows["/world/torso"] == rows["/plots/cpg"] == rows["/plots/sole_forces/left"] == rollout.n_ticks
    assert "link poses not recorded" in str(_column(path, "/events", "TextLog:text")[0])


def test_inconsistent_rollouts_are_refused(rollout: Rollout) -> None:
    rec = rr.RecordingStream("cpgwalk_test")
    rec.memory_recording()
    short = rollout.replace(oscillator=rollout.oscillator[:-1])
    with pytest.raises(cpgwalk.InvalidParameterError, match=r"rollout\.oscillator has shape"):
        viz.log_rollout(short, rec)
    steps = rollout.replace(step_feet=np.append(rollout.step_feet, 0))
    with pytest.raises(cpgwalk.InvalidParameterError, match="step events disagree"):
        viz.log_rollout(steps, rec)


def test_logging_needs_a_recording(rollout: Rollout) -> None:
    if rr.get_data_recording() is not None:
        pytest.skip("a global recording is active in this process")
    with pytest.raises(cpgwalk.InvalidParameterError, match="no Rerun recording"):
        viz.log_rollout(rollout)


def test_metrics_document_lists_every_metric(rollout: Rollout) -> None:
    text = metrics_markdown(rollout)
    assert f"**{rollout.end_reason}**" in text
    for key in rollout.metrics:
        assert f"| {key} | {rollout.metrics[key]:.6g} |" in text
