"""Where the optimizer's episodes run: Rust threads here (the default), any :class:`concurrent.futures.Executor`,
or Ray actors on a cluster.

The driver keeps the QEA (and the checkpoint, the re-scoring and the re-evaluation); each generation's
episodes are cut into sub-batches that workers simulate in Rust, one core each, on their own copy of the
model. Episodes are pure functions of (set-up, candidate, seed), and the driver combines the scores in job
order, so a run gives the same result, bit for bit, on threads, on processes or on Ray, with any number of
workers, and also when a worker dies and its sub-batch is simulated again elsewhere.

Pass any of these as ``executor=`` to :func:`cpgwalk.optimize`, :func:`cpgwalk.walking_objective` and the
experiments (``cpgwalk optimize --ray [ADDRESS]`` on the command line):

- ``None``: Rust threads in this process (``threads=``).
- a :class:`concurrent.futures.Executor`: for example ``ProcessPoolExecutor(4)``, or
  ``dask.distributed.Client(...).get_executor()``. Tested here with ``ProcessPoolExecutor`` and
  ``ThreadPoolExecutor``. A worker that raises fails the run with its exception; a process pool whose
  worker was killed is broken for good (``BrokenProcessPool``), so the run fails: use Ray for fault
  tolerance.
- ``"ray"`` or a :class:`RayEvaluator`: Ray actors (``pip install "cpgwalk[ray]"``), on the cluster that
  ``ray.init(address=...)`` (or ``RAY_ADDRESS``) names, else a local one. An actor that dies has its
  sub-batch re-run on a fresh actor.

Every worker loads the model itself, from the URDF path the driver used (absolute; on a cluster the path
must exist on every node, e.g. a shared file system) and checks it against the driver's ``Model.fingerprint``; a
worker that cannot load it fails the run at once with its own error.

Example:
    >>> from concurrent.futures import ProcessPoolExecutor
    >>> import cpgwalk
    >>> with ProcessPoolExecutor(2) as pool:  # doctest: +SKIP
    ...     r = cpgwalk.optimize(generations=3, population=6, steps=4, executor=pool)
"""

from __future__ import annotations

import contextlib
import math
import os
import threading
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Executor
from typing import Any

import numpy as np

from . import _core
from .exceptions import (
    InvalidParameterError,
    MissingExtraError,
    ModelError,
    ParameterTypeError,
    SimulationError,
    _describe,
)

__all__ = [
    "BUILTIN_MODEL",
    "ExecutorEvaluator",
    "RayEvaluator",
    "backend",
    "evaluator_for",
    "portable_source",
    "score_chunk",
    "walk_chunk",
]

#: Sub-batches in flight per Ray actor. One: the next sub-batch goes to whichever actor finishes first, the
#: best balance for episodes of 0.1 s to 20 s; a round trip (about a millisecond here) is what it costs.
INFLIGHT = 1

#: The source name of the built-in robot.
BUILTIN_MODEL = "builtin:hsr9"

#: An evaluator: ``(setup, x (n, D), seeds (n,)) -> dict`` of ``cpgwalk._core.score_episodes``; ``setup`` is
#: the JSON text of the core's objective set-up record (``hsr_sim::optimize::ObjectiveSetup``).
Evaluate = Callable[[str, np.ndarray, Sequence[int]], dict]

_models: dict[tuple[str, int | None], Any] = {}
_models_lock = threading.Lock()


def worker_model(source: str) -> Any:
    """The model of ``source`` (a URDF path or :data:`BUILTIN_MODEL`), loaded once per worker process and
    again when the file changes."""
    if source.startswith("<"):
        raise ModelError(
            f"model {source!r} was built from a string, which workers cannot load: save it to a file and pass its path"
        )
    try:
        stamp = None if source == BUILTIN_MODEL else os.stat(source).st_mtime_ns
    except OSError:
        stamp = None  # the loader below raises its own error (MissingFileError naming the file)
    key = (source, stamp)
    with _models_lock:
        if key not in _models:
            _models[key] = _core.Model() if source == BUILTIN_MODEL else _core.Model(source)
        return _models[key]


def score_chunk(setup: str, x: np.ndarray, seeds: Sequence[int]) -> dict:
    """Worker side: one sub-batch of episodes, simulated in Rust on one core (see ``_core.score_episodes``)."""
    return _core.score_episodes(setup, x, list(seeds), worker_model(_core.setup_model_source(setup)), threads=1)


