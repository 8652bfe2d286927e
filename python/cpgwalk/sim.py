"""The simulated HSR-IX: whole CPG walking episodes, and a control-rate simulation for your own controller.

Everything runs in the Rust core (``hsr_sim``, rapier3d): :func:`walk` simulates a whole episode with the GIL
released and returns a :class:`~cpgwalk.Rollout` of NumPy arrays; :func:`walk_many` runs many episodes
in parallel (one world per episode). :class:`Simulation` steps the robot one control period at a time.

Units: SI (m, s, rad, N), except the pattern lengths AX, AY, AZ, Zc of :class:`WalkParams`, which are the
paper's centimetres (``cpg_core::generator``, the one place they are converted).
"""

from __future__ import annotations

import dataclasses
import numbers
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from . import _core
from ._core import Rollout
from .exceptions import CpgwalkError, InvalidParameterError, ParameterTypeError, _describe

#: The walking parameter presets (:meth:`WalkParams.preset`).
PRESETS: tuple[str, ...] = tuple(_core.WalkParams.preset_names())

#: The named physics profiles (``physics=`` of :class:`EpisodeOptions` and :class:`Simulation`): name ->
#: ``dt`` s, ``solver_iterations``, ``stabilization_iterations``, ``servo_solver`` ("motor": rapier joint
#: motors with the torque limit; "implicit": implicit joint springs wherever the limit cannot bind) and
#: ``collisions`` ("all", or "feet": only the feet collide). ``reference`` is the yardstick, ``accurate`` the
#: default, ``fast`` the optimizer's search (docs/model/physics.md has their speed and deviation).
PHYSICS_PROFILES: dict[str, dict[str, Any]] = dict(_core.physics_profiles())
#: The settings of one profile by name; an unknown name is the core's InvalidParameterError naming ``physics``.
physics_profile = _core.physics_profile

#: The named perturbation sets (``perturbations=`` of :class:`EpisodeOptions`): name -> the value of each
#: perturbation option it sets (``init_perturbation``, ``sensor_noise`` N, ``friction_jitter``, ``roughness`` m,
#: ``slope_pitch`` rad, ``push_count``, ...; options given alongside override them). ``nominal`` is an
#: episode's default; ``trials`` the random differences between the experiments' trials (Figs. 3-5), for robust
#: fitness and re-evaluation too; ``field`` the trials outside the lab (rough ground, servo spread, sensor
#: dropout and delay, a random push).
PERTURBATIONS: dict[str, dict[str, float]] = dict(_core.perturbation_sets())

#: Why an episode can end (``Rollout.end_reason``), the core's ``EndReason`` names: ``steps`` (the target
#: reached), ``fall``, ``time_limit``, ``numerical_failure``, and with ``early_stop`` ``stalled`` and ``falling``.
END_REASONS: tuple[str, ...] = tuple(_core.END_REASONS)


def _end_reason(name: str) -> str:
    """``name``, checked once at import against the core's :data:`END_REASONS` (a rename fails here)."""
    if name not in END_REASONS:
        raise ImportError(f"the core has no end reason {name!r}: {END_REASONS}")
    return name


#: The end reasons library code compares against, each checked against the core's list.
END_STEPS = _end_reason("steps")
END_FALL = _end_reason("fall")
END_TIME_LIMIT = _end_reason("time_limit")
END_NUMERICAL_FAILURE = _end_reason("numerical_failure")
END_STALLED = _end_reason("stalled")
END_FALLING = _end_reason("falling")

#: Every :class:`EpisodeOptions` field's default, as the core resolves it (``EpisodeOptions::default()`` in
#: ``hsr_sim::options``: the ``accurate`` profile, the ``nominal`` perturbations); the brackets of the
#: :class:`EpisodeOptions` docs state these values. A field left ``None`` takes its profile's or perturbation
#: set's value, which is this one unless ``physics`` or ``perturbations`` is given.
EPISODE_DEFAULTS: dict[str, Any] = dict(_core.episode_defaults())

WalkParams = _core.WalkParams


