"""``cpgwalk optimize``: the walking optimization from the command line (see ``EPILOG``): the QEA, CMA-ES, a GA or
random search (``--optimizer``).

Writes ``best.json`` (replay it: ``cpgwalk walk --params DIR/best.json``), ``history.csv`` and ``fitness.png``
into ``--out``, and ``checkpoint.json`` after every generation (``--resume`` continues from it).
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import sys
import time
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from .. import _core
from . import _common

#: Rerun application id of optimization recordings.
APP_ID = "cpgwalk_optimize"
DESCRIPTION = (
    "Optimize the CPG walking parameters on the fitness of eq. (15) of simulated episodes, with the paper's QEA "
    "or another optimizer (--optimizer)."
)
EPILOG = """examples:
  cpgwalk optimize --out runs/a                       # the paper's size: population 20, 50 generations
  cpgwalk optimize --generations 5 --population 6 --steps 6 --names AX,AY,A_tau --bounds ax=2:5 --out runs/b
  cpgwalk optimize --optimizer cmaes --max-evaluations 1000 --out runs/c   # CMA-ES, 1,000 candidates
  cpgwalk optimize --resume runs/a/checkpoint.json --out runs/a   # continue after Ctrl-C (same arguments)
  cpgwalk walk --params runs/a/best.json --spawn      # watch the best gait
