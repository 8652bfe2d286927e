"""The walking optimization of Park et al. (Sec. 2.4): an optimizer minimising eq. (15) of simulated episodes.

The optimizer is the paper's QEA (native, the default) or any other behind the ask/tell protocol of
:mod:`cpgwalk.optimizers`: ``"cmaes"`` (CMA-ES), ``"ga"`` (pymoo's GA), ``"random"`` (random search), or an
object with ``ask()`` and ``tell(x, fitness)``. :func:`optimize` runs the whole optimization in Rust with the
GIL released except for the optimizer's calls: each generation's episodes are simulated in parallel (one world
per episode), and the result is bit-identical whatever the thread count, for every optimizer.
A candidate's fitness is eq. (15), ``f = kx T1/d + ky sum|Perr| + BP`` (``cpg_core::fitness``: a fall costs
``BP (1 + missing steps / steps)``, no progress caps the speed term at ``kx / 0.01 m/s``, and an episode that
blows up numerically or cannot be simulated scores ``kx / 0.01 + ky sum|Perr| + 2 BP``), averaged over
``episodes_per_candidate`` episodes on seeds ``seed, seed + 1, ...`` (the same for every candidate).

Multi-fidelity (the default): the search simulates on the ``fast`` physics profile with early ends of hopeless
episodes (``stalled``, ``falling``: scored as the full episodes they stand for), and the ``rescore_top`` best
distinct candidates are then re-scored on the ``accurate`` profile with full episodes; the result is the best of
them by that score, and both fitnesses are reported (docs/guide/optimize.md, "Optimizing the walk").

Units: AX, AY, AZ, Zc in centimetres (names, bounds, vectors), the rest as in :class:`~cpgwalk.sim.WalkParams`.

Example:
    >>> import cpgwalk
    >>> r = cpgwalk.optimize(generations=2, population=4, steps=2, max_time=2.0)  # doctest: +SKIP
    >>> r.save("best.json")  # replay: cpgwalk walk --params best.json  # doctest: +SKIP
"""

from __future__ import annotations

import numbers
import os
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from . import optimizers as _optimizers
from ._core import GenerationRecord, OptimizeResult
from .exceptions import InvalidParameterError, ParameterTypeError, _describe
from .parallel import evaluator_for
from .sim import PHYSICS_PROFILES, EpisodeOptions, Model, WalkParams, _model, _options, _params

__all__ = [
    "DEFAULT_BOUNDS",
    "DEFAULT_NAMES",
    "PARAM_NAMES",
    "GenerationRecord",
    "OptimizeResult",
    "optimize",
    "walking_objective",
]

_DEFAULTS = _core.optimize_defaults()
#: Every optimizable :class:`~cpgwalk.sim.WalkParams` field.
PARAM_NAMES: tuple[str, ...] = tuple(_DEFAULTS["names"])
#: The paper's eight, optimized by default: AX, AY, AZ, Zc, A_tau, k1, k2, k3.
DEFAULT_NAMES: tuple[str, ...] = tuple(_DEFAULTS["default"])
#: Default ``(lo, hi)`` per name: cm for ax, ay, az, zc (AX 1-6, AY 1-8, AZ 0.5-2, Zc 19-21 cm); A_tau 1-3;
#: k1, k2 in [-0.5, 0.5] and k3 in [-1, 0.5] per unit body weight (both signs); beta 1-4, u0 0.5-2. They
#: bracket the ``walk`` preset and the random search that found it (``crates/hsr_sim/src/optimize/space.rs``).
DEFAULT_BOUNDS: dict[str, tuple[float, float]] = {
    n: (float(lo), float(hi)) for n, (lo, hi) in _DEFAULTS["bounds"].items()
}


#: The optimizer's search profile and re-scoring profile unless told otherwise.
SEARCH_PHYSICS = "fast"
RESCORE_PHYSICS = "accurate"


