"""The cpgwalk robot in MuJoCo, built to match the rapier world of ``hsr_sim`` (for ``cpgwalk bench engines`` and
``cpgwalk sim2sim``).

MuJoCo is an optional extra (``pip install "cpgwalk[mujoco]"``, also in ``cpgwalk[bench]``); it is imported when
:func:`build` is called, not when this module is imported, and a missing install raises
:class:`MujocoMissingError` with that advice.

What is the same as in cpgwalk (``crates/hsr_sim/src/world.rs``):

- the URDF, read by MuJoCo's own importer (``MjSpec.from_string``); links on fixed joints fused into their
  parent (``fusestatic``), visual geometry dropped, any joint that is not one of the 12 leg joints removed
  (cpgwalk holds those rigid); a free joint on the root link (torso), no damping on it;
- the servo model, from the values cpgwalk's world uses (``Simulation.servo_params``: the servo config with
  the URDF's ``<dynamics>`` and per-joint overrides resolved): a position actuator per leg joint with gain
  kp and velocity gain kd, force range +-effort, control range = the joint limits (cpgwalk clamps its targets
  into them), and the joint's armature, viscous damping and dry friction (``frictionloss``); joint limits on;
- the ground: a plane at z = 0, friction ``friction`` (1.0), the robot's geoms with the same coefficient;
- collision filtering (``contype`` / ``conaffinity`` bits: ground 1, left leg 2, right leg 4): the sole
  sensors touch the ground only; leg parts touch the ground and the other leg; torso, head and arms touch
  the ground only; links of one leg never touch each other or the torso;
- the sole sensors: the eight sphere geoms of ``SENSOR_NAMES``; a sensor's force in one physics step is the
  sum of the normal forces (``mj_contactForce``) of the contacts it takes part in, and a control tick's
  reading is the mean over the tick's physics steps, as cpgwalk averages its contact impulses / dt;
- the initial state: cpgwalk's standing posture (``Simulation.stand_posture()``) and torso pose
  (``Simulation.observe().torso_pose``), at rest, servo targets = the posture;
- time step ``dt``, gravity 9.81 m/s^2, tilted by a slope as cpgwalk's world tilts it.

What is MuJoCo's own: its default integrator (Euler, with implicit joint damping), solver (Newton, 100
iterations, tolerance 1e-8), pyramidal friction cone, soft contacts (default solref / solimp), no margin.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._core import Model as _CoreModel
from .._core import builtin_model_urdf
from ..exceptions import CpgwalkError, InvalidParameterError, ModelError
from ..sim import Model, Simulation

__all__ = [
    "CONTACT_BITS",
    "INSTALL_HINT",
    "MujocoMissingError",
    "MujocoRobot",
    "build",
    "import_mujoco",
    "true_vertical",
    "urdf_text",
]

#: How to get MuJoCo.
INSTALL_HINT = (
    'MuJoCo is not installed: `pip install "cpgwalk[mujoco]"` (`pip install "cpgwalk[bench]"` has it too; or '
    "`pip install mujoco`)"
)

#: Collision bits (MuJoCo collides two geoms if ``contype1 & conaffinity2 or contype2 & conaffinity1``).
CONTACT_BITS = {"ground": 1, "leg_left": 2, "leg_right": 4}


class MujocoMissingError(CpgwalkError, ImportError):
    """MuJoCo (the ``bench`` extra) is not installed."""


def import_mujoco() -> Any:
    """The ``mujoco`` module, imported now.

    Raises:
        MujocoMissingError: it is not installed (the message says how to install it).
    """
    try:
        import mujoco
    except ImportError as e:
        raise MujocoMissingError(INSTALL_HINT) from e
    return mujoco


def urdf_text(model: Model | None = None) -> str:
    """The URDF text of a cpgwalk model: the built-in model's from the extension, else the file it came from.

    Raises:
        InvalidParameterError: a model made with :meth:`Model.from_string` (pass its text to :func:`build` instead).
    """
    source = "builtin:hsr9" if model is None else model.source
    if source.startswith("builtin:"):
        return builtin_model_urdf(source.removeprefix("builtin:"))
    if source == "<string>":
        raise InvalidParameterError("the model was made from URDF text: pass that text as `urdf`")
    return Path(source).read_text(encoding="utf-8")


@dataclass
class MujocoRobot:
    """A compiled MuJoCo model of a cpgwalk robot, its data, and where things are in them.

    Attributes:
        mujoco: The ``mujoco`` module.
        model: The ``MjModel``.
        data: The ``MjData`` (starts in the initial state).
        dt: Physics time step, s.
        joint_names: The 12 leg joints (cpgwalk's order); actuator ``k`` drives joint ``k``.
        root_qpos_adr: qpos address of the free root joint (x y z qw qx qy qz).
        qpos_adr: (12,) qpos address of each leg joint.
        dof_adr: (12,) dof address of each leg joint.
        sensor_geoms: (2, 4) geom id of each sole sensor, ``[foot][corner]``.
        initial_qpos: The initial generalized coordinates (free joint first: x y z qw qx qy qz).
        initial_ctrl: (12,) the initial servo targets (the standing posture), rad.
        total_mass: Total mass of the robot, kg.
        weight: m g, N.
    """

    mujoco: Any
    model: Any
    data: Any
    dt: float
    joint_names: list[str]
    root_qpos_adr: int
    qpos_adr: NDArray[np.int64]
    dof_adr: NDArray[np.int64]
    sensor_geoms: NDArray[np.int64]
    initial_qpos: NDArray[np.float64]
    initial_ctrl: NDArray[np.float64]
    total_mass: float
    weight: float
    _sensor_index: dict[int, int] = field(default_factory=dict, repr=False)
    _force6: NDArray[np.float64] = field(default_factory=lambda: np.zeros(6), repr=False)

    def __post_init__(self) -> None:
        self._sensor_index = {int(g): k for k, g in enumerate(self.sensor_geoms.ravel())}

    def reset(self) -> None:
        """Back to the initial state (standing posture, at rest, targets = posture, t = 0)."""
        mj = self.mujoco
        mj.mj_resetData(self.model, self.data)
        self.data.qpos[:] = self.initial_qpos
        self.data.ctrl[:] = self.initial_ctrl
        mj.mj_forward(self.model, self.data)

    def sensor_forces(self) -> NDArray[np.float64]:
        """(2, 4) normal force of each sole sensor in the last physics step, N."""
        out = np.zeros(8)
        d, idx = self.data, self._sensor_index
        for i in range(d.ncon):
            c = d.contact[i]
            k = idx.get(int(c.geom1), idx.get(int(c.geom2)))
            if k is not None:
                self.mujoco.mj_contactForce(self.model, d, i, self._force6)
                out[k] += self._force6[0]
        return out.reshape(2, 4)

    def tick(self, targets: ArrayLike, substeps: int) -> NDArray[np.float64]:
        """Sets the servo targets and runs ``substeps`` physics steps one by one; returns the (2, 4) mean
        sensor forces over them (cpgwalk's reading of a control period), N."""
        self.data.ctrl[:] = targets
        acc = np.zeros((2, 4))
        for _ in range(substeps):
            self.mujoco.mj_step(self.model, self.data)
            acc += self.sensor_forces()
        return acc / substeps

    def torso_pose(self) -> NDArray[np.float64]:
        """(7,) torso pose ``[x, y, z, qx, qy, qz, qw]`` (cpgwalk's convention), world frame."""
        a = self.root_qpos_adr
        x, y, z, qw, qx, qy, qz = self.data.qpos[a : a + 7]
        return np.array([x, y, z, qx, qy, qz, qw])

    def joint_angles(self) -> NDArray[np.float64]:
        """(12,) leg joint angles, rad."""
        return np.array(self.data.qpos[self.qpos_adr])


def _leg_side(body: Any, hip_yaw: tuple[str, str], side: int | None = None) -> dict[str, int | None]:
    """Body name -> leg (0 left, 1 right, None torso) for the subtree of ``body``: every body below a hip yaw
    joint belongs to that leg (cpgwalk's rule)."""
    out: dict[str, int | None] = {}
    for child in body.bodies:
        s = side
        for j in child.joints:
            if j.name in hip_yaw:
                s = hip_yaw.index(j.name)
        out[child.name] = s
        out |= _leg_side(child, hip_yaw, s)
    return out


def true_vertical(pitch: float, roll: float) -> NDArray[np.float64]:
    """The direction up against gravity on a slope of ``pitch``, ``roll`` rad, in the ground frame (cpgwalk's
    ``WorldParams::up``): pitch > 0 rises along +x, roll > 0 rises towards +y."""
    return np.array([np.sin(pitch), np.cos(pitch) * np.sin(roll), np.cos(pitch) * np.cos(roll)])


def build(
    model: Model | str | os.PathLike[str] | None = None,
    *,
    dt: float = 0.001,
    friction: float = 1.0,
    gravity: float = 9.81,
    stand_height: float | None = None,
    urdf: str | None = None,
    slope: tuple[float, float] = (0.0, 0.0),
) -> MujocoRobot:
    """Builds MuJoCo's model of a cpgwalk robot (see the module doc for what matches).

    Args:
        model: A :class:`~cpgwalk.sim.Model`, a URDF path, or ``None`` for the built-in robot.
        dt: Physics time step, s.
        friction: Ground (and robot geom) friction coefficient.
        gravity: m/s^2, pointing -z (on flat ground).
        stand_height: Hip-centre-to-ankle height of the starting posture, m, as ``Simulation`` takes it
            (default: cpgwalk's, 0.20 m; an episode starts at its gait's Zc, ``WalkParams.zc_m``).
        urdf: The URDF text, for a model made from a string (default: read from the model's source).
        slope: Ground slope ``(pitch, roll)``, rad, as cpgwalk's ``slope_pitch`` / ``slope_roll``: the ground
            stays the plane z = 0 and gravity tilts, as in cpgwalk's world (``WorldParams::up``: the true
            vertical is z rotated by -pitch about y, then roll about x).

    Raises:
        MujocoMissingError: MuJoCo is not installed.
        ModelError: a servo with a speed-dependent torque model (MuJoCo's actuator force range is constant),
            or a sole sensor that is not a sphere geom in MuJoCo's import.
    """
    mj = import_mujoco()
    if model is not None and not isinstance(model, Model):
        model = Model(model)
    sim = Simulation(model, gravity=gravity, friction=friction, stand_height=stand_height)
    servo = sim.servo_params
    if any(t != "constant" for t in servo["torque_model"]):
        raise ModelError("MuJoCo's actuators have a constant force range: the servo torque_model must be 'constant'")
    joint_names = list(sim.joint_names)
    sensor_names = _CoreModel().sensor_names if model is None else model.sensor_names
    text = urdf if urdf is not None else urdf_text(model)

    spec = mj.MjSpec.from_string(text)
    spec.compiler.discardvisual = True
    spec.compiler.fusestatic = True
    spec.option.timestep = dt
    spec.option.integrator = mj.mjtIntegrator.mjINT_EULER
    spec.option.gravity = list(-gravity * true_vertical(*slope))
    # Joints other than the 12 leg joints are rigid in cpgwalk.
    for j in list(spec.joints):
        if j.name not in joint_names:
            spec.delete(j)
    root = spec.worldbody.first_body()
    root.add_freejoint(name="root")
    sides = _leg_side(spec.worldbody, (joint_names[0], joint_names[6]))
    bits = CONTACT_BITS
    leg_bits = (bits["leg_left"], bits["leg_right"])
    sensors = {n for foot in sensor_names for n in foot}
    for body in spec.bodies:
        if body.name == "world":
            continue
        side = sides.get(body.name)
        for g in body.geoms:
            g.friction = [friction, g.friction[1], g.friction[2]]
            if g.name in sensors or side is None:
                g.contype, g.conaffinity = 0, bits["ground"]
            else:
                g.contype, g.conaffinity = leg_bits[side], bits["ground"] | leg_bits[1 - side]
    spec.worldbody.add_geom(
        name="ground",
        type=mj.mjtGeom.mjGEOM_PLANE,
        size=[0.0, 0.0, 1.0],
        friction=[friction, 0.005, 0.0001],
        contype=bits["ground"],
        conaffinity=0,
    )
    for k, name in enumerate(joint_names):
        j = spec.joint(name)
        j.armature = float(servo["armature"][k])
        if np.ndim(j.damping):  # MuJoCo 4: damping coefficients, the first one linear in the speed
            damping = np.zeros(np.shape(j.damping))
            damping[0] = float(servo["damping"][k])
            j.damping = damping
        else:
            j.damping = float(servo["damping"][k])
        j.frictionloss = float(servo["friction"][k])
        j.range = [float(servo["lower"][k]), float(servo["upper"][k])]
        j.limited = mj.mjtLimited.mjLIMITED_TRUE
        a = spec.add_actuator(name=f"servo_{name}", target=name, trntype=mj.mjtTrn.mjTRN_JOINT)
        a.set_to_position(kp=float(servo["kp"][k]), kv=float(servo["kd"][k]))
        e = float(servo["effort"][k])
        a.forcelimited = mj.mjtLimited.mjLIMITED_TRUE
        a.forcerange = [-e, e]
        a.ctrllimited = mj.mjtLimited.mjLIMITED_TRUE
        a.ctrlrange = [float(servo["lower"][k]), float(servo["upper"][k])]
    m = spec.compile()
    d = mj.MjData(m)

    jid = [mj.mj_name2id(m, mj.mjtObj.mjOBJ_JOINT, n) for n in joint_names]
    qpos_adr = np.array([m.jnt_qposadr[i] for i in jid], dtype=np.int64)
    dof_adr = np.array([m.jnt_dofadr[i] for i in jid], dtype=np.int64)
    sensor_geoms = np.array(
        [[mj.mj_name2id(m, mj.mjtObj.mjOBJ_GEOM, n) for n in foot] for foot in sensor_names], dtype=np.int64
    )
    for n, g in zip((n for foot in sensor_names for n in foot), sensor_geoms.ravel(), strict=True):
        if g < 0 or m.geom_type[g] != mj.mjtGeom.mjGEOM_SPHERE:
            raise ModelError(f"sole sensor `{n}` is not a sphere geom in MuJoCo's import of the URDF")

    obs = sim.observe()
    posture = sim.stand_posture()
    p = obs.torso_pose
    qpos0 = np.array(m.qpos0, dtype=np.float64)
    root_adr = int(m.jnt_qposadr[mj.mj_name2id(m, mj.mjtObj.mjOBJ_JOINT, "root")])
    qpos0[root_adr : root_adr + 7] = [p[0], p[1], p[2], p[6], p[3], p[4], p[5]]
    qpos0[qpos_adr] = posture
    mass = float(np.sum(m.body_mass))
    robot = MujocoRobot(
        mujoco=mj,
        model=m,
        data=d,
        dt=dt,
        joint_names=joint_names,
        root_qpos_adr=root_adr,
        qpos_adr=qpos_adr,
        dof_adr=dof_adr,
        sensor_geoms=sensor_geoms,
        initial_qpos=qpos0,
        initial_ctrl=np.array(posture, dtype=np.float64),
        total_mass=mass,
        weight=mass * gravity,
    )
    robot.reset()
    return robot
