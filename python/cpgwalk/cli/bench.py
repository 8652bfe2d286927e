"""``cpgwalk bench WHAT``: timing runs (not tests). Each benchmark lives in a library module (``cpgwalk.bench.cpg``,
``.sim``, ``.qea``, ``.engines``, ``.parallel``, ``.envs``, ``.viz``) that measures and formats;
this module only parses its flags and prints the text or, with ``--json``, the numbers."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from . import _common


@dataclass(frozen=True)
class Benchmark:
    """One ``cpgwalk bench`` subcommand: its one-line help, its flags, and its run (returns the exit status)."""

    help: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]


def _print(args: argparse.Namespace, data: Any, text: Callable[[], str]) -> int:
    print(_common.dumps(data) if args.json else text())
    return 0


def _cpg_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--steps", type=int, default=1_000_000, help="Rust steps (default: 10**6)")
    p.add_argument(
        "--numpy-steps",
        type=int,
        default=20_000,
        help="NumPy steps actually timed, extrapolated to --steps (default: 20000)",
    )
    p.add_argument("--repeats", type=int, default=3, help="Rust repeats, best time kept (default: 3)")


def _cpg(args: argparse.Namespace) -> int:
    from ..bench.cpg import bench_cpg, format_cpg

    r = bench_cpg(steps=args.steps, numpy_steps=args.numpy_steps, repeats=args.repeats)
    return _print(args, r.to_dict(), lambda: format_cpg(r))


def _sim_args(p: argparse.ArgumentParser) -> None:
    from ..sim import PHYSICS_PROFILES

    p.add_argument(
        "--physics",
        nargs="+",
        default=["accurate", "fast"],
        metavar="PROFILE",
        help=f"profiles to compare, the first is the ratios' base ({', '.join(PHYSICS_PROFILES)}; "
        "default: accurate fast)",
    )
    p.add_argument("--repeats", type=int, default=5, help="interleaved single-thread rounds (default: 5)")
    p.add_argument("--episodes", type=int, default=8, help="episodes of the all-cores batch (default: 8)")


def _sim(args: argparse.Namespace) -> int:
    from ..bench.sim import format_report, measure

    res = measure(args.physics, args.repeats, args.episodes)
    return _print(args, res, lambda: format_report(res))


def _qea_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--candidates", type=int, default=20, help="candidates per timing (default: 20, one paper generation)"
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the candidates and episodes (default: 0)")
    p.add_argument("--dt", type=float, default=None, metavar="S", help="physics time step, s (default: 0.001)")
    p.add_argument("--paper", action="store_true", help="also time a population-20, 50-generation run")
    p.add_argument("--population", type=int, default=20, help="--paper population (default: 20)")
    p.add_argument("--generations", type=int, default=50, help="--paper generations (default: 50)")


def _qea(args: argparse.Namespace) -> int:
    from ..bench.qea import format_report, measure_objective, measure_paper

    res: dict[str, Any] = {"objective": measure_objective(args.candidates, args.seed, args.dt)}
    if args.paper:
        res["paper"] = measure_paper(args.population, args.generations, args.dt)
    return _print(args, res, lambda: format_report(res))


def _engines_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--preset", default="walk", help="walking preset whose targets are replayed (default: walk)")
    p.add_argument("--seed", type=int, default=0, help="seed of the episode that makes the targets (default: 0)")
    _common.add_model(p)
    p.add_argument(
        "--dt",
        type=float,
        nargs="+",
        default=None,
        metavar="S",
        help="physics time steps to compare, s (default: 0.001 0.002 0.004; none if only --physics is given)",
    )
    p.add_argument(
        "--physics",
        nargs="+",
        default=None,
        metavar="PROFILE",
        help="cpgwalk physics profiles to compare as well; MuJoCo runs at their dt",
    )
    p.add_argument("--repeats", type=int, default=5, help="timed replays per engine and setting (default: 5)")
    p.add_argument("--ticks", type=int, default=None, help="replay only the first N control ticks")
    p.add_argument(
        "--stand-time",
        type=float,
        default=2.0,
        metavar="S",
        help="standing time of the same-robot check, s (default: 2)",
    )


def _engines(args: argparse.Namespace) -> int:
    """0 if both engines hold the same robot, 1 if not, 2 without MuJoCo."""
    from ..bench.engines import format_report, measure
    from ..mujoco.model import MujocoMissingError

    try:
        res = measure(
            preset=args.preset,
            seed=args.seed,
            model=args.model,
            dts=args.dt,
            physics=args.physics,
            repeats=args.repeats,
            ticks=args.ticks,
            stand_time=args.stand_time,
        )
    except MujocoMissingError as e:
        print(f"cpgwalk bench engines: {e}", file=sys.stderr)
        return 2
    _print(args, res, lambda: format_report(res))
    return 0 if res["check"]["ok"] else 1


def _viz_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--preset", default=None, help="gait preset (default: walk)")
    p.add_argument("--steps", type=int, default=15, help="episode step limit (default: 15)")
    p.add_argument("--seed", type=int, default=0, help="seed of the episode (default: 0)")
    p.add_argument("--max-time", type=float, default=None, metavar="S", help="simulated time limit, s (default: 20)")
    p.add_argument("--repeats", type=int, default=5, help="timed runs, after one warm-up (default: 5)")


def _viz(args: argparse.Namespace) -> int:
    from ..bench.viz import measure, report

    b = measure(preset=args.preset, steps=args.steps, seed=args.seed, repeat=args.repeats, max_time=args.max_time)
    return _print(args, b.to_dict(), lambda: report(b))


def _parallel_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--population", type=int, default=20, help="episodes per generation (default: 20, the paper's)")
    p.add_argument("--rounds", type=int, default=3, help="interleaved rounds per backend (default: 3)")
    p.add_argument(
        "--cost-scale",
        type=float,
        default=0.25,
        metavar="F",
        help="simulated episodes sleep F x their real 1-thread time (default: 0.25)",
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the population and episodes (default: 0)")


def _parallel(args: argparse.Namespace) -> int:
    from ..bench.parallel import format_report, measure

    res = measure(population=args.population, rounds=args.rounds, cost_scale=args.cost_scale, seed=args.seed)
    return _print(args, res, lambda: format_report(res))


def _envs_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--num-envs", type=int, nargs="+", default=[2, 4, 8, 16], metavar="N", help="vector sizes (default: 2 4 8 16)"
    )
    p.add_argument("--steps", type=int, default=250, help="environment steps per timed loop (default: 250)")
    p.add_argument("--repeats", type=int, default=5, help="interleaved rounds (default: 5)")
    p.add_argument(
        "--env", default="cpgwalk/CPGWalk-v0", help="cpgwalk/CPGWalk-v0 or cpgwalk/JointWalk-v0 (default: CPGWalk)"
    )
    p.add_argument("--physics", default=None, help="cpgwalk physics profile (default: accurate)")
    p.add_argument("--no-anchor", action="store_true", help="skip Gymnasium's MuJoCo Humanoid-v5")
    p.add_argument("--seed", type=int, default=0, help="seed of the actions and episodes (default: 0)")


def _envs(args: argparse.Namespace) -> int:
    """2 without Gymnasium (or without MuJoCo for the anchor)."""
    from ..bench.envs import format_report, measure

    try:
        res = measure(
            num_envs=args.num_envs,
            steps=args.steps,
            repeats=args.repeats,
            env_id=args.env,
            physics=args.physics,
            anchor=not args.no_anchor,
            seed=args.seed,
        )
    except ImportError as e:
        print(f"cpgwalk bench envs: {e}", file=sys.stderr)
        return 2
    return _print(args, res, lambda: format_report(res))


#: The benchmarks, by subcommand name.
BENCHMARKS: dict[str, Benchmark] = {
    "cpg": Benchmark("Matsuoka oscillator steps/s: Rust against a plain NumPy loop (target >= 100x)", _cpg_args, _cpg),
    "sim": Benchmark(
        "simulation real-time factor per physics profile, 1 thread and all cores, medians with spread",
        _sim_args,
        _sim,
    ),
    "qea": Benchmark(
        "walking-objective evaluations/s on 1 and 2 threads (target >= 1.9x); --paper: a 20 x 50 optimization",
        _qea_args,
        _qea,
    ),
    "engines": Benchmark(
        "cpgwalk (rapier) against MuJoCo on the same robot and targets: steps/s, real-time factor, ratio, gait",
        _engines_args,
        _engines,
    ),
    "envs": Benchmark(
        "Gymnasium environment steps/s: 1 env and N-world vector envs against MuJoCo's Humanoid-v5 (gym extra)",
        _envs_args,
        _envs,
    ),
    "parallel": Benchmark(
        "a generation on Ray actors against threads (targets: 2 actors >= 1.8x, overhead < 5 %), and a simulated "
        "scale-out to N actors (needs the ray extra)",
        _parallel_args,
        _parallel,
    ),
    "viz": Benchmark(
        "Rerun logging time of a walking episode against its simulation time (target: under 10 percent)",
        _viz_args,
        _viz,
    ),
}


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> argparse.ArgumentParser:
    """Register ``bench`` (one nested parser per entry of :data:`BENCHMARKS`) on the ``cpgwalk`` subcommands."""
    p = sub.add_parser("bench", help="timing runs: " + ", ".join(BENCHMARKS), description="Timing runs (not tests).")
    what = p.add_subparsers(dest="what", metavar="WHAT", required=True)
    for name, b in BENCHMARKS.items():
        q = what.add_parser(name, help=_common.plain_help(b.help), description=b.help)
        b.add_arguments(q)
        q.add_argument("--json", action="store_true", help="print the result as JSON")
        q.set_defaults(handler=b.run)
    return p