def _episode_options(
    options: EpisodeOptions | None,
    steps: int | None,
    max_time: float | None,
    physics: str | None = None,
    early_stop: bool | None = None,
) -> dict[str, Any]:
    """The search's episode options: ``options`` with ``steps``/``max_time``; the physics profile is
    ``physics``, else ``options.physics``, else :data:`SEARCH_PHYSICS`; early ends likewise (default on)."""
    d = _options(options, steps, max_time, {})
    o = options or EpisodeOptions()
    d["physics"] = next(p for p in (physics, o.physics, SEARCH_PHYSICS) if p is not None)
    d["early_stop"] = next(v for v in (early_stop, o.early_stop, True) if v is not None)
    return d


#: The episode options a physics profile sets.
_PROFILE_KEYS = ("dt", "solver_iterations", "stabilization_iterations", "servo_solver", "collisions")


def _rescore_options(search: dict[str, Any], physics: str) -> dict[str, Any]:
    """The re-scoring's episode options: the search's, on the ``physics`` profile's own step and iterations,
    with full-length episodes."""
    if not isinstance(physics, str) or physics not in PHYSICS_PROFILES:
        raise InvalidParameterError(
            f"invalid parameter `rescore_physics` = {_describe(physics)}: one of {', '.join(PHYSICS_PROFILES)}"
        )
    d = {k: v for k, v in search.items() if k not in (*_PROFILE_KEYS, "no_step_time", "falling_tilt")}
    d["physics"] = physics
    d["early_stop"] = False
    return d


def _bounds_arg(bounds: Mapping[str, tuple[float, float]] | None) -> list[tuple[str, tuple[float, float]]] | None:
    if bounds is None:
        return None
    if not isinstance(bounds, Mapping):
        raise ParameterTypeError(f"bounds: expected a dict name -> (lo, hi), got {_describe(bounds)}")
    out = []
    for name, pair in bounds.items():
        if not isinstance(name, str):
            raise ParameterTypeError(f"bounds: expected parameter names as keys, got {_describe(name)}")
        try:
            lo, hi = pair
        except (TypeError, ValueError):
            raise InvalidParameterError(
                f"invalid parameter `bounds[{name}]` = {_describe(pair)}: must be a pair (lo, hi)"
            ) from None
        if not all(isinstance(v, numbers.Real) for v in (lo, hi)):
            raise ParameterTypeError(f"bounds[{name}]: expected a pair (lo, hi) of real numbers, got {_describe(pair)}")
        try:
            out.append((name, (float(lo), float(hi))))
        except OverflowError:
            raise InvalidParameterError(f"invalid parameter `bounds[{name}]` = {_describe(pair)}: too large") from None
    return out


def _names_arg(names: Sequence[str] | str | None) -> Sequence[str] | None:
    """``names`` as the core takes them: a comma-separated str split; anything else as given (the core refuses
    what is not a sequence of str, naming ``names``)."""
    if isinstance(names, str):
        return [n for n in names.split(",") if n.strip()]
    return names


