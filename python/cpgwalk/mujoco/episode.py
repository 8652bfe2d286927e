"""The sim-to-sim check: the paper's closed loop in MuJoCo, episode for episode against cpgwalk's rapier world.

:func:`mujoco_episode` runs one episode of :class:`~cpgwalk.Controller` on the MuJoCo robot of
:mod:`cpgwalk.mujoco.model` (same URDF, servo model, contact bits and sole sensors; see its module doc), judged
by cpgwalk's own episode rules: an :class:`~cpgwalk.sim.EpisodeJudge` (``crates/hsr_sim/src/judge.rs``, the code
the rapier episode runs) is fed MuJoCo's state once per control tick and gives what the controller reads, the
steps, the end and the metrics. What MuJoCo's loop does itself:

- start: the standing posture at the gait's Zc, at rest, t = 0; the controller stands ``stand_time`` s, then
  ramps its amplitudes in over ``ramp_time`` s; one controller step per control period; the first step reads
  0 N on every sensor, as the rapier episode's does (its sensors have not been read yet);
- physics: MuJoCo at the options' physics dt (``dt``, else the profile's); the rapier-only settings of a
  profile (solver and stabilization iterations, servo solver, colliders) have no MuJoCo counterpart; a slope
  tilts gravity as cpgwalk's world does (``WorldParams::up``);
- each tick it hands the judge the time, the torso pose, each sole sensor's contact normal force at every
  physics step and the largest generalized speed, and ends a non-finite state as a numerical failure.

What the judge does with it (the rules of ``crates/hsr_sim/src/episode.rs``): the FSR model of the sole sensors
(first-order response, saturation, mean over the period, noise, dropout, delay), steps (touchdown
hysteresis), the fall (torso height, tilt from the true vertical), the end (``steps`` steps, a fall,
``max_time``, a speed above ``max_speed``) and the metrics of ``Rollout.metrics`` that apply (steps, T1,
distance, mean speed, the lateral error Perr summed and per tick, its maximum, heading drift); each foot's
force RMS is :func:`derived`.

The perturbations supported are ``init_perturbation`` (the controller draws the oscillator's start from the
seed exactly as the rapier episode does), ``friction_jitter`` (the factor is drawn by the rapier core from the
seed, the same in both engines when the caller passes it, see ``friction``), ``sensor_noise``,
``sensor_dropout`` and ``sensor_delay`` (the judge's sensor model with the rapier episode's random streams
of the seed: the same noise and dropout values in both engines) and the slope (``slope_pitch``,
``slope_roll``). Every other perturbation is refused.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._core import EpisodeJudge, episode_defaults
from ..controller import Controller
from ..exceptions import InvalidParameterError
from ..sim import (
    END_FALL,
    END_NUMERICAL_FAILURE,
    END_TIME_LIMIT,
    PERTURBATIONS,
    PHYSICS_PROFILES,
    EpisodeOptions,
    Model,
    WalkParams,
    _model,
    _options,
    _params,
)
from .model import MujocoMissingError, MujocoRobot, build

__all__ = [
    "SUPPORTED_PERTURBATIONS",
    "Episode",
    "MujocoMissingError",
    "Settings",
    "derived",
    "mujoco_episode",
    "settings_of",
]

#: The perturbations a MuJoCo episode reproduces (the ``trials`` set's, the sensors' and the slope).
SUPPORTED_PERTURBATIONS = (
    "init_perturbation",
    "sensor_noise",
    "friction_jitter",
    "sensor_dropout",
    "sensor_delay",
    "slope_pitch",
    "slope_roll",
)
#: The perturbation options it refuses unless at their nominal value.
UNSUPPORTED_PERTURBATIONS = tuple(k for k in PERTURBATIONS["nominal"] if k not in SUPPORTED_PERTURBATIONS)


#: The core's episode defaults (``hsr_sim::options::EpisodeOptions::default()``), the defaults of :class:`Settings`.
_DEFAULTS: dict[str, Any] = episode_defaults()
#: rapier's ground contact softness, the only value the MuJoCo episode accepts for ``contact_frequency``.
DEFAULT_CONTACT_FREQUENCY = float(_DEFAULTS["contact_frequency"])


@dataclass(frozen=True)
class Settings:
    """The resolved options of an episode, SI; the defaults are the core's ``EpisodeOptions`` defaults (what
    ``cpgwalk walk`` uses)."""

    dt: float = _DEFAULTS["dt"]
    control_period: float = _DEFAULTS["control_period"]
    friction: float = _DEFAULTS["friction"]
    gravity: float = _DEFAULTS["gravity"]
    init_perturbation: float = _DEFAULTS["init_perturbation"]
    sensor_noise: float = _DEFAULTS["sensor_noise"]
    friction_jitter: float = _DEFAULTS["friction_jitter"]
    sensor_dropout: float = _DEFAULTS["sensor_dropout"]
    sensor_delay: float = _DEFAULTS["sensor_delay"]
    slope_pitch: float = _DEFAULTS["slope_pitch"]
    slope_roll: float = _DEFAULTS["slope_roll"]
    fsr_time_constant: float = _DEFAULTS["fsr_time_constant"]
    fsr_saturation: float = _DEFAULTS["fsr_saturation"]
    stand_time: float = _DEFAULTS["stand_time"]
    ramp_time: float = _DEFAULTS["ramp_time"]
    fall_height: float = _DEFAULTS["fall_height"]
    fall_tilt: float = _DEFAULTS["fall_tilt"]
    max_speed: float = _DEFAULTS["max_speed"]
    touchdown_on: float = _DEFAULTS["touchdown_on"]
    touchdown_off: float = _DEFAULTS["touchdown_off"]
    min_swing: float = _DEFAULTS["min_swing"]
    steps: int = _DEFAULTS["steps"]
    max_time: float = _DEFAULTS["max_time"]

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
    # EpisodeOptions checks its profile and perturbation names when made.
    o = options or EpisodeOptions()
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
    if o.contact_frequency is not None and o.contact_frequency != DEFAULT_CONTACT_FREQUENCY:
        raise InvalidParameterError(
            f"invalid parameter `contact_frequency` = {o.contact_frequency!r}: rapier's contact softness; the "
            "MuJoCo episode has MuJoCo's own soft contact"
        )
    if o.early_stop:
        raise InvalidParameterError("invalid parameter `early_stop` = True: the MuJoCo episode runs to its end")
    physics = o.physics or "accurate"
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


@dataclass(frozen=True)
class Episode:
    """One MuJoCo episode: the time series per control tick and the metrics.

    Attributes:
        time: (T,) tick end times, s.
        torso_pose: (T, 7) ``[x, y, z, qx, qy, qz, qw]``, world frame.
        sole_forces: (T, 2, 4) the readings the controller got, N.
        joint_targets: (T, 12) rad.
        perr: (T,) lateral offset of the hip centre from the walking line, m, + left.
        step_times: (S,) touchdown times, s (the judge's).
        end_reason: ``"steps"``, ``"fall"``, ``"time_limit"`` or ``"numerical_failure"``.
        metrics: As ``Rollout.metrics`` where it applies (``steps``, ``T1``, ``distance``, ``mean_speed``,
            ``perr_sum``, ``perr_max``, ``heading_drift``, ``duration``), SI; and ``fell`` (1 or 0) and the
            quantities of :func:`derived` (``perr_mean_m``, ``force_rms_left_n``, ``force_rms_right_n``).
        friction: The ground friction the episode ran on.
        settings: The resolved options.
        weight: m g, N.
        judge_metrics: The episode judge's :class:`~cpgwalk.Metrics` (all of ``Rollout.metrics``' keys; NaN for
            one whose input MuJoCo does not give), what eq. (15) is computed from.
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
    judge_metrics: Any = None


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
        seed: Seed of the oscillator's start and the sensors' noise and dropout (as in cpgwalk) and, unless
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
        robot = build(
            m,
            dt=s.dt,
            friction=friction,
            gravity=s.gravity,
            stand_height=p.zc_m,
            slope=(s.slope_pitch, s.slope_roll),
        )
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
    start = robot.torso_pose()
    judge = EpisodeJudge(p, _options(options, steps, max_time, {}), m, seed, start_pose=start)
    rows: dict[str, list[Any]] = {k: [] for k in ("time", "pose", "forces", "targets", "perr")}
    forces = judge.sole_forces
    raw = np.zeros((s.substeps, 2, 4))
    work = np.zeros(2)  # the servos' positive and absolute mechanical work so far, J
    k = 0
    while judge.end_reason is None:
        t = (k + 1) * s.control_period
        try:
            q = ctl.step(forces, time=k * s.control_period)
        except ValueError:
            judge.fail(ik_reach_clamps=ctl.reach_clamps, ik_limit_clamps=ctl.limit_clamps)
            break
        k += 1
        d.ctrl[:] = q
        for i in range(s.substeps):
            mj.mj_step(mm, d)
            raw[i] = robot.sensor_forces()
            # The actuators' power at the step's state (the force and speed its forward pass used), held over it.
            power = d.actuator_force * d.actuator_velocity
            work += (np.clip(power, 0.0, None).sum() * s.dt, np.abs(power).sum() * s.dt)
        if not (np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all() and np.isfinite(raw).all()):
            judge.fail(ik_reach_clamps=ctl.reach_clamps, ik_limit_clamps=ctl.limit_clamps)
            break
        pose = robot.torso_pose()
        forces = judge.observe(
            t,
            pose,
            raw,
            speed=float(np.abs(d.qvel).max()),
            ik_reach_clamps=ctl.reach_clamps,
            ik_limit_clamps=ctl.limit_clamps,
            servo_work=work,
        )
        if judge.end_reason == END_NUMERICAL_FAILURE:
            break
        for key, v in zip(rows, (t, pose, forces, q, judge.progress[1]), strict=True):
            rows[key].append(v)
    end = judge.end_reason or END_TIME_LIMIT
    jm = judge.metrics
    metrics = {k: jm[k] for k in ("steps", "contact_steps", "T1", "distance", "mean_speed", "perr_sum", "perr_max")}
    metrics |= {k: jm[k] for k in ("heading_drift", "duration", "walking_distance", "positive_work", "absolute_work")}
    metrics["fell"] = float(end == END_FALL)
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
        step_times=np.asarray(judge.step_times, dtype=np.float64),
        end_reason=end,
        metrics=metrics,
        friction=float(friction),
        settings=s,
        weight=judge.weight,
        judge_metrics=jm,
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
