"""Fig. 5: optimizations with kx 500 and ky 100 vs 200, and the velocity and lateral error of their results.

Each ky gets R optimization runs (the QEA, or ``optimizer``; seeds S, S + 1, ...; the same seeds for every ky,
so run r of each starts from the same random population), searching around the walk gait with a robust
fitness: each candidate is scored on K perturbed episodes (the ``trials`` perturbation set by default), fresh
every generation and shared by its candidates (common random numbers). Each run's best gait is then
re-evaluated on fresh perturbed episodes (seeds from 10000 + S). The unit of the comparison is the run: a ky's
velocity is the mean over its runs of each run's mean over its trials, and the claims are judged on the
differences between runs of equal seed. The default size (20 runs per ky, 10 trials) takes about 70 min on 2
cores; the episodes can run on Ray (``--ray [ADDRESS]``) with the same result. Every run is checkpointed in
``runs/`` after each generation: the same command after a stop (Ctrl-C, a lost machine) resumes the sweep.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import InvalidParameterError
from ..optimize import DEFAULT_NAMES
from ..parallel import backend
from ..sim import EpisodeOptions, WalkParams, _params
from . import optruns, render
from .common import (
    CONFIG_JSON,
    FIGURE_PNG,
    TRIALS_CSV,
    Claim,
    Condition,
    Log,
    Perturbations,
    Result,
    check_count,
    column,
    flag_if,
    fmt_ci,
    group_stats,
    judge_all,
    read_csv,
    run_trials,
    select,
    setup_flags,
    unique,
    write_config,
    write_csv,
)
from .stats import mean_ci, wilson_interval

NAME = "fig5"
TITLE = "Fig. 5: optimizations with kx 500, ky 100 vs 200"
SUMMARY = "QEA optimizations with kx 500 and ky 100 vs 200: velocity and lateral error of the best gaits"

PAPER = (
    "Sec. 3.3, Fig. 5 (A: kx = 500, ky = 100; B: kx = 500, ky = 200): when ky increased, the walking "
    "velocity was slower, but the position error along the lateral direction decreased."
)
#: Summary columns: (CSV column, heading).
TABLE = (
    ("mean_speed", "speed (m/s)"),
    ("perr_mean_m", "lateral error per tick (m)"),
    ("perr_sum", "lateral error sum (m)"),
    ("heading_drift_deg", "heading drift (deg)"),
    ("total_steps", "total steps"),
    ("fell", "fall rate"),
)
#: Columns of the per-run table.
RUN_TABLE = (*TABLE[:3], ("total_steps", "total steps"))
PANELS = (("mean_speed", "velocity (m/s)"), ("perr_mean_m", "lateral position error, mean per tick (m)"))


@dataclass(frozen=True)
class Config:
    """Fig. 5's size and set-up.

    Attributes:
        kx: Weight of the inverse speed in eq. (15).
        kys: The ky values compared (the paper's 100 and 200), in increasing order.
        runs: Optimization runs per ky, >= 2 (the samples of the comparison).
        generations: Generations per run (the initial population counts as one).
        population: Population size.
        optimizer: The optimizer (:data:`cpgwalk.optimizers.NAMES`; the paper's ``"qea"``).
        rescore_top: Best candidates of each search re-scored on the trials' physics (the result is the best).
        rescore_episodes: Episodes per re-scored candidate (``None``: the search's K).
        validate: ``"mujoco"``: the re-scored candidates are also simulated in MuJoCo and the result is the one
            whose worse engine is best (:func:`cpgwalk.optimize`'s ``validate``); ``None``: rapier only.
        trials: Re-evaluation episodes of each run's best gait, >= 2.
        base: Preset supplying the parameters that are not optimized, and the centre of the search box.
        names: Optimized parameters (``None``: the optimizer's default, the paper's eight).
        search_box: Search each parameter within its ``base`` value x (1 -+ ``search_box``) (intersected with
            the optimizer's default bounds): a local search among walking gaits, so that a small budget
            compares what ky trades rather than the luck of finding any walking gait. ``None``: the
            optimizer's default bounds.
        episodes_per_candidate: Episodes K averaged per candidate during the optimization (the robust fitness).
        search_perturbations: The named perturbation set (:data:`cpgwalk.sim.PERTURBATIONS`) of the search's
            episodes.
        seed_schedule: ``"generation"`` (fresh episode seeds every generation, shared by its candidates) or
            ``"run"`` (the same K seeds throughout); see :func:`cpgwalk.optimize`.
        steps: Episodes end after this many steps.
        max_time: Episode time limit, s (optimization and re-evaluation).
        seed: First optimization seed; re-evaluation seeds start at ``EVAL_SEED_OFFSET + seed``.
        threads: Simulation threads (``None``: all cores); results do not depend on it.
        perturbations: What a re-evaluation trial's seed perturbs (the optimizer's episodes are unperturbed
            apart from the default initial-state perturbation).
        model: URDF of the robot of every episode (``None``: the built-in one).
        physics: Physics profile of the re-evaluation trials, and of the re-scoring of each run's best
            candidates (the search runs on the optimizer's own profile); ``None``: the core's default.
        dt: Physics time step of the re-evaluation trials, s (``None``: the profile's).
        gait_changes: ``(field, value)`` pairs set on ``base`` (e.g. ``("beta", 2.0)``): an assumption varied, in
            the search (its box is centred on the changed base) and in every trial.
        gait_scales: ``(field, factor)`` pairs multiplying a field of ``base``.
        option_changes: ``(EpisodeOptions field, value)`` pairs of every search episode and trial.
        out: Output directory.
    """

    kx: float = 500.0
    kys: tuple[float, ...] = (100.0, 200.0)
    runs: int = 20
    generations: int = 8
    population: int = 10
    optimizer: str = "qea"
    rescore_top: int = 3
    rescore_episodes: int | None = None
    validate: str | None = None
    trials: int = 10
    base: str = "walk"
    names: tuple[str, ...] | None = None
    search_box: float | None = 0.25
    episodes_per_candidate: int = 3
    search_perturbations: str = "trials"
    seed_schedule: str = "generation"
    steps: int = 15
    max_time: float = 20.0
    seed: int = 0
    threads: int | None = None
    perturbations: Perturbations = field(default_factory=Perturbations)
    model: str | None = None
    physics: str | None = None
    dt: float | None = None
    gait_changes: tuple[tuple[str, Any], ...] = ()
    gait_scales: tuple[tuple[str, float], ...] = ()
    option_changes: tuple[tuple[str, Any], ...] = ()
    out: Path = Path("out/experiments/fig5")


def base_params(c: Config) -> WalkParams:
    """The base gait with the config's assumed changes: the centre of the search box and the parameters
    that are not optimized."""
    p = _params(c.base, "base")
    return p.replace(**dict(c.gait_changes), **{k: getattr(p, k) * f for k, f in c.gait_scales})


def group_label(i: int, kx: float, ky: float) -> str:
    """``A: kx 500, ky 100`` for the first ky, ``B: ...`` for the second, as the paper names them."""
    return f"{chr(ord('A') + i)}: kx {kx:g}, ky {ky:g}"


def run(config: Config | None = None, *, log: Log | None = None, executor: Any = None) -> Result:
    """Runs every optimization, re-evaluates each best gait, writes the CSVs, then the figures and summary.

    ``executor``: where the optimizations' episodes run (see :mod:`cpgwalk.parallel`; one Ray evaluator
    serves every run); the results do not depend on it."""
    started = time.time()
    c = config or Config()
    check_count("runs", c.runs, 2)
    check_count("trials", c.trials, 2)
    if list(c.kys) != sorted(set(c.kys)) or len(c.kys) < 2:
        raise InvalidParameterError(f"kys must be at least two distinct values in increasing order, got {c.kys}")
    outcomes = []
    with backend(executor) as evaluator:
        outcomes = _optimize_all(c, log, evaluator)
        rows = _trials(c, outcomes, log, evaluator)
    kys = {group_label(i, c.kx, ky): ky for i, ky in enumerate(c.kys)}
    out = Path(c.out)
    write_csv(out / TRIALS_CSV, rows)
    write_csv(
        out / optruns.RUNS_CSV,
        [
            optruns.run_row(
                o,
                kx=c.kx,
                ky=kys[o.group],
                population=c.population,
                base=c.base,
                search_box=c.search_box,
                episodes_per_candidate=c.episodes_per_candidate,
                search_perturbations=c.search_perturbations,
                seed_schedule=c.seed_schedule,
            )
            for o in outcomes
        ],
    )
    write_csv(out / optruns.HISTORY_CSV, [h for o in outcomes for h in optruns.history_rows(o)])
    searched = sum(o.wall_s for o in outcomes)
    write_config(out / CONFIG_JSON, c, started=started, extra={"optimization_wall_s_all_sessions": searched})
    return report_from_csv(out)


def conditions_of(c: Config, outcomes: Sequence[optruns.RunOutcome]) -> list[Condition]:
    """Every run's best gait as a condition of the re-evaluation: its ky's group, ``run r``, and the run's columns."""
    kys = {group_label(i, c.kx, ky): ky for i, ky in enumerate(c.kys)}
    return [
        Condition(
            o.group,
            f"run {o.run}",
            o.result.params,
            {"kx": c.kx, "ky": kys[o.group], "run": o.run, "opt_seed": o.seed, "opt_fitness": o.result.fun},
        )
        for o in outcomes
    ]


def optimize_all(c: Config, log: Log | None = None, executor: Any = None) -> list[optruns.RunOutcome]:
    """Every optimization run of ``c`` (resumed from its checkpoints: a finished run costs only its re-scoring)."""
    with backend(executor) as evaluator:
        return _optimize_all(c, log, evaluator)


def _trials(c: Config, outcomes: list[optruns.RunOutcome], log: Log | None, evaluator: Any) -> list[dict[str, Any]]:
    """Every run's best gait on the re-evaluation trials."""
    conditions = conditions_of(c, outcomes)
    return run_trials(
        NAME,
        conditions,
        trials=c.trials,
        seed=optruns.EVAL_SEED_OFFSET + c.seed,
        threads=c.threads,
        steps=c.steps,
        max_time=c.max_time,
        perturbations=c.perturbations,
        log=log,
        model=c.model,
        physics=c.physics,
        dt=c.dt,
        executor=evaluator,
        option_changes=dict(c.option_changes),
    )


def search_kwargs(c: Config, ky: float) -> dict[str, Any]:
    """The :func:`cpgwalk.optimize` arguments of one Fig. 5 search with weight ``ky`` (the seed aside)."""
    names = c.names or DEFAULT_NAMES
    base = base_params(c)
    bounds = None if c.search_box is None else optruns.local_box(base, names, c.search_box)
    return {
        "kx": c.kx,
        "ky": ky,
        "generations": c.generations,
        "population": c.population,
        "optimizer": c.optimizer,
        "rescore_top": c.rescore_top,
        "rescore_episodes": c.rescore_episodes,
        "validate": c.validate,
        "threads": c.threads,
        "params": base if c.gait_changes or c.gait_scales else c.base,
        "names": names,
        "bounds": bounds,
        "episodes_per_candidate": c.episodes_per_candidate,
        "options": EpisodeOptions(perturbations=c.search_perturbations, **dict(c.option_changes)),
        "seed_schedule": c.seed_schedule,
        "steps": c.steps,
        "max_time": c.max_time,
        **optruns.setup_kwargs(c.model, c.physics),
    }


def checkpoint_path(c: Config, ky: float, run: int) -> Path:
    """Where the run ``run`` of weight ``ky`` keeps its checkpoint: ``runs/ky<ky>-r<run>.json`` in ``out``."""
    return _checkpoint_in(Path(c.out), ky, run)


def _checkpoint_in(out: Path, ky: float, run: int) -> Path:
    return out / optruns.RUNS_DIR / f"ky{ky:g}-r{run}.json"


def _optimize_all(c: Config, log: Log | None, evaluator: Any) -> list[optruns.RunOutcome]:
    """Every optimization run, ky by ky, on the same evaluator, each checkpointed (a stopped sweep run again
    resumes: finished runs cost only their re-scoring, the stopped one continues from its last generation).

    Raises:
        KeyboardInterrupt: a run was stopped by Ctrl-C (its checkpoint and every finished run are kept).
    """
    outcomes = []
    for i, ky in enumerate(c.kys):
        for r in range(c.runs):
            o = optruns.optimize_run(
                group_label(i, c.kx, ky),
                r,
                c.seed + r,
                log,
                checkpoint=checkpoint_path(c, ky, r),
                executor=evaluator,
                **search_kwargs(c, ky),
            )
            if o.result.stop_reason == "stopped":
                raise KeyboardInterrupt(f"stopped in ky {ky:g}, run {r}: run the same command again to resume")
            outcomes.append(o)
    return outcomes


def claims(groups: list[str]) -> list[Claim]:
    """For each pair of consecutive ky values: the larger ky walks slower with a smaller lateral error."""
    out = []
    for lo_ky, hi_ky in itertools.pairwise(groups):
        a, b = {"group": lo_ky}, {"group": hi_ky}
        pair = f"{hi_ky.split(': ')[0]} vs {lo_ky.split(': ')[0]}"
        out += [
            Claim(f"{pair}: with the larger ky the walk is slower", "mean_speed", "velocity (m/s)", a, b, "run", True),
            Claim(
                f"{pair}: with the larger ky the lateral position error is smaller (mean per tick)",
                "perr_mean_m",
                "lateral error per tick (m)",
                a,
                b,
                "run",
                True,
            ),
            Claim(
                f"{pair}: with the larger ky the lateral position error is smaller (sum over the episode, eq. 15)",
                "perr_sum",
                "lateral error sum (m)",
                a,
                b,
                "run",
                True,
            ),
        ]
    return out


def report_from_csv(out: Path) -> Result:
    """Reads the CSVs in ``out`` and writes the figures and ``summary.md`` computed from them alone."""
    out = Path(out)
    rows = read_csv(out / TRIALS_CSV)
    runs = read_csv(out / optruns.RUNS_CSV)
    history = read_csv(out / optruns.HISTORY_CSV)
    metrics = [m for m, _ in TABLE]
    groups = unique(rows, "group")
    per_ky = group_stats(rows, ("group",), metrics, unit="run")
    per_run = group_stats(rows, ("group", "condition"), metrics)
    verdicts = judge_all(rows, claims(groups))
    spreads = largest_spreads(out, runs)
    n_runs = len(unique(select(rows, group=groups[0]), "run"))
    trials = len(select(rows, group=groups[0], condition=rows[0]["condition"]))
    bars = [
        render.Bar(
            w["group"],
            w["group"],
            ci,
            {m: _run_means(select(rows, **w), m) for m, _ in PANELS},
        )
        for w, _, ci in per_ky
    ]
    caption = (
        f"bars: mean over {n_runs} optimization runs of each best gait's mean over {trials} fresh trials; "
        "whiskers: 95 % intervals over runs (t; bootstrap for steps and fall rates); dots: runs"
    )
    figure = render.bar_figure(out / FIGURE_PNG, bars, PANELS, TITLE, caption)
    convergence = convergence_figure(
        out / optruns.CONVERGENCE_PNG, runs, history, f"{TITLE}: {_optimizer_text(runs[0])} convergence"
    )
    fitness = {g: mean_ci(column(select(runs, group=g), "fitness")) for g in groups}
    ky_table = render.markdown_table(
        ["optimization", "runs", "trials per run", *(h for _, h in TABLE), "fitness found, eq. (15)"],
        [
            [w["group"], str(n_runs), str(trials), *(fmt_ci(ci[m]) for m in metrics), fmt_ci(fitness[w["group"]])]
            for w, _, ci in per_ky
        ],
    )
    names = runs[0]["optimized"].split()
    run_table = render.markdown_table(
        ["optimization", "run", "seed", "fitness", "parameters found", *(h for _, h in RUN_TABLE)],
        [
            [
                w["group"],
                w["condition"],
                _run(runs, w)["opt_seed"],
                f"{float(_run(runs, w)['fitness']):.1f}",
                optruns.params_cell(_run(runs, w), names),
                *(fmt_ci(ci[m]) for m, _ in RUN_TABLE),
            ]
            for w, _, ci in per_run
        ],
    )
    r0 = runs[0]
    setup = [
        f"Each optimization: {_optimizer_text(r0)} on eq. (15) with kx, ky as labelled, "
        f"{int(float(r0['generations']))} generations "
        f"(the initial population included) of population {_population(runs)}, "
        f"{_search_text(r0)}; run seeds {_seeds(runs)} for every ky.",
        f"Optimized: {', '.join(names)} (cm for ax, ay, az, zc) within {r0['bounds']}; every other field from "
        f"the preset `{r0['base']}`.",
        *render.setup_lines(rows, gaits=False),
        "Statistics over runs: each run's best gait is re-evaluated on the trials above (seeds none of the "
        "optimizations used); a ky's value is the mean over its runs of the per-run means, with its 95 % t "
        "interval over runs (n = runs). Run r of every ky has the same seed (common random numbers: the same "
        "initial population and draws), so the claims are judged on the paired differences between the runs "
        "of equal seed.",
    ]
    text = render.summary_markdown(
        title=TITLE,
        paper=PAPER,
        setup=setup,
        tables=[
            ("Results per ky (mean ± 95 % CI over runs)", ky_table),
            ("Results per run (mean ± 95 % CI over its trials)", run_table),
            *(
                [
                    (
                        "The paper's two points: ky 200 against ky 100, paired by run seed (95 % intervals of the "
                        "paired differences: t, bootstrap for the fall rate)",
                        render.markdown_table(
                            [
                                "quantity",
                                "pairs",
                                "ky 100",
                                "ky 200",
                                "ky 200 - ky 100",
                                "the paper",
                                "here (95 % interval)",
                                "p, Holm over this summary's claims",
                            ],
                            paper_point_rows(rows, runs, verdicts),
                        ),
                    )
                ]
                if _has_paper_points(runs)
                else []
            ),
            (
                "Convergence: the best search fitness so far against search episodes, median [IQR] over runs",
                render.markdown_table(
                    [
                        "optimization",
                        "runs",
                        *(f"at {q:.0%} of the episodes" for q in CONVERGENCE_AT),
                        "last half",
                        "search spread at the end",
                    ],
                    [[*r, spread_cell(spreads, runs, r[0])] for r in convergence_rows(runs, history)],
                )
                + "\n\n"
                + SPREAD_NOTE
                + "\n\n"
                + convergence_sentence(runs, history, spreads),
            ),
            (
                "The trade-off over ky (speed and lateral error: mean ± 95 % CI over runs; falls over distinct gaits)",
                render.markdown_table(
                    [
                        "optimization",
                        "runs",
                        "distinct gaits",
                        "speed (m/s)",
                        "lateral error sum (m)",
                        "falls / trials of distinct gaits [Wilson 95 %]",
                    ],
                    trade_off_rows(rows, runs, names),
                ),
            ),
        ],
        verdicts=verdicts,
        notes=[
            *wall_notes(out),
            *fall_notes(rows, groups),
            distinct_fall_note(rows, runs, names),
            *same_gait_notes(runs, names),
            *render.marking_time_notes(per_run),
            *render.clearance_notes(rows),
        ],
        reproduce=(
            f"cpgwalk experiment fig5 --runs {n_runs} --generations {int(float(r0['generations']))} "
            f"--population {_population(runs)} --trials {trials} --seed {min(int(r['opt_seed']) for r in runs)}"
            + flag_if("--max-time", float(rows[0]["max_time"]), Config.max_time)
            + setup_flags(rows[0])
            + flag_if("--kx", float(r0["kx"]), Config.kx)
            + _ky_flag(runs)
            + _box_flag(r0)
            + _search_flags(r0)
            + ("" if (r0.get("optimizer") or "qea") == "qea" else f" --optimizer {r0['optimizer']}")
            + (f" --validate {r0['validator']}" if r0.get("validator") else "")
        ),
        files=optruns.OUTPUT_FILES,
    )
    files = optruns.write_summary(out, text, figure, convergence)
    files["front"] = front_figure(out / FRONT_PNG, rows, runs)
    return Result(NAME, out, files, rows, verdicts, text)


#: The trade-off figure: speed against lateral error, one point per run and per ky.
FRONT_PNG = "front.png"


def distinct_gaits(runs: list[dict[str, str]], names: list[str]) -> dict[tuple[str, ...], list[dict[str, str]]]:
    """The runs grouped by the gait they found (equal optimized values), in first-seen order."""
    out: dict[tuple[str, ...], list[dict[str, str]]] = {}
    for r in runs:
        out.setdefault(tuple(r[n] for n in names), []).append(r)
    return out


def trade_off_rows(rows: list[dict[str, str]], runs: list[dict[str, str]], names: list[str]) -> list[list[str]]:
    """Per ky: runs, distinct gaits among them, mean speed and lateral error sum over runs (95 % t intervals),
    and the falls of its distinct gaits' trials (each gait's trials counted once) with the Wilson interval."""
    table = []
    for g in unique(runs, "group"):
        mine = select(runs, group=g)
        gaits = distinct_gaits(mine, names)
        falls, trials = 0, 0
        for same in gaits.values():
            t = select(rows, group=g, condition=f"run {same[0]['run']}")
            falls += int(column(t, "fell").sum())
            trials += len(t)
        lo, hi = wilson_interval(falls, trials)
        group_rows = select(rows, group=g)
        speed = mean_ci(_run_means(group_rows, "mean_speed"))
        perr = mean_ci(_run_means(group_rows, "perr_sum"))
        table.append(
            [
                g,
                str(len(mine)),
                str(len(gaits)),
                fmt_ci(speed),
                fmt_ci(perr),
                f"{falls}/{trials} [{lo:.2f}, {hi:.2f}]",
            ]
        )
    return table


def distinct_fall_note(rows: list[dict[str, str]], runs: list[dict[str, str]], names: list[str]) -> str:
    """The fall rate over the distinct gaits of the whole experiment (a gait found under several ky or seeds
    counted once), with its Wilson 95 % interval."""
    gaits = distinct_gaits(runs, names)
    falls, trials = 0, 0
    for same in gaits.values():
        t = select(rows, group=same[0]["group"], condition=f"run {same[0]['run']}")
        falls += int(column(t, "fell").sum())
        trials += len(t)
    lo, hi = wilson_interval(falls, trials)
    return (
        f"Over the {len(gaits)} distinct gaits of the {len(runs)} runs (a gait found by several runs counted once): "
        f"{falls} falls in {trials} trials = {falls / max(trials, 1):.1%} [Wilson 95 %: {lo:.1%}, {hi:.1%}]."
    )


def front_figure(path: Path, rows: list[dict[str, str]], runs: list[dict[str, str]]) -> Path:
    """Mean speed against the lateral error sum: each run's best gait (mean over its trials) and each ky's
    mean over runs with 95 % t intervals, joined in the order of ky: the trade-off eq. (15)'s ky sets."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.5, 4.6), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    centres = []
    for i, g in enumerate(unique(runs, "group")):
        colour = render.COLOURS[i % len(render.COLOURS)]
        group_rows = select(rows, group=g)
        x, y = _run_means(group_rows, "perr_sum"), _run_means(group_rows, "mean_speed")
        ax.scatter(x, y, s=14, alpha=0.45, color=colour)
        cx, cy = mean_ci(x), mean_ci(y)
        ax.errorbar(
            cx.mean,
            cy.mean,
            xerr=[[cx.mean - cx.lo], [cx.hi - cx.mean]] if np.isfinite(cx.lo) else None,
            yerr=[[cy.mean - cy.lo], [cy.hi - cy.mean]] if np.isfinite(cy.lo) else None,
            fmt="o",
            color=colour,
            capsize=3,
            label=g,
        )
        centres.append((cx.mean, cy.mean))
    if len(centres) > 1:
        ax.plot(*zip(*centres, strict=True), color="0.5", lw=1, zorder=0)
    ax.set_xlabel("lateral error sum over the episode (m), eq. (15)'s ky term")
    ax.set_ylabel("speed (m/s)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(f"{TITLE}: the speed / lateral-error trade-off over ky", fontsize=9)
    fig.savefig(path, dpi=120)
    return path


#: The fractions of a run's search episodes at which the convergence table reads the best fitness so far.
CONVERGENCE_AT = (0.25, 0.5, 0.75, 1.0)
#: The paper's two weights (its A and B).
PAPER_KYS = (100.0, 200.0)


def _episodes_and_best(runs: list[dict[str, str]], history: list[dict[str, str]], group: str, run: str) -> tuple:
    """A run's search episodes after each generation (candidates x K) and the best fitness so far there."""
    k = int(float(_run(runs, {"group": group, "condition": f"run {run}"})["episodes_per_candidate"]))
    h = select(history, group=group, run=run)
    return column(h, "nfev") * k, np.minimum.accumulate(column(h, "best"))


def _best_at(episodes: np.ndarray, best: np.ndarray, at: float) -> float:
    return float(best[episodes <= at][-1]) if np.any(episodes <= at) else math.nan


def _levelled_off(episodes: np.ndarray, best: np.ndarray) -> bool:
    """Whether a run improved its best search fitness by less than 1 % over the last half of its episodes."""
    return bool(best[-1] >= 0.99 * _best_at(episodes, best, 0.5 * episodes[-1]))


def convergence_sentence(
    runs: list[dict[str, str]], history: list[dict[str, str]], spreads: Mapping[tuple[str, str], float | None]
) -> str:
    """The convergence test's outcome over all runs, in one sentence, and the search spread beside it
    (:func:`largest_spreads`)."""
    keys = [(g, r) for g in unique(runs, "group") for r in unique(select(runs, group=g), "run")]
    flat = sum(_levelled_off(*_episodes_and_best(runs, history, g, r)) for g, r in keys)
    verdict = "most runs have levelled off" if 2 * flat > len(keys) else "most runs are still improving"
    text = (
        f"**Convergence test**: {flat} of {len(keys)} runs improved their best search fitness by less than 1 % over "
        f"the last half of their episodes: {verdict} at this budget."
    )
    found = [v for v in spreads.values() if v is not None]
    if found:
        text += (
            f" Their search distributions ended at a median largest spread of {np.median(found):.3f} of a "
            f"parameter's range ({min(found):.3f}-{max(found):.3f} over runs)."
        )
    return text


def convergence_rows(runs: list[dict[str, str]], history: list[dict[str, str]]) -> list[list[str]]:
    """Per ky: the median [IQR] over runs of the best search fitness so far at each fraction
    :data:`CONVERGENCE_AT` of the run's episodes, and how many runs improved it by less than 1 % over the last
    half of their episodes (a search that has levelled off; the search fitness is noisy, K perturbed episodes
    on fresh seeds each generation, so the best so far also drifts down by luck)."""
    table = []
    for g in unique(runs, "group"):
        ids = unique(select(runs, group=g), "run")
        at = np.full((len(ids), len(CONVERGENCE_AT)), math.nan)
        flat = 0
        for i, r in enumerate(ids):
            episodes, best = _episodes_and_best(runs, history, g, r)
            at[i] = [_best_at(episodes, best, q * episodes[-1]) for q in CONVERGENCE_AT]
            flat += _levelled_off(episodes, best)
        cells = []
        for col in at.T:
            if np.isnan(col).all():  # before the first generation ended
                cells.append("-")
                continue
            q1, med, q3 = np.nanpercentile(col, [25, 50, 75])
            cells.append(f"{med:.0f} [{q1:.0f}, {q3:.0f}]")
        table.append([g, str(len(ids)), *cells, f"{flat}/{len(ids)} runs improved < 1 %"])
    return table


SPREAD_NOTE = (
    "*Search spread at the end*: the largest standard deviation of the optimizer's search distribution along a "
    "parameter, as a fraction of that parameter's search range, when the run stopped (median [IQR] over runs; "
    "CMA-ES starts at sigma0, 0.3; from the runs' checkpoints in `runs/`, `-` without them). A search that has "
    "settled samples a small neighbourhood of its mean; one still moving keeps a wide distribution."
)


def largest_spreads(out: Path, runs: list[dict[str, str]]) -> dict[tuple[str, str], float | None]:
    """Per run ``(group, run)``: the largest coordinate of :func:`optruns.final_spread` from its checkpoint in
    ``out`` (``None`` without a checkpoint or a spread). Each checkpoint is read once."""
    out_dir = Path(out)
    spreads: dict[tuple[str, str], float | None] = {}
    for r in runs:
        s = optruns.final_spread(_checkpoint_in(out_dir, float(r["ky"]), int(float(r["run"]))))
        spreads[(r["group"], r["run"])] = None if s is None else float(np.max(s))
    return spreads


def spread_cell(spreads: Mapping[tuple[str, str], float | None], runs: list[dict[str, str]], group: str) -> str:
    """Median [IQR] over the group's runs of their :func:`largest_spreads`; ``-`` without any."""
    mine = select(runs, group=group)
    values = [v for r in mine if (v := spreads.get((r["group"], r["run"]))) is not None]
    if not values:
        return "-"
    q1, med, q3 = np.percentile(values, [25, 50, 75])
    some = "" if len(values) == len(mine) else f" ({len(values)} of {len(mine)} runs)"
    return f"{med:.3f} [{q1:.3f}, {q3:.3f}]{some}"


def convergence_figure(path: Path, runs: list[dict[str, str]], history: list[dict[str, str]], title: str) -> Path:
    """The best search fitness so far against search episodes: every run thin, each ky's median thick."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.5, 4.2), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    for gi, g in enumerate(unique(runs, "group")):
        colour = render.COLOURS[gi % len(render.COLOURS)]
        curves = [_episodes_and_best(runs, history, g, r) for r in unique(select(runs, group=g), "run")]
        for episodes, best in curves:
            ax.plot(episodes, best, color=colour, lw=0.6, alpha=0.35)
        grid = curves[0][0]
        if all(len(e) == len(grid) and np.array_equal(e, grid) for e, _ in curves):
            ax.plot(grid, np.median([b for _, b in curves], axis=0), color=colour, lw=2, label=f"{g} (median)")
    ax.set_yscale("log")
    ax.set_xlabel("search episodes (candidates x K)")
    ax.set_ylabel("best search fitness so far, eq. (15) (lower is better)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(title, fontsize=9)
    fig.savefig(path, dpi=110)
    return path


def _has_paper_points(runs: list[dict[str, str]]) -> bool:
    kys = {float(k) for k in unique(runs, "ky")}
    return all(k in kys for k in PAPER_KYS)


def _group_of(runs: list[dict[str, str]], ky: float) -> str:
    return next(r["group"] for r in runs if float(r["ky"]) == ky)


def paper_point_rows(
    rows: list[dict[str, str]], runs: list[dict[str, str]], verdicts: Sequence[Any] = ()
) -> list[list[str]]:
    """ky 200 against ky 100 (the paper's B against A): per quantity, the run means of each (mean ± 95 % t
    interval over runs), their paired difference over runs of equal seed with its 95 % t interval, the paper's
    direction, whether the interval shows it here, and the claim's permutation p with its Holm adjustment over
    every claim of the summary (from ``verdicts``, when the two weights are consecutive in the sweep)."""
    from .common import fmt_p, interval_of
    from .stats import bootstrap_difference, paired_difference

    lo_g, hi_g = (_group_of(runs, k) for k in PAPER_KYS)
    expected = {"mean_speed": "slower", "perr_sum": "smaller", "perr_mean_m": "smaller"}
    out = []
    for metric, heading in (*TABLE[:3], ("fell", "fall rate")):
        a, b = _run_means(select(rows, group=lo_g), metric), _run_means(select(rows, group=hi_g), metric)
        # A run's fall rate is bounded: its intervals are bootstrap ones, the rest t.
        d = bootstrap_difference(b, a, paired=True) if metric == "fell" else paired_difference(b, a)
        if metric in expected:
            want = expected[metric]
            # Every expected direction is a negative difference (slower, smaller).
            seen = "as the paper" if d.hi < 0.0 else "reversed" if d.lo > 0.0 else "not resolved"
            if d.lo == d.hi == 0.0:
                seen = "no difference"
        else:
            want, seen = "-", "-"
        ca, cb = (interval_of(x, metric, per_unit=True) for x in (a, b))
        pair = {lo_g, hi_g}
        v = next((v for v in verdicts if v.claim.metric == metric and _groups_of(v) == pair), None)
        ps = "-" if v is None else f"{fmt_p(v.p)}, Holm {fmt_p(v.p_adjusted)}: {v.outcome}"
        out.append([heading, str(d.a.n), fmt_ci(ca), fmt_ci(cb), fmt_ci(_diff_ci(d)), want, seen, ps])
    return out


def _groups_of(v: Any) -> set[str]:
    return {v.claim.high["group"], v.claim.low["group"]}


def _diff_ci(d: Any) -> Any:
    from .stats import MeanCI

    return MeanCI(d.a.n, d.diff, math.nan, d.lo, d.hi, d.method)


def wall_notes(out: Path) -> list[str]:
    """The wall time of the run that wrote ``out`` (its ``provenance.json``) and the command for a cluster."""
    from .. import provenance

    rec = provenance.read(out)
    if rec is None:
        return []
    searched = rec.get("optimization_wall_s_all_sessions")
    machine = rec["machine"]
    text = (
        f"Wall time here: {rec['wall_s'] / 60:.0f} min for the last session ({rec['started_utc']} to "
        f"{rec['finished_utc']}) on {machine['cores']} cores ({machine['cpu']})"
    )
    if searched is not None:
        text += f"; the optimizations took {float(searched) / 60:.0f} min over every session they ran in"
    return [
        text + ". On a Ray cluster the same command with `--ray ADDRESS` (or `RAY_ADDRESS` set) runs the episodes "
        "on its workers with the same result; a stopped sweep resumes from `runs/`."
    ]


#: The fall rate the optimized gaits should stay under in the perturbed re-evaluations.
FALL_RATE_TARGET = 0.10


def fall_notes(rows: list[dict[str, str]], groups: list[str]) -> list[str]:
    """The fall rate of each ky's gaits over all their re-evaluation trials, against :data:`FALL_RATE_TARGET`."""
    parts = []
    for g in groups:
        fell = column(select(rows, group=g), "fell")
        parts.append(f"{g}: {fell.mean():.1%} ({int(fell.sum())} of {fell.size})")
    every = column(rows, "fell")
    met = "met" if every.mean() < FALL_RATE_TARGET else "not met"
    return [
        f"Fall rate of the optimized gaits in their perturbed re-evaluations: {'; '.join(parts)}; all: "
        f"{every.mean():.1%} of {every.size} (target under {FALL_RATE_TARGET:.0%}: {met})."
    ]


def same_gait_notes(runs: list[dict[str, str]], names: list[str]) -> list[str]:
    """A note counting the seeds whose runs found the very same gait under every ky (ky changed nothing)."""
    seeds = unique(runs, "opt_seed")
    same = [s for s in seeds if len({tuple(r[n] for n in names) for r in runs if r["opt_seed"] == s}) == 1]
    if not same:
        return []
    return [
        f"{len(same)} of {len(seeds)} seeds ({', '.join(same)}) ended at the very same gait for every ky: with "
        "this budget the larger ky did not change the search's outcome there (the same initial population and "
        "draws; the fitness ranks differ only where the lateral term reorders candidates)."
    ]


def report(out: Path) -> Result:
    """Rewrites the figures and summary from the CSVs in ``out``."""
    return report_from_csv(out)


def _run_means(rows: list, metric: str) -> np.ndarray:
    return np.array([column(select(rows, run=r), metric).mean() for r in unique(rows, "run")])


def _run(runs: list, where: Mapping[str, str]) -> Mapping[str, str]:
    return select(runs, group=where["group"], run=where["condition"].removeprefix("run "))[0]


def _population(runs: list) -> int:
    return int(float(runs[0]["population"]))


def _optimizer_text(r0: Mapping[str, str]) -> str:
    """The runs' optimizer as text (runs.csv written before the choice of optimizer: the QEA)."""
    name = {"qea": "QEA", "cmaes": "CMA-ES", "ga": "GA", "random": "random search"}
    o = r0.get("optimizer") or "qea"
    validated = f", validated in {r0['validator']}" if r0.get("validator") else ""
    return name.get(o, o) + validated


def _ky_flag(runs: list) -> str:
    kys = tuple(float(k) for k in unique(runs, "ky"))
    return "" if kys == Config.kys else " --ky " + " ".join(f"{k:g}" for k in kys)


def _box_flag(r0: dict) -> str:
    box = float(r0["search_box"]) if r0["search_box"] else 0.0
    return "" if box == Config.search_box else f" --search-box {box:g}"


def _search_text(r0: Mapping[str, str]) -> str:
    """How the search scored a candidate (runs.csv written before the robust fitness: one nominal episode)."""
    k = r0["episodes_per_candidate"]
    pert = r0.get("search_perturbations") or "nominal"
    schedule = r0.get("seed_schedule") or "run"
    if pert == "nominal" and k == "1":
        return (
            "1 episode per candidate with the simulation's default episode options (no sensor noise or friction jitter)"
        )
    seeds = (
        "fresh seeds every generation, shared by all its candidates (common random numbers)"
        if schedule == "generation"
        else "the same seeds for every candidate of every generation"
    )
    return (
        f"robust fitness: the mean of eq. (15) over {k} episodes per candidate with the `{pert}` perturbations, "
        f"on {seeds}"
    )


def _search_flags(r0: Mapping[str, str]) -> str:
    k = int(float(r0["episodes_per_candidate"]))
    pert = r0.get("search_perturbations") or "nominal"
    schedule = r0.get("seed_schedule") or "run"
    return (
        ("" if k == Config.episodes_per_candidate else f" --episodes-per-candidate {k}")
        + ("" if pert == Config.search_perturbations else f" --search-perturbations {pert}")
        + ("" if schedule == Config.seed_schedule else f" --seed-schedule {schedule}")
    )


def _seeds(runs: list) -> str:
    return ", ".join(unique(runs, "opt_seed"))