def walk_chunk(source: str, params: Sequence[Any], options: dict, seeds: Sequence[int]) -> list[Any]:
    """Worker side of :func:`cpgwalk.walk_many`: whole rollouts of a sub-batch, simulated on one core."""
    return _core.walk_many(list(params), options, list(seeds), 1, worker_model(source))


def portable_source(source: str) -> str:
    """A model source that workers with another working directory find: file paths made absolute."""
    if source != BUILTIN_MODEL and not source.startswith("<") and os.path.exists(source):
        return os.path.abspath(source)
    return source


def _score(backend: Any, setup: str, x: np.ndarray, seeds: Sequence[int]) -> dict:
    """One batch of the optimizer's episodes on ``backend``, in sub-batches (the set-up's model source is
    already absolute, as :func:`portable_source` makes it)."""
    calls = [(setup, x[s], list(seeds[s])) for s in _chunks(len(seeds), backend.workers)]
    return _merge(backend.map(score_chunk, calls, _core.setup_model_source(setup)))


def _chunks(n: int, workers: int, per_worker: int = 4) -> list[slice]:
    """About ``per_worker`` sub-batches per worker (episodes vary from 0.1 s to the time limit, so several
    per worker balance the load), each of at least one episode."""
    size = max(1, math.ceil(n / max(1, workers * per_worker)))
    return [slice(i, min(i + size, n)) for i in range(0, n, size)]


def _merge(parts: Sequence[dict]) -> dict:
    """One answer from the answers of consecutive sub-batches."""
    if not parts:
        return {
            "seed": [],
            "fitness": np.zeros(0),
            "end_reason": [],
            "ticks": [],
            "metrics": np.zeros((0, len(_core.METRIC_NAMES))),
            "error": [],
        }
    return {
        "seed": [s for p in parts for s in p["seed"]],
        "fitness": np.concatenate([np.asarray(p["fitness"], dtype=np.float64) for p in parts]),
        "end_reason": [e for p in parts for e in p["end_reason"]],
        "ticks": [t for p in parts for t in p["ticks"]],
        "metrics": np.concatenate(
            [np.asarray(p["metrics"], dtype=np.float64).reshape(-1, len(_core.METRIC_NAMES)) for p in parts]
        ),
        "error": [e for p in parts for e in p["error"]],
    }


def _workers_of(executor: Executor) -> int:
    n = getattr(executor, "_max_workers", None)
    return int(n) if isinstance(n, int) and n > 0 else (os.cpu_count() or 1)


class ExecutorEvaluator:
    """Sub-batches of episodes on a :class:`concurrent.futures.Executor` (the executor is the caller's:
    it is not shut down here).

    Args:
        executor: Any executor whose workers can import ``cpgwalk`` (processes, threads, dask's).
        workers: The executor's worker count, for the sub-batch size (default: its ``_max_workers``, else
            the number of cores).
    """

    def __init__(self, executor: Executor, workers: int | None = None) -> None:
        if not isinstance(executor, Executor):
            raise ParameterTypeError(f"executor must be a concurrent.futures.Executor, got {type(executor).__name__}")
        self.executor = executor
        self.workers = workers or _workers_of(executor)
        #: Sub-batches submitted so far.
        self.tasks = 0

    def map(self, fn: Callable[..., Any], calls: Sequence[tuple], source: str) -> list[Any]:
        """``fn(*args)`` for every ``args`` of ``calls`` on the executor, results in order (``source``, the
        model the calls load, is loaded by each worker process on first use)."""
        del source
        futures = [self.executor.submit(fn, *args) for args in calls]
        self.tasks += len(futures)
        try:
            return [f.result() for f in futures]
        except BaseException:
            for f in futures:
                f.cancel()
            raise

    def __call__(self, setup: str, x: np.ndarray, seeds: Sequence[int]) -> dict:
        return _score(self, setup, x, seeds)


def _ray() -> Any:
    try:
        import ray
    except ImportError:
        raise MissingExtraError(
            'evaluating on Ray needs the `ray` extra: pip install "cpgwalk[ray]" (or pip install "ray>=2.40")'
        ) from None
    return ray


