"""``cpgwalk experiment``: rerun the paper's comparisons (Figs. 3-5, Sec. 3.4) and write CSV, PNG and summary."""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path
from typing import Any

from . import _common

DESCRIPTION = (
    "Rerun one of the paper's experiments: every trial into trials.csv, the figure in the paper's layout "
    "(figure.png, bars with 95 % confidence intervals) and summary.md, which states whether each of the "
    "paper's claims holds here, with the numbers."
)
EPILOG = f"""examples:
  cpgwalk experiment --list
  cpgwalk experiment fig3                         # default size, into {_common.default_out("experiment-fig3")}
  cpgwalk experiment fig4 --trials 50 --out results/fig4
  cpgwalk experiment fig5 --runs 5 --generations 20 --population 12
  cpgwalk experiment sec34 --runs 3 --generations 10
  cpgwalk experiment fig5 --optimizer cmaes --validate mujoco
  cpgwalk experiment optimizers --budgets 1000 --seeds 3 --ray   # the optimizer study (resumes when rerun)
  cpgwalk experiment transfer --seeds 0 1 2 3     # rapier's choice against the MuJoCo-validated one
  cpgwalk experiment survival                     # time to fall, Kaplan-Meier, from uncut episodes
  cpgwalk experiment pushes                       # pushes by direction, impulse and gait phase
  cpgwalk experiment phases                       # the Sec. 2.2 phase lags, open and closed loop
  cpgwalk experiment transport                    # mechanical cost of transport from the servo work
  cpgwalk experiment stability --ray              # Figs. 3, 4, 5, Sec. 3.4 with each assumption varied
  cpgwalk experiment all --dry-run                # every committed result: the plan and its wall time
"""
#: Options of the experiments that run optimizations: (flag, Config field, type, help).
_OPTIMIZATION_FLAGS = (
    ("--runs", "runs", int, "optimization runs (seeds --seed, --seed + 1, ...)"),
    ("--generations", "generations", int, "generations per run, the initial population included"),
    ("--population", "population", int, "population size"),
    ("--kx", "kx", float, "weight kx of the inverse speed in eq. (15)"),
)
_METAVARS = {"runs": "R", "generations": "G", "population": "P", "kx": "KX"}
#: The files of an experiment in ``--out``: a folder holding one of them is not written over without ``--force``.
RESULTS = ("trials.csv", "summary.md")
#: Flags copied into the Config field of the same name when given.
_CONFIG_FLAGS = ("trials", "out", "threads", "seed", "max_time", "physics", "dt")
#: Flags of some experiments only, copied likewise when given.
_OPTIONAL_CONFIG_FLAGS = ("episodes_per_candidate", "search_perturbations", "seed_schedule", "optimizer", "validate")


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> argparse.ArgumentParser:
    """Register ``experiment`` (one sub-command per experiment) on the ``cpgwalk`` subcommand parsers."""
    from ..experiments import EXPERIMENTS

    p = sub.add_parser(
        "experiment",
        help="rerun one of the paper's experiments (fig3, fig4, fig5, sec34) into CSV, PNG and summary",
        description=DESCRIPTION,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--list", action="store_true", help="list the experiments and exit")
    p.set_defaults(handler=run, experiment=None)
    names = p.add_subparsers(dest="experiment", metavar="NAME")
    for name, e in EXPERIMENTS.items():
        defaults = e.config_type()
        q = names.add_parser(
            name,
            help=_common.plain_help(e.summary),
            description=(e.module.__doc__ or e.summary).replace("``", ""),
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        _common_flags(q, name, defaults)
        fields = {f.name for f in dataclasses.fields(defaults)}
        for flag, field, kind, text in _OPTIMIZATION_FLAGS:
            if field in fields:
                q.add_argument(
                    flag,
                    type=kind,
                    default=None,
                    metavar=_METAVARS[field],
                    help=f"{text} (default: {getattr(defaults, field):g})",
                )
        if "optimizer" in fields:
            from ..optimizers import NAMES

            q.add_argument(
                "--optimizer",
                choices=NAMES,
                default=None,
                help=f"the searches' optimizer (default: {defaults.optimizer})",
            )
        if "validate" in fields:
            q.add_argument(
                "--validate",
                choices=("mujoco", "mujoco-search"),
                default=None,
                help="also simulate each search's re-scored candidates in MuJoCo and keep the one whose worse "
                "engine is best; mujoco-search: every search episode too (default: rapier only)",
            )
        if "kys" in fields:
            q.add_argument(
                "--ky",
                type=float,
                nargs="+",
                default=None,
                metavar="KY",
                help=f"the ky values compared, increasing (default: {' '.join(f'{k:g}' for k in defaults.kys)})",
            )
            q.add_argument(
                "--search-box",
                type=float,
                default=None,
                metavar="F",
                help=(
                    f"search each parameter within its base value x (1 -+ F) (default: {defaults.search_box}); "
                    "0: the optimizer's default bounds"
                ),
            )
        if "seed_schedule" in fields:
            q.add_argument(
                "--episodes-per-candidate",
                type=int,
                default=None,
                metavar="K",
                help=f"episodes of the robust fitness per candidate (default: {defaults.episodes_per_candidate})",
            )
            q.add_argument(
                "--search-perturbations",
                default=None,
                metavar="NAME",
                help=f"perturbation set of the search's episodes (default: {defaults.search_perturbations})",
            )
            q.add_argument(
                "--seed-schedule",
                choices=("run", "generation"),
                default=None,
                help=f"episode seeds of the search (see cpgwalk optimize; default: {defaults.seed_schedule})",
            )
        if "gaits" in fields and defaults.gaits:
            q.add_argument(
                "--gaits",
                nargs="+",
                default=None,
                metavar="GAIT",
                help=f"presets or parameter files (best.json) (default: {' '.join(defaults.gaits)})",
            )
        if "gyro_balance" in fields:
            q.add_argument(
                "--gyro-balance",
                type=float,
                nargs="*",
                default=None,
                metavar="G",
                help=(
                    "gyro balance gain scales (times OP3's) each condition also runs with; none: only off "
                    f"(default: {' '.join(f'{g:g}' for g in defaults.gyro_balance)})"
                ),
            )
        if "push_levels" in fields:
            for axis, unit in (("push", "N s"), ("slope", "degrees, > 0 uphill"), ("roughness", "mm")):
                levels = " ".join(f"{v:g}" for v in getattr(defaults, f"{axis}_levels"))
                q.add_argument(
                    f"--{axis}-levels",
                    type=float,
                    nargs="+",
                    default=None,
                    metavar="L",
                    help=f"levels of the {axis} sweep, {unit} (default: {levels})",
                )
        if "ky" in fields and "seed_schedule" not in fields:
            q.add_argument("--ky", type=float, default=None, help=f"weight ky of eq. (15) (default: {defaults.ky:g})")
        q.set_defaults(handler=run)
    _add_optimizers(names)
    _add_transfer(names)
    _add_all(names)
    _add_stability(names)
    return p


def _add_transfer(names: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """``experiment transfer``: rapier's choice against the MuJoCo-validated choice of the Fig. 5 search
    (:mod:`cpgwalk.experiments.transfer`)."""
    from ..experiments import transfer

    d = transfer.Config()
    q = names.add_parser(
        "transfer",
        help="the Fig. 5 search chosen on rapier alone and with MuJoCo validation, both gaits in both engines",
        description=(transfer.__doc__ or "").replace("``", ""),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    q.add_argument(
        "--seeds",
        type=int,
        nargs="+",
        default=None,
        metavar="S",
        help=f"search seeds (default: {' '.join(map(str, d.seeds))})",
    )
    q.add_argument(
        "--modes",
        nargs="+",
        choices=transfer.MODES,
        default=None,
        help=f"how each search's result is chosen (default: {' '.join(d.modes)})",
    )
    q.add_argument("--ky", type=float, default=None, help=f"weight ky of eq. (15) (default: {d.ky:g})")
    q.add_argument(
        "--rescore-top",
        type=int,
        default=None,
        metavar="N",
        help=f"candidates re-scored, and validated in MuJoCo (default: {d.rescore_top})",
    )
    q.add_argument(
        "--rescore-episodes",
        type=int,
        default=None,
        metavar="N",
        help="episodes per re-scored candidate, in each engine (default: the search's K)",
    )
    q.add_argument(
        "--trials", type=int, default=None, metavar="N", help=f"trials per gait and engine (default: {d.trials})"
    )
    q.add_argument(
        "--optimizer",
        default=None,
        metavar="NAME",
        help=f"the search's optimizer (default: {d.search.optimizer})",
    )
    _common.add_ray(q)
    _common.add_out(q, "experiment-transfer", what="folder of the comparison")
    q.set_defaults(handler=run_transfer)


def _add_all(names: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """``experiment all``: every committed results folder regenerated (:mod:`cpgwalk.experiments.regenerate`)."""
    from ..experiments import regenerate

    q = names.add_parser(
        "all",
        help="regenerate every results folder of docs/results (prints the plan and its expected wall time first)",
        description=(regenerate.__doc__ or "").replace("``", ""),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    q.add_argument("--out", type=Path, default=Path("docs/results"), help="the results folder (default: docs/results)")
    q.add_argument("--dry-run", action="store_true", help="print the plan and its expected wall time, run nothing")
    _common.add_ray(q)
    q.set_defaults(handler=run_all)


def _add_stability(names: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """``experiment stability``: Figs. 3, 4, 5 and Sec. 3.4 with one assumption varied at a time
    (:mod:`cpgwalk.experiments.stability`)."""
    from ..experiments import stability

    d = stability.Config()
    q = names.add_parser(
        "stability",
        help="the verdicts of Figs. 3, 4, 5 and Sec. 3.4 with each assumed number varied (resumable)",
        description=(stability.__doc__ or "").replace("``", ""),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    q.add_argument("--trials", type=int, default=None, metavar="N", help=f"seeds per condition (default: {d.trials})")
    q.add_argument(
        "--experiments",
        nargs="+",
        choices=tuple(stability.EXPERIMENTS),
        default=None,
        help="default: " + " ".join(d.experiments),
    )
    q.add_argument("--report", action="store_true", help="only rewrite README.md from the finished cells")
    _common.add_threads(q, what="simulation threads (the results do not depend on it)")
    _common.add_ray(q)
    _common.add_out(q, "experiment-stability", what="folder of the grid")
    q.set_defaults(handler=run_stability)


def run_stability(args: argparse.Namespace) -> int:
    """Run ``cpgwalk experiment stability`` with parsed arguments; returns the exit status."""
    from ..experiments import stability

    d = stability.Config()
    config = dataclasses.replace(
        d,
        trials=d.trials if args.trials is None else args.trials,
        experiments=d.experiments if args.experiments is None else tuple(args.experiments),
        threads=args.threads,
        out=args.out,
    )
    if args.report:
        print(stability.report(config.out, config))
        return 0
    print(stability.run(config, log=_log, executor=_common.executor_of(args)))
    return 0


def run_all(args: argparse.Namespace) -> int:
    """Run ``cpgwalk experiment all`` with parsed arguments; returns the exit status."""
    from ..experiments import regenerate

    if args.dry_run:
        print(regenerate.plan_text(regenerate.PLAN, args.out))
        return 0
    done = regenerate.run(args.out, ray=args.ray, log=_log)
    print(f"cpgwalk experiment all: regenerated {len(done)} folders: {', '.join(done) or 'none (all current)'}")
    return 0


def run_transfer(args: argparse.Namespace) -> int:
    """Run ``cpgwalk experiment transfer`` with parsed arguments; returns the exit status."""
    from ..experiments import transfer

    d = transfer.Config()
    search = d.search if args.optimizer is None else dataclasses.replace(d.search, optimizer=args.optimizer)
    config = dataclasses.replace(
        d,
        seeds=d.seeds if args.seeds is None else tuple(args.seeds),
        modes=d.modes if args.modes is None else tuple(args.modes),
        ky=d.ky if args.ky is None else args.ky,
        rescore_top=d.rescore_top if args.rescore_top is None else args.rescore_top,
        rescore_episodes=args.rescore_episodes,
        trials=d.trials if args.trials is None else args.trials,
        search=search,
        out=args.out,
    )
    transfer.run(config, log=_log, executor=_common.executor_of(args))
    print(f"wrote {config.out}/README.md, gaits.csv, trials.csv, transfer.json")
    return 0


def _add_optimizers(names: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """``experiment optimizers``: the optimizer study at equal episode budgets
    (:mod:`cpgwalk.experiments.optimizers`)."""
    from ..experiments import optimizers
    from ..optimizers import NAMES
    from ..sim import PERTURBATIONS

    d = optimizers.Config()
    q = names.add_parser(
        "optimizers",
        help="the QEA, CMA-ES, the GA and random search at equal episode budgets (checkpointed; resumes)",
        description=(optimizers.__doc__ or "").replace("``", ""),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    q.add_argument(
        "--optimizers",
        nargs="+",
        choices=NAMES,
        default=None,
        metavar="NAME",
        help=f"optimizers compared: {', '.join(NAMES)} (default: all)",
    )
    q.add_argument(
        "--budgets",
        type=int,
        nargs="+",
        default=None,
        metavar="EPISODES",
        help=f"search budgets in episodes (default: {' '.join(map(str, d.budgets))})",
    )
    q.add_argument(
        "--seeds",
        type=int,
        nargs="+",
        default=None,
        metavar="N",
        help=f"seeds per budget, one count per budget (default: {' '.join(map(str, d.seeds))})",
    )
    q.add_argument(
        "--episodes-per-candidate",
        type=int,
        default=None,
        metavar="K",
        help=f"perturbed episodes averaged per candidate (default: {d.episodes_per_candidate})",
    )
    q.add_argument(
        "--perturbations",
        default=None,
        metavar="NAME",
        help=f"perturbation set of every episode: {', '.join(PERTURBATIONS)} (default: {d.perturbations})",
    )
    q.add_argument(
        "--seed-schedule",
        choices=("run", "generation"),
        default=None,
        help=f"episode seeds of the search (see cpgwalk optimize; default: {d.seed_schedule})",
    )
    q.add_argument("--steps", type=int, default=None, metavar="N", help=f"steps per episode (default: {d.steps})")
    q.add_argument(
        "--max-time", type=float, default=None, metavar="S", help=f"episode time limit, s (default: {d.max_time:g})"
    )
    q.add_argument(
        "--rescore-top",
        type=int,
        default=None,
        metavar="N",
        help=f"best candidates re-scored on accurate (default: {d.rescore_top})",
    )
    q.add_argument(
        "--reevaluate",
        type=int,
        default=None,
        metavar="N",
        help=f"fresh episodes each result is re-evaluated on (default: {d.reevaluate})",
    )
    q.add_argument(
        "--population",
        type=int,
        default=None,
        metavar="P",
        help="one population size for every optimizer (default: each optimizer's own: QEA 20, CMA-ES 10, GA 20, "
        "random 20)",
    )
    q.add_argument(
        "--report",
        action="store_true",
        help="only rewrite runs.csv, README.md and the figures from the run records in --out",
    )
    _common.add_threads(q, what="simulation threads (the results do not depend on it)")
    _common.add_ray(q)
    _common.add_out(q, "experiment-optimizers", what="folder of the study (a study there resumes)")
    q.set_defaults(handler=run_optimizers)


#: ``experiment optimizers`` flags copied into its Config when given (tuples for the lists).
_STUDY_FLAGS = (
    "optimizers",
    "budgets",
    "seeds",
    "episodes_per_candidate",
    "perturbations",
    "seed_schedule",
    "steps",
    "max_time",
    "rescore_top",
    "reevaluate",
    "population",
    "threads",
)


def run_optimizers(args: argparse.Namespace) -> int:
    """Run ``cpgwalk experiment optimizers`` with parsed arguments; returns the exit status (130 when stopped)."""
    from ..experiments import optimizers

    if args.report:
        print(_report_text(optimizers.report(args.out)))
        return 0
    changes: dict[str, Any] = {"out": args.out}
    for key in _STUDY_FLAGS:
        value = getattr(args, key)
        if value is not None:
            changes[key] = tuple(value) if isinstance(value, list) else value
    config = dataclasses.replace(optimizers.Config(), **changes)
    t0 = time.perf_counter()
    try:
        result = optimizers.run(config, log=_log, executor=_common.executor_of(args))
    except KeyboardInterrupt:
        print(
            "interrupted: every finished run and the last complete generation of the current one are kept; "
            "run the same command again to resume",
            file=sys.stderr,
        )
        return 130
    if result.stopped or result.report is None:
        print("stopped: run the same command again to resume", file=sys.stderr)
        return 130
    print(_report_text(result.report))
    print(f"cpgwalk experiment optimizers: done in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 0


def _report_text(report: Any) -> str:
    return "\n".join(f"{role}: {path}" for role, path in report.files.items())


def _common_flags(q: argparse.ArgumentParser, name: str, defaults: Any) -> None:
    optimizes = hasattr(defaults, "runs")
    what = "re-evaluation episodes of each gait found" if optimizes else "episodes per condition"
    q.add_argument("--trials", type=int, default=None, metavar="N", help=f"{what} (default: {defaults.trials})")
    _common.add_out(q, f"experiment-{name}")
    q.add_argument("--force", action="store_true", help="replace the results already in --out (default: refuse)")
    _common.add_threads(q, what="simulation threads (the results do not depend on it)")
    _common.add_ray(q)
    q.add_argument("--seed", type=int, default=None, metavar="S", help=f"first seed (default: {defaults.seed})")
    q.add_argument(
        "--max-time",
        type=float,
        default=None,
        metavar="S",
        help=f"episode time limit, s (default: {defaults.max_time})",
    )
    _common.add_model(q)
    if hasattr(defaults, "perturbations"):
        _common.add_perturbations(q, default="trials")
    rescored = " and of the re-scoring of each optimization's best (the search runs on fast)" if optimizes else ""
    _common.add_physics(q, default=None, what=f"the trials{rescored}", dt_what="the trials")


def list_text() -> str:
    """The experiments, one per line."""
    from ..experiments import EXPERIMENTS

    width = max(len(n) for n in EXPERIMENTS)
    return "\n".join(f"{n:<{width}}  {e.summary}" for n, e in EXPERIMENTS.items())


def config_from(args: argparse.Namespace) -> Any:
    """The experiment's Config: its defaults with the given flags applied (the experiment checks the values)."""
    from ..experiments import get

    changes: dict[str, Any] = {k: getattr(args, k) for k in _CONFIG_FLAGS if getattr(args, k) is not None}
    changes |= {k: v for k in _OPTIONAL_CONFIG_FLAGS if (v := getattr(args, k, None)) is not None}
    if args.model is not None:
        changes["model"] = str(args.model)
    for flag, field, _, _ in _OPTIMIZATION_FLAGS:
        value = getattr(args, flag.lstrip("-"), None)
        if value is not None:
            changes[field] = value
    ky = getattr(args, "ky", None)
    if ky is not None:
        changes["kys" if isinstance(ky, list) else "ky"] = tuple(ky) if isinstance(ky, list) else ky
    for key in ("gaits", "push_levels", "slope_levels", "roughness_levels", "gyro_balance"):
        value = getattr(args, key, None)
        if value is not None:
            changes[key] = tuple(value)
    overrides = _common.perturbation_overrides(args)
    named = getattr(args, "perturbations", None)
    if named is not None or overrides:
        from ..experiments.common import Perturbations

        if named is None:  # the flags change the experiment's own default set (trials, or survival's field)
            base = get(args.experiment).config_type().perturbations
            changes["perturbations"] = dataclasses.replace(base, **overrides)
        else:
            changes["perturbations"] = Perturbations.named(named, **overrides)
    box = getattr(args, "search_box", None)
    if box is not None:
        changes["search_box"] = box or None
    return dataclasses.replace(get(args.experiment).config_type(), **changes)


def _log(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


def run(args: argparse.Namespace) -> int:
    """Run ``cpgwalk experiment`` with parsed arguments; returns the exit status."""
    if args.list:
        print(list_text())
        return 0
    if args.experiment is None:
        raise _common.CliError("name an experiment (see --list) or give --list")
    from ..experiments import get

    config = config_from(args)
    _common.prepare_out(Path(config.out), RESULTS, force=args.force)
    t0 = time.perf_counter()
    try:
        result = get(args.experiment).run(config, log=_log, executor=_common.executor_of(args))
    except KeyboardInterrupt as stop:
        from ..experiments.optruns import RUNS_DIR

        runs = Path(config.out) / RUNS_DIR
        if not runs.is_dir():
            raise
        why = f" ({stop})" if str(stop) else ""
        print(
            f"interrupted{why}: the finished optimization runs and the last complete generation of the current "
            f"one are kept in {runs}; run the same command again to resume",
            file=sys.stderr,
        )
        return 130
    print(result.text())
    print(f"cpgwalk experiment {args.experiment}: done in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 0