Ctrl-C stops between generations and writes the best so far (a generation is population x K episodes).
"""
#: The files of a run in ``--out``: a folder holding one of them is not written over without ``--force``.
RESULTS = ("best.json", "checkpoint.json", "history.csv")
#: Columns of ``history.csv``: the optimizer's history record, one row per generation (from the core).
HISTORY_COLUMNS = tuple(_core.HISTORY_COLUMNS)


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> argparse.ArgumentParser:
    """Register ``optimize`` on the ``cpgwalk`` subcommand parsers."""
    from ..viz.sink import add_sink_args

    p = sub.add_parser(
        "optimize",
        help="optimize the walking parameters with the QEA, CMA-ES, a GA or random search (eq. 15)",
        description=DESCRIPTION,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    f = p.add_argument_group("fitness (eq. 15)")
    f.add_argument("--kx", type=float, default=500.0, help="weight of T1/d, s/m (default: 500, the paper)")
    f.add_argument(
        "--ky", type=float, default=100.0, help="weight of sum |Perr|, per m (default: 100; paper: 100, 200)"
    )
    f.add_argument("--fall-penalty", type=float, default=None, metavar="BP", help="BP (default: 1e5)")
    q = p.add_argument_group("optimizer")
    add_optimizer_args(q)
    q.add_argument("--generations", type=int, default=50, help="generations incl. the first (default: 50)")
    q.add_argument(
        "--max-evaluations",
        type=int,
        default=None,
        metavar="N",
        help="candidate budget: stop before a generation that would exceed it (default: none)",
    )
    q.add_argument(
        "--population",
        type=int,
        default=None,
        help="population size (default: the optimizer's: QEA 20, CMA-ES 4 + 3 ln D, GA 20, random 20)",
    )
    q.add_argument("--bits", type=int, default=None, help="bits per parameter, the QEA only (default: 16)")
    q.add_argument("--seed", type=int, default=0, help="run seed; episode seeds are seed, seed+1, ... (default: 0)")
    _common.add_threads(q, what="worker threads simulating the population")
    _common.add_ray(q)
    s = p.add_argument_group("search space and episodes")
    _common.add_params(s, what="base parameters, supplying every field not optimized")
    s.add_argument("--names", metavar="AX,AY,...", default=None, help="optimized fields (default: the paper's 8)")
    s.add_argument(
        "--bounds",
        metavar="NAME=LO:HI",
        action="append",
        default=[],
        help="override a default bound (cm for ax, ay, az, zc); repeatable",
    )
    s.add_argument("--episodes-per-candidate", type=int, default=1, metavar="K", help="episodes averaged (default: 1)")
    s.add_argument(
        "--seed-schedule",
        choices=("run", "generation"),
        default="run",
        help="episode seeds: the same K in every generation (run) or fresh K per generation, shared by its "
        "candidates (generation) (default: run)",
    )
    s.add_argument("--steps", type=int, default=15, help="steps of a complete episode (default: 15)")
    s.add_argument("--max-time", type=float, default=None, metavar="S", help="episode time limit, s (default: 20)")
    _common.add_model(s)
    _common.add_physics(s, default="fast", what="the search")
    s.add_argument(
        "--early-stop",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="end hopeless search episodes early: no step for 3 s, or tipping over (default: on)",
    )
    s.add_argument(
        "--rescore-top",
        type=int,
        default=3,
        metavar="K",
        help="re-score the K best candidates on --rescore-physics with full episodes; 0: off (default: 3)",
    )
    s.add_argument(
        "--rescore-episodes",
        type=int,
        default=None,
        metavar="N",
        help="episodes per re-scored candidate (default: the search's K)",
    )
    s.add_argument(
        "--validate",
        choices=("mujoco", "mujoco-search"),
        default=None,
        help="a second engine: mujoco also simulates the re-scored candidates in MuJoCo and keeps the one whose "
        "worse engine is best; mujoco-search also scores every search episode by the worse engine (default: "
        "rapier only; the mujoco extra)",
    )
    s.add_argument(
        "--rescore-physics",
        default="accurate",
        metavar="PROFILE",
        help="the re-scoring's physics profile (default: accurate, what `cpgwalk walk` replays)",
    )
    s.add_argument(
        "--perturbations",
        default=None,
        metavar="NAME",
        help="a named perturbation set of every episode (cpgwalk.PERTURBATIONS: nominal, trials; default: nominal)",
    )
    s.add_argument(
        "--reevaluate",
        type=int,
        default=0,
        metavar="N",
        help="re-evaluate the result on N fresh episodes (never trained on) on --rescore-physics; 0: off (default: 0)",
    )
    o = p.add_argument_group("output")
    _common.add_out(o, "optimize", what="directory of best.json, history.csv, fitness.png, checkpoint.json")
    o.add_argument(
        "--checkpoint-every-generation",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="write DIR/checkpoint.json after every generation (default: on)",
    )
    o.add_argument("--resume", type=Path, default=None, metavar="CHECKPOINT", help="continue from a checkpoint")
    o.add_argument(
        "--force",
        action="store_true",
        help="replace the run already in --out (without it, an --out that holds best.json or checkpoint.json is "
        "refused)",
    )
    o.add_argument("--quiet", action="store_true", help="no progress display")
    add_sink_args(p, default_save=None)
    p.set_defaults(handler=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Run ``cpgwalk optimize`` with parsed arguments; returns the exit status (130 after Ctrl-C)."""
    from .. import viz
    from ..optimize import optimize
    from ..sim import EpisodeOptions, walk

    base = _common.load_params(args.params)
    bounds = _parse_bounds(args.bounds)
    names = None if args.names is None else [n.strip() for n in args.names.split(",") if n.strip()]
    out = _common.prepare_out(args.out, RESULTS, force=args.force, resume=args.resume is not None)
    rec = _common.open_recording(args, APP_ID, viz.make_optimization_blueprint)
    bar = None if args.quiet else ProgressLine(args.generations, sys.stderr, max_evaluations=args.max_evaluations)

    def progress(record: Any) -> None:
        if bar is not None:
            bar.update(record)
        if rec is not None:
            viz.log_optimization({c: np.asarray([getattr(record, c)]) for c in HISTORY_COLUMNS}, rec)

    t0 = time.perf_counter()
    try:
        result = _optimize(args, optimize, base, bounds, names, out, progress, EpisodeOptions)
    except KeyboardInterrupt:
        if bar is not None:
            bar.close()
        print(
            "interrupted while the workers simulated a generation: the checkpoint holds the last complete one; "
            f"continue with --resume {out / 'checkpoint.json'}",
            file=sys.stderr,
        )
        return 130
    wall = time.perf_counter() - t0
    if bar is not None:
        bar.close()
    best = out / "best.json"
    result.save(best)
    written = [best, write_history_csv(result.history, out / "history.csv")]
    written.append(plot_fitness(result.history, out / "fitness.png", title=_title(result, args)))
    replay = replay_settings(result, args)
    if rec is not None:
        viz.log_rollout(walk(result.params, **{k: v for k, v in replay.items() if v is not None}), rec)
        _common.close_recording(rec, args)
    print(summary(result, args, wall, written, replay=replay_command(best, replay)))
    if result.stop_reason == "stopped":
        resume = out / "checkpoint.json"
        print(f"interrupted: the best so far is written; continue with --resume {resume}", file=sys.stderr)
        return 130
    return 0


