"""A real simulated episode logged to Rerun and read back: entities, rows per tick, values, and the geometry."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np
import pytest

import cpgwalk
from cpgwalk import viz
from cpgwalk.rollout import COMMANDED_COLUMNS, Rollout
from cpgwalk.viz import camera
from cpgwalk.viz.rollout_log import (
    FORCE_ARROW_M_PER_N,
    JOINT_KINDS,
    joint_groups,
    metrics_markdown,
    robot_height,
    sole_force_arrows,
    torso_path_rows,
)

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


def _timed_column(path: Path, entity: str, component: str) -> tuple[np.ndarray, list[object]]:
    """A component's rows in time order: times (s) and values."""
    chunks = RrdReader(path).stream().filter(content=entity, is_static=False, components=component).to_chunks()
    values: list[tuple[int, object]] = []
    for chunk in chunks:
        batch = chunk.to_record_batch()
        times = batch.column("sim_time").cast("int64").to_pylist()  # durations, ns
        values += zip(times, batch.column(component).to_pylist(), strict=True)
    values.sort(key=lambda tv: tv[0])
    return np.array([t for t, _ in values], dtype=np.float64) * 1e-9, [v for _, v in values]


def _column(path: Path, entity: str, component: str) -> list[object]:
    return _timed_column(path, entity, component)[1]


def _static(path: Path, entity: str, component: str) -> object:
    """The static value of a component that the viewer shows: the latest written."""
    chunks = RrdReader(path).stream().filter(content=entity, is_static=True, components=component).to_chunks()
    values = []
    for chunk in chunks:
        batch = chunk.to_record_batch()
        values += zip(
            batch.column("rerun.controls.RowId").to_pylist(), batch.column(component).to_pylist(), strict=True
        )
    assert values, f"no static {component} on {entity}"
    return max(values, key=lambda rv: rv[0])[1]  # the latest write (row ids grow with time) is what Rerun shows


def blueprint_components(path: Path) -> dict[str, dict[str, object]]:
    """The blueprint stored in a .rrd or .rbl file: entity path -> component -> its latest value."""
    reader = RrdReader(path)
    (store,) = reader.blueprints()
    out: dict[str, dict[str, object]] = {}
    for chunk in reader.stream(store=store).to_chunks():
        batch = chunk.to_record_batch()
        row = out.setdefault(chunk.entity_path, {})
        for name in batch.schema.names:
            if ":" in name:
                row[name] = batch.column(name).to_pylist()[-1]
    return out


def blueprint_views(path: Path) -> list[dict[str, object]]:
    """Each view of a stored blueprint: class, name, origin, and its properties by archetype (``EyeControls3D``)."""
    comps = blueprint_components(path)
    views = []
    for entity, row in comps.items():
        parts = entity.strip("/").split("/")
        if len(parts) != 2 or parts[0] != "view":
            continue
        view: dict[str, object] = {
            "class": row["ViewBlueprint:class_identifier"][0],
            "name": row["ViewBlueprint:display_name"][0],
            "origin": row["ViewBlueprint:space_origin"][0],
        }
        for sub, sub_row in comps.items():
            if sub.startswith(entity + "/"):
                view[sub[len(entity) + 1 :]] = sub_row
        views.append(view)
    return views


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
    per_tick = ["/world/torso", "/world/torso_position", "/world/camera_target", "/plots/cpg", "/plots/foot_forces"]
    per_tick += [f"/plots/ankles/{c}" for c in ("PLX", "PRX", "PLZ", "PRZ")] + ["/plots/hip/PCOHY"]
    per_tick += [f"/{kind}/sole_forces/{foot}" for kind in ("world", "plots") for foot in ("left", "right")]
    per_tick += [f"/plots/joints/{kind}" for kind in JOINT_KINDS] + ["/plots/perr"]
    per_tick += ["/plots/imu/gyro", "/plots/imu/accel"]
    for entity in per_tick:
        assert rows[entity] == t, entity
    s = len(rollout.step_times)
    assert rows["/events"] == s + 1  # every touchdown and the end of the episode
    assert rows.get("/world/footsteps", 0) == s
    assert 0 < rows["/world/torso_path"] < t  # a row every PATH_STEP_S, not every tick
    static = _rows(recording, static=True)
    for entity in ("/world", "/world/ground", "/world/camera_target", "/metrics", "/world/robot/head/visual/sphere"):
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