@dataclass(frozen=True)
class EpisodeOptions:
    """How an episode runs and ends. ``None`` keeps the core's default (given in brackets).

    Attributes:
        physics: Physics profile, a name of :data:`PHYSICS_PROFILES` ["accurate"]; ``dt`` and
            ``solver_iterations``, if given, override its values.
        dt: Physics time step, s [the profile's: 0.001].
        control_period: Control period, s, a multiple of ``dt`` [8 ms, ``_core.CONTROL_PERIOD``].
        solver_iterations: rapier solver iterations per step [the profile's: 1].
        stabilization_iterations: rapier stabilization iterations per step [the profile's].
        servo_solver: ``"motor"`` or ``"implicit"`` [the profile's].
        collisions: ``"all"`` or ``"feet"`` [the profile's].
        perturbations: A named set of :data:`PERTURBATIONS` ["nominal"]: the defaults of the perturbation
            options below (``init_perturbation`` ... ``push_window``), which override it if given.
        friction: Ground friction coefficient [1.0].
        gravity: Gravity, m/s^2 [9.81].
        contact_frequency: Natural frequency of the ground contact's position correction, Hz: rapier's
            softness of a contact with the fixed ground (damping ratio 10), lower is softer [60, rapier's
            default; 5 to 500].
        sensor_noise: Standard deviation of the noise on each sole-force reading, N [0].
        friction_jitter: Relative random change of the friction per episode, from the seed [0].
        init_perturbation: Amplitude of the random change of the oscillator's initial state, from the seed
            [0.01].
        sensor_dropout: Probability that a sole-sensor reading is lost in a tick (reads 0 N), from the seed [0].
        sensor_delay: Delay of the sole-sensor readings, s, a whole number of control periods [0].
        fsr_time_constant: First-order response of the sole sensors, s [0.010; 0: the contact force itself].
        fsr_saturation: Largest sole-sensor reading, N [30; 0: none]. docs/model/robot.md, "Sole sensors",
            says why these defaults.
        roughness: Uneven ground: the height range of a seeded height field, m (0.005 = 5 mm) [0: flat].
        slope_pitch: Ground slope, rad, > 0 uphill along the walking direction +x [0].
        slope_roll: Ground slope, rad, > 0 rising to the robot's left (+y) [0].
        payload: A mass on the torso at its centre of mass, kg [0].
        kp_spread: Each servo's gain kp is scaled by U(1 - s, 1 + s), from the seed [0].
        strength_spread: Each servo's torque limit is scaled by U(1 - s, 1 + s), from the seed [0].
        imu_rate: The torso IMU's sample rate, Hz, a whole number of physics steps per sample [0: once per control
            period].
        gyro_noise: White noise of the IMU's gyro per sample and axis, standard deviation, rad/s [0].
        gyro_bias: Standard deviation of the gyro's constant bias per axis, drawn from the seed, rad/s [0].
        accel_noise: White noise of the IMU's accelerometer per sample and axis, standard deviation, m/s^2 [0].
        accel_bias: Standard deviation of the accelerometer's constant bias per axis, from the seed, m/s^2 [0].
        push_count: Random pushes on the torso, from the seed [0]: each at a time uniform in ``push_window``,
            in a horizontal direction uniform in [0, 360) degrees, of impulse ``push_impulse`` N s
            x U(1 - ``push_impulse_spread``, 1 + ``push_impulse_spread``), for ``push_duration`` s.
        push_impulse: See ``push_count``, N s [0.5].
        push_impulse_spread: See ``push_count`` [0].
        push_duration: See ``push_count``, s [0.1].
        push_window: See ``push_count``, ``(from, to)`` s [(2, 6)].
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
        steps: The episode ends after this many steps [15]; :func:`walk`'s ``steps`` takes precedence.
        max_time: Time limit, s [20]; :func:`walk`'s ``max_time`` takes precedence.
        early_stop: End hopeless episodes early [False]: ``"stalled"`` after ``no_step_time`` s without a
            step [3], ``"falling"`` when the torso tilts beyond ``falling_tilt`` rad and still tips [0.5]; the
            fitness scores each as the full episode it stands for (the optimizer turns this on).
        no_step_time: See ``early_stop``, s [3.0].
        falling_tilt: See ``early_stop``, rad [0.5].
        gyro_balance: The gyro balance pathway beside the sole-force feedback: the gains of ROBOTIS OP3's walking
            module times this [0: off, the paper's controller] (:class:`Controller`'s ``gyro_balance``).
    """

    physics: str | None = None
    dt: float | None = None
    control_period: float | None = None
    solver_iterations: int | None = None
    stabilization_iterations: int | None = None
    servo_solver: str | None = None
    collisions: str | None = None
    perturbations: str | None = None
    friction: float | None = None
    gravity: float | None = None
    contact_frequency: float | None = None
    sensor_noise: float | None = None
    friction_jitter: float | None = None
    init_perturbation: float | None = None
    sensor_dropout: float | None = None
    sensor_delay: float | None = None
    fsr_time_constant: float | None = None
    fsr_saturation: float | None = None
    roughness: float | None = None
    slope_pitch: float | None = None
    slope_roll: float | None = None
    payload: float | None = None
    kp_spread: float | None = None
    strength_spread: float | None = None
    imu_rate: float | None = None
    gyro_noise: float | None = None
    gyro_bias: float | None = None
    accel_noise: float | None = None
    accel_bias: float | None = None
    push_count: int | None = None
    push_impulse: float | None = None
    push_impulse_spread: float | None = None
    push_duration: float | None = None
    push_window: tuple[float, float] | None = None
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
    steps: int | None = None
    max_time: float | None = None
    early_stop: bool | None = None
    no_step_time: float | None = None
    falling_tilt: float | None = None
    gyro_balance: float | None = None

    def __post_init__(self) -> None:
        """Every field is converted and checked by the Rust core now, where it is written: a bad value is an error
        also where :func:`walk`'s own ``steps`` or ``max_time`` would override it.

        Raises:
            ParameterTypeError: A field of the wrong type (named).
            InvalidParameterError: A field out of range or not finite (named, with its value).
        """
        _core.check_episode_options(self.to_dict())

    def to_dict(self) -> dict[str, Any]:
        """The set fields as a dict (the form the Rust core takes); the Rust core checks the values.

        Raises:
            ParameterTypeError: ``pushes`` is not a sequence of ``(time, duration, (fx, fy, fz))``.
        """
        d = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if getattr(self, f.name) is not None}
        if not _is_sequence(self.pushes):
            raise ParameterTypeError(f"pushes: expected a sequence of pushes, got {_describe(self.pushes)}")
        d["pushes"] = [_push(i, p) for i, p in enumerate(self.pushes)]
        return d


