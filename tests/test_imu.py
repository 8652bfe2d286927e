"""The torso IMU: what an ideal gyro and accelerometer must read (gravity at rest, the torso's rotation and
velocity when integrated), its noise and bias as configured, and that reading it changes no motion."""

from __future__ import annotations

import numpy as np
import pytest

import cpgwalk


def _rotation(q: np.ndarray) -> np.ndarray:
    """The rotation matrix of a quaternion ``[qx, qy, qz, qw]``."""
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _walk(seed: int = 4, ticks: int = 500, **options: float) -> list[cpgwalk.Observation]:
    """The walk preset's closed loop on a Simulation, 4 s, one observation per tick."""
    params = cpgwalk.WalkParams.preset("walk")
    sim = cpgwalk.Simulation(stand_height=params.zc_m, **options)
    sim.reset(seed)
    ctl = cpgwalk.Controller(params)
    ctl.reset(seed)
    obs = [sim.observe()]
    for _ in range(ticks):
        obs.append(sim.step(ctl.step(obs[-1].sole_forces, time=sim.time)))
    return obs


def test_standing_the_accelerometer_reads_gravity_in_the_torso_frame_and_the_gyro_nothing() -> None:
    sim = cpgwalk.Simulation()
    q = sim.stand_posture()
    for _ in range(500):
        o = sim.step(q)
    up = _rotation(o.torso_pose[3:]).T @ np.array([0.0, 0.0, 9.81])
    np.testing.assert_allclose(o.imu_accel, up, atol=1e-3)
    assert np.abs(o.imu_gyro).max() < 1e-3  # the standing torso still settles by a fraction of a mrad/s


def test_integrating_the_ideal_imu_gives_back_the_torsos_rotation_and_velocity() -> None:
    # At the control rate each sample is the mean over the tick: the gyro's rotation vector composes tick by
    # tick to the torso's orientation, and the accelerometer, turned into the world frame with gravity added
    # back, integrates to its velocity (the frames and signs of the two sensors; exact up to rounding).
    obs = _walk(imu_rate=125.0)
    dt = 0.008
    rot = _rotation(obs[0].torso_pose[3:])
    v = obs[0].torso_velocity.copy()
    worst_angle = worst_v = 0.0
    for o in obs[1:]:
        w = o.imu_gyro * dt
        angle = np.linalg.norm(w)
        k = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]) / max(angle, 1e-300)
        step = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k  # exp of the body-frame rotation
        rot = rot @ step
        v = v + (_rotation(o.torso_pose[3:]) @ o.imu_accel + np.array([0.0, 0.0, -9.81])) * dt
        err = rot.T @ _rotation(o.torso_pose[3:])
        worst_angle = max(worst_angle, float(np.arccos(np.clip((np.trace(err) - 1) / 2, -1, 1))))
        worst_v = max(worst_v, float(np.linalg.norm(v - o.torso_velocity)))
    print(f"over 4 s of walking: orientation within {worst_angle:.2e} rad, velocity within {worst_v:.2e} m/s")
    assert worst_angle < 1e-6
    assert worst_v < 1e-9


def test_noise_and_bias_are_as_configured_from_their_own_stream() -> None:
    quiet = _walk(ticks=250, imu_rate=125.0)
    noisy = _walk(ticks=250, imu_rate=125.0, gyro_noise=0.004, gyro_bias=0.01, accel_noise=0.07, accel_bias=0.05)
    # the IMU only reads: the motion is the same, bit for bit
    for a, b in zip(quiet, noisy, strict=True):
        np.testing.assert_array_equal(a.joint_angles, b.joint_angles)
        np.testing.assert_array_equal(a.torso_pose, b.torso_pose)
    dg = np.array([b.imu_gyro - a.imu_gyro for a, b in zip(quiet[1:], noisy[1:], strict=True)])
    da = np.array([b.imu_accel - a.imu_accel for a, b in zip(quiet[1:], noisy[1:], strict=True)])
    # white noise of the stated sd around a constant bias per axis
    assert dg.std(axis=0) == pytest.approx([0.004] * 3, rel=0.15)
    assert da.std(axis=0) == pytest.approx([0.07] * 3, rel=0.15)
    # the same seed draws the same bias, another seed another; constant over the episode
    biased = _walk(ticks=250, imu_rate=125.0, gyro_bias=0.01)
    other = _walk(seed=5, ticks=20, imu_rate=125.0, gyro_bias=0.01)
    quiet5 = _walk(seed=5, ticks=20, imu_rate=125.0)
    bias = np.array([b.imu_gyro - a.imu_gyro for a, b in zip(quiet, biased, strict=True)])
    np.testing.assert_allclose(bias, np.broadcast_to(bias[0], bias.shape), atol=1e-12)
    assert 1e-4 < np.abs(bias[0]).max() < 5 * 0.01
    assert dg.mean(axis=0) == pytest.approx(bias[0], abs=4 * 0.004 / np.sqrt(len(dg)))
    assert not np.allclose(other[-1].imu_gyro - quiet5[-1].imu_gyro, bias[0])


def test_the_rollout_records_the_imu_at_every_tick() -> None:
    r = cpgwalk.walk("walk", seed=0, max_time=2.0)
    assert r.imu_gyro.shape == r.imu_accel.shape == (len(r.time), 3)
    # standing still before the oscillator starts (0.5 s; the first 0.3 s the contact settles): gravity, no rotation
    assert np.linalg.norm(r.imu_accel[50]) == pytest.approx(9.81, abs=0.005)
    assert np.abs(r.imu_gyro[50]).max() < 1e-3


@pytest.mark.parametrize(
    ("option", "value", "match"),
    [
        ("imu_rate", 300.0, "imu_rate"),  # 3.33 physics steps per sample
        ("imu_rate", -1.0, "imu_rate"),
        ("imu_rate", float("nan"), "imu_rate"),
        ("gyro_noise", -0.1, "gyro_noise"),
        ("accel_bias", float("inf"), "accel_bias"),
    ],
)
def test_bad_imu_settings_are_refused_by_name(option: str, value: float, match: str) -> None:
    with pytest.raises(cpgwalk.InvalidParameterError, match=match):
        cpgwalk.walk("walk", seed=0, max_time=0.1, **{option: value})
    with pytest.raises(cpgwalk.InvalidParameterError, match=match):
        cpgwalk.Simulation(**{option: value})