def test_plots_hold_one_quantity_each_in_the_stated_units(rollout: Rollout, recording: Path) -> None:
    measured = viz.measured_pattern(rollout)
    for k, column in enumerate(COMMANDED_COLUMNS):
        entity = "/plots/hip/PCOHY" if column == "PCOHY" else f"/plots/ankles/{column}"
        values = np.array(_column(recording, entity, "Scalars:scalars"))
        np.testing.assert_array_equal(values, np.stack([rollout.commanded[:, k], measured[:, k]], axis=1))
    totals = np.array(_column(recording, "/plots/foot_forces", "Scalars:scalars"))
    np.testing.assert_allclose(totals, rollout.sole_forces.sum(axis=2), rtol=1e-12)
    # Standing at the start, both feet carry the body weight (37.8 N for hsr9) between them.
    assert totals[0].sum() == pytest.approx(37.8, rel=0.1)
    names = rollout.joint_names
    for kind in JOINT_KINDS:
        values = np.array(_column(recording, f"/plots/joints/{kind}", "Scalars:scalars"))
        left, right = names.index(f"l_{kind}"), names.index(f"r_{kind}")
        expected = [a[:, j] for j in (left, right) for a in (rollout.joint_targets, rollout.joint_angles)]
        np.testing.assert_allclose(values, np.degrees(np.stack(expected, axis=1)), rtol=1e-12)  # degrees
        series = _static(recording, f"/plots/joints/{kind}", "SeriesLines:names")
        assert series == ["left target", "left measured", "right target", "right measured"]


def test_joints_group_by_kind_across_the_legs() -> None:
    groups = dict(joint_groups(["l_knee", "r_knee", "waist", "right_hip", "left_hip", "l_", "r_knee2"]))
    assert groups == {
        "knee": [(0, 0), (1, 1)],
        "waist": [(None, 2)],
        "hip": [(0, 4), (1, 3)],
        "l_": [(None, 5)],
        "knee2": [(1, 6)],
    }
    assert [k for k, _ in joint_groups(["l_hip_yaw", "l_knee", "l_hip_pitch"])] == ["hip_pitch", "knee", "hip_yaw"]


def test_torso_path_grows_with_time(rollout: Rollout, recording: Path) -> None:
    times, strips = _timed_column(recording, "/world/torso_path", "LineStrips3D:strips")
    ticks, expected = torso_path_rows(rollout)
    np.testing.assert_allclose(times, rollout.time[ticks], atol=1e-9)
    assert times[0] == pytest.approx(rollout.time[0]) and times[-1] == pytest.approx(rollout.time[-1])
    assert np.all(np.diff(times) <= 0.04 + 1e-9)  # PATH_STEP_S
    lengths = [len(row[0]) for row in strips]  # one strip per row
    assert lengths == [len(e) for e in expected] == list(range(1, len(ticks) + 1))
    for k, row in zip(ticks, strips, strict=True):
        # The path at time t ends where the torso is at t: no future path is drawn.
        np.testing.assert_allclose(row[0][-1], rollout.torso_pose[k, :3], atol=1e-6)
    np.testing.assert_allclose(np.array(strips[-1][0]), rollout.torso_pose[ticks, :3], atol=1e-6)


def test_camera_target_sets_the_eye_beside_the_robot(rollout: Rollout, recording: Path) -> None:
    shapes = viz.load_model_shapes(rollout.model_path)
    height = robot_height(rollout, shapes)
    assert height == pytest.approx(0.488, abs=0.01)  # hsr9: head sphere top, feet on the ground
    centres = _static(recording, "/world/camera_target", "Boxes3D:centers")
    half = np.array(_static(recording, "/world/camera_target", "Boxes3D:half_sizes"))
    assert _static(recording, "/world/camera_target", "Boxes3D:colors") == [0]  # RGBA 0: transparent
    # Rerun tracks at 1.5x the bounding-sphere radius of the tracked entity's geometry.
    distance = camera.TRACKING_RADIUS_FACTOR * float(np.linalg.norm(half[0]))
    assert distance == pytest.approx(camera.view_distance(height), rel=1e-6)
    # The robot then fills ROBOT_VIEW_FRACTION of the 55 degree field of view's height.
    visible = 2 * distance * np.tan(np.radians(camera.VIEWER_FOV_Y_DEG / 2))
    assert height / visible == pytest.approx(camera.ROBOT_VIEW_FRACTION, rel=1e-6)
    np.testing.assert_allclose(centres[0], [0, 0, camera.LOOK_HEIGHT_FRACTION * height], atol=1e-6)
    follow = np.array(_column(recording, "/world/camera_target", "Transform3D:translation")).reshape(-1, 3)
    torso = rollout.torso_pose[:, :3]
    assert np.all(follow[:, 2] == 0)
    assert np.max(np.abs(follow[:, :2] - torso[:, :2])) < 0.02  # m: it stays with the robot
    np.testing.assert_allclose(follow[[0, -1], :2], torso[[0, -1], :2], atol=1e-6)
    np.testing.assert_allclose(follow, camera.follow_path(rollout.time, torso[:, :2]), atol=1e-6)