class RayEvaluator:
    """Sub-batches of episodes on Ray actors, each holding its own loaded model and one core.

    The driver keeps :data:`INFLIGHT` sub-batches in flight per actor and hands out the next one as each
    returns, so fast and slow episodes balance. An actor that dies (its process killed, its node lost)
    is replaced and its sub-batch simulated again on the new actor, up to ``max_retries`` times per
    sub-batch; the result is unchanged (episodes are pure functions of their inputs).

    Args:
        address: The Ray cluster (``"auto"``, ``"ray://host:10001"``, ...); ``None`` joins the cluster this
            process is already connected to, else ``RAY_ADDRESS``, else starts a local one.
        num_actors: Actors (one core each); ``None``: the cluster's CPU count.
        max_retries: Re-runs of one sub-batch after actor deaths before the run fails.
        start_timeout: Seconds an actor may take to start and load the model (the cluster may have no free
            CPU for it) before the run fails.
        init_kwargs: Further ``ray.init`` arguments (e.g. ``runtime_env``).

    Use it as a context manager, or call :meth:`close` (it shuts down a Ray it started).
    """

    def __init__(
        self,
        address: str | None = None,
        *,
        num_actors: int | None = None,
        max_retries: int = 3,
        start_timeout: float = 120.0,
        init_kwargs: dict[str, Any] | None = None,
    ) -> None:
        ray = _ray()
        if num_actors is not None and (
            isinstance(num_actors, bool) or not isinstance(num_actors, int) or num_actors < 1
        ):
            raise InvalidParameterError(f"invalid parameter `num_actors` = {num_actors!r}: must be an integer >= 1")
        if not (isinstance(start_timeout, (int, float)) and start_timeout > 0):
            raise InvalidParameterError(f"invalid parameter `start_timeout` = {start_timeout!r}: must be > 0 s")
        if isinstance(max_retries, bool) or not isinstance(max_retries, int) or max_retries < 0:
            raise InvalidParameterError(f"invalid parameter `max_retries` = {max_retries!r}: must be an integer >= 0")
        self._started = not ray.is_initialized()
        if self._started:
            kwargs = {"include_dashboard": False, "log_to_driver": False} | dict(init_kwargs or {})
            ray.init(address=address or os.environ.get("RAY_ADDRESS"), **kwargs)
        self.ray = ray
        self.num_actors = num_actors or max(1, int(ray.cluster_resources().get("CPU", 1)))
        self.workers = self.num_actors
        self.max_retries = max_retries
        self.start_timeout = float(start_timeout)
        self._worker_class = ray.remote(num_cpus=1, max_restarts=0)(EpisodeWorker)
        self.actors: list[Any] = []
        self._loaded: dict[str, Any] = {}
        #: Sub-batches submitted so far, and how many of them ran again after an actor died.
        self.tasks = 0
        self.retries = 0

    def __enter__(self) -> RayEvaluator:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Ends the actors, and the local Ray if this evaluator started it."""
        for a in self.actors:
            self.ray.kill(a)
        self.actors = []
        if self._started and self.ray.is_initialized():
            self.ray.shutdown()

    def pids(self) -> list[int]:
        """The process ids of the actors (for fault tests and monitoring)."""
        return self.ray.get([a.pid.remote() for a in self.actors])

    def _new_actor(self, source: str) -> Any:
        actor = self._worker_class.remote()
        # Load first and wait: a worker that cannot load the model fails the run now, with its own error.
        try:
            self.ray.get(actor.load.remote(source), timeout=self.start_timeout)
        except self.ray.exceptions.GetTimeoutError:
            self.ray.kill(actor)
            free = self.ray.available_resources().get("CPU", 0.0)
            raise SimulationError(
                f"a Ray actor did not start within start_timeout = {self.start_timeout:g} s: the cluster has "
                f"{free:g} free CPUs for {self.num_actors} actors of one CPU each (lower num_actors, or free CPUs)"
            ) from None
        return actor

    def _ensure(self, source: str) -> None:
        if self._loaded.get("source") != source or len(self.actors) != self.num_actors:
            for a in self.actors:
                self.ray.kill(a)
            self.actors = [self._new_actor(source) for _ in range(self.num_actors)]
            self._loaded = {"source": source}

    def __call__(self, setup: str, x: np.ndarray, seeds: Sequence[int]) -> dict:
        return _score(self, setup, x, seeds)

    def map(self, fn: Callable[..., Any], calls: Sequence[tuple], source: str) -> list[Any]:
        """``fn(*args)`` for every ``args`` of ``calls`` on the actors (which hold the model of ``source``),
        results in order; a call whose actor died runs again on a fresh actor."""
        ray = self.ray
        self._ensure(source)
        todo: list[int] = list(range(len(calls)))[::-1]
        tries = [0] * len(calls)
        results: list[Any] = [None] * len(calls)
        inflight: dict[Any, tuple[int, int]] = {}  # ref -> (call, actor index)
        load = [0] * len(self.actors)

        def submit() -> None:
            while todo:
                i = min(range(len(self.actors)), key=lambda a: load[a])
                if load[i] >= INFLIGHT:
                    return
                c = todo.pop()
                ref = self.actors[i].call.remote(fn, *calls[c])
                inflight[ref] = (c, i)
                load[i] += 1
                self.tasks += 1

        try:
            submit()
            while inflight:
                done, _ = ray.wait(list(inflight), num_returns=1)
                ref = done[0]
                c, i = inflight.pop(ref)
                load[i] -= 1
                try:
                    results[c] = ray.get(ref)
                except ray.exceptions.RayActorError as e:
                    tries[c] += 1
                    if tries[c] > self.max_retries:
                        raise SimulationError(
                            f"episodes lost: a sub-batch failed on {tries[c]} actors in turn (last: {e})"
                        ) from e
                    self.retries += 1
                    todo.append(c)
                    self._replace(i, source, inflight, todo, load)
                submit()
        except BaseException:
            for ref in inflight:
                try:
                    ray.cancel(ref, force=False)
                except Exception:  # best effort: the run is ending anyway
                    pass
            raise
        return results

    def _replace(self, i: int, source: str, inflight: dict, todo: list[int], load: list[int]) -> None:
        """Actor ``i`` died: every sub-batch still assigned to it goes back to the queue, and a new actor
        takes its place."""
        for ref, (c, a) in list(inflight.items()):
            if a == i:
                del inflight[ref]
                todo.append(c)
        load[i] = 0
        self.ray.kill(self.actors[i])
        self.actors[i] = self._new_actor(source)


class EpisodeWorker:
    """A Ray actor: one loaded model, sub-batches of episodes simulated in Rust on one core."""

    def load(self, source: str) -> str:
        """Loads the model (raising the loader's own error if it cannot); returns its source."""
        worker_model(source)
        return source

    def call(self, fn: Callable[..., Any], *args: Any) -> Any:
        """``fn(*args)`` in this actor (``score_chunk``, ``walk_chunk``)."""
        return fn(*args)

    def pid(self) -> int:
        return os.getpid()


@contextlib.contextmanager
def backend(executor: Any) -> Iterator[Evaluate | None]:
    """:func:`evaluator_for` as a context: the evaluator of ``executor``, ended on exit if it was made here."""
    evaluator, close = evaluator_for(executor)
    try:
        yield evaluator
    finally:
        close()


def evaluator_for(executor: Any) -> tuple[Evaluate | None, Callable[[], None]]:
    """The evaluator of an ``executor=`` argument and what ends it afterwards (``"ray"`` starts a
    :class:`RayEvaluator` for the call and closes it; objects passed in are the caller's to close).

    An evaluator is any callable ``(setup, x, seeds) -> dict`` answering as ``cpgwalk._core.score_episodes``
    (a custom transport); :func:`cpgwalk.walk_many` needs one with ``map`` and ``workers`` (the two here).

    Raises:
        TypeError: Not None, ``"ray"``, ``"ray://..."``/an address after ``"ray:"``, an Executor or an evaluator.
    """
    if executor is None:
        return None, lambda: None
    if isinstance(executor, (RayEvaluator, ExecutorEvaluator)):
        return executor, lambda: None
    if isinstance(executor, Executor):
        return ExecutorEvaluator(executor), lambda: None
    if callable(executor):
        return executor, lambda: None
    if isinstance(executor, str) and (executor == "ray" or executor.startswith("ray:")):
        address = None if executor == "ray" else executor.removeprefix("ray:") or None
        if executor.startswith("ray://"):
            address = executor
        r = RayEvaluator(address)
        return r, r.close
    raise ParameterTypeError(
        "executor: expected None, 'ray', 'ray:ADDRESS', a concurrent.futures.Executor or a cpgwalk.parallel "
        f"evaluator, got {_describe(executor)}"
    )
