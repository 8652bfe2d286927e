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
must exist on every node, e.g. a shared file system) and checks it against the driver's fingerprint; a
worker that cannot load it fails the run at once with its own error.

Example:
    >>> from concurrent.futures import ProcessPoolExecutor
    >>> import cpgwalk
    >>> with ProcessPoolExecutor(2) as pool:  # doctest: +SKIP
    ...     r = cpgwalk.optimize(generations=3, population=6, steps=4, executor=pool)
"""

from __future__ import annotations

import math
import os
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from typing import Any

import numpy as np

from . import _core
from .exceptions import InvalidParameterError, MissingExtraError, ModelError, ParameterTypeError, SimulationError

__all__ = ["BUILTIN_MODEL", "ExecutorEvaluator", "RayEvaluator", "evaluator_for", "score_chunk"]

#: The source name of the built-in robot.
BUILTIN_MODEL = "builtin:hsr9"

#: An evaluator: ``(setup, x (n, D), seeds (n,)) -> dict`` of ``cpgwalk._core.score_episodes``.
Evaluate = Callable[[dict, np.ndarray, Sequence[int]], dict]

_models: dict[str, Any] = {}
_models_lock = threading.Lock()


def worker_model(source: str) -> Any:
    """The model of ``source`` (a URDF path or :data:`BUILTIN_MODEL`), loaded once per worker process."""
    with _models_lock:
        if source not in _models:
            if source == BUILTIN_MODEL:
                _models[source] = _core.Model()
            elif source.startswith("<"):
                raise ModelError(
                    f"model {source!r} was built from a string, which workers cannot load: save it to a file and "
                    "pass its path"
                )
            else:
                _models[source] = _core.Model(source)
        return _models[source]


def score_chunk(setup: dict, x: np.ndarray, seeds: Sequence[int]) -> dict:
    """Worker side: one sub-batch of episodes, simulated in Rust on one core (see ``_core.score_episodes``)."""
    return _core.score_episodes(setup, x, list(seeds), worker_model(setup["model"]), threads=1)


def _portable(setup: dict) -> dict:
    """The set-up with its model path made absolute, so workers with another working directory find it."""
    src = setup["model"]
    if src != BUILTIN_MODEL and not src.startswith("<") and os.path.exists(src):
        setup = {**setup, "model": os.path.abspath(src)}
    return setup


def _chunks(n: int, workers: int, per_worker: int = 4) -> list[slice]:
    """About ``per_worker`` sub-batches per worker (episodes vary from 0.1 s to the time limit, so several
    per worker balance the load), each of at least one episode."""
    size = max(1, math.ceil(n / max(1, workers * per_worker)))
    return [slice(i, min(i + size, n)) for i in range(0, n, size)]


def _merge(parts: Sequence[dict]) -> dict:
    """One answer from the answers of consecutive sub-batches."""
    return {
        "seed": [s for p in parts for s in p["seed"]],
        "fitness": np.concatenate([np.asarray(p["fitness"], dtype=np.float64) for p in parts]),
        "end_reason": [e for p in parts for e in p["end_reason"]],
        "ticks": [t for p in parts for t in p["ticks"]],
        "metrics": np.concatenate([np.asarray(p["metrics"], dtype=np.float64).reshape(-1, 14) for p in parts]),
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

    def __call__(self, setup: dict, x: np.ndarray, seeds: Sequence[int]) -> dict:
        setup = _portable(setup)
        futures = [
            self.executor.submit(score_chunk, setup, x[s], list(seeds[s])) for s in _chunks(len(seeds), self.workers)
        ]
        self.tasks += len(futures)
        try:
            return _merge([f.result() for f in futures])
        except BaseException:
            for f in futures:
                f.cancel()
            raise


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

    The driver keeps at most two sub-batches in flight per actor and hands out the next one as each
    returns, so fast and slow episodes balance. An actor that dies (its process killed, its node lost)
    is replaced and its sub-batch simulated again on the new actor, up to ``max_retries`` times per
    sub-batch; the result is unchanged (episodes are pure functions of their inputs).

    Args:
        address: The Ray cluster (``"auto"``, ``"ray://host:10001"``, ...); ``None`` joins the cluster this
            process is already connected to, else ``RAY_ADDRESS``, else starts a local one.
        num_actors: Actors (one core each); ``None``: the cluster's CPU count.
        max_retries: Re-runs of one sub-batch after actor deaths before the run fails.
        init_kwargs: Further ``ray.init`` arguments (e.g. ``runtime_env``).

    Use it as a context manager, or call :meth:`close` (it shuts down a Ray it started).
    """

    def __init__(
        self,
        address: str | None = None,
        *,
        num_actors: int | None = None,
        max_retries: int = 3,
        init_kwargs: dict[str, Any] | None = None,
    ) -> None:
        ray = _ray()
        if num_actors is not None and (
            isinstance(num_actors, bool) or not isinstance(num_actors, int) or num_actors < 1
        ):
            raise InvalidParameterError(f"invalid parameter `num_actors` = {num_actors!r}: must be an integer >= 1")
        if isinstance(max_retries, bool) or not isinstance(max_retries, int) or max_retries < 0:
            raise InvalidParameterError(f"invalid parameter `max_retries` = {max_retries!r}: must be an integer >= 0")
        self._started = not ray.is_initialized()
        if self._started:
            kwargs = {"include_dashboard": False, "log_to_driver": False} | dict(init_kwargs or {})
            ray.init(address=address or os.environ.get("RAY_ADDRESS"), **kwargs)
        self.ray = ray
        self.num_actors = num_actors or max(1, int(ray.cluster_resources().get("CPU", 1)))
        self.max_retries = max_retries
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
        self.ray.get(actor.load.remote(source))
        return actor

    def _ensure(self, source: str) -> None:
        if self._loaded.get("source") != source or len(self.actors) != self.num_actors:
            for a in self.actors:
                self.ray.kill(a)
            self.actors = [self._new_actor(source) for _ in range(self.num_actors)]
            self._loaded = {"source": source}

    def __call__(self, setup: dict, x: np.ndarray, seeds: Sequence[int]) -> dict:
        ray = self.ray
        setup = _portable(setup)
        self._ensure(setup["model"])
        setup_ref = ray.put(setup)
        chunks = _chunks(len(seeds), self.num_actors)
        todo: list[int] = list(range(len(chunks)))[::-1]
        tries = [0] * len(chunks)
        results: list[dict | None] = [None] * len(chunks)
        inflight: dict[Any, tuple[int, int]] = {}  # ref -> (chunk, actor index)
        load = [0] * len(self.actors)

        def submit() -> None:
            while todo:
                i = min(range(len(self.actors)), key=lambda a: load[a])
                if load[i] >= 2:
                    return
                c = todo.pop()
                s = chunks[c]
                ref = self.actors[i].evaluate.remote(setup_ref, x[s], list(seeds[s]))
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
                    self._replace(i, setup["model"], inflight, todo, load)
                submit()
        except BaseException:
            for ref in inflight:
                try:
                    ray.cancel(ref, force=False)
                except Exception:  # best effort: the run is ending anyway
                    pass
            raise
        return _merge([r for r in results if r is not None])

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

    def evaluate(self, setup: dict, x: np.ndarray, seeds: Sequence[int]) -> dict:
        return score_chunk(setup, x, seeds)

    def pid(self) -> int:
        return os.getpid()


def evaluator_for(executor: Any) -> tuple[Evaluate | None, Callable[[], None]]:
    """The evaluator of an ``executor=`` argument and what ends it afterwards (``"ray"`` starts a
    :class:`RayEvaluator` for the call and closes it; objects passed in are the caller's to close).

    Raises:
        TypeError: Not None, ``"ray"``, ``"ray://..."``/an address after ``"ray:"``, an Executor or an evaluator.
    """
    if executor is None:
        return None, lambda: None
    if isinstance(executor, (RayEvaluator, ExecutorEvaluator)):
        return executor, lambda: None
    if isinstance(executor, Executor):
        return ExecutorEvaluator(executor), lambda: None
    if isinstance(executor, str) and (executor == "ray" or executor.startswith("ray:")):
        address = None if executor == "ray" else executor.removeprefix("ray:") or None
        if executor.startswith("ray://"):
            address = executor
        r = RayEvaluator(address)
        return r, r.close
    raise ParameterTypeError(
        "executor must be None, 'ray', 'ray:ADDRESS', a concurrent.futures.Executor or a cpgwalk.parallel "
        f"evaluator, got {executor!r}"
    )
