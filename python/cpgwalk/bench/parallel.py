"""The ``parallel`` benchmark (``cpgwalk bench parallel``; timing, not a test): the optimizer's episodes on Ray
actors against Rust threads, and how a generation's time grows with the number of actors.

1. Real episodes. A paper-sized generation (a QEA's first population of 20 over the default bounds, one
   episode each on the search's ``fast`` profile, the mix of walkers, fallers and standers an optimization
   really evaluates) through :func:`cpgwalk.walking_objective` on 1 and 2 Rust threads and on 1 and 2 Ray
   actors, in interleaved rounds (medians with min-max). Derived: the speed-up of 2 actors over 1 (target
   >= 1.8x) and Ray's overhead per episode against threads at equal worker count, as a share of the mean
   episode time (target under 5 %).
2. Simulated scale-out. Ray restarted with N logical CPUs, N actors, and episodes of known cost: each
   sleeps the wall time its real counterpart took on one thread (times ``cost_scale``), sent through the
   same sub-batching, dispatch and payload (set-up, candidates, a full answer) as real episodes. The
   generation time is set against its bounds: the work bound (total cost / N), the slowest episode, and the
   makespan of the sub-batches on N actors; what is left is the driver's and Ray's overhead.

This machine has 2 cores: part 2 measures the dispatch, not N cores of simulation (the sleeping actors need
no CPU). The load average is recorded before and after.
"""

from __future__ import annotations

import contextlib
import itertools
import statistics
import sys
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from .. import _core
from ..optimize import DEFAULT_BOUNDS, DEFAULT_NAMES, walking_objective
from ..parallel import INFLIGHT, RayEvaluator, _chunks, _ray
from ..qea import QEA
from ..sim import END_STEPS
from .qea import _load

#: Speed-up asked of 2 Ray actors over 1.
TARGET_SPEEDUP = 1.8
#: Ray's overhead per episode asked, as a share of an episode's time.
TARGET_OVERHEAD = 0.05
#: Actor counts of the simulated scale-out.
SCALE_OUT = (1, 2, 4, 8, 16, 20, 32)


def _stats(values: Sequence[float]) -> dict[str, float]:
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}


def sleep_chunk(setup: str, x: np.ndarray, seeds: Sequence[int], costs: Sequence[float]) -> dict:
    """An episode sub-batch of known cost: sleeps ``sum(costs)`` s and answers a full score dict of its size."""
    del setup
    time.sleep(float(sum(costs)))
    n = len(seeds)
    return {
        "seed": list(seeds),
        "fitness": np.zeros(n),
        "end_reason": [END_STEPS] * n,
        "ticks": [0] * n,
        "metrics": np.zeros((n, len(_core.METRIC_NAMES))),
        "error": [None] * n,
        "x": x,
    }


def makespan(costs: Sequence[float], workers: int, inflight: int = INFLIGHT) -> float:
    """The finish time of ``costs`` cut into the evaluators' sub-batches and dispatched as
    :class:`~cpgwalk.parallel.RayEvaluator` does (up to ``inflight`` per worker, each next one to the least
    loaded worker as sub-batches finish), with no overhead: the schedule's own bound."""
    chunks = [float(sum(costs[s])) for s in _chunks(len(costs), workers)]
    queues: list[list[float]] = [[] for _ in range(workers)]  # finish times of each worker's sub-batches
    todo = list(range(len(chunks)))[::-1]
    now = 0.0

    def submit() -> None:
        while todo:
            i = min(range(workers), key=lambda w: len(queues[w]))
            if len(queues[i]) >= inflight:
                return
            start = queues[i][-1] if queues[i] else now
            queues[i].append(start + chunks[todo.pop()])

    submit()
    end = 0.0
    while any(queues):
        i = min((w for w in range(workers) if queues[w]), key=lambda w: queues[w][0])
        now = queues[i].pop(0)
        end = max(end, now)
        submit()
    return end


