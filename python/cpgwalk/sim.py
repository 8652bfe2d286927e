"""The simulated HSR-IX: whole CPG walking episodes, and a control-rate simulation for your own controller.

Everything runs in the Rust core (``hsr_sim``, rapier3d): :func:`walk` simulates a whole episode with the GIL
released and returns a :class:`~cpgwalk.rollout.Rollout` of NumPy arrays; :func:`walk_many` runs many episodes
in parallel (one world per episode). :class:`Simulation` steps the robot one control period at a time.

Units: SI (m, s, rad, N), except the pattern lengths AX, AY, AZ, Zc of :class:`WalkParams` and the
``stand_height`` of :class:`Simulation`, which are in centimetres like the paper's amplitudes.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from .rollout import Rollout

#: Names accepted by :meth:`WalkParams.preset`.
PRESETS: tuple[str, ...] = tuple(_core.walk_preset_names())

_DEFAULTS = _core.walk_preset("walk")

#: The named physics profiles (``physics=`` of :class:`EpisodeOptions` and :class:`Simulation`): name ->
#: ``dt`` s, ``solver_iterations``, ``stabilization_iterations``, ``servo_solver`` ("motor": rapier joint
#: motors with the torque limit; "implicit": implicit joint springs wherever the limit cannot bind) and
#: ``collisions`` ("all", or "feet": only the feet collide). ``reference`` is the yardstick, ``accurate`` the
#: default, ``fast`` the optimizer's search (README "Physics profiles" has their speed and deviation).
PHYSICS_PROFILES: dict[str, dict[str, Any]] = dict(_core.physics_profiles())


@dataclass(frozen=True)
class WalkParams:
    """The CPG controller's parameters: the paper's eight (AX, AY, AZ, Zc, A_tau, k1, k2, k3) and switches.

    Attributes:
        ax: AX of eqs. (4)-(5), cm per unit of o1 - o2 (sagittal ankle amplitude; positive walks forward).
        ay: AY of eq. (8), cm per unit of o5 - o6 (lateral hip sway; positive moves the hip toward the
            stance foot).
        az: AZ of eqs. (6)-(7), cm per unit of o3 - o4 (foot lift).
        zc: Zc, the nominal hip-centre-to-ankle height, cm.
        a_tau: A_tau: tau = 0.105 A_tau s, tau' = 0.132 A_tau s (sets the period).
        k1: Feedback gain of eq. (9) (front-back load difference), per unit body weight; either sign.
        k2: Feedback gain of eq. (11) (left-right foot load difference), per unit body weight.
        k3: Feedback gain of eq. (13) (left-right edge load difference), per unit body weight.
        lateral: Whether the lateral hip trajectory (eq. 8) is on.
        feedback: Whether the feedback pathways (eqs. 9-14) are on.
        variant: Reading of the paper's weight matrix: ``"printed"`` or ``"w15"``.
        beta: Self-inhibition weight of the Matsuoka neurons (not in the paper).
        u0: Tonic input of the Matsuoka neurons (not in the paper).
    """

    ax: float
    ay: float
    az: float
    zc: float
    a_tau: float
    k1: float
    k2: float
    k3: float
    lateral: bool = True
    feedback: bool = True
    variant: str = str(_DEFAULTS["variant"])
    beta: float = float(_DEFAULTS["beta"])
    u0: float = float(_DEFAULTS["u0"])

    @classmethod
    def preset(cls, name: str) -> WalkParams:
        """A named parameter set: ``"walk"`` (a gait that walks this robot 15 steps), ``"sec3.1"``,
        ``"sec3.2"``, ``"sec3.4"`` (the paper's sections; see the README for what was assumed).

        Raises:
            ValueError: unknown name (the message lists the names).
        """
        return cls(**_core.walk_preset(name))

    def to_dict(self) -> dict[str, Any]:
        """The fields as a dict (the form the Rust core takes)."""
        return dataclasses.asdict(self)

    def replace(self, **changes: Any) -> WalkParams:
        """A copy with some fields changed."""
        return dataclasses.replace(self, **changes)

    def validate(self) -> WalkParams:
        """Checks every field in the Rust core; returns ``self``.

        Raises:
            ValueError: a field out of range or not finite (the message names it).
        """
        _core.check_walk_params(self.to_dict())
        return self

    def commanded_gait(self, control_period: float = 0.008) -> dict[str, float]:
        """The open-loop gait the pattern commands: ``period`` (s), ``stride`` (peak-to-peak sagittal ankle
        excursion, m) and ``speed`` = 2 stride / period (m/s), from the network alone at step
        ``control_period`` (s)."""
        period, stride, speed = _core.commanded_gait(self.to_dict(), control_period)
        return {"period": period, "stride": stride, "speed": speed}


@dataclass(frozen=True)
class EpisodeOptions:
    """How an episode runs and ends. ``None`` keeps the core's default (given in brackets).

    Attributes:
        physics: Physics profile, a name of :data:`PHYSICS_PROFILES` ["accurate"]; ``dt`` and
            ``solver_iterations``, if given, override its values.
        dt: Physics time step, s [the profile's: 0.001].
        control_period: Control period, s, a multiple of ``dt`` [0.008].
        solver_iterations: rapier solver iterations per step [the profile's: 1].
        friction: Ground friction coefficient [1.0].
        gravity: Gravity, m/s^2 [9.81].
        sensor_noise: Standard deviation of the noise on each sole-force reading, N [0].
        friction_jitter: Relative random change of the friction per episode, from the seed [0].
        init_perturbation: Amplitude of the random change of the oscillator's initial state, from the seed
            [0.01].
        stand_time: Standing time before the oscillator starts, s [0.5].
        ramp_time: Time over which the amplitudes ramp in, s [1.0].
        fall_height: Fall below this fraction of the starting torso height [0.6].
        fall_tilt: Fall beyond this torso tilt, rad [0.8].
        max_speed: Numerical failure above this joint or body speed, rad/s or m/s [100].
        touchdown_on: A foot is loaded above this fraction of the body weight [0.25].
        touchdown_off: A foot is unloaded below this fraction of the body weight [0.10].
        min_swing: Shortest unloaded time of a counted step, s [0.05].
        record_links: Record every link's pose at every tick [True].
        pushes: External pushes on the torso, ``(time s, duration s, (fx, fy, fz) N)`` each.
        early_stop: End hopeless episodes early [False]: ``"stalled"`` after ``no_step_time`` s without a
            step [3], ``"falling"`` when the torso tilts beyond ``falling_tilt`` rad and still tips [0.5]; the
            fitness scores each as the full episode it stands for (the optimizer turns this on).
        no_step_time: See ``early_stop``, s [3.0].
        falling_tilt: See ``early_stop``, rad [0.5].
    """

    physics: str | None = None
    dt: float | None = None
    control_period: float | None = None
    solver_iterations: int | None = None
    friction: float | None = None
    gravity: float | None = None
    sensor_noise: float | None = None
    friction_jitter: float | None = None
    init_perturbation: float | None = None
    stand_time: float | None = None
    ramp_time: float | None = None
    fall_height: float | None = None
    fall_tilt: float | None = None
    max_speed: float | None = None
    touchdown_on: float | None = None
    touchdown_off: float | None = None
    min_swing: float | None = None
    record_links: bool | None = None
    pushes: tuple[tuple[float, float, tuple[float, float, float]], ...] = ()
    early_stop: bool | None = None
    no_step_time: float | None = None
    falling_tilt: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """The set fields as a dict (the form the Rust core takes)."""
        d = {k: v for k, v in dataclasses.asdict(self).items() if v is not None}
        d["pushes"] = [(float(t), float(dur), tuple(float(x) for x in f)) for t, dur, f in self.pushes]
        return d


class Model:
    """A robot model: a URDF with the 12 leg joints and 8 sole sensors of the built-in HSR-IX-like robot.

    Args:
        urdf: Path of a URDF file; ``None`` is the built-in model (``assets/hsr9/hsr9.urdf``).
        servo: Servo config: a path or a JSON string; ``None`` uses ``servo.json`` next to the URDF if there
            is one, else the built-in config.

    Raises:
        FileNotFoundError: the file does not exist.
        ModelError: the model cannot be simulated (missing joint or sensor, invalid numbers, parse error).
    """

    def __init__(self, urdf: str | os.PathLike[str] | None = None, servo: str | os.PathLike[str] | None = None):
        self._inner = _core.Model(None if urdf is None else os.fspath(urdf), None if servo is None else str(servo))

    @classmethod
    def from_string(cls, text: str, servo: str | None = None) -> Model:
        """A model from URDF text (``servo``: a JSON string or a path)."""
        m = cls.__new__(cls)
        m._inner = _core.Model.from_string(text, servo)
        return m

    @property
    def name(self) -> str:
        """The URDF robot name."""
        return self._inner.name

    @property
    def source(self) -> str:
        """The URDF path, ``builtin:hsr9`` or ``<string>``."""
        return self._inner.source

    @property
    def total_mass(self) -> float:
        """Total mass, kg."""
        return self._inner.total_mass

    @property
    def joint_names(self) -> list[str]:
        """The 12 leg joints, in the column order of every joint array."""
        return self._inner.joint_names

    @property
    def link_names(self) -> list[str]:
        """Every URDF link, in the order of the link-pose arrays."""
        return self._inner.link_names

    @property
    def sensor_names(self) -> list[list[str]]:
        """Sole sensor names, ``[foot][corner]`` (left, right; FL, FR, BL, BR)."""
        return self._inner.sensor_names

    @property
    def legs(self) -> dict[str, float]:
        """Leg dimensions read from the model, m: hip_offset_y, thigh, shank, ankle_height."""
        return self._inner.legs

    @property
    def joint_limits(self) -> NDArray[np.float64]:
        """(12, 2) lower and upper joint limits, rad."""
        return self._inner.joint_limits

    def __repr__(self) -> str:
        return repr(self._inner)


def _model(model: Model | str | os.PathLike[str] | None) -> _core.Model | None:
    if model is None:
        return None
    if isinstance(model, Model):
        return model._inner
    return Model(model)._inner


def _params(params: WalkParams | str) -> WalkParams:
    return WalkParams.preset(params) if isinstance(params, str) else params


def _options(options: EpisodeOptions | None, steps: int, max_time: float, overrides: dict[str, Any]) -> dict[str, Any]:
    opts = dataclasses.replace(options or EpisodeOptions(), **overrides)
    d = opts.to_dict()
    d["steps"] = steps
    d["max_time"] = max_time
    return d


def _rollout(d: dict[str, Any], params: WalkParams) -> Rollout:
    return Rollout(
        time=d["time"],
        oscillator=d["oscillator"],
        commanded=d["commanded"],
        joint_names=list(d["joint_names"]),
        joint_targets=d["joint_targets"],
        joint_angles=d["joint_angles"],
        sole_forces=d["sole_forces"],
        ankle_positions=d["ankle_positions"],
        torso_pose=d["torso_pose"],
        link_names=list(d["link_names"]),
        link_poses=d["link_poses"],
        step_times=d["step_times"],
        step_feet=d["step_feet"],
        step_positions=d["step_positions"],
        end_reason=d["end_reason"],
        metrics=dict(d["metrics"]),
        model_path=d["model_path"],
        params=params,
        perr=d["perr"],
    )


def walk(
    params: WalkParams | str = "walk",
    *,
    steps: int = 15,
    max_time: float = 20.0,
    seed: int = 0,
    model: Model | str | os.PathLike[str] | None = None,
    options: EpisodeOptions | None = None,
    **overrides: Any,
) -> Rollout:
    """Simulates one walking episode of the CPG controller (in Rust, GIL released).

    Args:
        params: Walking parameters or a preset name.
        steps: The episode ends after this many steps (the paper's 15).
        max_time: Time limit, s.
        seed: Seed of every random element (oscillator initial state, noise, friction perturbation).
        model: A :class:`Model`, a URDF path, or ``None`` for the built-in robot.
        options: Episode options; keyword ``overrides`` (any :class:`EpisodeOptions` field) change them.

    Returns:
        The :class:`~cpgwalk.rollout.Rollout`; ``end_reason`` is ``"steps"``, ``"fall"``, ``"time_limit"``
        or ``"numerical_failure"``.

    Raises:
        ValueError: a parameter or option out of range (the message names it).
        TypeError: an unknown option or a value of the wrong type.
        ModelError: an invalid model.
    """
    p = _params(params)
    d = _core.walk(p.to_dict(), _options(options, steps, max_time, overrides), seed, _model(model))
    return _rollout(d, p)


def walk_many(
    params: Sequence[WalkParams | str],
    seeds: Sequence[int],
    *,
    steps: int = 15,
    max_time: float = 20.0,
    threads: int = 0,
    model: Model | str | os.PathLike[str] | None = None,
    options: EpisodeOptions | None = None,
    **overrides: Any,
) -> list[Rollout]:
    """Simulates ``len(params)`` episodes in parallel, episode ``i`` with ``params[i]`` and ``seeds[i]``.

    Results do not depend on ``threads`` (0 = all cores). Link poses are not recorded unless
    ``record_links=True`` is passed. Other arguments as :func:`walk`.
    """
    overrides.setdefault("record_links", False)
    ps = [_params(p) for p in params]
    ds = _core.walk_many(
        [p.to_dict() for p in ps],
        _options(options, steps, max_time, overrides),
        [int(s) for s in seeds],
        threads,
        _model(model),
    )
    return [_rollout(d, p) for d, p in zip(ds, ps, strict=True)]


@dataclass(frozen=True)
class Observation:
    """What the robot senses after a control period.

    Attributes:
        time: Simulated time, s.
        joint_angles: (12,) joint angles, rad.
        joint_velocities: (12,) joint speeds, rad/s.
        sole_forces: (2, 4) mean normal force of each sole sensor over the period, N (feet x corners).
        torso_pose: (7,) torso pose ``[x, y, z, qx, qy, qz, qw]``, world frame.
        torso_velocity: (3,) torso linear velocity, m/s.
    """

    time: float
    joint_angles: NDArray[np.float64]
    joint_velocities: NDArray[np.float64]
    sole_forces: NDArray[np.float64]
    torso_pose: NDArray[np.float64]
    torso_velocity: NDArray[np.float64]


class Simulation:
    """The robot on flat ground, stepped one control period at a time (the low-level interface).

    Starts standing on the nominal posture (ankles below the hips at ``stand_height``). ``None`` keeps the
    core's default (in brackets).

    Args:
        model: A :class:`Model`, a URDF path, or ``None`` for the built-in robot.
        physics: Physics profile, a name of :data:`PHYSICS_PROFILES` ["accurate"].
        dt: Physics time step, s [the profile's: 0.001].
        control_period: Control period, s, a multiple of ``dt`` [0.008].
        solver_iterations: rapier solver iterations per step [the profile's: 1].
        friction: Ground friction coefficient [1.0].
        gravity: Gravity, m/s^2 [9.81].
        sensor_noise: Noise on each sole-force reading, N [0].
        friction_jitter: Relative random change of the friction at each reset, from the seed [0].
        stand_height: Hip-centre-to-ankle height of the starting posture, cm [20].
        fixed_base: Hold the torso fixed in the air (the legs swing freely; a test mode) [False].
        fixed_base_lift: How far above its standing height the torso is held, m [0.1].

    Raises:
        ValueError: an argument out of range, e.g. ``dt <= 0`` (the message names it).
    """

    def __init__(
        self,
        model: Model | str | os.PathLike[str] | None = None,
        *,
        physics: str | None = None,
        dt: float | None = None,
        control_period: float | None = None,
        solver_iterations: int | None = None,
        friction: float | None = None,
        gravity: float | None = None,
        sensor_noise: float | None = None,
        friction_jitter: float | None = None,
        stand_height: float | None = None,
        fixed_base: bool = False,
        fixed_base_lift: float | None = None,
    ):
        given = {
            "physics": physics,
            "dt": dt,
            "control_period": control_period,
            "solver_iterations": solver_iterations,
            "friction": friction,
            "gravity": gravity,
            "sensor_noise": sensor_noise,
            "friction_jitter": friction_jitter,
            "stand_height": stand_height,
            "fixed_base": fixed_base,
            "fixed_base_lift": fixed_base_lift,
        }
        self._inner = _core.Simulation(_model(model), **{k: v for k, v in given.items() if v is not None})

    def reset(self, seed: int = 0) -> None:
        """Back to the standing posture at t = 0; ``seed`` drives the sensor noise and friction jitter."""
        self._inner.reset(seed)

    def step(self, joint_targets: ArrayLike) -> Observation:
        """Holds the (12,) servo targets (rad, clamped into the joint limits) for one control period.

        Raises:
            ValueError: wrong shape or non-finite targets.
            RuntimeError: the physics state stopped being finite.
        """
        return Observation(**self._inner.step(joint_targets))

    def replay(self, joint_targets: ArrayLike, max_speed: float = 100.0) -> dict[str, Any]:
        """Steps once per row of the (T, 12) servo targets (rad) in one Rust call with the GIL released, the
        same as :meth:`step` in a loop (bit-identical), and returns the rows actually simulated.

        Returns:
            ``time`` (T,) s, ``sole_forces`` (T, 2, 4) N, ``torso_pose`` (T, 7), ``joint_angles`` (T, 12) rad,
            ``end_reason`` (``"completed"``, or ``"numerical_failure"``: a non-finite state, whose row is left
            out, or a generalized speed above ``max_speed`` m/s or rad/s, whose row is kept) and ``message``.

        Raises:
            ValueError: ``joint_targets`` not of shape (T, 12), or not finite (the message names the row).
        """
        return self._inner.replay(joint_targets, max_speed)

    def observe(self) -> Observation:
        """The observation now, without stepping."""
        return Observation(**self._inner.observe())

    def sole_forces(self) -> NDArray[np.float64]:
        """(2, 4) sole sensor forces of the last control period, N."""
        return self._inner.sole_forces()

    def joint_angles(self) -> NDArray[np.float64]:
        """(12,) measured joint angles, rad."""
        return self._inner.joint_angles()

    def link_poses(self) -> NDArray[np.float64]:
        """(L, 7) every link's pose ``[x, y, z, qx, qy, qz, qw]`` in the world frame (order: ``link_names``)."""
        return self._inner.link_poses()

    def ankle_positions(self) -> NDArray[np.float64]:
        """(2, 3) measured ankle centres in the pelvis frame, m (left, right)."""
        return self._inner.ankle_positions()

    def stand_posture(self) -> NDArray[np.float64]:
        """(12,) joint angles of the starting posture, rad."""
        return self._inner.stand_posture()

    def servo_torques(self) -> NDArray[np.float64]:
        """(12,) torques the servo loops ask for now, clamp(kp (q* - q) - kd qdot, +-limit), N m."""
        return self._inner.servo_torques()

    def apply_force(self, force: ArrayLike) -> None:
        """Pushes the torso with a (3,) world-frame force, N, until :meth:`clear_forces`."""
        self._inner.apply_force(force)

    def clear_forces(self) -> None:
        """Removes the external force."""
        self._inner.clear_forces()

    @property
    def time(self) -> float:
        """Simulated time, s."""
        return self._inner.time

    @property
    def total_mass(self) -> float:
        """Total mass of the robot, kg."""
        return self._inner.total_mass

    @property
    def servo_params(self) -> dict[str, Any]:
        """The servo model the world uses, per leg joint (joint order): (12,) arrays ``kp`` N m/rad, ``kd``
        N m s/rad, ``armature`` kg m^2, ``damping`` N m s/rad, ``friction`` N m, ``effort`` N m, ``velocity``
        rad/s, ``lower``/``upper`` rad, and the ``torque_model`` names."""
        return self._inner.servo_params

    @property
    def dt(self) -> float:
        """Physics time step, s."""
        return self._inner.dt

    @property
    def control_period(self) -> float:
        """Control period, s."""
        return self._inner.control_period

    @property
    def joint_names(self) -> list[str]:
        """The 12 leg joints (column order of the joint arrays)."""
        return self._inner.joint_names

    @property
    def link_names(self) -> list[str]:
        """Every link (row order of :meth:`link_poses`)."""
        return self._inner.link_names
