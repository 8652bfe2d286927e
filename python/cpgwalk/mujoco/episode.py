"""The sim-to-sim check: the paper's closed loop in MuJoCo, episode for episode against cpgwalk's rapier world.

:func:`mujoco_episode` runs one episode of :class:`~cpgwalk.Controller` on the MuJoCo robot of
:mod:`cpgwalk.mujoco.model` (same URDF, servo model, contact bits and sole sensors; see its module doc) with
the rules of cpgwalk's episode (``crates/hsr_sim/src/episode.rs``):

- start: the standing posture at the gait's Zc, at rest, t = 0; the controller stands ``stand_time`` s, then
  ramps its amplitudes in over ``ramp_time`` s; one controller step per control period; the first step reads
  0 N on every sensor, as the rapier episode's does (its sensors have not been read yet);
- physics: MuJoCo at the options' physics dt (``dt``, else the profile's); the rapier-only settings of a
  profile (solver and stabilization iterations, servo solver, colliders) have no MuJoCo counterpart;
- sole sensors, the FSR model of ``crates/hsr_sim/src/sim.rs`` in its order (:class:`FsrModel`): the contact
  normal force per physics step, a first-order response (backward Euler at the physics dt, started at the
  first step's force), saturation of the response, the mean over the control period, Gaussian noise clipped
  at 0 N;
- a step: a foot's load (sum of its four readings / m g) falls below ``touchdown_off`` and rises above
  ``touchdown_on`` again after at least ``min_swing`` s; a fall: the torso below ``fall_height`` x its
  start height or tilted more than ``fall_tilt`` rad; the end: ``steps`` steps, a fall, ``max_time``, or a
  numerical failure (non-finite state, a generalized speed above ``max_speed``);
- the metrics of the rapier ``Rollout.metrics`` that apply (steps, T1, distance, mean speed, the lateral
  error Perr summed and per tick, its maximum, heading drift) and each foot's force RMS (:func:`derived`).

The perturbations of the experiments' ``trials`` set are supported: ``init_perturbation`` (the controller
draws the oscillator's start from the seed exactly as the rapier episode does: the same u_i in both
engines), ``friction_jitter`` (the factor is drawn by the rapier core from the seed, the same in both engines
when the caller passes it, see ``friction``) and ``sensor_noise`` (from a NumPy ``Generator`` seeded with the
episode's seed: the rapier core's ChaCha8 stream is not reachable from Python, so the noise values differ
between the engines, their distribution does not). Every other perturbation is refused.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..controller import Controller
from ..exceptions import InvalidParameterError
from ..sim import PERTURBATIONS, PHYSICS_PROFILES, EpisodeOptions, Model, WalkParams, _model, _params
from .model import MujocoMissingError, MujocoRobot, build

__all__ = [
    "SUPPORTED_PERTURBATIONS",
    "Episode",
    "FsrModel",
    "MujocoMissingError",
    "Settings",
    "derived",
    "mujoco_episode",
    "settings_of",
]

#: The perturbations a MuJoCo episode reproduces (the ``trials`` set's).
SUPPORTED_PERTURBATIONS = ("init_perturbation", "sensor_noise", "friction_jitter")
#: The perturbation options it refuses unless at their nominal value.
UNSUPPORTED_PERTURBATIONS = tuple(k for k in PERTURBATIONS["nominal"] if k not in SUPPORTED_PERTURBATIONS)


@dataclass(frozen=True)
class Settings:
    """The resolved options of an episode, SI; the defaults are the core's ``EpisodeOptions`` defaults (what
    ``cpgwalk walk`` uses)."""

    dt: float = 0.001
    control_period: float = 0.008
    friction: float = 1.0
    gravity: float = 9.81
    init_perturbation: float = 0.01
    sensor_noise: float = 0.0
    friction_jitter: float = 0.0
    fsr_time_constant: float = 0.010
    fsr_saturation: float = 30.0
    stand_time: float = 0.5
    ramp_time: float = 1.0
    fall_height: float = 0.6
    fall_tilt: float = 0.8
    max_speed: float = 100.0
    touchdown_on: float = 0.25
    touchdown_off: float = 0.10
    min_swing: float = 0.05
    steps: int = 15
    max_time: float = 20.0

    @property
    def substeps(self) -> int:
        """Physics steps per control period."""
        return round(self.control_period / self.dt)


def settings_of(
    options: EpisodeOptions | None = None, *, steps: int | None = None, max_time: float | None = None
) -> Settings:
    """The :class:`Settings` of ``options`` (a named perturbation set, then the fields that override it);
    ``steps`` and ``max_time`` take precedence, as in :func:`cpgwalk.walk`.

    Raises:
        InvalidParameterError: a perturbation MuJoCo's episode does not reproduce (named), scheduled pushes,
            early ends, an unknown profile or perturbation set, a control period that is not a whole number
            of physics steps, ``steps`` < 1 or ``max_time`` <= 0.
    """
    o = options or EpisodeOptions()
    if o.perturbations is not None and o.perturbations not in PERTURBATIONS:
        raise InvalidParameterError(
            f"invalid parameter `perturbations` = {o.perturbations!r}: must be one of {', '.join(PERTURBATIONS)}"
        )
    values: dict[str, Any] = dict(PERTURBATIONS[o.perturbations or "nominal"])
    for k in values:
        if getattr(o, k, None) is not None:
            values[k] = getattr(o, k)
    for k in UNSUPPORTED_PERTURBATIONS:
        # The push_* fields other than the count only matter with pushes (which are refused).
        if k.startswith("push_") and k != "push_count":
            continue
        if values[k] != PERTURBATIONS["nominal"][k]:
            where = f" (set by perturbations={o.perturbations!r})" if getattr(o, k, None) is None else ""
            raise InvalidParameterError(
                f"invalid parameter `{k}` = {values[k]!r}{where}: the MuJoCo episode reproduces only the "
                f"perturbations {', '.join(SUPPORTED_PERTURBATIONS)}"
            )
    if o.pushes:
        raise InvalidParameterError("invalid parameter `pushes`: the MuJoCo episode has no pushes")
    if o.early_stop:
        raise InvalidParameterError("invalid parameter `early_stop` = True: the MuJoCo episode runs to its end")
    physics = o.physics or "accurate"
    if physics not in PHYSICS_PROFILES:
        raise InvalidParameterError(
            f"invalid parameter `physics` = {physics!r}: must be one of {', '.join(PHYSICS_PROFILES)}"
        )
    base = Settings()
    fields = {f.name for f in dataclasses.fields(Settings)}
    chosen = {k: v for k, v in dataclasses.asdict(o).items() if k in fields and v is not None}
    chosen |= {k: values[k] for k in SUPPORTED_PERTURBATIONS}
    chosen.setdefault("dt", float(PHYSICS_PROFILES[physics]["dt"]))
    if steps is not None:
        chosen["steps"] = steps
    if max_time is not None:
        chosen["max_time"] = max_time
    s = dataclasses.replace(base, **chosen)
    if isinstance(s.steps, bool) or not isinstance(s.steps, int) or s.steps < 1:
        raise InvalidParameterError(f"invalid parameter `steps` = {s.steps!r}: must be an integer >= 1")
    for name in ("dt", "control_period", "max_time", "max_speed", "fall_tilt"):
        v = getattr(s, name)
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise InvalidParameterError(f"invalid parameter `{name}` = {v!r}: must be a finite number > 0")
    checks = (
        ("fall_height", 0 < s.fall_height < 1, "must be in (0, 1)"),
        ("touchdown_off", 0 < s.touchdown_off < s.touchdown_on < 1, "needs 0 < touchdown_off < touchdown_on < 1"),
        ("friction_jitter", 0 <= s.friction_jitter <= 1, "must be in [0, 1]"),
        ("friction", s.friction > 0, "must be > 0"),
    )
    for name, ok, rule in checks:
        if not ok:
            raise InvalidParameterError(f"invalid parameter `{name}` = {getattr(s, name)!r}: {rule}")
    for name in ("min_swing", "init_perturbation", "sensor_noise", "fsr_time_constant", "fsr_saturation"):
        if not getattr(s, name) >= 0:
            raise InvalidParameterError(f"invalid parameter `{name}` = {getattr(s, name)!r}: must be >= 0")
    if abs(s.substeps * s.dt - s.control_period) > 1e-9 * s.control_period or s.substeps < 1:
        raise InvalidParameterError(
            f"invalid parameter `control_period` = {s.control_period}: must be a whole number of physics steps "
            f"of {s.dt} s"
        )
    return s


class FsrModel:
    """The sole sensors of ``crates/hsr_sim/src/sim.rs``, stages 1-5, on forces from any engine.

    Per physics step, per sensor: y += a (f - y) with a = dt / (tau + dt) (backward Euler of tau y' = f - y;
    y starts at the first step's f: the robot stood still before t = 0), then min(y, saturation); a control
    period's reading is the mean of those over its physics steps, plus Gaussian noise of ``noise`` N s.d.,
    clipped at 0 N. The filter state is not saturated, only its output, as in the Rust code.

    Args:
        time_constant: tau, s (0: the contact force itself).
        saturation: Largest reading, N (0: none).
        dt: Physics time step, s.
        noise: Noise standard deviation, N.
        rng: The noise's random stream (needed if ``noise`` > 0).
    """

    def __init__(
        self,
        time_constant: float,
        saturation: float,
        dt: float,
        noise: float = 0.0,
        rng: np.random.Generator | None = None,
    ) -> None:
        if noise > 0 and rng is None:
            raise InvalidParameterError("invalid parameter `rng` = None: sensor noise needs a random stream")
        self.a = dt / (time_constant + dt)
        self.cap = saturation if saturation > 0 else math.inf
        self.noise = noise
        self.rng = rng
        self.state: NDArray[np.float64] | None = None

    def read(self, raw: ArrayLike) -> NDArray[np.float64]:
        """One control period: ``raw`` (n, 2, 4) contact forces of its n physics steps, N -> (2, 4) reading, N."""
        f = np.asarray(raw, dtype=np.float64)
        acc = np.zeros(f.shape[1:])
        y = f[0].copy() if self.state is None else self.state
        for fk in f:
            y += self.a * (fk - y)
            acc += np.minimum(y, self.cap)
        self.state = y
        out = acc / f.shape[0]
        if self.noise > 0 and self.rng is not None:
            out = np.maximum(out + self.noise * self.rng.standard_normal(out.shape), 0.0)
        return out


@dataclass(frozen=True)
class Episode:
    """One MuJoCo episode: the time series per control tick and the metrics.

    Attributes:
        time: (T,) tick end times, s.
        torso_pose: (T, 7) ``[x, y, z, qx, qy, qz, qw]``, world frame.
        sole_forces: (T, 2, 4) the readings the controller got, N.
        joint_targets: (T, 12) rad.
        perr: (T,) lateral offset of the hip centre from the walking line, m, + left.
        step_times: (S,) touchdown times, s.
        end_reason: ``"steps"``, ``"fall"``, ``"time_limit"`` or ``"numerical_failure"``.
        metrics: As ``Rollout.metrics`` where it applies (``steps``, ``T1``, ``distance``, ``mean_speed``,
            ``perr_sum``, ``perr_max``, ``heading_drift``, ``duration``), SI; and ``fell`` (1 or 0) and the
            quantities of :func:`derived` (``perr_mean_m``, ``force_rms_left_n``, ``force_rms_right_n``).
        friction: The ground friction the episode ran on.
        settings: The resolved options.
        weight: m g, N.
    """

    time: NDArray[np.float64]
    torso_pose: NDArray[np.float64]
    sole_forces: NDArray[np.float64]
    joint_targets: NDArray[np.float64]
    perr: NDArray[np.float64]
    step_times: NDArray[np.float64]
    end_reason: str
    metrics: dict[str, float]
    friction: float
    settings: Settings
    weight: float


def _tilt(pose: NDArray[np.float64]) -> float:
    """Angle of the torso z axis from vertical, rad (pose ``[x, y, z, qx, qy, qz, qw]``)."""
    up_z = 1.0 - 2.0 * (pose[3] ** 2 + pose[4] ** 2)
    return math.acos(min(1.0, max(-1.0, up_z)))


def _heading(pose: NDArray[np.float64]) -> float:
    """Yaw of the torso x axis, rad."""
    _, _, _, x, y, z, w = pose
    return math.atan2(2.0 * (x * y + w * z), 1.0 - 2.0 * (y * y + z * z))


def mujoco_episode(
    params: WalkParams | str = "walk",
    *,
    seed: int = 0,
    options: EpisodeOptions | None = None,
    steps: int | None = None,
    max_time: float | None = None,
    model: Model | str | None = None,
    friction: float | None = None,
    robot: MujocoRobot | None = None,
) -> Episode:
    """Runs one closed-loop episode of ``params`` in MuJoCo (see the module doc for what matches cpgwalk's).

    Args:
        params: Walking parameters or a preset name.
        seed: Seed of the oscillator's start (as in cpgwalk), the sensor noise (NumPy) and, unless
            ``friction`` is given, the friction factor (NumPy).
        options: Episode options (:class:`~cpgwalk.EpisodeOptions`); ``steps`` and ``max_time`` take precedence.
        model: A :class:`~cpgwalk.Model`, a URDF path, or ``None`` for the built-in robot.
        friction: The episode's ground friction, already drawn (the rapier episode's
            ``Rollout.conditions["friction"]`` of the same seed, so that both engines meet the same ground);
            ``None`` draws it here: ``friction`` x U(1 - jitter, 1 + jitter).
        robot: A MuJoCo robot built for these settings (to reuse its compiled model; its friction must be the
            episode's), else one is built.

    Raises:
        MujocoMissingError: MuJoCo is not installed.
        InvalidParameterError: an unsupported option (see :func:`settings_of`).
    """
    p = _params(params)
    m = _model(model)
    s = settings_of(options, steps=steps, max_time=max_time)
    rng = np.random.default_rng(seed)
    if friction is None:
        friction = s.friction * (1.0 + s.friction_jitter * rng.uniform(-1.0, 1.0)) if s.friction_jitter else s.friction
    if robot is None:
        robot = build(m, dt=s.dt, friction=friction, gravity=s.gravity, stand_height=p.zc_m)
    robot.reset()
    mj, mm, d = robot.mujoco, robot.model, robot.data
    ctl = Controller(
        p,
        m,
        control_period=s.control_period,
        stand_time=s.stand_time,
        ramp_time=s.ramp_time,
        init_perturbation=s.init_perturbation,
    )
    ctl.reset(seed)
    fsr = FsrModel(s.fsr_time_constant, s.fsr_saturation, s.dt, s.sensor_noise, rng)
    weight = ctl.weight
    n_max = math.ceil(s.max_time / s.control_period)
    start = robot.torso_pose()
    p0, yaw0 = start[:3].copy(), _heading(start)
    fwd = np.array([math.cos(yaw0), math.sin(yaw0), 0.0])
    left = np.array([-math.sin(yaw0), math.cos(yaw0), 0.0])
    rows: dict[str, list[Any]] = {k: [] for k in ("time", "pose", "forces", "targets", "perr")}
    loaded, since = [True, True], [0.0, 0.0]
    step_times: list[float] = []
    forces = np.zeros((2, 4))
    raw = np.zeros((s.substeps, 2, 4))
    perr_sum = perr_max = 0.0
    end = "time_limit"
    pose = start
    for k in range(n_max):
        t = (k + 1) * s.control_period
        try:
            q = ctl.step(forces, time=k * s.control_period)
        except ValueError:
            end = "numerical_failure"
            break
        d.ctrl[:] = q
        for i in range(s.substeps):
            mj.mj_step(mm, d)
            raw[i] = robot.sensor_forces()
        if not (np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all() and np.isfinite(raw).all()):
            end = "numerical_failure"
            break
        if np.abs(d.qvel).max() > s.max_speed:
            end = "numerical_failure"
            break
        forces = fsr.read(raw)
        pose = robot.torso_pose()
        perr = float((pose[:3] - p0) @ left)
        if t > s.stand_time + 1e-12:
            perr_sum += abs(perr)
        perr_max = max(perr_max, abs(perr))
        for key, v in zip(rows, (t, pose, forces, q, perr), strict=True):
            rows[key].append(v)
        for foot in range(2):
            load = forces[foot].sum() / weight
            if loaded[foot] and load < s.touchdown_off:
                loaded[foot], since[foot] = False, t
            elif not loaded[foot] and load > s.touchdown_on:
                loaded[foot] = True
                if t - since[foot] >= s.min_swing:
                    step_times.append(t)
        if pose[2] < s.fall_height * p0[2] or _tilt(pose) > s.fall_tilt:
            end = "fall"
            break
        if len(step_times) >= s.steps:
            end = "steps"
            break
    t_end = rows["time"][-1] if rows["time"] else 0.0
    last = rows["pose"][-1] if rows["pose"] else start
    distance = float((last[:3] - p0) @ fwd)
    drift = (_heading(last) - yaw0 + math.pi) % (2 * math.pi) - math.pi
    t1 = max(0.0, t_end - s.stand_time)
    metrics = {
        "steps": float(min(len(step_times), s.steps)),
        "T1": t1,
        "distance": distance,
        "mean_speed": distance / t1 if t1 > 0 else 0.0,
        "perr_sum": perr_sum,
        "perr_max": perr_max,
        "heading_drift": drift,
        "duration": t_end,
        "fell": float(end == "fall"),
    }
    time_s = np.array(rows["time"], dtype=np.float64)
    perr_s = np.array(rows["perr"], dtype=np.float64)
    sole = np.array(rows["forces"], dtype=np.float64).reshape(-1, 2, 4)
    metrics |= derived(time_s, perr_s, sole, s.stand_time)
    return Episode(
        time=time_s,
        torso_pose=np.array(rows["pose"], dtype=np.float64).reshape(-1, 7),
        sole_forces=sole,
        joint_targets=np.array(rows["targets"], dtype=np.float64).reshape(-1, 12),
        perr=perr_s,
        step_times=np.array(step_times, dtype=np.float64),
        end_reason=end,
        metrics=metrics,
        friction=float(friction),
        settings=s,
        weight=weight,
    )


def derived(time: ArrayLike, perr: ArrayLike, sole_forces: ArrayLike, stand_time: float) -> dict[str, float]:
    """The per-trial quantities both engines are compared on beyond the metrics, from an episode's series:
    ``perr_mean_m`` (mean |Perr| per control tick after the standing phase, m) and ``force_rms_left_n`` /
    ``force_rms_right_n`` (RMS over those ticks of each foot's summed sole reading, N)."""
    t = np.asarray(time, dtype=np.float64)
    walking = t > stand_time + 1e-12
    e = np.abs(np.asarray(perr, dtype=np.float64)[walking])
    f = np.asarray(sole_forces, dtype=np.float64).reshape(-1, 2, 4)[walking].sum(axis=2)
    rms = np.sqrt((f**2).mean(axis=0)) if f.shape[0] else np.zeros(2)
    return {
        "perr_mean_m": float(e.mean()) if e.size else 0.0,
        "force_rms_left_n": float(rms[0]),
        "force_rms_right_n": float(rms[1]),
    }
