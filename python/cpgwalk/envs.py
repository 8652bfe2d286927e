"""Gymnasium environments (the ``gym`` extra: ``pip install "cpgwalk[gym]"``, Gymnasium >= 1.0).

Registered when this module is imported, the way Gymnasium documents for third-party environments:
``gymnasium.make("cpgwalk.envs:cpgwalk/CPGWalk-v0")`` imports it, or ``import cpgwalk.envs`` then
``gymnasium.register_envs(cpgwalk.envs)`` and ``gymnasium.make("cpgwalk/CPGWalk-v0")`` (``import cpgwalk`` alone
does not import Gymnasium):

- ``cpgwalk/CPGWalk-v0`` (:class:`CPGWalkEnv`): the action modulates the CPG. Its 8 components, in
  [-1, 1], set the paper's eight parameters of eq. (15) (:data:`CPG_ACTION_NAMES`: AX, AY, AZ, Zc in cm,
  A_tau, k1, k2, k3) every control period; the oscillator, feedback, pattern generator and IK run
  underneath. ``action_mode="residual"`` (default): parameter = base + a * ``action_scale`` * half-width of
  the optimizer's default bounds (:data:`cpgwalk.DEFAULT_BOUNDS`), clipped into them; a zero action walks
  the base gait (``params``, default the ``walk`` preset). ``action_mode="absolute"``: -1 .. 1 spans
  the bounds.
- ``cpgwalk/JointWalk-v0`` (:class:`JointWalkEnv`): the action is the 12 servo targets, rad, as
  q = q_stand + a * ``joint_scale`` (0.5 rad) around the base gait's standing posture, for comparison with
  end-to-end policies.

One step is one control period (8 ms). Observations (float64), in order: joint angles (12, rad), joint
speeds (12, rad/s), torso orientation (4, quaternion ``[qx, qy, qz, qw]``, world frame), torso angular
velocity (3, rad/s, torso frame: a gyro), the 8 sole forces (N, left then right, each ``[FL, FR, BL,
BR]``); ``CPGWalk`` adds the oscillator state u (6) and v (6). :data:`OBSERVATION_NAMES` names them.

Reward per step, from the terms of eq. (15): ``forward_weight * delta_d - lateral_weight * |Perr| * dt +
alive_bonus * dt``, minus ``fall_penalty`` on the step that falls: delta_d the step's progress of the hip
centre along the initial heading, m (eq. 15's d); |Perr| its lateral offset from the walking line, m (eq.
15's sum of |Perr|); the fall penalty eq. 15's BP. Defaults 100 /m, 100 /(m s), 10, 0.

``terminated`` on a fall (or a numerical failure, or the ``steps`` target if given), ``truncated`` at
``max_time`` (10 s). ``reset(seed=s)`` starts the episode of seed s, which fixes every random element of
the episode (perturbations of :class:`~cpgwalk.EpisodeOptions`, passed as keyword arguments, e.g.
``perturbations="trials"``); a reset without a seed starts the next episode of the seed sequence.

``render_mode="rerun"`` logs each episode, when it ends (and on :meth:`render`), with the logging of
``cpgwalk walk``: saved to ``rerun_dir/episode_NNNN.rrd`` if ``rerun_dir`` is given, else streamed to a
spawned viewer. An episode with no step yet is not logged.

``gymnasium.make_vec("cpgwalk/CPGWalk-v0", num_envs=N)`` gives :class:`CPGWalkVectorEnv`: N worlds
stepped in Rust threads in one call (GIL released), Gymnasium's next-step autoreset, environment i reset
to seed + i; bit-identical to N single environments with those seeds.
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from .exceptions import MissingExtraError

try:
    import gymnasium as gym
except ImportError as exc:  # the gym extra is optional
    raise MissingExtraError(
        'Gymnasium is not installed: `pip install "cpgwalk[gym]"` (or `pip install gymnasium`)'
    ) from exc
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from numpy.typing import NDArray

from . import _core
from .exceptions import InvalidParameterError, ParameterTypeError
from .sim import EpisodeOptions, Model, WalkParams, _describe, _model, _params, _seed

__all__ = [
    "CPG_ACTION_NAMES",
    "ENV_IDS",
    "OBSERVATION_NAMES",
    "CPGWalkEnv",
    "CPGWalkVectorEnv",
    "JointWalkEnv",
    "JointWalkVectorEnv",
    "register_envs",
]

#: The environments' ids.
ENV_IDS = ("cpgwalk/CPGWalk-v0", "cpgwalk/JointWalk-v0")

#: What the 8 components of a ``CPGWalk`` action set (AX, AY, AZ, Zc in cm): the paper's eight, from the core.
CPG_ACTION_NAMES: tuple[str, ...] = _core.CPG_ACTION_NAMES

#: The observation components, in order (``CPGWalk``: all; ``JointWalk``: without the oscillator's), from
#: the core's layout (``hsr_sim::env::observation_names``).
OBSERVATION_NAMES: tuple[str, ...] = _core.OBSERVATION_NAMES

#: The environments' defaults, from the core (``hsr_sim::env``): the action mode and scales, the reward
#: weights and the time limit, s.
ENV_DEFAULTS: dict[str, Any] = _core.env_defaults()
_D = ENV_DEFAULTS

_MAX_SEED = 2**64


def _core_kwargs(
    kind: str,
    params: WalkParams | str,
    model: Model | str | os.PathLike[str] | None,
    max_time: float,
    steps: int | None,
    record_links: bool,
    action_mode: str,
    action_scale: float,
    joint_scale: float,
    forward_weight: float,
    lateral_weight: float,
    fall_penalty: float,
    alive_bonus: float,
    options: dict[str, Any],
) -> dict[str, Any]:
    """The arguments of the Rust cores: episode options from :class:`EpisodeOptions` keyword arguments."""
    unknown = sorted(set(options) - {f.name for f in dataclasses.fields(EpisodeOptions)})
    if unknown:
        raise ParameterTypeError(f"unknown environment option(s) {unknown}: the options are the EpisodeOptions fields")
    # A known option with a bad value raises the core's error, which names it.
    opts = EpisodeOptions(max_time=max_time, steps=steps or 100_000, record_links=record_links, **options)
    return {
        "kind": kind,
        "params": _params(params),
        "options": opts.to_dict(),
        "model": _model(model),
        "action_mode": action_mode,
        "action_scale": action_scale,
        "joint_scale": joint_scale,
        "forward_weight": forward_weight,
        "lateral_weight": lateral_weight,
        "fall_penalty": fall_penalty,
        "alive_bonus": alive_bonus,
    }


class _RerunEpisodes:
    """Logs episodes to Rerun as ``cpgwalk walk`` does: one recording per episode."""

    def __init__(self, rerun_dir: str | os.PathLike[str] | None) -> None:
        from .viz._rerun import import_rerun

        self.rr = import_rerun()
        self.dir = None if rerun_dir is None else Path(rerun_dir)
        if self.dir is not None and not self.dir.is_dir():
            raise InvalidParameterError(f"invalid parameter `rerun_dir` = {str(self.dir)!r}: not a directory")
        self.count = 0
        self.paths: list[Path] = []

    def log(self, rollout: _core.Rollout) -> None:
        from . import viz

        rec = self.rr.RecordingStream("cpgwalk_env", recording_id=f"episode-{self.count:04d}")
        rec.set_log_time_enabled(False)
        if self.dir is None:
            rec.spawn(default_blueprint=viz.make_blueprint())
        else:
            path = self.dir / f"episode_{self.count:04d}.rrd"
            rec.save(path, default_blueprint=viz.make_blueprint())
            self.paths.append(path)
        viz.log_rollout(rollout, rec, model=viz.load_model_shapes(rollout.model_path))
        rec.flush()
        rec.disconnect()
        self.count += 1


class _WalkEnv(gym.Env[NDArray[np.float64], NDArray[np.float32]]):
    """The common part of :class:`CPGWalkEnv` and :class:`JointWalkEnv`."""

    metadata: dict[str, Any] = {"render_modes": ["rerun"], "render_fps": 125}  # noqa: RUF012
    _kind: ClassVar[str]

    def __init__(
        self,
        params: WalkParams | str = "walk",
        *,
        max_time: float = _D["max_time"],
        steps: int | None = None,
        model: Model | str | os.PathLike[str] | None = None,
        render_mode: str | None = None,
        rerun_dir: str | os.PathLike[str] | None = None,
        action_mode: str = _D["action_mode"],
        action_scale: float = _D["action_scale"],
        joint_scale: float = _D["joint_scale"],
        forward_weight: float = _D["forward_weight"],
        lateral_weight: float = _D["lateral_weight"],
        fall_penalty: float = _D["fall_penalty"],
        alive_bonus: float = _D["alive_bonus"],
        **options: Any,
    ) -> None:
        if render_mode not in (None, "rerun"):
            raise InvalidParameterError(f"invalid parameter `render_mode` = {render_mode!r}: must be None or 'rerun'")
        self.render_mode = render_mode
        kwargs = _core_kwargs(
            self._kind,
            params,
            model,
            max_time,
            steps,
            render_mode == "rerun",
            action_mode,
            action_scale,
            joint_scale,
            forward_weight,
            lateral_weight,
            fall_penalty,
            alive_bonus,
            options,
        )
        self._core = _core._EnvCore(**kwargs)
        self._rerun = _RerunEpisodes(rerun_dir) if render_mode == "rerun" else None
        self._logged = True
        self._seeded = False
        low, high = self._core.observation_bounds()
        self.observation_space = spaces.Box(low, high, dtype=np.float64)
        self.action_space = spaces.Box(-1.0, 1.0, (self._core.action_len,), np.float32)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float64], dict[str, Any]]:
        """A new episode: of ``seed``, or the next of the sequence (the first from Gymnasium's RNG)."""
        if options:
            raise InvalidParameterError(f"invalid parameter `options` = {options!r}: reset takes no options")
        episode_seed: int | None = None if seed is None else _seed(seed)
        super().reset(seed=seed)
        if seed is None and not self._seeded:
            episode_seed = int(self.np_random.integers(0, 2**63))
        self._seeded = True
        self._finish_log()
        obs = self._core.reset(episode_seed)
        self._logged = False
        return obs, {"seed": self._core.seed}

    def step(self, action: Any) -> tuple[NDArray[np.float64], float, bool, bool, dict[str, Any]]:
        """One control period (8 ms) with ``action`` (components clipped into [-1, 1])."""
        obs, reward, terminated, truncated, end = self._core.step(action)
        d, perr = self._core.progress
        info: dict[str, Any] = {"steps": self._core.steps, "distance": d, "perr": perr, "time": self._core.time}
        if end is not None:
            info["end_reason"] = end
            self._finish_log()
        return obs, reward, terminated, truncated, info

    def rollout(self) -> _core.Rollout:
        """The episode so far as a :class:`~cpgwalk.Rollout` (ended now by its time limit if it runs on)."""
        return self._core.rollout()

    def render(self) -> None:
        """With ``render_mode="rerun"``: logs the episode so far (else nothing)."""
        if self._rerun is not None and self._core.time > 0:
            self._rerun.log(self._core.rollout())

    def _finish_log(self) -> None:
        if self._rerun is not None and not self._logged and self._core.time > 0:
            self._rerun.log(self._core.rollout())
        self._logged = True

    def close(self) -> None:
        """Logs an episode that has not been logged yet."""
        self._finish_log()


class CPGWalkEnv(_WalkEnv):
    """The action modulates the CPG (see the module docs)."""

    _kind = "cpg"

    @property
    def current_params(self) -> WalkParams:
        """The walking parameters the last action set."""
        return self._core.current_params


class JointWalkEnv(_WalkEnv):
    """The action is the 12 servo targets (see the module docs)."""

    _kind = "joints"


class _WalkVectorEnv(VectorEnv[NDArray[np.float64], NDArray[np.float32], NDArray[Any]]):
    """N environments in Rust threads, next-step autoreset (see the module docs)."""

    metadata: dict[str, Any] = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}  # noqa: RUF012
    _kind: ClassVar[str]

    def __init__(
        self,
        num_envs: int,
        params: WalkParams | str = "walk",
        *,
        threads: int = 0,
        max_time: float = _D["max_time"],
        steps: int | None = None,
        model: Model | str | os.PathLike[str] | None = None,
        render_mode: str | None = None,
        action_mode: str = _D["action_mode"],
        action_scale: float = _D["action_scale"],
        joint_scale: float = _D["joint_scale"],
        forward_weight: float = _D["forward_weight"],
        lateral_weight: float = _D["lateral_weight"],
        fall_penalty: float = _D["fall_penalty"],
        alive_bonus: float = _D["alive_bonus"],
        **options: Any,
    ) -> None:
        if render_mode is not None:
            raise InvalidParameterError(
                f"invalid parameter `render_mode` = {render_mode!r}: the vector environment does not render "
                "(log a single environment's episodes, or `rollout(i)` with cpgwalk.viz.log_rollout)"
            )
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise InvalidParameterError(
                f"invalid parameter `num_envs` = {_describe(num_envs)}: must be an integer >= 1"
            )
        kwargs = _core_kwargs(
            self._kind,
            params,
            model,
            max_time,
            steps,
            False,
            action_mode,
            action_scale,
            joint_scale,
            forward_weight,
            lateral_weight,
            fall_penalty,
            alive_bonus,
            options,
        )
        self._core = _core._VecEnvCore(num_envs=int(num_envs), threads=threads, **kwargs)
        self.num_envs = int(num_envs)
        self.render_mode = None
        low, high = self._core.observation_bounds()
        self.single_observation_space = spaces.Box(low, high, dtype=np.float64)
        self.single_action_space = spaces.Box(-1.0, 1.0, (self._core.action_len,), np.float32)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._seeded = False

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float64], dict[str, Any]]:
        """Every environment: i to ``seed + i`` (or ``seed[i]`` for a list); without seeds, the next episodes."""
        if options:
            raise InvalidParameterError(f"invalid parameter `options` = {options!r}: reset takes no options")
        if isinstance(seed, (list, tuple)):
            if len(seed) != self.num_envs:
                raise InvalidParameterError(
                    f"invalid parameter `seed`: {len(seed)} seeds for {self.num_envs} environments"
                )
            seeds: list[int | None] = [None if s is None else _seed(s, f"seed[{i}]") for i, s in enumerate(seed)]
            super().reset(seed=next((s for s in seeds if s is not None), None))
        else:
            base = None if seed is None else _seed(seed)
            super().reset(seed=seed)
            if base is not None:
                seeds = [(base + i) % _MAX_SEED for i in range(self.num_envs)]
            elif not self._seeded:
                base = int(self.np_random.integers(0, 2**63))
                seeds = [base + i for i in range(self.num_envs)]
            else:
                seeds = [None] * self.num_envs
        self._seeded = True
        obs = self._core.reset(seeds)
        _, _, episode_seeds = self._core.episode_state()
        return obs, {"seed": episode_seeds}

    def step(
        self, actions: Any
    ) -> tuple[NDArray[np.float64], NDArray[Any], NDArray[Any], NDArray[Any], dict[str, Any]]:
        """One control period of every environment; (N, 8) or (N, 12) actions."""
        obs, rewards, terminated, truncated, ends = self._core.step(actions)
        steps, distance, _ = self._core.episode_state()
        ended = np.array([e is not None for e in ends])
        info: dict[str, Any] = {"steps": steps, "distance": distance}
        if ended.any():
            info["end_reason"] = np.array([e or "" for e in ends], dtype=object)
            info["_end_reason"] = ended
        return obs, rewards, terminated, truncated, info

    def rollout(self, index: int) -> _core.Rollout:
        """Environment ``index``'s episode so far as a :class:`~cpgwalk.Rollout`."""
        return self._core.rollout(index)


class CPGWalkVectorEnv(_WalkVectorEnv):
    """N :class:`CPGWalkEnv` in Rust threads."""

    _kind = "cpg"


class JointWalkVectorEnv(_WalkVectorEnv):
    """N :class:`JointWalkEnv` in Rust threads."""

    _kind = "joints"


def register_envs() -> None:
    """Registers ``cpgwalk/CPGWalk-v0`` and ``cpgwalk/JointWalk-v0`` (again is harmless)."""
    for env_id, single, vector in (
        (ENV_IDS[0], "CPGWalkEnv", "CPGWalkVectorEnv"),
        (ENV_IDS[1], "JointWalkEnv", "JointWalkVectorEnv"),
    ):
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=f"cpgwalk.envs:{single}", vector_entry_point=f"cpgwalk.envs:{vector}")


register_envs()
