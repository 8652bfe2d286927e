"""Time to fall: Kaplan-Meier survival curves of each gait and condition, from episodes not cut at 15 steps.

For each gait and condition (as the gait has it, lateral hip trajectory off, sole-force feedback off; each also
with the gyro balance pathway on, ROBOTIS OP3's law at ``gyro_balance`` times OP3's gains, so that a
gait with feedback has FSR only, gyro only, both and neither), ``trials``
episodes that run until they fall or reach the time limit (no step limit), under the ``field`` perturbations
by default (sensor noise, dropout and delay, friction jitter, 5 mm rough ground, servo spreads and one 0.2 N s
push). An episode that falls is an event at its end time; one that reaches the limit (or ends otherwise) is
censored there. Per condition: the Kaplan-Meier curve with its 95 % pointwise interval (Greenwood, log-log),
the median time to fall, the survival at the limit and the restricted mean survival time (the area under the
curve up to the limit). Conditions of a gait are compared with the log-rank test, Holm-corrected over the
comparisons of the summary.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import InvalidParameterError
from . import render
from .common import (
    CONFIG_JSON,
    FIGURE_PNG,
    TRIAL_SEED,
    TRIALS_CSV,
    Log,
    Perturbations,
    Result,
    check_count,
    column,
    flag_if,
    read_csv,
    run_trials,
    save_summary,
    select,
    setup_flags,
    tail_lines,
    unique,
    write_config,
    write_csv,
)
from .robustness import conditions
from .stats import Survival, holm, kaplan_meier, logrank_p

NAME = "survival"
TITLE = "Time to fall: Kaplan-Meier survival of each gait and condition"
SUMMARY = "time to fall as Kaplan-Meier curves from uncut episodes, conditions compared by log-rank tests"
#: Episodes are not cut by a step count: the step target is the largest the core takes, beyond reach.
NO_STEP_LIMIT = 100_000


@dataclass(frozen=True)
class Config:
    """The survival experiment's size and set-up.

    Attributes:
        gaits: Presets or ``best.json`` files.
        trials: Episodes per gait and condition, >= 2.
        seed: First trial seed (trial i has seed + i in every condition).
        max_time: The time limit, s: episodes that reach it are censored there.
        perturbations: What a trial's seed perturbs (default: the ``field`` set).
        threads: Simulation threads (``None``: all cores); results do not depend on it.
        model: URDF of the robot (``None``: the built-in one).
        physics: Physics profile (``None``: the core's default).
        dt: Physics time step, s (``None``: the profile's).
        gyro_balance: The gyro balance gain scales each condition runs with besides 0 (off), times OP3's gains;
            ``()``: none.
        out: Output directory.
    """

    gaits: tuple[str, ...] = ("walk", "sec3.2")
    trials: int = 20
    seed: int = TRIAL_SEED
    max_time: float = 30.0
    perturbations: Perturbations = field(default_factory=lambda: Perturbations.named("field"))
    threads: int | None = None
    model: str | None = None
    physics: str | None = None
    dt: float | None = None
    gyro_balance: tuple[float, ...] = (1.0,)
    out: Path = Path("out/experiments/survival")


def run(config: Config | None = None, *, log: Log | None = None, executor: Any = None) -> Result:
    """Simulates every trial, writes the CSV and config, then the figure and summary from the CSV."""
    started = time.time()
    c = config or Config()
    check_count("trials", c.trials, 2)
    if not c.gaits:
        raise InvalidParameterError("gaits must name at least one gait")
    if not (math.isfinite(c.max_time) and c.max_time > 0):
        raise InvalidParameterError(f"max_time must be a positive number of seconds, got {c.max_time}")
    rows = []
    for gyro in (0.0, *c.gyro_balance):
        base = conditions(c.gaits)
        labelled = base if gyro == 0.0 else [dataclasses.replace(k, label=gyro_label(k.label, gyro)) for k in base]
        rows += run_trials(
            NAME,
            labelled,
            trials=c.trials,
            seed=c.seed,
            threads=c.threads,
            steps=NO_STEP_LIMIT,
            max_time=c.max_time,
            perturbations=c.perturbations,
            log=log,
            model=c.model,
            physics=c.physics,
            dt=c.dt,
            executor=executor,
            option_changes={"gyro_balance": gyro},
        )
    out = Path(c.out)
    write_csv(out / TRIALS_CSV, rows)
    write_config(out / CONFIG_JSON, c, started=started)
    return report_from_csv(out)


def gyro_label(label: str, gyro: float) -> str:
    """A condition's label with the gyro balance on: ``as is + gyro x1``, ``feedback off + gyro x1``."""
    return f"{label} + gyro x{gyro:g}"


@dataclass(frozen=True)
class Curve:
    """One condition's survival: its label, curve, restricted mean survival time (s) and time limit (s)."""

    group: str
    condition: str
    km: Survival
    rmst_s: float
    limit_s: float


def rmst(km: Survival, limit: float) -> float:
    """The restricted mean survival time: the area under the Kaplan-Meier curve from 0 to ``limit``, s."""
    edges = np.concatenate([[0.0], km.times[km.times < limit], [limit]])
    levels = np.concatenate([[1.0], km.survival[km.times < limit]])
    return float(np.sum(np.diff(edges) * levels))


def curves(rows: Sequence[Mapping[str, str]]) -> list[Curve]:
    """Every (gait, condition)'s Kaplan-Meier curve from the trial rows."""
    out = []
    for g in unique(rows, "group"):
        for cond in unique(select(rows, group=g), "condition"):
            r = select(rows, group=g, condition=cond)
            t, fell = column(r, "duration"), column(r, "fell").astype(bool)
            limit = float(column(r, "max_time").max())
            km = kaplan_meier(t, fell)
            out.append(Curve(g, cond, km, rmst(km, limit), limit))
    return out


@dataclass(frozen=True)
class Comparison:
    """A condition against another of the same gait (``as is``, or the same condition without the gyro balance):
    the log-rank p, raw and Holm-adjusted, and the difference of the restricted mean survival times (s)."""

    group: str
    condition: str
    against: str
    p: float
    p_adjusted: float
    rmst_difference_s: float


def comparisons(rows: Sequence[Mapping[str, str]], found: Sequence[Curve]) -> list[Comparison]:
    """Each condition against ``as is`` of the same gait, and each condition with the gyro balance against the
    same without it; log-rank tests Holm-corrected over all of them."""
    raw = []
    for c in found:
        against = ["as is"] if c.condition != "as is" else []
        if " + gyro x" in c.condition:
            without = c.condition.split(" + gyro x")[0]
            against += [without] if without != "as is" else []
        for a_label in against:
            base = next((b for b in found if b.group == c.group and b.condition == a_label), None)
            if base is None:
                continue
            a, b = select(rows, group=c.group, condition=a_label), select(rows, group=c.group, condition=c.condition)
            p = logrank_p(column(a, "duration"), column(a, "fell") > 0, column(b, "duration"), column(b, "fell") > 0)
            raw.append((c, a_label, p, base.rmst_s - c.rmst_s))
    adjusted = holm([p for _, _, p, _ in raw])
    return [Comparison(c.group, c.condition, a, p, q, d) for (c, a, p, d), q in zip(raw, adjusted, strict=True)]


def figure(path: Path, found: Sequence[Curve]) -> Path:
    """The survival curves, one panel per gait, with their 95 % pointwise bands."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    groups = list(dict.fromkeys(c.group for c in found))
    fig = Figure(figsize=(5.0 * len(groups), 3.8), layout="constrained")
    FigureCanvasAgg(fig)
    for i, g in enumerate(groups):
        ax = fig.add_subplot(1, len(groups), i + 1)
        for k, c in enumerate(x for x in found if x.group == g):
            colour = render.COLOURS[k % len(render.COLOURS)]
            t = np.concatenate([[0.0], c.km.times, [c.limit_s]])
            s = np.concatenate([[1.0], c.km.survival, [c.km.survival[-1] if c.km.times.size else 1.0]])
            lo = np.concatenate([[1.0], c.km.lo, [c.km.lo[-1] if c.km.times.size else 1.0]])
            hi = np.concatenate([[1.0], c.km.hi, [c.km.hi[-1] if c.km.times.size else 1.0]])
            ax.step(t, s, where="post", color=colour, label=f"{c.condition} ({c.km.events}/{c.km.n} fell)")
            ax.fill_between(t, lo, hi, step="post", color=colour, alpha=0.15)
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel("time since the episode's start (s)")
        ax.set_ylabel("share of trials not fallen")
        ax.set_title(g, fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(TITLE, fontsize=10)
    fig.savefig(path, dpi=110)
    return path


def report_from_csv(out: Path) -> Result:
    """Reads ``out/trials.csv`` and writes the figure and ``summary.md`` computed from it alone."""
    out = Path(out)
    rows = read_csv(out / TRIALS_CSV)
    found = curves(rows)
    compared = comparisons(rows, found)
    fig = figure(out / FIGURE_PNG, found)
    table = render.markdown_table(
        ["gait", "condition", "trials", "fell", "median time to fall (s)", "survival at the limit [95 %]", "RMST (s)"],
        [
            [
                c.group,
                c.condition,
                str(c.km.n),
                str(c.km.events),
                f"{m:.1f}" if math.isfinite(m := c.km.median()) else f"> {c.limit_s:g}",
                "{:.2f} [{:.2f}, {:.2f}]".format(*c.km.at(c.limit_s)),
                f"{c.rmst_s:.1f}",
            ]
            for c in found
        ],
    )
    tests = render.markdown_table(
        ["gait", "condition", "against", "RMST against - condition (s)", "log-rank p", "p (Holm)"],
        [
            [x.group, x.condition, x.against, f"{x.rmst_difference_s:+.1f}", f"{x.p:.2g}", f"{x.p_adjusted:.2g}"]
            for x in compared
        ],
    )
    r0 = rows[0]
    trials = len(unique(select(rows, group=r0["group"], condition=r0["condition"]), "seed"))
    gaits = tuple(unique(rows, "gait_spec"))
    sentences = [
        f"`{x.group}`, {x.condition}: "
        + (
            f"the time to fall differs from `{x.against}` (log-rank p = {x.p:.2g}, Holm {x.p_adjusted:.2g}): up to "
            f"the limit, `{x.against}` stays up {abs(x.rmst_difference_s):.1f} s "
            f"{'longer' if x.rmst_difference_s > 0 else 'shorter'} on average (restricted mean survival time)."
            if x.p_adjusted < 0.05
            else f"no difference in the time to fall from `{x.against}` is resolved (log-rank p = {x.p:.2g}, Holm "
            f"{x.p_adjusted:.2g}; RMST difference {x.rmst_difference_s:+.1f} s)."
        )
        for x in compared
    ]
    text = "\n".join(
        [
            f"# {TITLE}",
            "",
            "## Set-up",
            "",
            *(f"- {s}" for s in render.setup_lines(rows)),
            f"- Episodes run until a fall or the {float(r0['max_time']):g} s limit (no step limit); a fall is an "
            "event at its end time, any other end is censored there. Survival intervals: 95 % pointwise, "
            "Greenwood's variance on the log(-log S) scale. RMST: the area under the curve up to the limit. "
            "Conditions against `as is` of the same gait, and each with the gyro balance against the same "
            "without it: two-sided log-rank tests, Holm-corrected over the table.",
            "- *+ gyro xG*: the condition with the gyro balance pathway on (ROBOTIS OP3's law on the torso IMU's "
            "rate, OP3's gains times G; `cpgwalk.Controller(gyro_balance=G)`): at `as is` the sole-force feedback "
            "and the gyro both, at *feedback off* the gyro only.",
            "",
            "## Time to fall",
            "",
            table,
            "",
            "## Conditions compared",
            "",
            tests if compared else "(no condition besides `as is`)",
            "",
            *(f"- {s}" for s in sentences),
            "",
            "## Notes",
            "",
            *(f"- {n}" for n in render.clearance_notes(rows)),
            "",
            *tail_lines(
                f"cpgwalk experiment survival --trials {trials} --max-time {float(r0['max_time']):g}"
                + flag_if("--seed", int(column(rows, "seed").min()), Config.seed)
                + ("" if gaits == Config.gaits else " --gaits " + " ".join(gaits))
                + _gyro_flag(rows)
                + setup_flags(r0),
                figure=True,
            ),
        ]
    )
    return save_summary(NAME, out, text, rows, fig)


def _gyro_flag(rows: Sequence[Mapping[str, str]]) -> str:
    """``--gyro-balance ...`` when the rows ran other gyro scales than the default's."""
    scales = tuple(sorted({float(r.get("gyro_balance") or 0.0) for r in rows} - {0.0}))
    if scales == Config.gyro_balance:
        return ""
    return " --gyro-balance " + (" ".join(f"{g:g}" for g in scales) if scales else "")


def report(out: Path) -> Result:
    """Rewrites the figure and summary from the CSV in ``out``."""
    return report_from_csv(out)