def _is_sequence(value: Any) -> bool:
    """A list-like argument: iterable, and neither a str, bytes, a mapping nor a 0-d array."""
    return isinstance(value, Iterable) and not isinstance(value, (str, bytes, dict)) and getattr(value, "ndim", 1) != 0


def _push(i: int, push: Any) -> tuple[float, float, tuple[float, float, float]]:
    """Push ``i`` of ``EpisodeOptions.pushes`` as floats, or an error naming it."""
    try:
        t, duration, force = push
        fx, fy, fz = force
        values = [t, duration, fx, fy, fz]
    except (TypeError, ValueError):
        values = []
    if not values or not all(isinstance(v, numbers.Real) for v in values):
        raise ParameterTypeError(
            f"pushes[{i}]: expected (time s, duration s, (fx, fy, fz) N) of real numbers, got {_describe(push)}"
        )
    try:
        t, duration, fx, fy, fz = (float(v) for v in values)
    except OverflowError:
        raise InvalidParameterError(f"pushes[{i}]: a number too large for a float in {_describe(push)}") from None
    return (t, duration, (fx, fy, fz))


Model = _core.Model


def _model(model: Model | str | os.PathLike[str] | None) -> Model | None:
    """The ``model`` argument: a Model, a URDF path (loaded here; its errors name ``model``) or None."""
    if model is None or isinstance(model, Model):
        return model
    if not isinstance(model, (str, os.PathLike)):
        raise ParameterTypeError(f"model: expected a Model, a URDF path or None, got {_describe(model)}")
    try:
        return Model(model)
    except CpgwalkError as e:
        # The same error, naming this function's argument instead of Model's.
        raise type(e)(f"model: {str(e).removeprefix('urdf: ')}") from None


def _params(params: WalkParams | str, name: str = "params") -> WalkParams:
    """The argument ``name``: walking parameters, or a preset's name."""
    if isinstance(params, WalkParams):
        return params
    if not isinstance(params, str):
        raise ParameterTypeError(f"{name}: expected a WalkParams or a preset name, got {_describe(params)}")
    if params not in PRESETS:
        raise InvalidParameterError(
            f"invalid parameter `{name}` = {params!r}: not a WalkParams nor a preset ({', '.join(PRESETS)})"
        )
    return WalkParams.preset(params)