def _optimize(
    args: argparse.Namespace,
    optimize: Any,
    base: Any,
    bounds: Any,
    names: Any,
    out: Path,
    progress: Any,
    episode_options: Any,
) -> Any:
    """The :func:`cpgwalk.optimize` call of the parsed arguments."""
    return optimize(
        kx=args.kx,
        ky=args.ky,
        fall_penalty=args.fall_penalty,
        generations=args.generations,
        population=args.population,
        threads=args.threads,
        seed=args.seed,
        params=base,
        names=names,
        bounds=bounds,
        episodes_per_candidate=args.episodes_per_candidate,
        steps=args.steps,
        max_time=args.max_time,
        physics=args.physics,
        early_stop=args.early_stop,
        rescore_top=args.rescore_top,
        rescore_physics=args.rescore_physics,
        rescore_episodes=args.rescore_episodes,
        validate=args.validate,
        reevaluate=args.reevaluate,
        checkpoint=out / "checkpoint.json" if args.checkpoint_every_generation else None,
        resume=args.resume,
        bits=args.bits,
        optimizer=args.optimizer,
        optimizer_options=optimizer_options(args),
        max_evaluations=args.max_evaluations,
        progress=progress,
        options=episode_options(dt=args.dt, perturbations=args.perturbations),
        model=None if args.model is None else os.fspath(args.model),
        seed_schedule=args.seed_schedule,
        executor=_common.executor_of(args),
    )


def add_optimizer_args(group: Any) -> None:
    """``--optimizer NAME`` and ``--optimizer-option KEY=VALUE`` (:mod:`cpgwalk.optimizers`)."""
    from ..optimizers import NAMES

    group.add_argument(
        "--optimizer",
        choices=NAMES,
        default="qea",
        help="qea: the paper's QEA; cmaes: CMA-ES (the cmaes package); ga: pymoo's GA (extra `optimizers`); "
        "random: random search (default: qea)",
    )
    group.add_argument(
        "--optimizer-option",
        metavar="KEY=VALUE",
        action="append",
        default=[],
        help="an option of the chosen optimizer, VALUE read as JSON if it can be (e.g. sigma0=0.2, "
        "lr_adapt=true); repeatable; the QEA takes --bits instead",
    )


def optimizer_options(args: argparse.Namespace) -> dict[str, Any] | None:
    """The ``--optimizer-option`` items as a dict (None if none): VALUE as JSON if it parses, else the text."""
    if not args.optimizer_option:
        return None
    out: dict[str, Any] = {}
    for item in args.optimizer_option:
        key, sep, text = item.partition("=")
        if not (sep and key.strip()):
            raise _common.CliError(f"--optimizer-option {item!r}: expected KEY=VALUE, e.g. sigma0=0.2")
        try:
            out[key.strip()] = json.loads(text)
        except json.JSONDecodeError:
            out[key.strip()] = text
    return out


def _parse_bounds(items: list[str]) -> dict[str, tuple[float, float]] | None:
    """``--bounds NAME=LO:HI`` items; only their syntax is checked here (the core checks the values)."""
    if not items:
        return None
    bounds: dict[str, tuple[float, float]] = {}
    for item in items:
        name, sep, rng = item.partition("=")
        lo, sep2, hi = rng.partition(":")
        try:
            if not (sep and sep2):
                raise ValueError
            bounds[name.strip()] = (float(lo), float(hi))
        except ValueError:
            raise _common.CliError(f"--bounds {item!r}: expected NAME=LO:HI, e.g. ax=2:5") from None
    return bounds


def replay_settings(result: Any, args: argparse.Namespace) -> dict[str, Any]:
    """The ``cpgwalk walk`` settings of the result's first episode (None: walk's default): the re-scored
    episode if there was re-scoring, else the search's (which may have ended early)."""
    physics, dt = (args.rescore_physics, None) if result.rescored else (args.physics, args.dt)
    return {
        "seed": result.settings["episode_seeds"][0],
        "steps": args.steps,
        "physics": physics,
        "max_time": args.max_time,
        "dt": dt,
        "perturbations": args.perturbations,
        "model": None if args.model is None else os.fspath(args.model),
    }


