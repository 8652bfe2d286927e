"""The walking optimization of Park et al. (Sec. 2.4): the QEA minimising eq. (15) of simulated episodes.

:func:`optimize` runs the whole optimization in Rust with the GIL released: each generation's episodes are
simulated in parallel (one world per episode), and the result is bit-identical whatever the thread count.
A candidate's fitness is eq. (15), ``f = kx T1/d + ky sum|Perr| + BP`` (``cpg_core::fitness``: a fall costs
``BP (1 + missing steps / steps)``, no progress caps the speed term at ``kx / 0.01 m/s``, and an episode that
blows up numerically or cannot be simulated scores ``kx / 0.01 + ky sum|Perr| + 2 BP``), averaged over
``episodes_per_candidate`` episodes on seeds ``seed, seed + 1, ...`` (the same for every candidate).

Multi-fidelity (the default): the search simulates on the ``fast`` physics profile with early ends of hopeless
episodes (``stalled``, ``falling``: scored as the full episodes they stand for), and the ``rescore_top`` best
distinct candidates are then re-scored on the ``accurate`` profile with full episodes; the result is the best of
them by that score, and both fitnesses are reported (README "Optimizing the walk").

Units: AX, AY, AZ, Zc in centimetres (names, bounds, vectors), the rest as in :class:`~cpgwalk.sim.WalkParams`.

Example:
    >>> import cpgwalk
    >>> r = cpgwalk.optimize(generations=2, population=4, steps=2, max_time=2.0)  # doctest: +SKIP
    >>> r.save("best.json")  # replay: cpgwalk walk --params best.json  # doctest: +SKIP
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from .sim import EpisodeOptions, Model, WalkParams, _model, _params

__all__ = [
    "DEFAULT_BOUNDS",
    "DEFAULT_NAMES",
    "PARAM_NAMES",
    "GenerationProgress",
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


class GenerationProgress(NamedTuple):
    """What the ``progress`` callback of :func:`optimize` receives after each generation."""

    generation: int
    """Generation index (0 = the initial population)."""
    best: float
    """Best fitness so far."""
    mean: float
    """Mean fitness of this generation."""
    worst: float
    """Worst fitness of this generation."""
    evaluations: int
    """Candidates evaluated so far."""
    wall_time: float
    """Wall time since the optimization started, s (summed over resumed runs)."""


@dataclass(frozen=True)
class OptimizeResult:
    """The outcome of :func:`optimize`.

    Attributes:
        params: The best candidate's walking parameters.
        fitness: Its fitness (eq. 15, mean over its episodes; lower is better).
        metrics: Its episode metrics (the keys of ``Rollout.metrics``; the mean over the episodes when
            ``episodes_per_candidate > 1``), plus ``end_reason`` (of the episode, or ``"reason:count,..."``).
        history: Per-generation arrays: ``generation``, ``best``, ``mean``, ``worst``, ``evaluations``,
            ``wall_time`` (s).
        names: The optimized names, in the order of ``x``.
        x: The best vector (cm for ax, ay, az, zc).
        stopped: Why the run ended: ``"generations"``, ``"evaluations"``, ``"target"`` or ``"stopped"``
            (Ctrl-C).
        episodes: The best candidate's episodes: ``seed``, ``fitness``, ``end_reason``, ``metrics``, ``error``.
        bounds: ``(lo, hi)`` per name, as optimized.
        resolution: Resolution floor of the encoding per name, (hi - lo) / (2**bits - 1).
        seed: The run seed.
        settings: Everything else that defines the run (kx, ky, fall_penalty, steps, episode options, ...).
        rescored: With re-scoring: one dict per re-scored candidate, best search fitness first: ``x``,
            ``search_fitness``, ``fitness`` (on the re-scoring profile), ``metrics``, ``episodes``. The result is
            the candidate with the best re-scored fitness; ``fitness``/``metrics``/``episodes`` above are its
            search-profile values, :attr:`rescore_fitness`/:attr:`rescore_metrics` its re-scored ones.
        search_stats: What the search simulated in this call: ``episodes``, ``simulated_s``, ``full_length_s``
            (the same episodes without early ends, a stalled one counted to its time limit), ``saved_share``
            (1 - simulated / full length) and ``ends`` (end reason -> episodes).
    """

    params: WalkParams
    fitness: float
    metrics: dict[str, Any]
    history: dict[str, NDArray[Any]]
    names: tuple[str, ...]
    x: NDArray[np.float64]
    stopped: str
    episodes: list[dict[str, Any]] = field(default_factory=list)
    bounds: dict[str, tuple[float, float]] = field(default_factory=dict)
    resolution: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    seed: int = 0
    settings: dict[str, Any] = field(default_factory=dict)
    rescored: list[dict[str, Any]] = field(default_factory=list)
    search_stats: dict[str, Any] = field(default_factory=dict)

    def _rescored_self(self) -> dict[str, Any] | None:
        return next((c for c in self.rescored if np.array_equal(c["x"], self.x)), None)

    @property
    def rescore_fitness(self) -> float | None:
        """The result's fitness on the re-scoring profile (``None`` without re-scoring)."""
        c = self._rescored_self()
        return None if c is None else float(c["fitness"])

    @property
    def rescore_metrics(self) -> dict[str, Any] | None:
        """The result's episode metrics on the re-scoring profile (``None`` without re-scoring)."""
        c = self._rescored_self()
        return None if c is None else dict(c["metrics"])

    @property
    def generations(self) -> int:
        """Generations evaluated (including generation 0)."""
        return len(self.history["generation"])

    @property
    def evaluations(self) -> int:
        """Candidates evaluated."""
        ev = self.history["evaluations"]
        return int(ev[-1]) if len(ev) else 0

    def to_dict(self) -> dict[str, Any]:
        """What :meth:`save` writes (``best.json``): ``params``, ``fitness``, ``metrics``, ``names``, ``seed``,
        ``kx``, ``ky`` and the rest of the set-up; non-finite numbers become ``null``."""
        d: dict[str, Any] = {
            "params": self.params.to_dict(),
            "fitness": self.fitness,
            "metrics": self.metrics,
            "names": list(self.names),
            "seed": self.seed,
            "kx": self.settings.get("kx"),
            "ky": self.settings.get("ky"),
            "x": [float(v) for v in self.x],
            "bounds": {k: list(v) for k, v in self.bounds.items()},
            "stopped": self.stopped,
            "generations": self.generations,
            "evaluations": self.evaluations,
            "episodes": self.episodes,
            "settings": {k: v for k, v in self.settings.items() if k not in ("kx", "ky")},
            "search_stats": self.search_stats,
        }
        if self.rescored:
            d["rescore"] = {
                "physics": self.settings.get("rescore_physics"),
                "fitness": self.rescore_fitness,
                "metrics": self.rescore_metrics,
                "episodes": (self._rescored_self() or {}).get("episodes", []),
                "candidates": [
                    {"x": [float(v) for v in c["x"]], "search_fitness": c["search_fitness"], "fitness": c["fitness"]}
                    for c in self.rescored
                ],
            }
        return _jsonable(d)

    def to_json(self, indent: int | None = 2) -> str:
        """:meth:`to_dict` as JSON text."""
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Writes :meth:`to_json` to ``path`` (``cpgwalk walk --params PATH`` replays the best gait)."""
        p = Path(path)
        p.write_text(self.to_json() + "\n", encoding="utf-8")
        return p


#: The optimizer's search profile and re-scoring profile unless told otherwise.
SEARCH_PHYSICS = "fast"
RESCORE_PHYSICS = "accurate"


def _episode_options(
    options: EpisodeOptions | None,
    steps: int,
    max_time: float | None,
    physics: str | None = None,
    early_stop: bool | None = None,
) -> dict[str, Any]:
    """The search's episode options: ``options`` with ``steps``/``max_time``; the physics profile is
    ``physics``, else ``options.physics``, else :data:`SEARCH_PHYSICS`; early ends likewise (default on)."""
    o = options or EpisodeOptions()
    d = o.to_dict()
    d["steps"] = steps
    if max_time is not None:
        d["max_time"] = max_time
    d["physics"] = physics or o.physics or SEARCH_PHYSICS
    d["early_stop"] = next(v for v in (early_stop, o.early_stop, True) if v is not None)
    return d


def _rescore_options(search: dict[str, Any], physics: str) -> dict[str, Any]:
    """The re-scoring's episode options: the search's, on the ``physics`` profile's own step and iterations,
    with full-length episodes."""
    d = {k: v for k, v in search.items() if k not in ("dt", "solver_iterations", "no_step_time", "falling_tilt")}
    d["physics"] = physics
    d["early_stop"] = False
    return d


def _bounds_arg(bounds: Mapping[str, tuple[float, float]] | None) -> list[tuple[str, tuple[float, float]]] | None:
    if bounds is None:
        return None
    if not isinstance(bounds, Mapping):
        raise TypeError(f"`bounds` must be a dict name -> (lo, hi), got {type(bounds).__name__}")
    out = []
    for name, pair in bounds.items():
        try:
            lo, hi = pair
        except (TypeError, ValueError):
            raise ValueError(f"invalid parameter `bounds[{name}]` = {pair!r}: must be a pair (lo, hi)") from None
        out.append((str(name), (float(lo), float(hi))))
    return out


def _names_arg(names: Sequence[str] | str | None) -> list[str] | None:
    if names is None:
        return None
    if isinstance(names, str):
        names = [n for n in names.split(",") if n.strip()]
    return [str(n) for n in names]


def _mean_metrics(episodes: list[dict[str, Any]]) -> dict[str, Any]:
    if len(episodes) == 1:
        m = dict(episodes[0]["metrics"])
        m["end_reason"] = episodes[0]["end_reason"]
        return m
    keys = episodes[0]["metrics"].keys()
    m = {k: float(np.mean([e["metrics"][k] for e in episodes])) for k in keys}
    reasons = [e["end_reason"] for e in episodes]
    m["end_reason"] = ",".join(f"{r}:{reasons.count(r)}" for r in sorted(set(reasons)))
    return m


def optimize(
    *,
    kx: float = 500.0,
    ky: float = 100.0,
    fall_penalty: float | None = None,
    generations: int = 50,
    population: int = 20,
    threads: int | None = None,
    seed: int = 0,
    params: WalkParams | str | None = None,
    names: Sequence[str] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    episodes_per_candidate: int = 1,
    steps: int = 15,
    max_time: float | None = None,
    physics: str | None = None,
    early_stop: bool | None = None,
    rescore_top: int = 3,
    rescore_physics: str = RESCORE_PHYSICS,
    checkpoint: str | os.PathLike[str] | None = None,
    resume: str | os.PathLike[str] | None = None,
    bits: int = 16,
    qea_options: Mapping[str, Any] | None = None,
    progress: Callable[[GenerationProgress], Any] | None = None,
    options: EpisodeOptions | None = None,
    model: Model | str | os.PathLike[str] | None = None,
) -> OptimizeResult:
    """Optimizes the CPG's walking parameters with the QEA on eq. (15) of simulated episodes.

    Args:
        kx: Weight of the inverse speed T1/d, s/m (the paper: 500).
        ky: Weight of the summed lateral error, per m (the paper: 100 or 200).
        fall_penalty: BP; ``None`` is the core's default 1e5.
        generations: Generations, counting the initial population (``generations * population`` candidates).
        population: QEA population size.
        threads: Worker threads simulating the population; ``None`` = one per core. Results do not depend on it.
        seed: Run seed: the QEA's draws and the episode seeds ``seed + 0 .. seed + K - 1``.
        params: Base parameters (a :class:`~cpgwalk.sim.WalkParams` or a preset name; default ``"walk"``):
            they supply every field that is not optimized.
        names: The optimized fields (case-insensitive: ``"AX"`` or ``"ax"``), default :data:`DEFAULT_NAMES`.
        bounds: ``name -> (lo, hi)`` overriding :data:`DEFAULT_BOUNDS` (cm for ax, ay, az, zc).
        episodes_per_candidate: Episodes K per candidate, averaged (so a lucky episode does not lock in).
        steps: An episode ends after this many steps (the paper's 15); also the fall penalty's scale.
        max_time: Time limit of an episode, s; ``None`` is the core's 20 s.
        physics: The search's physics profile (:data:`~cpgwalk.sim.PHYSICS_PROFILES`); ``None`` takes
            ``options.physics``, else ``"fast"``.
        early_stop: End hopeless episodes early in the search (``stalled``, ``falling``; scored as the full
            episodes they stand for); ``None`` takes ``options.early_stop``, else on.
        rescore_top: Re-score this many of the search's best distinct candidates on ``rescore_physics`` with
            full episodes (same seeds) and return the best of them by that score; 0 turns re-scoring off.
        rescore_physics: The re-scoring's physics profile (default ``"accurate"``, what ``cpgwalk walk``
            replays).
        checkpoint: Write the whole state here after every generation.
        resume: Continue from a checkpoint written by a run with the same arguments (the set-up is checked);
            the result equals that of the uninterrupted run. ``generations`` may be raised to extend a run.
        bits: Bits per parameter of the QEA's binary encoding.
        qea_options: Further QEA options: ``delta``, ``local_group``, ``local_period``, ``global_period``,
            ``h_epsilon``, ``gray`` (see :class:`~cpgwalk.qea.QEA`), ``target``, ``max_evaluations``.
        progress: Called from Python after every generation with a :class:`GenerationProgress`; an exception
            it raises stops the run (the checkpoint is written) and propagates.
        options: Episode options (noise, pushes, ``dt``, ...); ``steps``/``max_time``/``physics``/``early_stop``
            take precedence.
        model: A :class:`~cpgwalk.sim.Model`, a URDF path, or ``None`` for the built-in robot.

    Returns:
        The :class:`OptimizeResult`. Ctrl-C stops the run cleanly between generations and returns the best so
        far with ``stopped == "stopped"`` (a generation takes ``population * K`` episodes of up to ``max_time``).

    Raises:
        ValueError: An invalid argument (named in the message): unknown name, ``lo >= hi``, NaN bounds, zero
            population, a bound the robot cannot use (e.g. Zc beyond the leg's reach), a checkpoint of another
            set-up.
        TypeError: An unknown ``qea_options`` key or episode option.
        FileNotFoundError: ``resume`` does not exist.
    """
    base = _params("walk" if params is None else params)
    callback = None
    if progress is not None:
        user = progress

        def callback(record: dict[str, Any]) -> None:
            user(GenerationProgress(**record))

    search = _episode_options(options, steps, max_time, physics, early_stop)
    rescore = _rescore_options(search, rescore_physics) if rescore_top else None
    raw = _core.optimize_walk(
        base.to_dict(),
        search,
        names=_names_arg(names),
        bounds=_bounds_arg(bounds),
        kx=kx,
        ky=ky,
        fall_penalty=fall_penalty,
        episodes_per_candidate=episodes_per_candidate,
        generations=generations,
        population=population,
        bits=bits,
        seed=seed,
        threads=threads,
        qea_options=None if qea_options is None else dict(qea_options),
        checkpoint=None if checkpoint is None else os.fspath(checkpoint),
        resume=None if resume is None else os.fspath(resume),
        progress=callback,
        model=_model(model),
        rescore_top=rescore_top,
        rescore_options=rescore,
    )
    names_out = tuple(raw["names"])
    settings = {
        "kx": kx,
        "ky": ky,
        "fall_penalty": 1e5 if fall_penalty is None else fall_penalty,
        "steps": steps,
        "max_time": max_time,
        "episodes_per_candidate": episodes_per_candidate,
        "episode_seeds": list(raw["episode_seeds"]),
        "population": population,
        "generations_requested": generations,
        "bits": bits,
        "qea_options": dict(qea_options or {}),
        "episode_options": search,
        "physics": search["physics"],
        "early_stop": search["early_stop"],
        "rescore_top": rescore_top,
        "rescore_physics": rescore_physics if rescore_top else None,
        "rescore_options": rescore,
        "base": base.to_dict(),
        "model": _model_source(model),
    }
    return OptimizeResult(
        # The base with the best vector's values, in the units the core decoded them in (cm for lengths):
        # converting them again gives the optimized episode's parameters bit for bit (replays exactly).
        params=base.replace(**{n: float(v) for n, v in zip(names_out, raw["x"], strict=True)}),
        fitness=float(raw["fitness"]),
        metrics=_mean_metrics(raw["episodes"]),
        history=dict(raw["history"]),
        names=names_out,
        x=raw["x"],
        stopped=str(raw["stopped"]),
        episodes=[dict(e) for e in raw["episodes"]],
        bounds={n: (float(lo), float(hi)) for n, (lo, hi) in zip(names_out, raw["bounds"], strict=True)},
        resolution=raw["resolution"],
        seed=seed,
        settings=settings,
        rescored=[
            {
                "x": c["x"],
                "search_fitness": float(c["search_fitness"]),
                "fitness": float(c["fitness"]),
                "metrics": _mean_metrics(c["episodes"]),
                "episodes": [dict(e) for e in c["episodes"]],
            }
            for c in raw["rescored"]
        ],
        search_stats={**raw["search_stats"], "ends": dict(raw["search_stats"]["ends"])},
    )


def _model_source(model: Model | str | os.PathLike[str] | None) -> str:
    """Where the model came from, for the record (``builtin:hsr9`` for the built-in robot)."""
    if model is None:
        return "builtin:hsr9"
    if isinstance(model, Model):
        return model.source
    return os.fspath(model)


def walking_objective(
    x: ArrayLike,
    *,
    params: WalkParams | str | None = None,
    names: Sequence[str] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    kx: float = 500.0,
    ky: float = 100.0,
    fall_penalty: float | None = None,
    episodes_per_candidate: int = 1,
    steps: int = 15,
    max_time: float | None = None,
    physics: str | None = None,
    early_stop: bool | None = None,
    seed: int = 0,
    threads: int | None = None,
    options: EpisodeOptions | None = None,
    model: Model | str | os.PathLike[str] | None = None,
) -> NDArray[np.float64]:
    """Eq. (15) of each row of ``x``, simulated in parallel in Rust: the objective :func:`optimize` minimises.

    The same code path as the optimization (for other optimizers, e.g. CMA-ES, and for checks): row ``i`` is
    a candidate vector over ``names`` (cm for ax, ay, az, zc), scored on the episodes seeded
    ``seed .. seed + K - 1``, with the search's physics and early ends (``physics="accurate",
    early_stop=False`` scores full episodes on the accurate profile). Arguments as :func:`optimize`.

    Args:
        x: Candidates, shape (n, D), each row inside ``bounds``.

    Returns:
        Fitness per row, shape (n,) (lower is better; always finite).

    Raises:
        ValueError: Wrong shape, a value outside the bounds or not finite (naming the row and name), or an
            invalid argument as in :func:`optimize`.
    """
    base = _params("walk" if params is None else params)
    return _core.walking_objective(
        x,
        base.to_dict(),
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
    )


def _jsonable(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
