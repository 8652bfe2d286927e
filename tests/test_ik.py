"""Leg IK/FK from Python: round trips, shapes, symmetry, unreachable targets and bad input."""

from __future__ import annotations

import re
import sys
import threading
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from numpy.typing import NDArray

import cpgwalk
from cpgwalk import LegGeometry, UnreachableError, leg_fk, leg_ik

SIDES = ("left", "right")
UNEQUAL = LegGeometry(hip_offset_y=0.05, thigh=0.12, shank=0.09, ankle_height=0.03)


def hip(geometry: LegGeometry, side: str) -> NDArray[np.float64]:
    return np.array([0.0, geometry.hip_offset_y if side == "left" else -geometry.hip_offset_y, 0.0])


def random_rotations(rng: np.random.Generator, n: int, max_angle: float = np.pi) -> NDArray[np.float64]:
    """n rotations about uniform random axes by angles uniform in [0, max_angle] (Rodrigues)."""
    axis = rng.normal(size=(n, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    angle = rng.uniform(0.0, max_angle, size=n)
    k = np.zeros((n, 3, 3))
    k[:, 0, 1], k[:, 0, 2], k[:, 1, 2] = -axis[:, 2], axis[:, 1], -axis[:, 0]
    k -= k.transpose(0, 2, 1)
    s, c = np.sin(angle)[:, None, None], np.cos(angle)[:, None, None]
    return np.eye(3) + s * k + (1.0 - c) * (k @ k)


def reachable_targets(rng: np.random.Generator, geometry: LegGeometry, side: str, n: int) -> NDArray[np.float64]:
    direction = rng.normal(size=(n, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    lo, hi = abs(geometry.thigh - geometry.shank), geometry.thigh + geometry.shank
    return hip(geometry, side) + rng.uniform(lo, hi, size=(n, 1)) * direction


def test_default_geometry_is_the_hsr_ix_like_leg() -> None:
    g = LegGeometry()
    assert (g.hip_offset_y, g.thigh, g.shank, g.ankle_height) == (0.035, 0.110, 0.110, 0.0305)
    assert g == LegGeometry() != UNEQUAL and repr(g).startswith("LegGeometry(hip_offset_y=0.035")
    with pytest.raises(AttributeError):
        g.thigh = 0.2  # type: ignore[misc]
    assert cpgwalk.LEG_JOINT_NAMES == ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
    limits = cpgwalk.leg_joint_limits()
    assert limits.shape == (6, 2)
    np.testing.assert_allclose(np.degrees(limits[3]), [0.0, 126.0])
    np.testing.assert_allclose(np.degrees(limits[1]), [-54.0, 54.0])


@pytest.mark.parametrize("side", SIDES)
def test_zero_pose_round_trip(side: str) -> None:
    g = LegGeometry()
    ankle = hip(g, side) - [0.0, 0.0, g.thigh + g.shank]
    np.testing.assert_allclose(leg_ik(ankle, side), np.zeros(6), atol=1e-15)
    pos, rot = leg_fk(np.zeros(6), side, return_rotation=True)
    np.testing.assert_allclose(pos, ankle, atol=1e-15)
    np.testing.assert_allclose(rot, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(leg_fk(np.zeros(6), side, point="sole"), ankle - [0, 0, g.ankle_height], atol=1e-15)


@pytest.mark.parametrize("geometry", [LegGeometry(), UNEQUAL], ids=["default", "unequal"])
@pytest.mark.parametrize("side", SIDES)
@pytest.mark.parametrize("feet", ["level", "tilted", "arbitrary"])
def test_fk_of_ik_returns_the_target(geometry: LegGeometry, side: str, feet: str) -> None:
    rng = np.random.default_rng(3)
    n = 1000
    targets = reachable_targets(rng, geometry, side, n)
    rot = None if feet == "level" else random_rotations(rng, n, 0.5 if feet == "tilted" else np.pi)
    q = leg_ik(targets, side, foot_rotation=rot, geometry=geometry)
    assert q.shape == (n, 6)
    assert np.all(q[:, 3] >= 0.0), "knee-forward branch"
    pos, achieved = leg_fk(q, side, geometry=geometry, return_rotation=True)
    assert np.max(np.linalg.norm(pos - targets, axis=1)) <= 1e-9
    expected = np.broadcast_to(np.eye(3), (n, 3, 3)) if rot is None else rot
    assert np.max(np.abs(achieved - expected)) <= 1e-9


@pytest.mark.parametrize("side", SIDES)
def test_ik_of_fk_recovers_the_joints_where_the_solution_is_unique(side: str) -> None:
    # The unique box (see cpg_core::ik): knee in (0, pi), |hip roll|, |ankle roll| < pi/2, the rest in
    # (-pi, pi), off the singular set where the hip centre lies on the foot's x axis.
    rng = np.random.default_rng(5)
    m, h = 1e-3, np.pi / 2
    lo = np.array([-np.pi + m, -h + m, -np.pi + m, m, -np.pi + m, -h + m])
    hi = np.array([np.pi - m, h - m, np.pi - m, np.pi - m, np.pi - m, h - m])
    q = rng.uniform(lo, hi, size=(5000, 6))
    pos, rot = leg_fk(q, side, return_rotation=True)
    r = np.einsum("nji,nj->ni", rot, hip(LegGeometry(), side) - pos)
    regular = np.hypot(r[:, 1], r[:, 2]) > 1e-3 * np.linalg.norm(r, axis=1)
    assert regular.sum() > 4900
    back = leg_ik(pos[regular], side, foot_rotation=rot[regular])
    assert np.max(np.abs(back - q[regular])) <= 1e-9


def test_single_rows_equal_the_batch() -> None:
    rng = np.random.default_rng(7)
    targets = reachable_targets(rng, LegGeometry(), "right", 20)
    rot = random_rotations(rng, 20, 0.4)
    batch = leg_ik(targets, "right", foot_rotation=rot)
    for i in range(20):
        np.testing.assert_array_equal(leg_ik(targets[i], "r", foot_rotation=rot[i]), batch[i])
    one_rot = leg_ik(targets, "right", foot_rotation=rot[0])
    np.testing.assert_array_equal(one_rot[3], leg_ik(targets[3], "right", foot_rotation=rot[0]))


def test_shapes_and_list_input() -> None:
    assert leg_ik([0.0, 0.035, -0.2], "left").shape == (6,)
    assert leg_ik(np.zeros((0, 3)), "left").shape == (0, 6)
    assert leg_fk([[0.0] * 6] * 4, "Right").shape == (4, 3)
    pos, rot = leg_fk(np.zeros((4, 6)), "L", return_rotation=True)
    assert pos.shape == (4, 3) and rot.shape == (4, 3, 3)
    pos, rot = leg_fk(np.zeros(6), "l", return_rotation=True)
    assert pos.shape == (3,) and rot.shape == (3, 3)
    # Non-contiguous and integer input is converted.
    wide = np.zeros((3, 6))
    wide[:, 2], wide[:, 4] = 0.035, -0.2
    view = wide[:, ::2]
    assert not view.flags.c_contiguous
    np.testing.assert_array_equal(leg_ik(view, "left"), leg_ik(np.ascontiguousarray(view), "left"))
    np.testing.assert_array_equal(leg_ik(np.array([0, 0, 0]), "left"), leg_ik([0.0, 0.0, 0.0], "left"))


def test_a_crouch_bends_the_knee_forward() -> None:
    q = leg_ik([0.0, 0.035, -0.19], "left")
    half = np.arccos(0.19 / 0.22)
    np.testing.assert_allclose(q, [0.0, 0.0, -half, 2 * half, -half, 0.0], atol=1e-14)


def test_the_legs_mirror_through_the_sagittal_plane() -> None:
    rng = np.random.default_rng(11)
    s = np.diag([1.0, -1.0, 1.0])
    targets = reachable_targets(rng, LegGeometry(), "left", 500)
    rot = random_rotations(rng, 500)
    left = leg_ik(targets, "left", foot_rotation=rot)
    right = leg_ik(targets @ s, "right", foot_rotation=s @ rot @ s)
    np.testing.assert_allclose(right, left * [-1, -1, 1, 1, 1, -1], atol=1e-12)


def test_unreachable_targets_raise_naming_side_and_row() -> None:
    targets = np.array([[0.0, -0.035, -0.2], [0.0, -0.035, -0.2], [0.1, -0.035, -0.25]])
    with pytest.raises(UnreachableError, match=r"right leg: ankle_pos\[2\]: .*thigh \+ shank = 0\.220000 m"):
        leg_ik(targets, "right")
    with pytest.raises(ValueError, match=r"left leg: ankle_pos: the ankle centre is 0\.300000 m"):
        leg_ik([0.0, 0.035, -0.3], "left")
    with pytest.raises(UnreachableError, match=r"\|thigh - shank\| = 0\.030000 m"):
        leg_ik([0.0, 0.05, -0.02], "left", geometry=UNEQUAL)
    # Just inside the boundary is fine.
    leg_ik([0.0, 0.035, -0.22 * (1 - 1e-12)], "left")


def test_large_batches_release_the_gil() -> None:
    """While a batch solve runs, another Python thread can run: the solve releases the GIL.

    The check does not depend on speed. The switch interval is raised far beyond the test's length, so the
    interpreter never forces a thread off the GIL: a thread waiting for it gets it only when the holder gives
    it up by itself. The worker sets ``inside`` just before ``leg_ik`` and clears it right after, and nothing
    in between gives the GIL up but the solve releasing it (``leg_ik`` is the Rust function itself, and the
    targets are already a C-contiguous float64 array, so no NumPy copy runs). So the main thread, woken once
    the worker has started a solve, runs Python while ``inside`` holds only if the solve released the GIL; were
    the GIL held for the whole call, the main thread would run only after the worker had cleared ``inside``
    and ended. The worker repeats the solve until the main thread has looked (at most 10 times), so a slow
    scheduler costs repetitions, not a failure. (Checked against stand-ins: a pure-Python loop in place of
    ``leg_ik`` fails, ``time.sleep`` passes.)
    """
    targets = np.tile([0.01, 0.035, -0.2], (400_000, 1))
    started, looked = threading.Event(), threading.Event()
    inside = [False]

    def work() -> None:
        for _ in range(10):
            inside[0] = True
            started.set()
            leg_ik(targets, "left")
            inside[0] = False
            if looked.is_set():
                return

    switch = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        worker = threading.Thread(target=work)
        worker.start()
        assert started.wait(timeout=300)  # only guards against a hang
        ran_inside = inside[0]  # the main thread runs Python here: is the worker inside a solve?
        looked.set()
        worker.join()
    finally:
        sys.setswitchinterval(switch)
    assert ran_inside, "the main thread ran Python only after the worker's solves had ended: the GIL was held"


BAD_CALLS: list[tuple[str, Any, type[Exception], str]] = [
    ("nan target", lambda: leg_ik([0.0, np.nan, -0.2], "left"), ValueError, r"`ankle_pos\[1\]` = NaN"),
    ("inf row", lambda: leg_ik([[0, 0, -0.2], [0, 0, np.inf]], "left"), ValueError, r"`ankle_pos\[1, 2\]` = inf"),
    ("short target", lambda: leg_ik([0.0, 0.0], "left"), ValueError, r"`ankle_pos`: expected \(3,\) or \(n, 3\)"),
    ("3-d target", lambda: leg_ik(np.zeros((2, 2, 3)), "left"), ValueError, "`ankle_pos`"),
    ("text target", lambda: leg_ik("abc", "left"), TypeError, "`ankle_pos` must be an array of real numbers"),
    ("complex target", lambda: leg_ik([1j, 0, 0], "left"), TypeError, "`ankle_pos`"),
    ("unknown side", lambda: leg_ik([0, 0, -0.2], "middle"), ValueError, r'`side` = "middle"'),
    ("side not str", lambda: leg_ik([0, 0, -0.2], 1), TypeError, "`side` must be a str"),  # type: ignore[arg-type]
    ("scaled rotation", lambda: leg_ik([0, 0, -0.2], "l", foot_rotation=2 * np.eye(3)), ValueError, "`foot_rotation`"),
    ("reflection", lambda: leg_ik([0, 0, -0.2], "l", foot_rotation=-np.eye(3)), ValueError, "not a reflection"),
    (
        "nan rotation",
        lambda: leg_ik([0, 0, -0.2], "l", foot_rotation=np.full((3, 3), np.nan)),
        ValueError,
        r"`foot_rotation\[0, 0\]`",
    ),
    (
        "rotation rows",
        lambda: leg_ik(np.zeros((2, 3)), "l", foot_rotation=np.zeros((3, 3, 3))),
        ValueError,
        r"expected \(3, 3\) or \(2, 3, 3\)",
    ),
    (
        "rotation stack for one",
        lambda: leg_ik([0, 0, -0.2], "l", foot_rotation=np.zeros((1, 3, 3))),
        ValueError,
        r"expected \(3, 3\)",
    ),
    (
        "bad geometry object",
        lambda: leg_ik([0, 0, -0.2], "l", geometry=object()),  # type: ignore[arg-type]
        TypeError,
        "`geometry` must be a cpgwalk.LegGeometry",
    ),
    ("nan joints", lambda: leg_fk([0, 0, 0, np.nan, 0, 0], "left"), ValueError, r"`joints\[3\]` = NaN"),
    ("joint row", lambda: leg_fk(np.ones((2, 6)) * [1, 1, 1, 1, 1, np.inf], "left"), ValueError, r"`joints\[0, 5\]`"),
    ("short joints", lambda: leg_fk(np.zeros(5), "left"), ValueError, r"`joints`: expected \(6,\) or \(n, 6\)"),
    ("unknown point", lambda: leg_fk(np.zeros(6), "left", point="toe"), ValueError, r'`point` = "toe"'),  # type: ignore[call-overload]
    ("fk side", lambda: leg_fk(np.zeros(6), "centre"), ValueError, "`side`"),
]


@pytest.mark.parametrize(("call", "error", "pattern"), [c[1:] for c in BAD_CALLS], ids=[c[0] for c in BAD_CALLS])
def test_bad_input_raises_naming_the_argument(call: Any, error: type[Exception], pattern: str) -> None:
    with pytest.raises(error, match=pattern):
        call()


@pytest.mark.parametrize(
    ("field", "value", "error", "pattern"),
    [
        ("thigh", -0.1, ValueError, "`thigh` = -0.1"),
        ("shank", 0.0, ValueError, "`shank` = 0"),
        ("hip_offset_y", float("nan"), ValueError, "`hip_offset_y` = NaN"),
        ("ankle_height", float("inf"), ValueError, "`ankle_height` = inf"),
        ("thigh", "long", TypeError, "thigh"),
    ],
)
def test_invalid_geometry_raises_on_construction(
    field: str, value: object, error: type[Exception], pattern: str
) -> None:
    with pytest.raises(error, match=pattern):
        LegGeometry(**{field: value})  # type: ignore[arg-type]


@settings(max_examples=200, deadline=None)
@given(
    hnp.arrays(
        np.float64,
        hnp.array_shapes(min_dims=0, max_dims=3, max_side=4),
        elements=st.floats(allow_nan=True, allow_infinity=True, width=64),
    )
)
def test_fuzz_targets_give_finite_angles_or_a_clear_error(ankle_pos: NDArray[np.float64]) -> None:
    try:
        q = leg_ik(ankle_pos, "left")
    except UnreachableError as e:
        assert "left leg" in str(e)
        return
    except ValueError as e:
        assert "`ankle_pos" in str(e)
        return
    assert q.shape == (*ankle_pos.shape[:-1], 6)
    assert np.all(np.isfinite(q))
    np.testing.assert_allclose(leg_fk(q, "left"), ankle_pos, atol=1e-12)


@st.composite
def near_rotations(draw: st.DrawFn) -> NDArray[np.float64]:
    """Rotations, rotations perturbed around the 1e-6 tolerance, reflections, NaNs, and arbitrary matrices."""
    kind = draw(st.sampled_from(["rotation", "perturbed", "reflection", "nan", "arbitrary"]))
    if kind == "arbitrary":
        return draw(hnp.arrays(np.float64, (3, 3), elements=st.floats(-2.0, 2.0)))
    m = random_rotations(np.random.default_rng(draw(st.integers(0, 2**32 - 1))), 1)[0]
    if kind == "perturbed":
        m = m + draw(st.sampled_from([1e-9, 1e-7, 1e-5, 1e-3])) * draw(
            hnp.arrays(np.float64, (3, 3), elements=st.floats(-1, 1))
        )
    elif kind == "reflection":
        m = -m
    elif kind == "nan":
        m[draw(st.integers(0, 2)), draw(st.integers(0, 2))] = np.nan
    return np.asarray(m, dtype=np.float64)


@settings(max_examples=300, deadline=None)
@given(near_rotations())
def test_fuzz_foot_rotations_are_accepted_only_when_they_are_rotations(m: NDArray[np.float64]) -> None:
    finite = bool(np.all(np.isfinite(m)))
    is_rotation = finite and np.max(np.abs(m.T @ m - np.eye(3))) <= 1e-6 and np.linalg.det(m) > 0
    try:
        q = leg_ik([0.0, 0.035, -0.2], "left", foot_rotation=m)
    except ValueError as e:
        assert not is_rotation, str(e)
        assert "`foot_rotation" in str(e)
    else:
        assert is_rotation
        # The foot ends at the nearest rotation: within the tolerance of the request, exactly orthonormal.
        pos, rot = leg_fk(q, "left", return_rotation=True)
        np.testing.assert_allclose(pos, [0.0, 0.035, -0.2], atol=1e-12)
        np.testing.assert_allclose(rot.T @ rot, np.eye(3), atol=1e-14)
        assert np.max(np.abs(rot - m)) <= 2e-6


@given(st.text(max_size=8))
def test_fuzz_side_names(side: str) -> None:
    valid = side.lower() in {"left", "right", "l", "r"}
    try:
        leg_fk(np.zeros(6), side)
    except ValueError as e:
        assert not valid
        assert re.search("`side` = ", str(e))
    else:
        assert valid