def _setup(x: np.ndarray) -> str:
    """A real set-up (the payload a generation sends), captured from one evaluator call."""
    seen: list[str] = []

    def capture(setup: str, xs: np.ndarray, seeds: Sequence[int]) -> dict:
        seen.append(setup)
        return _core.score_episodes(setup, xs, list(seeds), _core.Model(), threads=1)

    walking_objective(x[:1], executor=capture)
    return seen[0]


def measure(population: int = 20, rounds: int = 3, cost_scale: float = 0.25, seed: int = 0) -> dict[str, Any]:
    """Runs both parts; returns every timing (s) and the derived ratios. Ray's own console messages go to
    stderr, so that stdout holds only the report (or its JSON)."""
    with contextlib.redirect_stdout(sys.stderr):
        return _measure(population, rounds, cost_scale, seed)


def _measure(population: int, rounds: int, cost_scale: float, seed: int) -> dict[str, Any]:
    ray = _ray()
    bounds = [DEFAULT_BOUNDS[n] for n in DEFAULT_NAMES]
    x = np.asarray(QEA(bounds, population=population, seed=seed).ask())
    out: dict[str, Any] = {"population": population, "rounds": rounds, "load_before": _load()}
    # Per-episode cost on one thread: the known costs of part 2.
    costs = []
    for i in range(population):
        t0 = time.perf_counter()
        walking_objective(x[i : i + 1], threads=1, seed=seed)
        costs.append(time.perf_counter() - t0)
    out["episode_s"] = _stats(costs)
    out["episode_s"]["total"] = float(sum(costs))

    # Part 1: real episodes, interleaved rounds.
    times: dict[str, list[float]] = {k: [] for k in ("threads_1", "threads_2", "ray_1", "ray_2")}
    reference = walking_objective(x, threads=2, seed=seed)
    identical = True
    # 3 logical CPUs for the 3 actors of both evaluators; only one evaluator simulates at a time.
    ray.init(num_cpus=3, include_dashboard=False, log_to_driver=False)
    try:
        with RayEvaluator(num_actors=1) as one, RayEvaluator(num_actors=2) as two:
            one(_setup(x), x[:1], [seed])  # start and load the actors before timing
            two(_setup(x), x[:2], [seed, seed])
            backends: dict[str, dict[str, Any]] = {
                "threads_1": {"threads": 1},
                "threads_2": {"threads": 2},
                "ray_1": {"executor": one},
                "ray_2": {"executor": two},
            }
            for _ in range(rounds):
                for name, kw in backends.items():
                    t0 = time.perf_counter()
                    f = walking_objective(x, seed=seed, **kw)
                    times[name].append(time.perf_counter() - t0)
                    identical &= bool(np.array_equal(f, reference))
    finally:
        ray.shutdown()
    out["real"] = {k: _stats(v) for k, v in times.items()}
    med = {k: v["median"] for k, v in out["real"].items()}
    out["identical"] = identical
    out["ray_speedup"] = med["ray_1"] / med["ray_2"]
    out["threads_speedup"] = med["threads_1"] / med["threads_2"]
    episode = med["threads_1"] / population
    out["overhead_per_episode_s"] = {w: (med[f"ray_{w}"] - med[f"threads_{w}"]) / population for w in ("1", "2")}
    out["overhead_share"] = {w: v / episode for w, v in out["overhead_per_episode_s"].items()}

    # Part 2: simulated scale-out with episodes of known cost.
    known = [c * cost_scale for c in costs]
    setup = _setup(x)
    source = _core.setup_model_source(setup)
    rows = []
    ray.init(num_cpus=max(SCALE_OUT), include_dashboard=False, log_to_driver=False)
    try:
        for n in SCALE_OUT:
            with RayEvaluator(num_actors=n) as ev:
                calls = [(setup, x[s], [seed] * (s.stop - s.start), known[s]) for s in _chunks(population, n)]
                ev.map(sleep_chunk, calls[:1], source)  # start and load the actors
                walls = []
                for _ in range(rounds):
                    t0 = time.perf_counter()
                    ev.map(sleep_chunk, calls, source)
                    walls.append(time.perf_counter() - t0)
            span = makespan(known, n)
            rows.append(
                {
                    "actors": n,
                    "generation_s": _stats(walls),
                    "work_bound_s": sum(known) / n,
                    "slowest_episode_s": max(known),
                    "makespan_s": span,
                    "overhead_s": statistics.median(walls) - span,
                    "sub_batches": len(calls),
                }
            )
    finally:
        ray.shutdown()
    for r in rows:
        r["speedup"] = rows[0]["generation_s"]["median"] / r["generation_s"]["median"]
    out["scale_out"] = {"cost_scale": cost_scale, "rows": rows, "saturates_at": _saturation(rows)}
    out["load_after"] = _load()
    return out