def optimize(
    *,
    kx: float | None = None,
    ky: float | None = None,
    fall_penalty: float | None = None,
    generations: int | None = None,
    population: int | None = None,
    threads: int | None = None,
    seed: int = 0,
    params: WalkParams | str | None = None,
    names: Sequence[str] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    episodes_per_candidate: int | None = None,
    steps: int | None = None,
    max_time: float | None = None,
    physics: str | None = None,
    early_stop: bool | None = None,
    rescore_top: int = 3,
    rescore_physics: str = RESCORE_PHYSICS,
    reevaluate: int = 0,
    checkpoint: str | os.PathLike[str] | None = None,
    resume: str | os.PathLike[str] | None = None,
    bits: int | None = None,
    qea_options: Mapping[str, Any] | None = None,
    progress: Callable[[GenerationRecord], Any] | None = None,
    options: EpisodeOptions | None = None,
    model: Model | str | os.PathLike[str] | None = None,
    seed_schedule: str = "run",
    executor: Any = None,
    optimizer: str | Any = "qea",
    optimizer_options: Mapping[str, Any] | None = None,
    target: float | None = None,
    max_evaluations: int | None = None,
    validate: str | None = None,
    rescore_episodes: int | None = None,
) -> OptimizeResult:
    """Optimizes the CPG's walking parameters with the QEA (or another optimizer) on eq. (15) of simulated
    episodes.

    Args:
        kx: Weight of the inverse speed T1/d, s/m [the paper's 500].
        ky: Weight of the summed lateral error, per m [100; the paper: 100 or 200].
        fall_penalty: BP [1e5].
        generations: Generations, counting the initial population (``generations * population`` candidates) [50].
        population: Population size [the QEA: 20; CMA-ES: 4 + 3 ln D, 10 for the paper's eight; GA: 20; random: 20].
        threads: Worker threads simulating the population; ``None`` = one per core. Results do not depend on it.
        seed: Run seed: the QEA's draws and the episode seeds ``seed + 0 .. seed + K - 1``.
        params: Base parameters (a :class:`~cpgwalk.sim.WalkParams` or a preset name; default ``"walk"``):
            they supply every field that is not optimized.
        names: The optimized fields (case-insensitive: ``"AX"`` or ``"ax"``), default :data:`DEFAULT_NAMES`.
        bounds: ``name -> (lo, hi)`` overriding :data:`DEFAULT_BOUNDS` (cm for ax, ay, az, zc).
        episodes_per_candidate: Episodes K per candidate (1..=100000), averaged (so a lucky episode does not
            lock in) [1].
        steps: An episode ends after this many steps [the paper's 15]; also the fall penalty's scale.
        max_time: Time limit of an episode, s; ``None`` is the core's 20 s.
        physics: The search's physics profile (:data:`~cpgwalk.sim.PHYSICS_PROFILES`); ``None`` takes
            ``options.physics``, else ``"fast"``.
        early_stop: End hopeless episodes early in the search (``stalled``, ``falling``; scored as the full
            episodes they stand for); ``None`` takes ``options.early_stop``, else on.
        rescore_top: Re-score this many of the search's best distinct candidates on ``rescore_physics`` with
            full episodes (same seeds) and return the best of them by that score; 0 turns re-scoring off.
        rescore_episodes: Episodes per re-scored (and validated) candidate, on seeds ``seed + 0 .. n - 1``; ``None``:
            the search's ``episodes_per_candidate`` seeds. More episodes make the choice among the top candidates
            hold on new ones.
        rescore_physics: The re-scoring's physics profile (default ``"accurate"``, what ``cpgwalk walk``
            replays).
        reevaluate: Re-evaluate the result on this many fresh episodes after the run (seeds
            ``seed + 2**32 + 0 ..``, never trained on), on ``rescore_physics`` with full episodes and the
            search's perturbations: ``reevaluation_fun``, ``reevaluation_fall_rate`` and the episodes are
            reported beside the training fitness, and in ``best.json``; 0 turns it off.
        checkpoint: Write the whole state here after every generation.
        resume: Continue from a checkpoint written by a run with the same arguments (the set-up is checked);
            the result equals that of the uninterrupted run. ``generations`` may be raised to extend a run.
        bits: Bits per parameter of the QEA's binary encoding [16] (the QEA only).
        qea_options: Further QEA options (the QEA only): ``delta``, ``local_group``, ``local_period``,
            ``global_period``, ``h_epsilon``, ``gray`` (see :class:`~cpgwalk.qea.QEA`); ``target`` and
            ``max_evaluations`` are also accepted here (or as arguments, not both).
        progress: Called from Python after every generation with a :class:`GenerationRecord`; an exception
            it raises stops the run (the checkpoint is written) and propagates.
        options: Episode options (noise, pushes, ``dt``, ...); ``steps``/``max_time``/``physics``/``early_stop``
            take precedence.
        model: A :class:`~cpgwalk.sim.Model`, a URDF path, or ``None`` for the built-in robot.
        seed_schedule: Which seeds a generation's candidates share (common random numbers within a
            generation either way): ``"run"``, the same ``seed + 0 .. K - 1`` in every generation (a fitness is
            a pure function of the candidate); ``"generation"``, fresh seeds ``seed + g K + 0 .. K - 1`` in
            generation g, so the search cannot fit one set of perturbation draws (re-scoring and the result's
            episodes use generation 0's). Recorded in ``settings["seed_schedule"]``.
        executor: Where the episodes run (:mod:`cpgwalk.parallel`): ``None`` for Rust threads here, a
            :class:`concurrent.futures.Executor`, ``"ray"`` / ``"ray:ADDRESS"`` or a
            :class:`~cpgwalk.parallel.RayEvaluator`. The result is the same, bit for bit, on every backend.
        optimizer: ``"qea"`` (the paper's, native), ``"cmaes"``, ``"ga"`` or ``"random"``
            (:data:`cpgwalk.optimizers.NAMES`), or an object with ``ask()`` and ``tell(x, fitness)`` (the protocol
            of :mod:`cpgwalk.optimizers`; it must pickle for checkpoints). Recorded in ``settings["optimizer"]``.
        optimizer_options: The named optimizer's own options (e.g. ``{"sigma0": 0.2}`` for CMA-ES; see
            :mod:`cpgwalk.optimizers`); not for the QEA (``qea_options``) or an object.
        target: Stop once the best fitness is <= target.
        max_evaluations: Candidate budget: a generation runs only if its whole population fits
            (``max_evaluations * episodes_per_candidate`` episodes at most).
        validate: ``"mujoco"``: the ``rescore_top`` re-scored candidates are also simulated in MuJoCo on the same
            options and seeds (:mod:`cpgwalk.mujoco.validate`, the ``mujoco`` extra), and the result is the one
            whose worse engine scores best, so the choice does not rest on rapier's contact model alone
            (``RescoredCandidate.validation_fun``; ``best.json["validation"]``). ``"mujoco-search"``: that, and
            every search episode simulated in both engines and scored by the worse
            (:func:`cpgwalk.mujoco.validate.worse_of_engines`; MuJoCo's episodes run one by one, here, so
            ``executor`` must be ``None``). ``None``: rapier only.

    Returns:
        The :class:`OptimizeResult`. Ctrl-C stops the run cleanly between generations and returns the best so
        far with ``stop_reason == "stopped"`` (a generation takes ``population * K`` episodes of up to ``max_time``).

    Raises:
        ValueError: An invalid argument (named in the message): unknown name, ``lo >= hi``, NaN bounds, zero
            population, a bound the robot cannot use (e.g. Zc beyond the leg's reach), a checkpoint of another
            set-up or optimizer, an unknown optimizer name, options of another optimizer (``bits`` or
            ``qea_options`` with CMA-ES).
        TypeError: An unknown ``qea_options`` / ``optimizer_options`` key or episode option, an optimizer object
            without ``ask``/``tell``.
        FileNotFoundError: ``resume`` does not exist.
    """
    chosen = _optimizer(optimizer, optimizer_options, population)
    validator = _validator(validate, rescore_top)
    if validate == "mujoco-search":
        if executor is not None:
            raise InvalidParameterError(
                f"invalid parameter `executor` = {_describe(executor)}: validate='mujoco-search' simulates the "
                "search's episodes in both engines here (give executor=None)"
            )
        from .mujoco.validate import worse_of_engines

        executor = worse_of_engines
    search = _episode_options(options, steps, max_time, physics, early_stop)
    # Made whether or not they are used (the core reads them for rescore_top > 0 or reevaluate > 0, and refuses
    # counts that are not ints, naming them).
    rescore = _rescore_options(search, rescore_physics)
    fresh = _rescore_options(search, rescore_physics)
    evaluator, close = evaluator_for(executor)
    try:
        return _core.optimize_walk(
            None if params is None else _params(params),
            search,
            names=_names_arg(names),
            bounds=_bounds_arg(bounds),
            kx=kx,
            ky=ky,
            fall_penalty=fall_penalty,
            episodes_per_candidate=episodes_per_candidate,
            generations=generations,
            population=population if chosen is None else None,
            bits=bits,
            seed=seed,
            threads=threads,
            qea_options=dict(qea_options) if isinstance(qea_options, Mapping) else qea_options,
            checkpoint=checkpoint,
            resume=resume,
            progress=progress,
            model=_model(model),
            rescore_top=rescore_top,
            rescore_options=rescore,
            reevaluate=reevaluate,
            reevaluate_options=fresh,
            seed_schedule=seed_schedule,
            evaluator=evaluator,
            optimizer=chosen,
            target=target,
            max_evaluations=max_evaluations,
            validator=validator,
            validator_name=None if validator is None else validate,
            rescore_episodes=rescore_episodes,
        )
    finally:
        close()


