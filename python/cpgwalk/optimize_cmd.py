"""``cpgwalk optimize``: the QEA walking optimization from the command line (see ``EPILOG``).

Writes ``best.json`` (replay it: ``cpgwalk walk --params DIR/best.json``), ``history.csv`` and ``fitness.png``
into the output folder, and ``checkpoint.json`` after every generation (``--resume`` continues from it).
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from .cli import CliError

#: Rerun application id of optimization recordings.
APP_ID = "cpgwalk_optimize"
DESCRIPTION = "Optimize the CPG walking parameters with the QEA on the fitness of eq. (15) of simulated episodes."
EPILOG = """examples:
  cpgwalk optimize --out runs/a                       # the paper's size: population 20, 50 generations
  cpgwalk optimize --generations 5 --population 6 --steps 6 --names AX,AY,A_tau --bounds ax=2:5 --out runs/b
  cpgwalk optimize --resume runs/a/checkpoint.json --out runs/a   # continue after Ctrl-C (same arguments)
  cpgwalk walk --params runs/a/best.json --spawn      # watch the best gait
Ctrl-C stops between generations and writes the best so far (a generation is population x K episodes).
"""
HISTORY_COLUMNS = ("generation", "best", "mean", "worst", "evaluations", "wall_time")


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> argparse.ArgumentParser:
    """Register ``optimize`` on the ``cpgwalk`` subcommand parsers."""
    from .viz.sink import add_sink_args

    p = sub.add_parser(
        "optimize",
        help="optimize the walking parameters with the QEA (eq. 15)",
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
    q = p.add_argument_group("QEA")
    q.add_argument("--generations", type=int, default=50, help="generations incl. the first (default: 50)")
    q.add_argument("--population", type=int, default=20, help="population size (default: 20)")
    q.add_argument("--bits", type=int, default=16, help="bits per parameter (default: 16)")
    q.add_argument("--seed", type=int, default=0, help="run seed; episode seeds are seed, seed+1, ... (default: 0)")
    q.add_argument("--threads", type=int, default=None, help="worker threads (default: one per core)")
    s = p.add_argument_group("search space and episodes")
    s.add_argument(
        "--params",
        metavar="PRESET|FILE",
        default="walk",
        help="base parameters: a preset name or a JSON file (WalkParams fields, or a best.json) (default: walk)",
    )
    s.add_argument("--names", metavar="AX,AY,...", default=None, help="optimized fields (default: the paper's 8)")
    s.add_argument(
        "--bounds",
        metavar="NAME=LO:HI",
        action="append",
        default=[],
        help="override a default bound (cm for ax, ay, az, zc); repeatable",
    )
    s.add_argument("--episodes-per-candidate", type=int, default=1, metavar="K", help="episodes averaged (default: 1)")
    s.add_argument("--steps", type=int, default=15, help="steps of a complete episode (default: 15)")
    s.add_argument("--max-time", type=float, default=None, metavar="S", help="episode time limit, s (default: 20)")
    s.add_argument(
        "--physics",
        default="fast",
        metavar="PROFILE",
        help="the search's physics profile: reference, accurate or fast (default: fast)",
    )
    s.add_argument(
        "--dt",
        type=float,
        default=None,
        metavar="S",
        help="physics time step, s, overriding the profile's (default: the profile's)",
    )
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
        "--rescore-physics",
        default="accurate",
        metavar="PROFILE",
        help="the re-scoring's physics profile (default: accurate, what `cpgwalk walk` replays)",
    )
    o = p.add_argument_group("output")
    o.add_argument("--out", type=Path, default=Path("optimize_out"), metavar="DIR", help="output folder")
    o.add_argument(
        "--checkpoint-every-generation",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="write DIR/checkpoint.json after every generation (default: on)",
    )
    o.add_argument("--resume", type=Path, default=None, metavar="CHECKPOINT", help="continue from a checkpoint")
    o.add_argument("--quiet", action="store_true", help="no progress display")
    add_sink_args(p, default_save=None)
    p.set_defaults(handler=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Run ``cpgwalk optimize`` with parsed arguments; returns the exit status (130 after Ctrl-C)."""
    import cpgwalk

    base = _base_params(args.params)
    bounds = _parse_bounds(args.bounds)
    names = None if args.names is None else [n.strip() for n in args.names.split(",") if n.strip()]
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    if args.resume is not None and not args.resume.is_file():
        raise CliError(f"--resume {args.resume}: no such file")
    rec = _open_recording(args)
    bar = None if args.quiet else ProgressLine(args.generations, sys.stderr)

    def progress(record: cpgwalk.GenerationProgress) -> None:
        if bar is not None:
            bar.update(record)
        if rec is not None:
            from . import viz

            viz.log_optimization({k: np.asarray([v]) for k, v in record._asdict().items()}, rec)

    options = cpgwalk.EpisodeOptions(dt=args.dt)
    if args.rescore_top < 0:
        raise CliError(f"--rescore-top {args.rescore_top}: must be >= 0")
    t0 = time.perf_counter()
    result = cpgwalk.optimize(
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
        checkpoint=out / "checkpoint.json" if args.checkpoint_every_generation else None,
        resume=args.resume,
        bits=args.bits,
        progress=progress,
        options=options,
    )
    wall = time.perf_counter() - t0
    if bar is not None:
        bar.close()
    written = [result.save(out / "best.json"), write_history_csv(result.history, out / "history.csv")]
    written.append(plot_fitness(result.history, out / "fitness.png", title=_title(result)))
    if rec is not None:
        _log_best_gait(result, rec)
        from . import viz

        viz.close_sink(rec, args)
    print(summary(result, wall, written))
    if result.stopped == "stopped":
        resume = out / "checkpoint.json"
        print(f"interrupted: the best so far is written; continue with --resume {resume}", file=sys.stderr)
        return 130
    return 0