def replay_command(best: Path, replay: dict[str, Any]) -> str:
    """The command line that replays ``best`` with the :func:`replay_settings`."""
    flags = "".join(f" --{k.replace('_', '-')} {v}" for k, v in replay.items() if v is not None)
    return f"cpgwalk walk --params {best}{flags}"


class ProgressLine:
    """A one-line progress display: generation, best and mean fitness, evaluations/s, elapsed and ETA.

    With a candidate budget (``max_evaluations``) the line also shows the candidates against it, and the ETA is
    that of whichever limit comes first (an optimizer's population, and so its generations, may vary).
    On a terminal the line is redrawn in place; otherwise (a log file, CI) one line is printed per generation.
    """

    def __init__(self, generations: int, out: TextIO, max_evaluations: int | None = None) -> None:
        self.generations = generations
        self.max_evaluations = max_evaluations
        self.out = out
        self.tty = bool(getattr(out, "isatty", lambda: False)())
        self.start = time.perf_counter()
        #: (time, evaluations, generations) the rates are measured from: the start of a fresh run, or the
        #: first generation seen when resuming (the earlier ones ran in another process).
        self.base: tuple[float, int, int] | None = None
        self.width = 0

    def line(self, r: Any) -> str:
        """The display of generation record ``r`` (a :class:`cpgwalk.GenerationRecord`)."""
        now = time.perf_counter()
        done = int(r.generation) + 1
        if self.base is None:
            self.base = (self.start, 0, 0) if done == 1 else (now, int(r.nfev), done)
        t0, e0, g0 = self.base
        elapsed, gens = now - t0, done - g0
        evals = int(r.nfev) - e0
        rate = f"{evals / elapsed:.2f}" if gens > 0 and elapsed > 0 else "-"
        remaining = [(self.generations - done) * elapsed / gens] if gens > 0 else []
        budget = ""
        if self.max_evaluations is not None:
            budget = f" ({int(r.nfev)}/{self.max_evaluations} candidates)"
            if evals > 0:
                remaining.append(max(self.max_evaluations - int(r.nfev), 0) * elapsed / evals)
        finished = done >= self.generations or (self.max_evaluations is not None and r.nfev >= self.max_evaluations)
        eta = "done" if finished else (_clock(min(remaining)) if remaining else "-")
        return (
            f"gen {done}/{self.generations}{budget} | best {r.best:.6g} | mean {r.mean:.4g} | "
            f"{rate} eval/s | {_clock(now - self.start)} elapsed, ETA {eta}"
        )

    def update(self, r: Any) -> None:
        """Show record ``r``."""
        text = self.line(r)
        if self.tty:
            pad = max(self.width - len(text), 0)
            self.out.write("\r" + text + " " * pad)
            self.width = len(text)
        else:
            self.out.write(text + "\n")
        self.out.flush()

    def close(self) -> None:
        """End the display (a newline after the in-place line)."""
        if self.tty and self.width:
            self.out.write("\n")
            self.out.flush()


def _clock(seconds: float) -> str:
    s = round(seconds)
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60:02d}:{s % 60:02d}"


def write_history_csv(history: Any, path: Path) -> Path:
    """One row per generation, the columns of :data:`HISTORY_COLUMNS` (floats at full precision), written to
    a temporary file and renamed (a run killed while writing leaves no half file)."""
    tmp = path.with_name(path.name + ".tmp")
    with tmp.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(HISTORY_COLUMNS)
        cols = [np.asarray(getattr(history, c)).tolist() for c in HISTORY_COLUMNS]
        for row in zip(*cols, strict=True):
            w.writerow([repr(v) if isinstance(v, float) else v for v in row])
    tmp.replace(path)
    return path