#: How an optimization can be validated in a second engine (``optimize(validate=...)``): its re-scored candidates
#: in MuJoCo, or also every search episode.
VALIDATORS = ("mujoco", "mujoco-search")


def _validator(validate: str | None, rescore_top: int) -> Any:
    """The evaluator of the validating engine ``validate`` (None: none), checked before any episode runs."""
    if validate is None:
        return None
    if validate not in VALIDATORS:
        raise InvalidParameterError(
            f"invalid parameter `validate` = {_describe(validate)}: one of {', '.join(VALIDATORS)} (or None)"
        )
    if not (isinstance(rescore_top, int) and rescore_top > 0):
        raise InvalidParameterError(
            f"invalid parameter `validate` = {validate!r}: it validates the re-scored candidates, so rescore_top "
            f"must be >= 1 (got {_describe(rescore_top)})"
        )
    from .mujoco.model import import_mujoco
    from .mujoco.validate import score_episodes

    import_mujoco()  # MujocoMissingError with the pip command, now rather than after the search
    return score_episodes


def _optimizer(optimizer: Any, options: Mapping[str, Any] | None, population: int | None) -> Any:
    """The ask/tell object the core runs: ``None`` for the native QEA, a built-in made by name, or the caller's
    object (checked for ``ask``/``tell``); options that belong to another optimizer are refused by name."""
    if isinstance(optimizer, str):
        if optimizer == "qea":
            if options is not None:
                raise InvalidParameterError(
                    f"invalid parameter `optimizer_options` = {_describe(options)}: not for the QEA "
                    "(give its options as qea_options and bits)"
                )
            return None
        return _optimizers.make(optimizer, population=population, options=options)
    for name, value in (("optimizer_options", options), ("population", population)):
        if value is not None:
            raise InvalidParameterError(
                f"invalid parameter `{name}` = {_describe(value)}: only for an optimizer given by name "
                f"(configure {_describe(optimizer)} itself)"
            )
    return _optimizers.check_ask_tell(optimizer)