def _base_params(spec: str) -> Any:
    import cpgwalk

    from .walk_cmd import params_from_file

    path = Path(spec)
    if spec.endswith(".json") or path.is_file():
        return params_from_file(path)
    try:
        return cpgwalk.WalkParams.preset(spec)
    except ValueError as exc:
        raise CliError(f"--params {spec}: not a file, and {' '.join(str(exc).split())}") from None


def _parse_bounds(items: list[str]) -> dict[str, tuple[float, float]] | None:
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
            raise CliError(f"--bounds {item!r}: expected NAME=LO:HI, e.g. ax=2:5") from None
    return bounds


def _open_recording(args: argparse.Namespace) -> Any:
    from . import viz

    if not (args.save or args.spawn or args.connect or args.serve):
        return None
    try:
        rec = viz.open_sink(args, APP_ID, blueprint=viz.make_optimization_blueprint())
    except ImportError as exc:
        raise CliError(str(exc)) from None
    where = viz.sink_description(args)
    if where:
        print(f"recording: {where}", file=sys.stderr)
    return rec


def _log_best_gait(result: Any, rec: Any) -> None:
    """The best candidate's first episode, simulated again (on the re-scoring profile if there was one, else
    on the search's) and logged beside the fitness curves."""
    import cpgwalk

    from . import viz

    s = result.settings
    episode = dict(s["rescore_options"] or s["episode_options"])
    episode["early_stop"] = False
    for k in ("steps", "max_time"):
        episode.pop(k, None)
    kwargs: dict[str, Any] = {"steps": s["steps"], "seed": s["episode_seeds"][0]}
    if s["max_time"] is not None:
        kwargs["max_time"] = s["max_time"]
    rollout = cpgwalk.walk(result.params, **kwargs, **episode)
    viz.log_rollout(rollout, rec)


