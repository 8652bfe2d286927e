"""The ``qea`` benchmark (``cpgwalk bench qea``; timing, not a test): speed of the walking optimization.

1. Evaluations per second of the walking objective (eq. 15 of one 15-step episode per candidate) on 1 thread
   and on 2 threads (the issue's target: >= 1.9x). The candidates are a QEA's first population over the
   default bounds (what an optimization really evaluates: a mix of walkers, fallers and standers), the same
   batch for both thread counts, through :func:`cpgwalk.walking_objective` (the optimization's code path).
2. :func:`measure_paper`: a paper-sized optimization (population 20, 50 generations) timed end to end (target
   under 2 minutes on 2 cores).

The load average is recorded before and after: other processes on the machine slow the 2-thread run most.
"""

from __future__ import annotations

import os
import time
from collections import Counter
from collections.abc import Sequence
from typing import Any

from .._core import EpisodeScore
from ..optimize import DEFAULT_BOUNDS, DEFAULT_NAMES, SEARCH_PHYSICS, optimize, walking_objective
from ..qea import QEA
from ..sim import PHYSICS_PROFILES, EpisodeOptions

#: Speed-up asked of 2 threads over 1.
TARGET_SPEEDUP = 1.9
#: Wall time asked of the paper-sized optimization on 2 cores, s.
TARGET_PAPER_S = 120.0


def _dt(dt: float | None) -> float:
    """The physics step the search runs at: ``dt``, else its profile's."""
    return dt if dt is not None else float(PHYSICS_PROFILES[SEARCH_PHYSICS]["dt"])


def _load() -> str:
    try:
        one, five, _ = os.getloadavg()
    except OSError:
        return "n/a"
    return f"{one:.2f} (1 min), {five:.2f} (5 min)"


def measure_objective(candidates: int = 20, seed: int = 0, dt: float | None = None) -> dict[str, Any]:
    """Times ``candidates`` evaluations on 1 and on 2 threads; returns rates, speed-up and simulated time."""
    bounds = [DEFAULT_BOUNDS[n] for n in DEFAULT_NAMES]
    x = QEA(bounds, population=candidates, seed=seed).ask()
    options = EpisodeOptions(dt=dt)
    out: dict[str, Any] = {"candidates": candidates, "dt": _dt(dt), "load_before": _load()}
    fitness = {}
    for threads in (1, 2):
        t0 = time.perf_counter()
        fitness[threads] = walking_objective(x, threads=threads, seed=seed, options=options)
        wall = time.perf_counter() - t0
        out[f"threads_{threads}"] = {"wall_s": wall, "evaluations_per_s": candidates / wall}
    out["speedup"] = out["threads_2"]["evaluations_per_s"] / out["threads_1"]["evaluations_per_s"]
    out["identical"] = bool((fitness[1] == fitness[2]).all())
    out["load_after"] = _load()
    return out


def _end_reasons(episodes: Sequence[EpisodeScore]) -> str:
    """The episodes' end reason, or ``"reason:count,..."`` when they differ."""
    counts = Counter(e.end_reason for e in episodes)
    if len(counts) == 1:
        return next(iter(counts))
    return ",".join(f"{reason}:{n}" for reason, n in sorted(counts.items()))


def measure_paper(population: int = 20, generations: int = 50, dt: float | None = None) -> dict[str, Any]:
    """Times a whole optimization (all cores) and returns its wall time and best fitness."""
    t0 = time.perf_counter()
    r = optimize(population=population, generations=generations, options=EpisodeOptions(dt=dt))
    wall = time.perf_counter() - t0
    return {
        "population": population,
        "generations": generations,
        "dt": _dt(dt),
        "wall_s": wall,
        "evaluations_per_s": r.nfev / wall,
        "best_fitness": r.fun,
        "first_generation_best": float(r.history.best[0]),
        "best_end_reason": _end_reasons(r.episodes),
        "load_after": _load(),
    }


def format_report(res: dict[str, Any]) -> str:
    """The result of ``{"objective": measure_objective(...), "paper": measure_paper(...)}`` (paper optional)."""
    o = res["objective"]
    verdict = "meets" if o["speedup"] >= TARGET_SPEEDUP else "BELOW"
    lines = [
        f"walking objective, {o['candidates']} candidates (a QEA first population), dt {o['dt'] * 1e3:g} ms",
        f"  load average before: {o['load_before']}; after: {o['load_after']}",
    ]
    for t in (1, 2):
        r = o[f"threads_{t}"]
        lines.append(
            f"  {t} thread{'s' if t > 1 else ''}: {r['wall_s']:.2f} s, {r['evaluations_per_s']:.2f} evaluations/s"
        )
    lines.append(f"  speed-up 2 / 1 threads: {o['speedup']:.3f}x ({verdict} the {TARGET_SPEEDUP}x target)")
    lines.append(f"  identical fitness on 1 and 2 threads: {o['identical']}")
    if "paper" in res:
        p = res["paper"]
        verdict = "meets" if p["wall_s"] <= TARGET_PAPER_S else "ABOVE"
        lines.append(
            f"optimization, population {p['population']} x {p['generations']} generations, dt {p['dt'] * 1e3:g} ms: "
            f"{p['wall_s']:.0f} s ({verdict} the {TARGET_PAPER_S:.0f} s target), {p['evaluations_per_s']:.2f} eval/s"
        )
        lines.append(
            f"  best fitness {p['best_fitness']:.6g} (first generation {p['first_generation_best']:.6g}), "
            f"{p['best_end_reason']}; load after: {p['load_after']}"
        )
    return "\n".join(lines)
