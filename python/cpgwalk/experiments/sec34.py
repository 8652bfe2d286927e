"""Sec. 3.4: the paper's hardware set-up (A_tau 4, AX 2.0, AY 3.0, AZ 0.5) with only k1, k2, k3 optimized.

The paper optimized the feedback gains in simulation before the real robot. Here a few QEA runs (one per
seed) optimize k1..k3 (preset sec3.4 supplies the rest, Zc 20 cm assumed); each best gain set is then
re-evaluated on fresh perturbed trials, against the same set-up with zero gains (no feedback) and with the
preset's unoptimized gains (those of the walk gait).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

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
    end_reasons,
    flag_if,
    fmt_ci,
    fmt_num,
    group_stats,
    judge_all,
    read_csv,
    run_trials,
    select,
    setup_flags,
    steps_ylim,
    unique,
    write_config,
    write_csv,
)

NAME = "sec34"
TITLE = "Sec. 3.4: the hardware set-up with k1..k3 optimized"
SUMMARY = "the paper's hardware set-up (A_tau 4, AX 2, AY 3, AZ 0.5) with only k1..k3 optimized vs zero gains"

PAPER = (
    "Sec. 3.4 (tau/tau' = 0.105/0.132, A_tau = 4, AX = 2.0, AY = 3.0, AZ = 0.5): the feedback gains k1..k3 "
    "were evolutionary optimized in simulation, then tuned by trial and error; the robot achieved stable "
    "walking."
)
PRESET = "sec3.4"
ZERO, PRESET_GAINS, OPTIMIZED = "zero gains", "preset gains", "optimized"
TABLE = (
    ("total_steps", "total steps"),
    ("mean_speed", "speed (m/s)"),
    ("perr_mean_m", "lateral error per tick (m)"),
    ("perr_sum", "lateral error sum (m)"),
    ("heading_drift_deg", "heading drift (deg)"),
    ("fell", "fall rate"),
)
PANELS = (("total_steps", "total number of steps"), ("perr_mean_m", "lateral position error, mean per tick (m)"))


@dataclass(frozen=True)
class Config:
    """Sec. 3.4's size and set-up.

    Attributes:
        kx: Weight of the inverse speed in eq. (15).
        ky: Weight of the summed lateral error (the paper does not say which it used here).
        runs: Optimization runs (seeds ``seed``, ``seed + 1``, ...), >= 1.
        generations: Generations per run (the initial population counts as one).
        population: Population size.
        optimizer: The optimizer (:data:`cpgwalk.optimizers.NAMES`; the paper's ``"qea"``).
        trials: Re-evaluation episodes per condition and run, >= 2.
        bounds: Bounds of k1, k2, k3 (``None``: the optimizer's defaults).
        steps: Episodes end after this many steps.
        max_time: Episode time limit, s: 15 steps of this slow gait (2.2 s period) take about 18 s.
        seed: First optimization seed; re-evaluation seeds start at ``EVAL_SEED_OFFSET + seed``.
        threads: Simulation threads (``None``: all cores); results do not depend on it.
        perturbations: What a re-evaluation trial's seed perturbs.
        model: URDF of the robot of every episode (``None``: the built-in one).
        physics: Physics profile of the re-evaluation trials, and of the re-scoring of each run's best
            candidates (the search runs on the optimizer's own profile); ``None``: the core's default.
        dt: Physics time step of the re-evaluation trials, s (``None``: the profile's).
        gait_changes: ``(field, value)`` pairs set on the preset (e.g. ``("beta", 3.0)``): an assumption varied,
            in the search and in every trial.
        gait_scales: ``(field, factor)`` pairs multiplying a field of the preset.
        option_changes: ``(EpisodeOptions field, value)`` pairs of every search episode and trial.
        out: Output directory.
    """

    kx: float = 500.0
    ky: float = 100.0
    runs: int = 2
    generations: int = 5
    population: int = 8
    optimizer: str = "qea"
    trials: int = 5
    bounds: dict[str, tuple[float, float]] | None = None
    steps: int = 15
    max_time: float = 25.0
    seed: int = 0
    threads: int | None = None
    perturbations: Perturbations = field(default_factory=Perturbations)
    model: str | None = None
    physics: str | None = None
    dt: float | None = None
    gait_changes: tuple[tuple[str, Any], ...] = ()
    gait_scales: tuple[tuple[str, float], ...] = ()
    option_changes: tuple[tuple[str, Any], ...] = ()
    out: Path = Path("out/experiments/sec34")


def _base(c: Config) -> WalkParams:
    """The preset with the config's assumed changes."""
    p = _params(PRESET)
    return p.replace(**dict(c.gait_changes), **{k: getattr(p, k) * f for k, f in c.gait_scales})


def _search_options(c: Config) -> EpisodeOptions | None:
    """The search episodes' options: the config's changes (``None``: the optimizer's defaults)."""
    return EpisodeOptions(**dict(c.option_changes)) if c.option_changes else None


def run(config: Config | None = None, *, log: Log | None = None, executor: Any = None) -> Result:
    """Optimizes k1..k3, re-evaluates the gains found and the baselines, writes the CSVs, figures, summary.

    ``executor``: where the optimizations' episodes run (:mod:`cpgwalk.parallel`); the results do not
    depend on it."""
    started = time.time()
    c = config or Config()
    check_count("runs", c.runs, 1)
    check_count("trials", c.trials, 2)
    with backend(executor) as evaluator:
        outcomes = _optimize_all(c, log, evaluator)
        baseline_fitness, rows = _baselines_and_trials(c, outcomes, log, evaluator)
    out = Path(c.out)
    write_csv(out / TRIALS_CSV, rows)
    write_csv(
        out / optruns.RUNS_CSV,
        [
            optruns.run_row(o, kx=c.kx, ky=c.ky, population=c.population, **f)
            for o, f in zip(outcomes, baseline_fitness, strict=True)
        ],
    )
    write_csv(out / optruns.HISTORY_CSV, [h for o in outcomes for h in optruns.history_rows(o)])
    write_config(out / CONFIG_JSON, c, started=started)
    return report_from_csv(out)


def _baselines_and_trials(
    c: Config, outcomes: list[optruns.RunOutcome], log: Log | None, evaluator: Any
) -> tuple[list[dict[str, float]], list[dict[str, Any]]]:
    """The baselines' fitness per run, and the trials of the baselines and of every gain set found."""
    base = _base(c)
    baselines = {ZERO: (0.0, 0.0, 0.0), PRESET_GAINS: (base.k1, base.k2, base.k3)}
    baseline_fitness = [_baseline_fitness(c, o.seed, baselines) for o in outcomes]
    conditions = [
        Condition(PRESET, ZERO, base.replace(k1=0.0, k2=0.0, k3=0.0), {"run": ""}),
        Condition(PRESET, PRESET_GAINS, base, {"run": ""}),
        *(Condition(PRESET, OPTIMIZED, o.result.params, {"run": o.run}) for o in outcomes),
    ]
    rows = run_trials(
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
    return baseline_fitness, rows


def _optimize_all(c: Config, log: Log | None, evaluator: Any) -> list[optruns.RunOutcome]:
    """Every optimization run, on the same evaluator, each checkpointed in ``runs/`` (run again after a stop,
    the experiment resumes).

    Raises:
        KeyboardInterrupt: a run was stopped by Ctrl-C (its checkpoint and every finished run are kept).
    """
    outcomes = []
    for r in range(c.runs):
        o = optruns.optimize_run(
            OPTIMIZED,
            r,
            c.seed + r,
            log,
            checkpoint=Path(c.out) / optruns.RUNS_DIR / f"r{r}.json",
            kx=c.kx,
            ky=c.ky,
            generations=c.generations,
            population=c.population,
            optimizer=c.optimizer,
            threads=c.threads,
            params=_base(c),
            names=("k1", "k2", "k3"),
            bounds=c.bounds,
            steps=c.steps,
            max_time=c.max_time,
            options=_search_options(c),
            executor=evaluator,
            **optruns.setup_kwargs(c.model, c.physics),
        )
        if o.result.stop_reason == "stopped":
            raise KeyboardInterrupt(f"stopped in run {r}: run the same command again to resume")
        outcomes.append(o)
    return outcomes


def _baseline_fitness(c: Config, seed: int, gains: dict[str, tuple[float, float, float]]) -> dict[str, float]:
    """Eq. (15) of the baseline gains on a run's own episode seeds (``fitness_zero``, ``fitness_preset``; NaN
    for gains outside the search bounds), to compare with the fitness the run found."""
    from ..optimize import walking_objective

    out = {}
    for label, k in gains.items():
        key = "fitness_zero" if label == ZERO else "fitness_preset"
        try:
            out[key] = float(
                walking_objective(
                    [list(k)],
                    params=_base(c),
                    names=("k1", "k2", "k3"),
                    bounds=c.bounds,
                    kx=c.kx,
                    ky=c.ky,
                    steps=c.steps,
                    max_time=c.max_time,
                    seed=seed,
                    threads=c.threads,
                    model=c.model,
                    options=_search_options(c),
                )[0]
            )
        except ValueError:
            out[key] = math.nan
    return out


def claims() -> list[Claim]:
    """The optimized gains against zero and preset gains: more steps, smaller lateral error."""
    opt, zero, pre = {"condition": OPTIMIZED}, {"condition": ZERO}, {"condition": PRESET_GAINS}
    return [
        Claim("the optimized gains walk more steps than zero gains", "total_steps", "total steps", opt, zero),
        Claim("the optimized gains walk more steps than the preset gains", "total_steps", "total steps", opt, pre),
        Claim(
            "the optimized gains walk with a smaller lateral error than zero gains (mean per tick)",
            "perr_mean_m",
            "lateral error per tick (m)",
            zero,
            opt,
        ),
    ]


def stable_walk_sentence(rows: list) -> str:
    """The paper's outcome, "stable walking", judged on the optimized trials: every one walks its 15 steps
    forward without falling."""
    opt = select(rows, condition=OPTIMIZED)
    max_steps = int(float(opt[0]["max_steps"]))
    ok = [r for r in opt if int(r["total_steps"]) >= max_steps and r["fell"] == "0" and float(r["mean_speed"]) > 0]
    holds = "**holds here**" if len(ok) == len(opt) else "**does not hold here**"
    return (
        f"with the optimized gains the set-up walks stably (all {max_steps} steps, forward, no fall): {holds}: "
        f"{len(ok)} of {len(opt)} optimized trials; steps {column(opt, 'total_steps').mean():.3f}, speed "
        f"{fmt_num(column(opt, 'mean_speed').mean())} m/s, falls {int(column(opt, 'fell').sum())} (trial means)."
    )


def report_from_csv(out: Path) -> Result:
    """Reads the CSVs in ``out`` and writes the figures and ``summary.md`` computed from them alone."""
    out = Path(out)
    rows = read_csv(out / TRIALS_CSV)
    runs = read_csv(out / optruns.RUNS_CSV)
    history = read_csv(out / optruns.HISTORY_CSV)
    metrics = [m for m, _ in TABLE]
    pooled = group_stats(rows, ("condition",), metrics)
    per_run = group_stats(select(rows, condition=OPTIMIZED), ("condition", "run"), metrics)
    verdicts = judge_all(rows, claims())
    trials = len(select(rows, condition=ZERO))
    bars = [
        render.Bar(PRESET, w["condition"], ci, {m: column(select(rows, **w), m) for m, _ in PANELS})
        for w, _, ci in pooled
    ]
    caption = (
        f"bars: mean of the trials ({trials} per condition and run, optimized pooled over {len(runs)} runs); "
        "whiskers: 95 % intervals (t; Wilson for falls, bootstrap for steps); dots: trials"
    )
    figure = render.bar_figure(out / FIGURE_PNG, bars, PANELS, TITLE, caption, steps_ylim(rows))
    convergence = optruns.convergence_figure(out / optruns.CONVERGENCE_PNG, history, f"{TITLE}: QEA convergence")
    end = {w["condition"] + "/" + w.get("run", ""): end_reasons(select(rows, **w)) for w, _, _ in pooled + per_run}
    table_rows = [
        [w["condition"], str(n), *(fmt_ci(ci[m]) for m in metrics), end[w["condition"] + "/"]] for w, n, ci in pooled
    ]
    table_rows += [
        [f"optimized, run {w['run']}", str(n), *(fmt_ci(ci[m]) for m in metrics), end[f"{OPTIMIZED}/{w['run']}"]]
        for w, n, ci in per_run
    ]
    table = render.markdown_table(["gains", "n", *(h for _, h in TABLE), "end reasons"], table_rows)
    gains_rows = []
    for r in runs:
        found = [f"{float(r[k]):.4g}" for k in ("k1", "k2", "k3")]
        fz, fp = float(r["fitness_zero"]), float(r["fitness_preset"])
        gains_rows.append([r["run"], r["opt_seed"], *found, f"{float(r['fitness']):.1f}", f"{fz:.1f}", f"{fp:.1f}"])
    k_pre = select(rows, condition=PRESET_GAINS)[0]
    gains = render.markdown_table(
        ["run", "seed", "k1", "k2", "k3", "fitness found", "fitness, zero gains", "fitness, preset gains"],
        gains_rows,
    )
    gains += (
        "\n\nFitness: eq. (15) on the run's own episode seed (lower is better) of the gains found and of the "
        f"baselines: zero gains, and the preset's gains k1, k2, k3 = {float(k_pre['k1']):g}, {float(k_pre['k2']):g}, "
        f"{float(k_pre['k3']):g}."
    )
    r0 = runs[0]
    setup = [
        f"Each optimization: QEA on eq. (15) with kx {float(r0['kx']):g}, ky {float(r0['ky']):g}, "
        f"{int(float(r0['generations']))} generations (the initial population included) of population "
        f"{int(float(r0['population']))}, optimizing k1, k2, k3 only; run seeds {', '.join(unique(runs, 'opt_seed'))}.",
        *render.setup_lines(select(rows, condition=PRESET_GAINS)),
    ]
    text = render.summary_markdown(
        title=TITLE,
        paper=PAPER,
        setup=setup,
        tables=[("Gains", gains), ("Results (mean ± 95 % CI over trials)", table)],
        verdicts=verdicts,
        extra_claims=[stable_walk_sentence(rows)],
        notes=[*render.marking_time_notes(pooled), *render.clearance_notes(rows)],
        reproduce=(
            f"cpgwalk experiment sec34 --runs {len(runs)} --generations {int(float(r0['generations']))} "
            f"--population {int(float(r0['population']))} --trials {trials} "
            f"--seed {min(int(r['opt_seed']) for r in runs)}"
            + flag_if("--max-time", float(rows[0]["max_time"]), Config.max_time)
            + setup_flags(rows[0])
            + flag_if("--kx", float(r0["kx"]), Config.kx)
            + flag_if("--ky", float(r0["ky"]), Config.ky)
        ),
        files=optruns.OUTPUT_FILES,
    )
    files = optruns.write_summary(out, text, figure, convergence)
    return Result(NAME, out, files, rows, verdicts, text)


def report(out: Path) -> Result:
    """Rewrites the figures and summary from the CSVs in ``out``."""
    return report_from_csv(out)
