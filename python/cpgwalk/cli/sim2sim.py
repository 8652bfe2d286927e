"""``cpgwalk sim2sim``: the same controller closed-loop in cpgwalk's rapier world and in MuJoCo, side by side."""

from __future__ import annotations

import argparse
import dataclasses
import os
import shlex
import sys
import time
from pathlib import Path
from typing import Any

from . import _common

#: The files a run writes into ``--out``.
TRIALS_CSV, RESULT_JSON, FIGURE_PNG, SUMMARY_MD = "trials.csv", "sim2sim.json", "figure.png", "summary.md"
DESCRIPTION = (
    "Run the same CPG controller closed-loop in cpgwalk's rapier simulation and in MuJoCo (same model, servo "
    "model and sole sensors; needs the mujoco extra) over several seeds, and print both engines' metrics side by "
    "side with 95 %% intervals; writes the per-trial rows, a figure and a summary into --out."
)
EPILOG = f"""examples:
  cpgwalk sim2sim                                  # the walk preset, 10 seeds, the `trials` perturbations
  cpgwalk sim2sim --params best.json --trials 20   # an optimizer result
  cpgwalk sim2sim --preset sec3.1 --no-lateral     # a preset with a switch off
  cpgwalk sim2sim --preset walk sec3.1 sec3.2      # several presets, one table and figure
  cpgwalk sim2sim --experiment fig4 --trials 10    # Fig. 4's conditions; the paper's claims judged per engine

files in --out (default {_common.default_out("sim2sim")}): {TRIALS_CSV} (one row per trial and engine), {RESULT_JSON},
{FIGURE_PNG} (torso paths from above, sole forces of one seed per engine), {SUMMARY_MD}.
MuJoCo: pip install "cpgwalk[mujoco]".
"""


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> argparse.ArgumentParser:
    """Register ``sim2sim`` on the ``cpgwalk`` subcommand parsers."""
    p = sub.add_parser(
        "sim2sim",
        help="the same controller in rapier and in MuJoCo: metrics side by side with 95 %% intervals",
        description=DESCRIPTION,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    src = p.add_mutually_exclusive_group()
    _common.add_params(src)
    src.add_argument(
        "--preset",
        metavar="NAME",
        nargs="+",
        default=None,
        help="one or more walking presets, each a condition (--preset walk is --params walk)",
    )
    src.add_argument(
        "--experiment",
        choices=("fig3", "fig4"),
        default=None,
        help="the conditions of Fig. 3 (lateral on/off) or Fig. 4 (feedback on/off); judges the paper's claims",
    )
    p.add_argument("--trials", type=int, default=10, help="seeds per condition and engine (default: 10)")
    from ..experiments.common import TRIAL_SEED

    p.add_argument(
        "--seed",
        type=int,
        default=TRIAL_SEED,
        help=f"first seed; trial i has seed + i (default: {TRIAL_SEED}, apart from the presets' selection seeds)",
    )
    p.add_argument("--steps", type=int, default=15, help="end an episode after this many steps (default: 15)")
    p.add_argument("--max-time", type=float, default=None, metavar="S", help="simulated time limit, s (default: 20)")
    _common.add_model(p)
    _common.add_physics(p, default=None, what="both engines (MuJoCo takes its dt)")
    _common.add_perturbations(p, default="trials")
    p.add_argument("--no-feedback", action="store_true", help="switch off the sole-force feedback")
    p.add_argument("--no-lateral", action="store_true", help="switch off the lateral hip trajectory (eq. 8)")
    _common.add_threads(p, what="rapier simulation threads")
    p.add_argument("--json", action="store_true", help="print the result as JSON instead of tables")
    p.add_argument("--force", action="store_true", help="replace the files of an earlier run in --out")
    _common.add_out(p, "sim2sim")
    p.set_defaults(handler=run)
    return p


def _conditions(args: argparse.Namespace) -> tuple[list[Any], str]:
    """The conditions to run and the run's title."""
    from ..experiments.common import Condition
    from ..experiments.sim2sim import EXPERIMENTS, experiment_conditions

    if args.experiment is not None:
        if args.no_feedback or args.no_lateral:
            raise _common.CliError("--experiment sets its own switches: drop --no-feedback / --no-lateral")
        return experiment_conditions(args.experiment), f"sim2sim: {EXPERIMENTS[args.experiment].title}"
    switches = {k: False for k, off in (("feedback", args.no_feedback), ("lateral", args.no_lateral)) if off}
    label = ", ".join(f"{k} off" for k in switches) or "as is"
    conditions = []
    for spec in args.preset or [args.params]:
        params = _common.load_params(spec)
        name = Path(spec).stem if spec.lower().endswith(".json") else spec
        conditions.append(Condition(name, label, params.replace(**switches) if switches else params))
    return conditions, "sim2sim: " + ", ".join(c.group for c in conditions)


def run(args: argparse.Namespace) -> int:
    """Run ``cpgwalk sim2sim`` with parsed arguments; returns the exit status."""
    from ..experiments import sim2sim as rep
    from ..experiments.common import write_csv
    from ..mujoco.model import import_mujoco
    from ..sim import EpisodeOptions

    if args.trials < 1:
        raise _common.CliError(f"--trials {args.trials}: must be >= 1")
    import_mujoco()  # the install hint before any work
    conditions, title = _conditions(args)
    overrides = {k: getattr(args, k) for k in ("physics", "dt") if getattr(args, k) is not None}
    options = EpisodeOptions(perturbations=args.perturbations or "trials", **overrides)
    perturb = _common.perturbation_overrides(args)
    if perturb:
        options = dataclasses.replace(options, **perturb)
    model = None
    if args.model is not None:
        from ..sim import Model

        model = Model(os.fspath(args.model))
    from ..mujoco.episode import settings_of

    settings = settings_of(options, steps=args.steps, max_time=args.max_time)  # refuses before the run
    _common.prepare_out(args.out, (TRIALS_CSV, RESULT_JSON, SUMMARY_MD), force=args.force)
    started = time.time()
    log = (lambda line: None) if args.json else (lambda line: print(line, file=sys.stderr))
    comp = rep.run(
        conditions,
        trials=args.trials,
        seed=args.seed,
        options=options,
        steps=args.steps,
        max_time=args.max_time,
        model=model,
        threads=args.threads,
        log=log,
    )
    verdicts = rep.judge_claims(comp.rows, args.experiment) if args.experiment and args.trials >= 2 else {}
    command = "cpgwalk " + shlex.join(sys.argv[1:]) if sys.argv[1:2] == ["sim2sim"] else _command(args)
    write_csv(args.out / TRIALS_CSV, comp.rows)
    fig = rep.figure(args.out / FIGURE_PNG, comp.traces, conditions, title)
    result = {
        "title": title,
        "command": command,
        "settings": dataclasses.asdict(settings),
        "perturbations": args.perturbations or "trials",
        "trials": args.trials,
        "seed": args.seed,
        "wall_s": comp.wall_s,
        "comparison": {f"{c.group} / {c.label}": rep.side_by_side(comp.rows, c.group, c.label) for c in conditions},
        "claims": rep.claim_dicts(verdicts) if verdicts else [],
        "files": {k: str(args.out / v) for k, v in (("trials", TRIALS_CSV), ("figure", FIGURE_PNG))},
    }
    (args.out / RESULT_JSON).write_text(_common.dumps(result) + "\n", encoding="utf-8")
    (args.out / SUMMARY_MD).write_text(_summary(title, command, comp, conditions, verdicts, settings), encoding="utf-8")
    from ..provenance import write as write_provenance

    given = {k: v for k, v in vars(args).items() if not callable(v)}
    record = {"args": given, "settings": dataclasses.asdict(settings)}
    write_provenance(args.out, record, started=started, model=args.model)
    if args.json:
        print(_common.dumps(result))
        return 0
    print(rep.table_text(comp.rows, conditions))
    for line in rep.claim_lines(verdicts) if verdicts else []:
        print(line)
    print(f"wall time: rapier {comp.wall_s['rapier']:.1f} s, MuJoCo {comp.wall_s['mujoco']:.1f} s")
    print(f"files: {args.out / TRIALS_CSV}, {fig}, {args.out / SUMMARY_MD}, {args.out / RESULT_JSON}")
    return 0


def _command(args: argparse.Namespace) -> str:
    """A command line that repeats this run (when not run from the shell)."""
    if args.experiment:
        source = f"--experiment {args.experiment}"
    else:
        source = f"--preset {' '.join(args.preset)}" if args.preset else f"--params {args.params}"
    return f"cpgwalk sim2sim {source} --trials {args.trials} --seed {args.seed}"


def _summary(title: str, command: str, comp: Any, conditions: list[Any], verdicts: Any, settings: Any) -> str:
    from ..experiments import sim2sim as rep

    lines = [
        f"# {title}",
        "",
        f"`{command}`",
        "",
        f"Settings: physics dt {settings.dt * 1e3:g} ms (both engines), control period "
        f"{settings.control_period * 1e3:g} ms, init_perturbation {settings.init_perturbation:g}, sensor noise "
        f"{settings.sensor_noise:g} N, friction jitter {settings.friction_jitter:g}, FSR "
        f"{settings.fsr_time_constant * 1e3:g} ms / {settings.fsr_saturation:g} N, "
        f"{settings.steps} steps or {settings.max_time:g} s.",
        f"Wall time: rapier {comp.wall_s['rapier']:.1f} s, MuJoCo {comp.wall_s['mujoco']:.1f} s.",
        "",
        "## Both engines (mean ± 95 % CI over seeds; falls: count, Wilson 95 % interval of the rate)",
        "",
        rep.table_markdown(comp.rows, conditions),
        "",
    ]
    if verdicts:
        lines += ["## The paper's claims in each engine", "", rep.claims_markdown(verdicts), ""]
    return "\n".join(lines)
