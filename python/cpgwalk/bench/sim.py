"""The ``sim`` benchmark (``cpgwalk bench sim``): the simulation's real-time factor per physics profile on
one core, and episodes/s on all cores.

For each profile (default ``accurate`` and ``fast``), ``repeats`` rounds, interleaved across
the profiles (accurate, fast, accurate, fast, ...) so that a change of machine load hits them alike: one
15-step ``walk`` episode (seed 0, whole episode in Rust) on one thread per round, timed; then one batch of
``episodes`` episodes on every core. Reports the median real-time factor (simulated s / wall s) with its
min-max over the rounds, the median of the per-round ratios to the first profile, and the machine's load
average before and after (a shared machine: compare ratios measured side by side, not absolute numbers).
"""

from __future__ import annotations

import os
import statistics
import time
from collections.abc import Sequence
from typing import Any

from ..exceptions import InvalidParameterError
from ..sim import PHYSICS_PROFILES, EpisodeOptions, physics_profile, walk, walk_many


def _one_episode(physics: str, seed: int = 0) -> tuple[float, dict[str, Any]]:
    """Real-time factor of one ``walk`` episode on this thread, and its metrics."""
    t0 = time.perf_counter()
    r = walk("walk", seed=seed, physics=physics, record_links=False)
    wall = time.perf_counter() - t0
    return r.metrics.duration / wall, {**r.metrics.to_dict(), "end_reason": r.end_reason}


def _batch(physics: str, n: int) -> dict[str, float]:
    t0 = time.perf_counter()
    rollouts = walk_many(["walk"] * n, list(range(n)), threads=0, options=EpisodeOptions(physics=physics))
    wall = time.perf_counter() - t0
    simulated = sum(r.metrics.duration for r in rollouts)
    return {"episodes_per_s": n / wall, "real_time_factor": simulated / wall, "wall_s": wall}


def _stats(values: list[float]) -> dict[str, float]:
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}


def measure(physics: Sequence[str] = ("accurate", "fast"), repeats: int = 5, episodes: int = 8) -> dict[str, Any]:
    """Measures the profiles (the first is the ratios' base); :func:`format_report` shows the result."""
    for p in physics:
        physics_profile(p)  # the core's check of the name
    if repeats < 1:
        raise InvalidParameterError(f"invalid parameter `repeats` = {repeats}: must be >= 1")
    load_before = os.getloadavg()
    rtf: dict[str, list[float]] = {p: [] for p in physics}
    outcome: dict[str, dict[str, Any]] = {}
    for _ in range(repeats):
        for p in physics:
            f, m = _one_episode(p)
            rtf[p].append(f)
            outcome[p] = m
    batches = {p: _batch(p, max(episodes, os.cpu_count() or 1)) for p in physics}
    first = physics[0]
    return {
        "cores": os.cpu_count() or 1,
        "repeats": repeats,
        "load_before": load_before,
        "load_after": os.getloadavg(),
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "profiles": {
            p: {
                "settings": PHYSICS_PROFILES[p],
                "single_thread_rtf": _stats(rtf[p]),
                "ratio_to_first": _stats([a / b for a, b in zip(rtf[p], rtf[first], strict=True)]),
                "all_cores": batches[p],
                "episode": outcome[p],
            }
            for p in physics
        },
    }


def format_report(res: dict[str, Any]) -> str:
    """The result of :func:`measure` as a line of set-up and a markdown table, one row per profile."""
    profiles = list(res["profiles"])
    lb, la = res["load_before"], res["load_after"]
    lines = [
        f"walk preset, 15 steps, seed 0; {res['repeats']} interleaved rounds per profile; {res['date']}; "
        f"load average {lb[0]:.2f} before, {la[0]:.2f} after ({res['cores']} cores)",
        f"| profile | 1 thread: real-time factor, median (min-max) | ratio to {profiles[0]} | "
        f"{res['cores']} threads: episodes/s | episode |",
        "|---|---|---|---|---|",
    ]
    for p, r in res["profiles"].items():
        s, q, b, e = r["single_thread_rtf"], r["ratio_to_first"], r["all_cores"], r["episode"]
        lines.append(
            f"| {p} | {s['median']:.1f}x ({s['min']:.1f}-{s['max']:.1f}) | {q['median']:.2f} "
            f"({q['min']:.2f}-{q['max']:.2f}) | {b['episodes_per_s']:.2f} | {e['end_reason']}, {e['steps']:.0f} steps, "
            f"{e['mean_speed']:.4f} m/s |"
        )
    return "\n".join(lines)
