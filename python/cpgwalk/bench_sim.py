"""Speed of the simulation per physics profile: real-time factor on one core and episodes/s on all cores.

For each profile (``--physics``, default ``accurate`` and ``fast``), ``--repeats`` rounds, interleaved across
the profiles (accurate, fast, accurate, fast, ...) so that a change of machine load hits them alike: one
15-step ``walk`` episode (seed 0, whole episode in Rust) on one thread per round, timed; then one batch of
``--episodes`` episodes on every core. Reports the median real-time factor (simulated s / wall s) with its
min-max over the rounds, the median of the per-round ratios to the first profile, and the machine's load
average before and after (a shared machine: compare ratios measured side by side, not absolute numbers).
Usage: ``cpgwalk bench sim`` or ``python -m cpgwalk.bench_sim``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from collections.abc import Sequence
from typing import Any

from .sim import PHYSICS_PROFILES, EpisodeOptions, walk, walk_many

#: One-line description for ``cpgwalk bench`` (target of issue 8: the optimization profile >= 60x per core).
HELP = "simulation real-time factor per physics profile, 1 thread and all cores, medians with spread"


def _one_episode(physics: str, seed: int = 0) -> tuple[float, dict[str, Any]]:
    """Real-time factor of one ``walk`` episode on this thread, and its metrics."""
    t0 = time.perf_counter()
    r = walk("walk", seed=seed, physics=physics, record_links=False)
    wall = time.perf_counter() - t0
    return r.metrics["duration"] / wall, {**r.metrics, "end_reason": r.end_reason}


def _batch(physics: str, n: int) -> dict[str, float]:
    t0 = time.perf_counter()
    rollouts = walk_many(["walk"] * n, list(range(n)), threads=0, options=EpisodeOptions(physics=physics))
    wall = time.perf_counter() - t0
    simulated = sum(r.metrics["duration"] for r in rollouts)
    return {"episodes_per_s": n / wall, "real_time_factor": simulated / wall, "wall_s": wall}


def _stats(values: list[float]) -> dict[str, float]:
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}


def measure(physics: Sequence[str] = ("accurate", "fast"), repeats: int = 5, episodes: int = 8) -> dict[str, Any]:
    """Measures and returns the numbers :func:`run` prints."""
    for p in physics:
        if p not in PHYSICS_PROFILES:
            raise ValueError(f"invalid parameter `physics` = {p!r}: must be one of {', '.join(PHYSICS_PROFILES)}")
    if repeats < 1:
        raise ValueError(f"invalid parameter `repeats` = {repeats}: must be >= 1")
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


def add_arguments(ap: argparse.ArgumentParser) -> None:
    """The options of ``cpgwalk bench sim``."""
    ap.add_argument(
        "--physics",
        default="accurate,fast",
        metavar="A,B,...",
        help=f"profiles to compare, the first is the ratios' base ({', '.join(PHYSICS_PROFILES)}; "
        "default: accurate,fast)",
    )
    ap.add_argument("--repeats", type=int, default=5, help="interleaved single-thread rounds (default 5)")
    ap.add_argument("--episodes", type=int, default=8, help="episodes of the all-cores batch (default 8)")


def run(args: argparse.Namespace) -> int:
    """Prints the benchmark."""
    physics = [p.strip() for p in args.physics.split(",") if p.strip()]
    res = measure(physics, args.repeats, args.episodes)
    if getattr(args, "json", False):
        print(json.dumps(res, indent=2))
        return 0
    lb, la = res["load_before"], res["load_after"]
    print(
        f"walk preset, 15 steps, seed 0; {res['repeats']} interleaved rounds per profile; {res['date']}; "
        f"load average {lb[0]:.2f} before, {la[0]:.2f} after ({res['cores']} cores)"
    )
    print(
        f"| profile | 1 thread: real-time factor, median (min-max) | ratio to {physics[0]} | "
        f"{res['cores']} threads: episodes/s | episode |"
    )
    print("|---|---|---|---|---|")
    for p, r in res["profiles"].items():
        s, q, b, e = r["single_thread_rtf"], r["ratio_to_first"], r["all_cores"], r["episode"]
        print(
            f"| {p} | {s['median']:.1f}x ({s['min']:.1f}-{s['max']:.1f}) | {q['median']:.2f} "
            f"({q['min']:.2f}-{q['max']:.2f}) | {b['episodes_per_s']:.2f} | {e['end_reason']}, {e['steps']} steps, "
            f"{100 * e['mean_speed']:.2f} cm/s |"
        )
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m cpgwalk.bench_sim``: the same as ``cpgwalk bench sim``."""
    ap = argparse.ArgumentParser(prog="cpgwalk bench sim", description=HELP)
    add_arguments(ap)
    ap.add_argument("--json", action="store_true", help="print the result as JSON")
    return run(ap.parse_args(argv))


if __name__ == "__main__":
    raise SystemExit(main())