def walking_objective(
    x: ArrayLike,
    *,
    params: WalkParams | str | None = None,
    names: Sequence[str] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    kx: float | None = None,
    ky: float | None = None,
    fall_penalty: float | None = None,
    episodes_per_candidate: int | None = None,
    steps: int | None = None,
    max_time: float | None = None,
    physics: str | None = None,
    early_stop: bool | None = None,
    seed: int = 0,
    threads: int | None = None,
    options: EpisodeOptions | None = None,
    model: Model | str | os.PathLike[str] | None = None,
    executor: Any = None,
) -> NDArray[np.float64]:
    """Eq. (15) of each row of ``x``, simulated in parallel in Rust: the objective :func:`optimize` minimises.

    The same code path as the optimization (for other optimizers, e.g. CMA-ES, and for checks): row ``i`` is
    a candidate vector over ``names`` (cm for ax, ay, az, zc), scored on the episodes seeded
    ``seed .. seed + K - 1``, with the search's physics and early ends (``physics="accurate",
    early_stop=False`` scores full episodes on the accurate profile). Arguments as :func:`optimize`.

    Args:
        x: Candidates, shape (n, D), each row inside ``bounds``.
        executor: Where the episodes run, as for :func:`optimize`.

    Returns:
        Fitness per row, shape (n,) (lower is better; always finite).

    Raises:
        ValueError: Wrong shape, a value outside the bounds or not finite (naming the row and name), or an
            invalid argument as in :func:`optimize`.
    """
    evaluator, close = evaluator_for(executor)
    try:
        return _core.walking_objective(
            x,
            None if params is None else _params(params),
            _episode_options(options, steps, max_time, physics, early_stop),
            names=_names_arg(names),
            bounds=_bounds_arg(bounds),
            kx=kx,
            ky=ky,
            fall_penalty=fall_penalty,
            episodes_per_candidate=episodes_per_candidate,
            seed=seed,
            threads=threads,
            model=_model(model),
            evaluator=evaluator,
        )
    finally:
        close()
