"""The robot's drawable geometry as the model loader read it: visuals, sole-sensor contact points, and bad files."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from cpgwalk import InvalidParameterError, MissingFileError, Model, ModelError
from cpgwalk.viz import load_model_shapes, parse_model_shapes
from cpgwalk.viz.rollout_log import quat_rotate

HSR9 = Path(__file__).resolve().parents[2] / "assets" / "hsr9" / "hsr9.urdf"


def _rotation_matrix(q: np.ndarray) -> np.ndarray:
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def test_hsr9_visuals_cover_every_drawn_link() -> None:
    shapes = load_model_shapes(HSR9)
    assert shapes.robot_name == "hsr9"
    legs = [f"{s}_{n}" for s in "lr" for n in ("hip_yaw_link", "hip_roll_link", "thigh", "shank", "ankle_pitch_link")]
    assert set(shapes.visuals) == {"torso", "head", "l_arm", "r_arm", "l_foot", "r_foot", *legs}
    (head,) = shapes.visuals["head"]
    assert head.kind == "sphere" and head.size == (0.04,) and head.xyz == (0.0, 0.0, 0.045)
    (foot,) = shapes.visuals["l_foot"]
    assert foot.kind == "box" and foot.size == pytest.approx((0.127, 0.08, 0.008))
    # No materials in the file: the left side is tinted differently from the right and from the body.
    assert len({shapes.visuals[k][0].rgba for k in ("torso", "l_thigh", "r_thigh")}) == 3


def test_hsr9_sole_sensors_are_the_corners_of_a_level_sole() -> None:
    shapes = load_model_shapes(HSR9)
    left, right = shapes.soles
    assert (left.link, right.link) == ("l_foot", "r_foot")
    for sole in shapes.soles:
        fl, fr, bl, br = sole.positions
        assert fl[0] == fr[0] > bl[0] == br[0]  # front ahead of back
        assert fl[1] == bl[1] > fr[1] == br[1]  # left of right
        # Contact points are the spheres' lowest points: all on the sole plane, 30.5 mm below the ankle axes.
        np.testing.assert_allclose(sole.positions[:, 2], -0.0305, atol=1e-12)
    # The feet mirror each other about the sagittal plane.
    np.testing.assert_allclose(left.positions[:, 1], -right.positions[[1, 0, 3, 2], 1])


def test_visual_rotations_follow_the_urdf_fixed_axis_convention() -> None:
    rng = np.random.default_rng(1)
    angles = rng.uniform(-math.pi, math.pi, size=(50, 3))
    sphere = '<geometry><sphere radius="0.01"/></geometry>'
    visuals = "".join(f'<visual><origin rpy="{" ".join(map(repr, a.tolist()))}"/>{sphere}</visual>' for a in angles)
    shapes = parse_model_shapes(_edited(_HEAD_VISUAL, visuals))
    head = shapes.visuals["head"]
    assert len(head) == len(angles)
    for (r, p, y), v in zip(angles, head, strict=True):
        rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
        ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
        rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
        q = np.array(v.quat)
        assert np.linalg.norm(q) == pytest.approx(1.0)
        np.testing.assert_allclose(_rotation_matrix(q), rz @ ry @ rx, atol=1e-12)


def test_quat_rotate_matches_rotation_matrices() -> None:
    rng = np.random.default_rng(2)
    q = rng.normal(size=(200, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    v = rng.normal(size=(200, 3))
    expected = np.einsum("nij,nj->ni", np.array([_rotation_matrix(x) for x in q]), v)
    np.testing.assert_allclose(quat_rotate(q, v), expected, atol=1e-12)


#: The built-in model's head visual, the target of the edits below.
_HEAD_VISUAL = """<visual>
      <origin xyz="0 0 0.045"/>
      <geometry><sphere radius="0.04"/></geometry>
    </visual>"""


def _edited(old: str, new: str, material: str = "") -> str:
    """The built-in URDF with ``old`` replaced by ``new`` and a top-level ``material`` added."""
    text = HSR9.read_text(encoding="utf-8")
    assert old in text
    return text.replace(old, new, 1).replace('<robot name="hsr9">', f'<robot name="hsr9">{material}', 1)


def test_materials_meshes_and_undrawn_visuals(tmp_path: Path) -> None:
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "head.stl").write_text("solid head\nendsolid head\n")
    visuals = """
      <visual><origin xyz="0 0 0.1" rpy="0 1.5707963267948966 0"/>
        <geometry><cylinder radius="0.02" length="0.3"/></geometry><material name="red"/></visual>
      <visual><geometry><box size="0.1 0.2 0.3"/></geometry><material name="x"><color rgba="0 0 1 0.5"/></material>
      </visual>
      <visual><geometry><mesh filename="meshes/head.stl" scale="2 2 2"/></geometry></visual>
      <visual><geometry><mesh filename="meshes/missing.stl"/></geometry></visual>
      <visual><geometry><mesh filename="package://robot/meshes/head.stl"/></geometry></visual>
      <visual><geometry><capsule radius="0.02" length="0.1"/></geometry></visual>"""
    urdf = tmp_path / "robot.urdf"
    urdf.write_text(_edited(_HEAD_VISUAL, visuals, '<material name="red"><color rgba="1 0 0 1"/></material>'))
    shapes = load_model_shapes(urdf)
    cyl, box, mesh = shapes.visuals["head"]  # missing and package:// meshes and capsules are not drawn
    assert cyl.kind == "cylinder" and cyl.size == (0.02, 0.3) and cyl.xyz == (0.0, 0.0, 0.1)
    assert cyl.rgba == (255, 0, 0, 255)
    np.testing.assert_allclose(cyl.quat, [0, math.sqrt(0.5), 0, math.sqrt(0.5)], atol=1e-12)
    assert box.kind == "box" and box.size == pytest.approx((0.1, 0.2, 0.3)) and box.rgba == (0, 0, 255, 128)
    assert mesh.kind == "mesh" and mesh.size == (2.0, 2.0, 2.0)
    assert mesh.mesh_path == str((tmp_path / "meshes" / "head.stl").resolve())
    # From text, relative mesh paths have no folder to be found in.
    assert len(parse_model_shapes(urdf.read_text()).visuals["head"]) == 2


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("<robot><link", "cannot read model"),
        ("<sdf/>", "one root link"),  # urdf-rs reads any root element as an empty robot
        ('<robot name="x"><link name="a"/></robot>', "no joint"),
        (_edited('<sphere radius="0.04"/>', '<sphere radius="nan"/>'), "visual 0 of link `head`"),
        (_edited('<box size="0.095 0.15 0.15"/>', '<box size="0.095 0.15"/>'), "cannot read model"),
    ],
)
def test_bad_models_raise_model_errors(tmp_path: Path, text: str, match: str) -> None:
    path = tmp_path / "bad.urdf"
    path.write_text(text)
    with pytest.raises(ModelError, match=match):
        load_model_shapes(path)
    with pytest.raises(ModelError, match=match):
        parse_model_shapes(text)


def test_missing_model_file_is_a_missing_file_error(tmp_path: Path) -> None:
    with pytest.raises(MissingFileError, match="pass model="):
        load_model_shapes(tmp_path / "nope.urdf")


def test_shapes_are_what_the_simulation_loaded() -> None:
    """The viewer's sensors and links are the loader's: same names, same contact points."""
    model = Model(HSR9)
    shapes = load_model_shapes(HSR9)
    assert set(shapes.visuals) <= set(model.link_names)
    for s in model.sole_sensors:
        assert shapes.soles[s.foot].link == s.link
        np.testing.assert_array_equal(shapes.soles[s.foot].positions[s.corner], s.contact_point)
    assert shapes.soles[0].positions[:, 2] == pytest.approx(-model.legs["ankle_height"])


def test_builtin_model_is_read_from_the_extension_not_the_source_tree() -> None:
    """A wheel install has no assets/ folder: the built-in URDF comes from the extension itself."""
    from cpgwalk import _core

    text = _core.builtin_model_urdf("hsr9")
    assert text.lstrip().startswith("<")
    shapes = load_model_shapes("builtin:hsr9")
    from_file = load_model_shapes(HSR9)
    assert shapes.robot_name == from_file.robot_name
    assert shapes.visuals == from_file.visuals
    for a, b in zip(shapes.soles, from_file.soles, strict=True):
        assert a.link == b.link
        np.testing.assert_array_equal(a.positions, b.positions)
    with pytest.raises(InvalidParameterError, match="name"):
        _core.builtin_model_urdf("nao")
    with pytest.raises(InvalidParameterError, match="name"):
        load_model_shapes("builtin:nao")
