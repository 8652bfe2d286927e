"""The paper's on/off comparisons (Figs. 3 and 4): one switch of the controller on vs off, at several gaits.

For each gait (a :meth:`~cpgwalk.sim.WalkParams.preset`), the preset with the switch on and with it off;
every other parameter as the preset has it. Per trial: total steps (min(n, 15)) and the lateral position
error, summed over control ticks (m, the quantity of eq. 15) and per tick (m).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..sim import _params
from . import render
from .common import (
    CONFIG_JSON,
    FIGURE_PNG,
    SUMMARY_MD,
    TRIAL_SEED,
    TRIALS_CSV,
    Claim,
    Condition,
    Log,
    Perturbations,
    Result,
    column,
    end_reasons,
    flag_if,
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

#: Columns of the summary table: (CSV column, heading).
TABLE = (
    ("total_steps", "total steps"),
    ("sensor_steps", "steps the sensors counted"),
    ("mean_speed", "speed (m/s)"),
    ("froude", "Froude number sign(v) v²/(g Zc)"),
    ("perr_mean_m", "lateral error per tick (m)"),
    ("perr_sum", "lateral error sum (m)"),
    ("heading_drift_deg", "heading drift (deg)"),
    ("fell", "fall rate"),
)
#: The figure's panels: (CSV column, axis label).
PANELS = (("total_steps", "total number of steps"), ("perr_mean_m", "lateral position error, mean per tick (m)"))


@dataclass(frozen=True)
class OnOffConfig:
    """An on/off experiment's size and set-up.

    Attributes:
        trials: Episodes per condition (seeds ``seed`` .. ``seed + trials - 1``), >= 2.
        seed: First trial seed.
        threads: Simulation threads (``None``: all cores); results do not depend on it.
        gaits: Presets to compare the switch at.
        steps: Episodes end after this many steps (the paper's 15).
        max_time: Episode time limit, s.
        perturbations: What the seed perturbs.
        model: URDF of the robot (``None``: the built-in one).
        physics: Physics profile of the trials (``None``: the core's default, ``accurate``).
        dt: Physics time step of the trials, s (``None``: the profile's).
        gait_changes: ``(field, value)`` pairs set on every gait (e.g. ``("beta", 3.0)``): an assumption varied.
        gait_scales: ``(field, factor)`` pairs multiplying a field of every gait (e.g. ``("ay", 1.33)``).
        option_changes: ``(EpisodeOptions field, value)`` pairs of every trial (e.g. ``("friction", 0.6)``).
        out: Output directory.
    """

    trials: int = 20
    seed: int = TRIAL_SEED
    threads: int | None = None
    gaits: tuple[str, ...] = ()
    steps: int = 15
    max_time: float = 20.0
    perturbations: Perturbations = field(default_factory=Perturbations)
    model: str | None = None
    physics: str | None = None
    dt: float | None = None
    gait_changes: tuple[tuple[str, Any], ...] = ()
    gait_scales: tuple[tuple[str, float], ...] = ()
    option_changes: tuple[tuple[str, Any], ...] = ()
    out: Path = Path("out/experiments")


@dataclass(frozen=True)
class OnOffSpec:
    """What distinguishes Fig. 3 from Fig. 4: the switch, its labels and the paper's words."""

    name: str
    title: str
    switch: str
    subject: str
    paper: str
    on_label: str
    off_label: str


def conditions(
    spec: OnOffSpec,
    gaits: tuple[str, ...],
    changes: Sequence[tuple[str, Any]] = (),
    scales: Sequence[tuple[str, float]] = (),
) -> list[Condition]:
    """Each gait with the switch on, then off (with ``changes`` set and ``scales`` applied to every gait)."""
    out = []
    for i, g in enumerate(gaits):
        p = _params(g, f"gaits[{i}]")  # a preset, or an error naming the config's field
        p = p.replace(**dict(changes), **{k: getattr(p, k) * f for k, f in scales})
        out.append(Condition(g, spec.on_label, p.replace(**{spec.switch: True})))
        out.append(Condition(g, spec.off_label, p.replace(**{spec.switch: False})))
    return out


def run(spec: OnOffSpec, config: OnOffConfig, log: Log | None = None, *, executor: Any = None) -> Result:
    """Simulates every trial, writes the CSV and config, then the figure and summary from the CSV; ``log``
    receives progress lines."""
    started = time.time()
    rows = run_trials(
        spec.name,
        conditions(spec, config.gaits, config.gait_changes, config.gait_scales),
        trials=config.trials,
        seed=config.seed,
        threads=config.threads,
        steps=config.steps,
        max_time=config.max_time,
        perturbations=config.perturbations,
        log=log,
        model=config.model,
        physics=config.physics,
        dt=config.dt,
        executor=executor,
        option_changes=dict(config.option_changes),
    )
    out = Path(config.out)
    write_csv(out / TRIALS_CSV, rows)
    write_config(out / CONFIG_JSON, config, started=started)
    return report_from_csv(spec, out)


def claims(spec: OnOffSpec, gait: str) -> list[Claim]:
    """The paper's claims at one gait: with the switch on, more steps and a smaller lateral error. Trial i of
    both conditions has the same seed (the same perturbation draws), so the claims compare the paired
    differences seed by seed."""
    on = {"group": gait, "condition": spec.on_label}
    off = {"group": gait, "condition": spec.off_label}
    pair = {"unit": "seed", "paired": True}
    return [
        Claim(
            f"{gait}: with {spec.subject} the total number of steps increases",
            "total_steps",
            "total steps",
            on,
            off,
            **pair,
        ),
        Claim(
            f"{gait}: with {spec.subject} the lateral position error decreases (mean per tick)",
            "perr_mean_m",
            "lateral error per tick (m)",
            off,
            on,
            **pair,
        ),
        Claim(
            f"{gait}: with {spec.subject} the lateral position error decreases (sum over the episode, eq. 15)",
            "perr_sum",
            "lateral error sum (m)",
            off,
            on,
            **pair,
        ),
    ]


def report_from_csv(spec: OnOffSpec, out: Path) -> Result:
    """Reads ``out/trials.csv`` and writes the figure and ``summary.md`` computed from it alone."""
    rows = read_csv(out / TRIALS_CSV)
    table = [(m, h) for m, h in TABLE if m in rows[0]]  # trials.csv of before the Froude number lack it
    metrics = [m for m, _ in table]
    stats = group_stats(rows, ("group", "condition"), metrics)
    verdicts = judge_all(rows, [c for g in unique(rows, "group") for c in claims(spec, g)])
    trials = len(select(rows, group=rows[0]["group"], condition=rows[0]["condition"]))
    seed = int(column(rows, "seed").min())
    bars = [
        render.Bar(
            where["group"],
            where["condition"],
            ci,
            {m: column(select(rows, **where), m) for m, _ in PANELS},
        )
        for where, _, ci in stats
    ]
    caption = (
        f"bars: mean of {trials} trials, whiskers: 95 % intervals (t; Wilson for falls, bootstrap for steps), "
        "dots: trials"
    )
    figure = render.bar_figure(out / FIGURE_PNG, bars, PANELS, spec.title, caption, steps_ylim(rows))
    table = render.markdown_table(
        ["gait", "condition", "n", *(h for _, h in table), "end reasons"],
        [
            [*r, end_reasons(select(rows, **w))]
            for r, (w, _, _) in zip(render.stats_rows(stats, metrics), stats, strict=True)
        ],
    )
    text = render.summary_markdown(
        title=spec.title,
        paper=spec.paper,
        setup=render.setup_lines(rows, spec.switch),
        tables=[("Results (mean ± 95 % CI over trials)", table)],
        verdicts=verdicts,
        notes=[*render.marking_time_notes(stats), *render.clearance_notes(rows)],
        reproduce=f"cpgwalk experiment {spec.name} --trials {trials} --seed {seed}"
        + flag_if("--max-time", float(rows[0]["max_time"]), OnOffConfig.max_time)
        + setup_flags(rows[0]),
        files=[TRIALS_CSV, FIGURE_PNG, SUMMARY_MD, CONFIG_JSON],
    )
    summary = out / SUMMARY_MD
    summary.write_text(text, encoding="utf-8")
    files = {"trials": out / TRIALS_CSV, "figure": figure, "summary": summary, "config": out / CONFIG_JSON}
    return Result(spec.name, out, files, rows, verdicts, text)