def plot_fitness(history: Any, path: Path, *, title: str = "") -> Path:
    """Best, mean and worst fitness per generation (log scale, linear if a fitness is not positive: ``--kx 0
    --ky 0`` scores 0), as a PNG (matplotlib's Agg canvas)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    fig = Figure(figsize=(7, 4), dpi=120)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    g = np.asarray(history.generation)
    ax.plot(g, history.worst, color="#db4437", alpha=0.35, lw=1, label="worst of generation")
    ax.plot(g, history.mean, color="#4285f4", lw=1.2, label="mean of generation")
    ax.plot(g, history.best, color="#2ea043", lw=2, label="best so far")
    values = np.concatenate([np.asarray(c, dtype=float) for c in (history.worst, history.mean, history.best)])
    finite = values[np.isfinite(values)]
    if finite.size and (finite > 0).all():
        ax.set_yscale("log")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("generation")
    ax.set_ylabel("fitness (eq. 15, lower is better)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    if title:
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    return path


def _title(result: Any, args: argparse.Namespace) -> str:
    name = {"qea": "QEA", "cmaes": "CMA-ES", "ga": "GA", "random": "random search"}.get(args.optimizer, args.optimizer)
    return (
        f"{name}: {result.nfev} candidates in {result.nit} generations, kx {args.kx:g}, ky {args.ky:g}, "
        f"K {args.episodes_per_candidate}, seed {result.seed}"
    )


def summary(result: Any, args: argparse.Namespace, wall_s: float, written: list[Path], *, replay: str) -> str:
    """What the command prints at the end."""
    lines = [
        f"stopped: {result.stop_reason} after {result.nit} generations, {result.nfev} candidates in {wall_s:.1f} s",
        f"best fitness: {result.fun:.6g} on the {args.physics} profile "
        f"({_episode_text(result.metrics, result.episodes)})",
        *_rescore_lines(result, args),
        *_reevaluation_lines(result, args),
        *_stats_lines(result),
        "best parameters: " + ", ".join(f"{n} {v:.4g}" for n, v in zip(result.names, result.x, strict=True)),
        "wrote: " + ", ".join(str(p) for p in written),
        f"replay: {replay}",
    ]
    return "\n".join(lines)


def _episode_text(m: Any, episodes: list[Any]) -> str:
    """End reasons, steps, speed and lateral error of a candidate's episodes (metrics: their mean)."""
    reasons = [e.end_reason for e in episodes]
    ends = ", ".join(r if len(reasons) == 1 else f"{r} x{reasons.count(r)}" for r in dict.fromkeys(reasons))
    return f"{ends}, {m['steps']:g} steps, {m['mean_speed']:.4f} m/s, sum |Perr| {m['perr_sum']:.3f} m"


def _rescore_lines(result: Any, args: argparse.Namespace) -> list[str]:
    """The re-scoring's summary: the result's fitness on the re-scoring profile and the candidates compared."""
    if not result.rescored:
        return []
    phys = args.rescore_physics
    mine = next(c for c in result.rescored if np.array_equal(c.x, result.x))
    ranked = ", ".join(f"{c.search_fun:.6g} -> {c.fun:.6g}" for c in result.rescored)
    lines = [
        f"re-scored on {phys}: {result.rescore_fun:.6g} ({_episode_text(result.rescore_metrics, mine.episodes)})",
        f"top {len(result.rescored)} re-scored (search -> {phys}): {ranked}",
    ]
    if mine.validation_fun is not None:
        worse = ", ".join(f"{max(c.fun, c.validation_fun):.6g}" for c in result.rescored)
        lines += [
            f"validated in MuJoCo: {mine.validation_fun:.6g} "
            f"({_episode_text(mine.validation_metrics, mine.validation_episodes)})",
            f"worse engine of the top {len(result.rescored)} (the result is the lowest): {worse}",
        ]
    return lines


def _reevaluation_lines(result: Any, args: argparse.Namespace) -> list[str]:
    """The result on fresh episodes: its fitness and how often it fell."""
    if result.reevaluation_fun is None:
        return []
    n = len(result.reevaluation_episodes)
    text = _episode_text(result.reevaluation_metrics, result.reevaluation_episodes)
    return [
        f"re-evaluated on {n} fresh episodes ({args.rescore_physics}): {result.reevaluation_fun:.6g}, "
        f"fall rate {result.reevaluation_fall_rate:.2f} ({text})"
    ]


def _stats_lines(result: Any) -> list[str]:
    """What the search simulated, and what its early ends saved."""
    st = result.search_stats
    if not st:
        return []
    ends = ", ".join(f"{k} {v}" for k, v in st["ends"].items() if v)
    return [
        f"search simulated {st['simulated_s']:.0f} s in {st['episodes']} episodes ({ends}); early ends saved "
        f"{100 * st['saved_share']:.0f} % of {st['full_length_s']:.0f} s"
    ]