def _saturation(rows: list[dict[str, Any]]) -> int:
    """The smallest actor count after which more actors shorten the generation by less than 5 %."""
    for a, b in itertools.pairwise(rows):
        if b["generation_s"]["median"] > 0.95 * a["generation_s"]["median"]:
            return int(a["actors"])
    return int(rows[-1]["actors"])


def _ms(s: dict[str, float]) -> str:
    return f"{s['median']:.3f} ({s['min']:.3f}-{s['max']:.3f})"


def format_report(r: dict[str, Any]) -> str:
    """The benchmark as text: the real-episode table, the derived ratios and the scale-out table."""
    n = r["population"]
    lines = [
        f"cpgwalk bench parallel: a generation of {n} real episodes (fast profile), {r['rounds']} interleaved "
        f"rounds, medians (min-max), s; load {r['load_before']}",
        f"  episode on 1 thread: {_ms(r['episode_s'])} s, {r['episode_s']['total']:.2f} s in all",
        "",
        "| backend | generation s | episodes/s |",
        "|---|---|---|",
    ]
    for k, v in r["real"].items():
        lines.append(f"| {k.replace('_', ' x ')} | {_ms(v)} | {n / v['median']:.2f} |")
    ok = "met" if r["ray_speedup"] >= TARGET_SPEEDUP else "not met"
    lines += [
        "",
        f"Ray 2 actors over 1: {r['ray_speedup']:.2f}x (target >= {TARGET_SPEEDUP}x: {ok}); threads 2 over 1: "
        f"{r['threads_speedup']:.2f}x",
    ]
    for w in ("1", "2"):
        share = r["overhead_share"][w]
        ok = "met" if share < TARGET_OVERHEAD else "not met"
        lines.append(
            f"Ray overhead per episode against {w} thread(s): {r['overhead_per_episode_s'][w] * 1e3:.1f} ms, "
            f"{share:.1%} of an episode (target under {TARGET_OVERHEAD:.0%}: {ok})"
        )
    lines.append(f"identical fitness on every backend: {r['identical']}")
    so = r["scale_out"]
    lines += [
        "",
        f"Simulated scale-out: {n} episodes of known cost ({so['cost_scale']:g} x their 1-thread time), N actors",
        "",
        "| actors N | sub-batches | generation s | speed-up | work bound s | slowest episode s | makespan s | "
        "overhead s |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in so["rows"]:
        lines.append(
            f"| {row['actors']} | {row['sub_batches']} | {_ms(row['generation_s'])} | {row['speedup']:.2f} | "
            f"{row['work_bound_s']:.3f} | {row['slowest_episode_s']:.3f} | {row['makespan_s']:.3f} | "
            f"{row['overhead_s']:.3f} |"
        )
    lines += ["", f"more actors stop paying (< 5 % shorter) beyond N = {so['saturates_at']}; load {r['load_after']}"]
    return "\n".join(lines)