def test_follow_path_glides_past_the_gait_sway() -> None:
    t = np.arange(1, 1001) * 0.008  # 8 s of control ticks
    middle = slice(300, 700)
    for period in (0.6, 0.75, 1.2):  # s, the lateral sway of one gait cycle (two steps)
        sway = 0.015 * np.sin(2 * np.pi * t / period)  # m
        out = camera.follow_path(t, np.column_stack([0.07 * t, sway]))
        assert np.ptp(out[middle, 1]) < 0.05 * np.ptp(sway[middle]), period  # the sway is gone ...
        np.testing.assert_allclose(out[middle, 0], 0.07 * t[middle], atol=1e-9)  # ... the walk kept exactly


def test_follow_path_holds_through_non_finite_rows() -> None:
    t = np.arange(1, 11) * 0.1
    xy = np.column_stack([t, np.zeros(10)])
    xy[6:] = np.nan
    out = camera.follow_path(t, xy)
    assert np.all(np.isfinite(out)) and out[-1, 0] == pytest.approx(0.6)
    assert not camera.follow_path(t, np.full((10, 2), np.nan)).any()
    assert camera.follow_path(t[:0], xy[:0]).shape == (0, 3)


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


def test_saved_blueprint_follows_the_robot_from_the_side_and_plots_one_quantity_per_axis(
    recording: Path, tmp_path: Path
) -> None:
    rbl = tmp_path / "walk.rbl"  # the same blueprint as a file of its own, as `rerun walk.rbl` opens it
    viz.make_blueprint().save("cpgwalk_test", rbl)
    logged = set(_rows(recording, static=False))
    for path in (recording, rbl):
        views = blueprint_views(path)
        (robot,) = [v for v in views if v["class"] == "3D"]
        assert robot["origin"] == "/world"
        eye = robot["EyeControls3D"]
        assert eye["EyeControls3D:tracking_entity"] == ["/world/camera_target"]
        assert eye["EyeControls3D:eye_up"] == [[0.0, 0.0, 1.0]]
        direction = np.subtract(eye["EyeControls3D:position"][0], eye["EyeControls3D:look_target"][0])
        np.testing.assert_allclose(direction / np.linalg.norm(direction), camera.view_direction(), atol=1e-6)
        assert direction[1] < 0 < direction[0] < -direction[1] and direction[2] > 0  # right side, a little ahead, above
        assert robot["ViewContents/overrides/world/camera_target/visualizers"] == {
            "EntityBehavior:interactive": [False]
        }
        assert robot["LineGrid3D"]["LineGrid3D:visible"] == [True]

        plots = [v for v in views if v["class"] == "TimeSeries"]
        for v in plots:
            assert v["origin"] in logged, v["origin"]  # every plot shows logged data
            assert v["PlotLegend"] == {"PlotLegend:visible": [False]}, v["name"]  # no legend over the data
            name = str(v["name"])
            assert (
                name.split(":")[0].endswith((", m", ", N", ", deg"))
                or name.endswith((", rad/s", ", m/s^2"))
                or ("CPG" in name)
            )
        by_origin: dict[object, list[str]] = {}
        for v in plots:
            by_origin.setdefault(v["origin"], []).append(str(v["name"]))
        assert by_origin["/plots/ankles/PLX"] == ["left ankle x (PLX), m"]
        assert by_origin["/plots/ankles/PLZ"] == ["left ankle z (PLZ, hip to ankle), m"]
        assert by_origin["/plots/hip/PCOHY"] == ["hip lateral (PCOHY), m"]
        assert {f"/plots/joints/{k}" for k in JOINT_KINDS} | {"/plots/foot_forces", "/plots/perr"} <= set(by_origin)
        # The CPG shows in three plots, a pair each (o1 o2, o3 o4, o5 o6).
        cpg = [v for v in plots if v["origin"] == "/plots/cpg"]
        shown = sorted(
            tuple(row["SeriesLines:visible_series"])
            for v in cpg
            for key, row in v.items()
            if key.startswith("ViewContents/overrides/plots/cpg/visualizers/")
        )
        assert shown == sorted(tuple(i // 2 == k for i in range(6)) for k in range(3))
        comps = blueprint_components(path)
        assert comps["/time_panel"]["TimePanelBlueprint:timeline"] == ["sim_time"]