def _options(
    options: EpisodeOptions | None, steps: int | None, max_time: float | None, overrides: dict[str, Any]
) -> dict[str, Any]:
    if options is not None and not isinstance(options, EpisodeOptions):
        raise ParameterTypeError(f"options: expected an EpisodeOptions or None, got {_describe(options)}")
    try:
        opts = dataclasses.replace(options or EpisodeOptions(), **overrides)
    except TypeError:
        known = [f.name for f in dataclasses.fields(EpisodeOptions)]
        unknown = sorted(set(overrides) - set(known))
        raise ParameterTypeError(f"unknown episode option(s) {unknown}: the options are {known}") from None
    d = opts.to_dict()
    if steps is not None:
        d["steps"] = steps
    if max_time is not None:
        d["max_time"] = max_time
    return d


def walk(
    params: WalkParams | str = "walk",
    *,
    steps: int | None = None,
    max_time: float | None = None,
    seed: int = 0,
    model: Model | str | os.PathLike[str] | None = None,
    options: EpisodeOptions | None = None,
    **overrides: Any,
) -> Rollout:
    """Simulates one walking episode of the CPG controller (in Rust, GIL released).

    Args:
        params: Walking parameters or a preset name.
        steps: The episode ends after this many steps [the paper's 15].
        max_time: Time limit, s [20].
        seed: Seed of every random element (oscillator initial state, noise, friction perturbation).
        model: A :class:`Model`, a URDF path, or ``None`` for the built-in robot.
        options: Episode options; keyword ``overrides`` (any :class:`EpisodeOptions` field) change them.

    Returns:
        The :class:`~cpgwalk.Rollout`; ``end_reason`` is ``"steps"``, ``"fall"``, ``"time_limit"``
        or ``"numerical_failure"``.

    Raises:
        ValueError: a parameter or option out of range (the message names it).
        TypeError: an unknown option or a value of the wrong type.
        ModelError: an invalid model.
    """
    return _core.walk(_params(params), _options(options, steps, max_time, overrides), seed, _model(model))


def _seed(s: Any, name: str = "seed") -> int:
    """The seed argument ``name``: an integer in [0, 2**64) (a float such as 1.5 is refused, not truncated)."""
    if isinstance(s, bool) or not isinstance(s, numbers.Integral) or not 0 <= int(s) < 2**64:
        raise InvalidParameterError(f"invalid parameter `{name}` = {_describe(s)}: must be an integer in [0, 2**64)")
    return int(s)


def walk_many(
    params: Sequence[WalkParams | str],
    seeds: Sequence[int],
    *,
    steps: int | None = None,
    max_time: float | None = None,
    threads: int | None = None,
    model: Model | str | os.PathLike[str] | None = None,
    options: EpisodeOptions | None = None,
    executor: Any = None,
    **overrides: Any,
) -> list[Rollout]:
    """Simulates ``len(params)`` episodes in parallel, episode ``i`` with ``params[i]`` and ``seeds[i]``.

    Results do not depend on ``threads`` (``None`` or 0 = all cores) nor on ``executor`` (where the episodes
    run: ``None`` for threads here, a :class:`concurrent.futures.Executor` or ``"ray"``, see
    :mod:`cpgwalk.parallel`; the rollouts come back pickled). Link poses are not recorded unless
    ``record_links=True`` is passed. Other arguments as :func:`walk`.
    """
    from .parallel import _chunks, evaluator_for, portable_source, walk_chunk

    overrides.setdefault("record_links", False)
    for name, value in (("params", params), ("seeds", seeds)):
        if not _is_sequence(value):
            raise ParameterTypeError(f"{name}: expected a sequence, got {_describe(value)}")
    ps = [_params(p, f"params[{i}]") for i, p in enumerate(params)]
    opts = _options(options, steps, max_time, overrides)
    ss = [_seed(s, f"seeds[{i}]") for i, s in enumerate(seeds)]
    m = _model(model)
    evaluator, close = evaluator_for(executor)
    if evaluator is None:
        return _core.walk_many(ps, opts, ss, threads, m)
    try:
        if not hasattr(evaluator, "map"):
            raise ParameterTypeError(
                "executor: walk_many needs an executor, 'ray' or a cpgwalk.parallel evaluator, got "
                f"{_describe(executor)}"
            )
        if len(ps) != len(ss):
            # The core's own check and message, before anything is sent.
            return _core.walk_many(ps, opts, ss, threads, m)
        source = portable_source(m.source if m is not None else "builtin:hsr9")
        calls = [(source, ps[c], opts, ss[c]) for c in _chunks(len(ps), evaluator.workers)]
        return [r for part in evaluator.map(walk_chunk, calls, source) for r in part]
    finally:
        close()


Simulation = _core.Simulation
Observation = _core.Observation
Replay = _core.Replay
EpisodeJudge = _core.EpisodeJudge
