"""Cost of transport of each gait: the servos' mechanical work per weight and distance walked.

Each gait walks ``trials`` episodes of ``max_time`` (``cpgwalk.walk_many``, the ``trials`` perturbations: every
experiment's trial seeds), not ended by a step count. The core integrates the servos' mechanical power at every
physics step (1 ms): each joint's power P = tau qdot from the servo torque clamp(kp (q* - q) - kd qdot, +-tau_max)
and the joint speed at the start of the step, held over it; the positive parts, joint by joint (a servo does
not get back the work another absorbs), summed over the walking part of the episode (after the stand and the
ramp) are the positive mechanical work W+ (the metric ``positive_work``), the absolute values the total work
|W| (``absolute_work``). The mechanical cost of transport is W+ / (m g d), with d the hip centre's forward
distance over the same time (``walking_distance``); |W| / (m g d) beside it. Every experiment's ``trials.csv``
carries the same ``cost_of_transport`` per episode.

For scale, Collins et al. (Science 307:1082, 2005) report mechanical costs of transport of about 0.05 for human
walking and 1.6 for Honda's ASIMO.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import InvalidParameterError
from . import render
from .common import (
    CONFIG_JSON,
    COT_MIN_DISTANCE_M,
    FIGURE_PNG,
    TRIAL_SEED,
    TRIALS_CSV,
    Condition,
    Log,
    Perturbations,
    Result,
    check_count,
    column,
    fmt_ci,
    read_csv,
    run_trials,
    save_summary,
    select,
    tail_lines,
    unique,
    write_config,
    write_csv,
)
from .robustness import gait_name, load_gait
from .stats import mean_ci

NAME = "transport"
TITLE = "Cost of transport: the servos' mechanical work per weight and distance"
SUMMARY = "mechanical cost of transport of each gait from the servo torques and joint speeds"
#: The work is counted after the standing phase (0.5 s) and the ramp (1 s), s.
WALK_FROM_S = 1.5
#: A step count no episode reaches: the episodes end at a fall or at their time limit.
NO_STEP_END = 100_000


@dataclass(frozen=True)
class Config:
    """The cost-of-transport measurement's size.

    Attributes:
        gaits: Presets or ``best.json`` files.
        trials: Episodes per gait, >= 2.
        seed: First trial seed.
        max_time: Episode length, s (> 1.5 + 2).
        threads: Simulation threads (``None``: all cores); the results do not depend on it.
        model: URDF of the robot (``None``: the built-in one).
        physics: Physics profile (``None``: the core's default).
        dt: Physics time step, s (``None``: the profile's).
        out: Output directory.
    """

    gaits: tuple[str, ...] = ("walk", "sec3.1", "sec3.2", "sec3.4")
    trials: int = 20
    seed: int = TRIAL_SEED
    max_time: float = 10.0
    threads: int | None = None
    model: str | None = None
    physics: str | None = None
    dt: float | None = None
    out: Path = Path("out/experiments/transport")


def run(config: Config | None = None, *, log: Log | None = None, executor: Any = None) -> Result:
    """Walks every gait's episodes (on ``executor``, see :mod:`cpgwalk.parallel`; the rows do not depend on it),
    writes the CSV and config, then the summary."""
    started = time.time()
    c = config or Config()
    check_count("trials", c.trials, 2)
    if not c.gaits or not c.max_time > WALK_FROM_S + 2.0:
        raise InvalidParameterError(f"need gaits and max_time > {WALK_FROM_S + 2.0:g} s, got {c.gaits}, {c.max_time}")
    conditions = [Condition(gait_name(spec), "as it is", load_gait(spec), {"gait": spec}) for spec in c.gaits]
    rows = run_trials(
        NAME,
        conditions,
        trials=c.trials,
        seed=c.seed,
        threads=c.threads,
        steps=NO_STEP_END,
        max_time=c.max_time,
        perturbations=Perturbations(),
        log=log,
        model=c.model,
        physics=c.physics,
        dt=c.dt,
        executor=executor,
    )
    for row in rows:
        walked = float(row["duration"]) - WALK_FROM_S
        d = float(row["walking_distance"])
        row["speed"] = d / walked if walked > 0 else math.nan
        cot = float(row["cost_of_transport"])
        # |W| / (m g d) where W+ / (m g d) is defined: the same weight and distance
        row["cot_abs"] = cot * float(row["absolute_work"]) / float(row["positive_work"]) if cot > 0 else math.nan
    out = Path(c.out)
    write_csv(out / TRIALS_CSV, rows)
    write_config(out / CONFIG_JSON, c, started=started)
    return report_from_csv(out)


def report_from_csv(out: Path) -> Result:
    """Reads ``out/trials.csv`` and writes ``summary.md`` computed from it alone."""
    out = Path(out)
    rows = read_csv(out / TRIALS_CSV)
    table = []
    bars = []
    for g in unique(rows, "group"):
        mine = select(rows, group=g)
        stood = [r for r in mine if r["fell"] == "0"]
        ok = [r for r in stood if math.isfinite(float(r["cost_of_transport"]))]
        cot = column(ok, "cost_of_transport")
        work = column(stood, "positive_work")
        short = g.rsplit("/", 1)[-1].removesuffix(".json")  # a file's name fits under its bar
        ci = {"positive_work": mean_ci(work), "cost_of_transport": mean_ci(cot)}
        bars.append(render.Bar(short, short, ci, {"positive_work": work, "cost_of_transport": cot}))
        table.append(
            [
                g,
                f"{len(mine) - len(stood)}/{len(mine)}",
                fmt_ci(mean_ci(column(stood, "walking_distance"))) if len(stood) > 1 else "n/a",
                fmt_ci(mean_ci(column(stood, "positive_work"))) if len(stood) > 1 else "n/a",
                f"{len(ok)}/{len(mine)}",
                fmt_ci(mean_ci(column(ok, "speed"))) if len(ok) > 1 else "n/a",
                fmt_ci(mean_ci(cot)) if len(ok) > 1 else "n/a",
                f"{np.min(cot):.3f}-{np.max(cot):.3f}" if ok else "n/a",
                fmt_ci(mean_ci(column(ok, "cot_abs"))) if len(ok) > 1 else "n/a",
            ]
        )
    r0 = rows[0]
    n = len(select(rows, group=r0["group"]))
    figure = render.bar_figure(
        out / FIGURE_PNG,
        bars,
        (("positive_work", "positive servo work (J)"), ("cost_of_transport", "cost of transport W+ / (m g d)")),
        TITLE,
        f"{n} episodes per gait (dots), mean and 95 % t interval; the cost of transport of those that walked forward",
    )
    text = "\n".join(
        [
            f"# {TITLE}",
            "",
            "## Set-up",
            "",
            f"- {n} episodes per gait of {float(r0['max_time']):g} s (`cpgwalk.walk_many`, seeds "
            f"{r0['seed']}.. with the `trials` perturbations: initial state, sensor noise, friction jitter), ended "
            "only by a fall or the time limit. The servos' mechanical work is integrated by the core at every "
            "physics step (P = tau qdot per joint, the positive parts joint by joint), counted from "
            f"{WALK_FROM_S:g} s (after the stand and the ramp); d: the hip centre's forward travel over the same "
            "time.",
            "- Forward distance and positive work: means ± 95 % t intervals over the episodes that did not fall. "
            "Mechanical cost of transport = positive work / (m g d); |work| / (m g d) beside it; means ± 95 % t "
            f"intervals and the range over the episodes that walked at least {COT_MIN_DISTANCE_M * 100:g} cm "
            "forward without falling (*walked forward*); a gait that walks in place or backward has none. "
            "The torque is the servo model's, clamp(kp (q* - q) - kd qdot, +-tau_max): "
            "rapier does not report the motor's own impulse.",
            "- For scale (Collins et al., Science 307:1082, 2005): about 0.05 for human walking, 1.6 for ASIMO.",
            "",
            "## Cost of transport",
            "",
            f"![Cost of transport]({FIGURE_PNG})",
            "",
            render.markdown_table(
                [
                    "gait",
                    "fell",
                    "forward distance (m)",
                    "positive work (J)",
                    "walked forward",
                    "speed (m/s)",
                    "CoT, positive work",
                    "CoT range",
                    "CoT, absolute work",
                ],
                table,
            ),
            "",
            *tail_lines(
                f"cpgwalk experiment transport --trials {n} --gaits {' '.join(unique(rows, 'gait'))}",
                figure=True,
            ),
        ]
    )
    return save_summary(NAME, out, text, rows, figure)


def report(out: Path) -> Result:
    """Rewrites the summary from the CSV in ``out``."""
    return report_from_csv(out)