class ProgressLine:
    """A one-line progress display: generation, best and mean fitness, evaluations/s, elapsed and ETA.

    On a terminal the line is redrawn in place; otherwise (a log file, CI) one line is printed per generation.
    """

    def __init__(self, generations: int, out: TextIO) -> None:
        self.generations = generations
        self.out = out
        self.tty = bool(getattr(out, "isatty", lambda: False)())
        self.start = time.perf_counter()
        #: (time, evaluations, generations) the rates are measured from: the start of a fresh run, or the
        #: first generation seen when resuming (the earlier ones ran in another process).
        self.base: tuple[float, int, int] | None = None
        self.width = 0

    def line(self, r: Any) -> str:
        """The display of history record ``r`` (a :class:`~cpgwalk.optimize.GenerationProgress`)."""
        now = time.perf_counter()
        done = int(r.generation) + 1
        if self.base is None:
            self.base = (self.start, 0, 0) if done == 1 else (now, int(r.evaluations), done)
        t0, e0, g0 = self.base
        elapsed, gens = now - t0, done - g0
        rate = f"{(int(r.evaluations) - e0) / elapsed:.2f}" if gens > 0 and elapsed > 0 else "-"
        if done >= self.generations:
            eta = "done"
        else:
            eta = _clock((self.generations - done) * elapsed / gens) if gens > 0 else "-"
        return (
            f"gen {done}/{self.generations} | best {r.best:.6g} | mean {r.mean:.4g} | "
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


def write_history_csv(history: dict[str, Any], path: Path) -> Path:
    """One row per generation: generation, best, mean, worst, evaluations, wall_time (s)."""
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(HISTORY_COLUMNS)
        cols = [np.asarray(history[c]) for c in HISTORY_COLUMNS]
        for row in zip(*cols, strict=True):
            w.writerow([repr(v.item()) if isinstance(v.item(), float) else v.item() for v in row])
    return path


def plot_fitness(history: dict[str, Any], path: Path, *, title: str = "") -> Path:
    """Best, mean and worst fitness per generation (log scale), as a PNG (matplotlib's Agg canvas)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    fig = Figure(figsize=(7, 4), dpi=120)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    g = np.asarray(history["generation"])
    ax.plot(g, history["worst"], color="#db4437", alpha=0.35, lw=1, label="worst of generation")
    ax.plot(g, history["mean"], color="#4285f4", lw=1.2, label="mean of generation")
    ax.plot(g, history["best"], color="#2ea043", lw=2, label="best so far")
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


def _title(result: Any) -> str:
    s = result.settings
    return (
        f"QEA: population {s['population']}, {result.generations} generations, kx {s['kx']:g}, ky {s['ky']:g}, "
        f"K {s['episodes_per_candidate']}, seed {result.seed}"
    )


def summary(result: Any, wall_s: float, written: list[Path]) -> str:
    """What the command prints at the end."""
    m = result.metrics
    lines = [
        f"stopped: {result.stopped} after {result.generations} generations, {result.evaluations} candidates "
        f"in {wall_s:.1f} s",
        f"best fitness: {result.fitness:.6g} on the {result.settings.get('physics')} profile "
        f"({m['end_reason']}, {m['steps']} steps, {m['mean_speed']:.4f} m/s, sum |Perr| {m['perr_sum']:.3f} m)",
        *_rescore_lines(result),
        *_stats_lines(result),
        "best parameters: " + ", ".join(f"{n} {v:.4g}" for n, v in zip(result.names, result.x, strict=True)),
        "wrote: " + ", ".join(str(p) for p in written),
        f"replay: cpgwalk walk --params {written[0]} --seed {result.settings['episode_seeds'][0]}"
        + (f" --steps {result.settings['steps']}" if result.settings["steps"] != 15 else ""),
    ]
    return "\n".join(lines)


def _rescore_lines(result: Any) -> list[str]:
    """The re-scoring's summary: the result's fitness on the re-scoring profile and the candidates compared."""
    if not result.rescored:
        return []
    m = result.rescore_metrics
    phys = result.settings.get("rescore_physics")
    ranked = ", ".join(f"{c['search_fitness']:.6g} -> {c['fitness']:.6g}" for c in result.rescored)
    return [
        f"re-scored on {phys}: {result.rescore_fitness:.6g} ({m['end_reason']}, {m['steps']} steps, "
        f"{m['mean_speed']:.4f} m/s, sum |Perr| {m['perr_sum']:.3f} m)",
        f"top {len(result.rescored)} re-scored (search -> {phys}): {ranked}",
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
