"""The MuJoCo model of the robot (``cpgwalk.mujoco.model``): the same mass, servo model, sole sensors, collision
bits and standing state as cpgwalk's rapier world."""

from __future__ import annotations

import numpy as np
import pytest

import cpgwalk
from cpgwalk.mujoco.model import CONTACT_BITS, build

#: Why a MuJoCo test may skip: MuJoCo is the optional `bench` extra, which `scripts/test.sh` (the README's test
#: command, and CI) installs; a plain `pip install .[dev]` lacks it.
MUJOCO_MISSING = 'MuJoCo is the optional extra `pip install ".[bench]"` (scripts/test.sh installs it)'


def test_mujoco_model_matches_the_robot() -> None:
    pytest.importorskip("mujoco", reason=MUJOCO_MISSING)
    robot = build()
    sim = cpgwalk.Simulation()
    assert robot.total_mass == pytest.approx(sim.total_mass, abs=1e-6)
    assert robot.total_mass == pytest.approx(3.85, abs=1e-9)
    m, mj = robot.model, robot.mujoco
    assert m.opt.timestep == 0.001 and m.opt.integrator == mj.mjtIntegrator.mjINT_EULER
    assert m.nu == 12 and np.allclose(m.actuator_gainprm[:, 0], 21.1)
    assert np.allclose(m.actuator_forcerange, [[-4.1, 4.1]] * 12)
    assert np.allclose(m.dof_armature[robot.dof_adr], 0.045)
    assert np.allclose(m.dof_frictionloss[robot.dof_adr], 0.03)
    assert np.allclose(m.dof_damping[robot.dof_adr], 1.084)
    assert np.allclose(m.dof_damping[:6], 0.0)
    assert np.allclose(robot.joint_angles(), sim.stand_posture())
    assert np.allclose(robot.torso_pose(), sim.observe().torso_pose)
    sensors = robot.sensor_geoms.ravel()
    assert np.allclose(m.geom_size[sensors, 0], 0.004)
    assert (m.geom_contype[sensors] == 0).all()
    assert (m.geom_conaffinity[sensors] == CONTACT_BITS["ground"]).all()
