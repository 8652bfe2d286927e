"""Survival curves: how hard each gait can be pushed, tilted and roughened before it falls.

For each gait (a preset, or the parameters of an optimizer's ``best.json``) and each condition of the paper
(as the gait has it, lateral hip trajectory off, sole-force feedback off), ``trials`` episodes at each level of
three perturbations, one at a time on top of the ``trials`` set of Figs. 3-5:

- **push**: one push on the torso at a random time in 2..6 s, in a random horizontal direction, of the
  level's impulse (N s) over 0.1 s;
- **slope**: the ground tilted along the walking direction by the level (degrees, > 0 uphill);
- **roughness**: uneven ground, a seeded height field whose vertex heights span the level (mm).

Per level: the fall probability with its 95 % Wilson interval, and the mean total steps before the episode
ended (fell or not) with its 95 % t interval. The summary gives, per gait, condition and perturbation, the level
at which half the trials fall (linear interpolation between levels; slopes uphill and downhill apart).
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import InvalidParameterError
from ..sim import PRESETS, WalkParams
from . import render
from .common import (
    CONFIG_JSON,
    FIGURE_PNG,
    SUMMARY_MD,
    TRIAL_SEED,
    TRIALS_CSV,
    Condition,
    Log,
    Perturbations,
    Result,
    check_count,
    column,
    flag_if,
    fmt_ci,
    params_from_spec,
    read_csv,
    run_trials,
    select,
    setup_flags,
    unique,
    write_config,
    write_csv,
)
from .stats import MeanCI, bootstrap_ci, wilson_interval

NAME = "robustness"
TITLE = "Survival curves: fall probability against push, slope and roughness"
SUMMARY = "fall probability and steps against push impulse, slope and roughness, per gait and condition"
#: The curves' table.
CURVES_CSV = "curves.csv"
#: The perturbations swept: name -> (Perturbations field, CLI unit per SI unit, unit, axis label).
AXES: dict[str, tuple[str, float, str, str]] = {
    "push": ("push_impulse", 1.0, "N s", "push impulse (N s), one random push"),
    "slope": ("slope_pitch", 180.0 / math.pi, "deg", "ground slope (degrees, > 0 uphill)"),
    "roughness": ("roughness", 1e3, "mm", "ground roughness (mm, height range)"),
}
#: The conditions of each gait: label -> the switch turned off (``None``: the gait as it is).
CONDITIONS: dict[str, str | None] = {"as is": None, "lateral off": "lateral", "feedback off": "feedback"}


@dataclass(frozen=True)
class Config:
    """The survival curves' size and set-up.

    Attributes:
        gaits: Presets or paths of parameter files (an optimizer's ``best.json``).
        push_levels: Push impulses, N s.
        slope_levels: Ground slopes, degrees (> 0 uphill).
        roughness_levels: Roughness, mm.
        trials: Episodes per gait, condition and level (seeds ``seed`` ..), >= 2.
        seed: First trial seed.
        threads: Simulation threads (``None``: all cores); results do not depend on it.
        steps: Episodes end after this many steps (the paper's 15).
        max_time: Episode time limit, s.
        perturbations: The perturbations every trial has besides the swept one.
        model: URDF of the robot (``None``: the built-in one).
        physics: Physics profile (``None``: the core's default).
        dt: Physics time step, s (``None``: the profile's).
        out: Output directory.
    """

    gaits: tuple[str, ...] = ("walk", "sec3.2")
    push_levels: tuple[float, ...] = (0.0, 0.5, 1.0, 1.5, 2.0, 3.0)
    slope_levels: tuple[float, ...] = (-4.0, 0.0, 1.0, 2.0, 3.0)
    roughness_levels: tuple[float, ...] = (0.0, 10.0, 20.0, 30.0)
    trials: int = 20
    seed: int = TRIAL_SEED
    threads: int | None = None
    steps: int = 15
    max_time: float = 20.0
    perturbations: Perturbations = field(default_factory=Perturbations)
    model: str | None = None
    physics: str | None = None
    dt: float | None = None
    out: Path = Path("out/experiments/robustness")

    def levels(self) -> dict[str, tuple[float, ...]]:
        """Each axis's levels, in its CLI units."""
        return {"push": self.push_levels, "slope": self.slope_levels, "roughness": self.roughness_levels}


def load_gait(spec: str) -> WalkParams:
    """A preset by name, else the parameters of a JSON file (fields directly or under ``"params"``)."""
    return params_from_spec(spec, "gait")


def gait_name(spec: str) -> str:
    """A gait's label: the preset name, or the file's parent folder and name."""
    if spec in PRESETS:
        return spec
    p = Path(spec)
    return f"{p.parent.name}/{p.name}" if p.parent.name else p.name


def conditions(gaits: Sequence[str]) -> list[Condition]:
    """Each gait as it is, with its lateral trajectory off and with its feedback off (a switch the gait
    already has off gives no condition of its own)."""
    out = []
    for spec in gaits:
        p = load_gait(spec)
        for label, switch in CONDITIONS.items():
            if switch is not None and not getattr(p, switch):
                continue
            params = p if switch is None else p.replace(**{switch: False})
            out.append(Condition(gait_name(spec), label, params, {"gait_spec": spec}))
    return out


def _check(config: Config) -> None:
    check_count("trials", config.trials, 2)
    if not config.gaits:
        raise InvalidParameterError("gaits must name at least one gait")
    for axis, levels in config.levels().items():
        if not levels:
            raise InvalidParameterError(f"{axis}_levels must hold at least one level")
        for v in levels:
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise InvalidParameterError(f"{axis}_levels holds {v!r}: levels must be finite numbers")


def run(config: Config | None = None, *, log: Log | None = None, executor: Any = None) -> Result:
    """Simulates every trial (one batch per axis and level), writes the CSV and config, then the curves, figure
    and summary from the CSV; ``executor``: where the trials run (:mod:`cpgwalk.parallel`)."""
    started = time.time()
    c = config or Config()
    _check(c)
    conds = conditions(c.gaits)
    rows: list[dict[str, Any]] = []
    # Level 0 of every axis is the same set-up: simulated once, its rows written under each axis.
    done: dict[Perturbations, list[dict[str, Any]]] = {}
    for axis, levels in c.levels().items():
        name, unit, _, _ = AXES[axis]
        for level in levels:
            changes: dict[str, Any] = {name: float(level) / unit}
            if axis == "push":
                # One push per trial, when and how long the perturbations say (--push-window; 2-6 s, 0.1 s).
                changes |= {"push_count": 1 if level > 0 else 0}
            perturbations = dataclasses.replace(c.perturbations, **changes)
            if perturbations.push_count == 0:
                perturbations = dataclasses.replace(perturbations, push_impulse=c.perturbations.push_impulse)
            if perturbations not in done:
                done[perturbations] = run_trials(
                    NAME,
                    conds,
                    trials=c.trials,
                    seed=c.seed,
                    threads=c.threads,
                    steps=c.steps,
                    max_time=c.max_time,
                    perturbations=perturbations,
                    log=None,
                    model=c.model,
                    physics=c.physics,
                    dt=c.dt,
                    executor=executor,
                )
            batch = done[perturbations]
            rows += [r | {"axis": axis, "level": float(level)} for r in batch]
            if log is not None:
                falls = sum(r["fell"] for r in batch)
                log(f"{NAME}: {axis} {level:g} {AXES[axis][2]}: {falls} of {len(batch)} episodes fell")
    out = Path(c.out)
    write_csv(out / TRIALS_CSV, rows)
    write_config(out / CONFIG_JSON, c, started=started)
    return report(out)


@dataclass(frozen=True)
class Point:
    """One point of a curve: a gait, condition, axis and level."""

    gait: str
    condition: str
    axis: str
    level: float
    n: int
    falls: int
    fall_lo: float
    fall_hi: float
    steps: MeanCI

    @property
    def fall_probability(self) -> float:
        return self.falls / self.n if self.n else math.nan


def curves(rows: Sequence[Mapping[str, str]]) -> list[Point]:
    """The points of every curve, from the trial rows."""
    out = []
    for g in unique(rows, "group"):
        for cond in unique(select(rows, group=g), "condition"):
            for axis in unique(rows, "axis"):
                sel = select(rows, group=g, condition=cond, axis=axis)
                for level in sorted({float(r["level"]) for r in sel}):
                    at = [r for r in sel if float(r["level"]) == level]
                    falls = int(column(at, "fell").sum())
                    lo, hi = wilson_interval(falls, len(at))
                    out.append(
                        Point(g, cond, axis, level, len(at), falls, lo, hi, bootstrap_ci(column(at, "total_steps")))
                    )
    return out


def half_survival(points: Sequence[Point], direction: int = 1) -> str:
    """The level at which the fall probability first reaches 0.5 going from the level nearest 0 in
    ``direction`` (+1 up, -1 down), interpolated linearly; ``"> L"`` (``"< L"`` going down) if it never does up to
    the last level L, ``"<= L"`` if the first level already has it."""
    pts = sorted((p for p in points if p.level * direction >= 0), key=lambda p: abs(p.level))
    if not any(p.level * direction > 0 for p in pts):
        return "n/a"
    if pts[0].fall_probability >= 0.5:
        return f"<= {pts[0].level:g}"
    for a, b in itertools.pairwise(pts):
        if b.fall_probability >= 0.5:
            pa, pb = a.fall_probability, b.fall_probability
            x = a.level + (0.5 - pa) / (pb - pa) * (b.level - a.level)
            return f"{x:.3g}"
    return f"{'>' if direction > 0 else '<'} {pts[-1].level:g}"


def write_curves(path: Path, points: Sequence[Point]) -> Path:
    """The curves as a CSV, one row per point."""
    rows = [
        {
            "gait": p.gait,
            "condition": p.condition,
            "axis": p.axis,
            "level": p.level,
            "unit": AXES[p.axis][2],
            "n": p.n,
            "falls": p.falls,
            "fall_probability": p.fall_probability,
            "fall_ci_lo": p.fall_lo,
            "fall_ci_hi": p.fall_hi,
            "steps_mean": p.steps.mean,
            "steps_ci_lo": p.steps.lo,
            "steps_ci_hi": p.steps.hi,
        }
        for p in points
    ]
    return write_csv(path, rows)


def figure(path: Path, points: Sequence[Point], caption: str, max_steps: int = 15) -> Path:
    """Two rows of panels, one column per perturbation: fall probability (95 % Wilson whiskers) and mean
    total steps (95 % t whiskers) against the level; colour = condition, line style = gait."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    axes_present = [a for a in AXES if any(p.axis == a for p in points)]
    gaits = list(dict.fromkeys(p.gait for p in points))
    conds = list(dict.fromkeys(p.condition for p in points))
    colour = {c: render.COLOURS[i % len(render.COLOURS)] for i, c in enumerate(conds)}
    style = {g: ("-", "--", ":", "-.")[i % 4] for i, g in enumerate(gaits)}
    fig = Figure(figsize=(4.6 * len(axes_present), 7.6), layout="constrained")
    FigureCanvasAgg(fig)
    for k, axis in enumerate(axes_present):
        top = fig.add_subplot(2, len(axes_present), k + 1)
        bottom = fig.add_subplot(2, len(axes_present), len(axes_present) + k + 1)
        for g in gaits:
            for cond in conds:
                pts = sorted(
                    (p for p in points if (p.gait, p.condition, p.axis) == (g, cond, axis)), key=lambda p: p.level
                )
                if not pts:
                    continue
                x = np.array([p.level for p in pts])
                pf = np.array([p.fall_probability for p in pts])
                kw = {"color": colour[cond], "ls": style[g], "marker": "o", "ms": 3.5, "lw": 1.4, "capsize": 3}
                top.errorbar(
                    x,
                    pf,
                    yerr=[pf - [p.fall_lo for p in pts], [p.fall_hi for p in pts] - pf],
                    label=f"{g}, {cond}",
                    **kw,
                )
                st = np.array([p.steps.mean for p in pts])
                lo = np.array([p.steps.lo if math.isfinite(p.steps.lo) else p.steps.mean for p in pts])
                hi = np.array([p.steps.hi if math.isfinite(p.steps.hi) else p.steps.mean for p in pts])
                bottom.errorbar(x, st, yerr=[st - lo, hi - st], **kw)
        label = AXES[axis][3]
        top.set_title(f"({chr(ord('a') + k)}) fall probability: {axis}", fontsize=10)
        top.set_ylim(-0.03, 1.03)
        top.axhline(0.5, color="0.5", lw=0.7, ls=":")
        top.set_ylabel("fall probability")
        top.grid(alpha=0.3)
        bottom.set_title(f"({chr(ord('a') + len(axes_present) + k)}) total steps: {axis}", fontsize=10)
        bottom.set_ylabel("total steps (min(n, 15))")
        bottom.set_ylim(-0.5, max_steps + 0.5)
        bottom.set_xlabel(label)
        bottom.grid(alpha=0.3)
        top.set_xlabel(label)
    handles, labels = fig.axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=min(len(labels), 3), fontsize=8)
    fig.suptitle(f"{TITLE}\n{caption}", fontsize=10)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path


def report(out: Path) -> Result:
    """Reads ``out/trials.csv`` and writes ``curves.csv``, the figure and ``summary.md`` from it alone."""
    out = Path(out)
    rows = read_csv(out / TRIALS_CSV)
    points = curves(rows)
    write_curves(out / CURVES_CSV, points)
    trials = points[0].n if points else 0
    caption = f"{trials} trials per point; whiskers: 95 % intervals (Wilson for the fall probability, t for steps)"
    fig_path = figure(out / FIGURE_PNG, points, caption, int(float(rows[0]["max_steps"])))

    halves = []
    for g in unique(rows, "group"):
        for cond in unique(select(rows, group=g), "condition"):
            mine = [p for p in points if (p.gait, p.condition) == (g, cond)]
            cell = {a: [p for p in mine if p.axis == a] for a in AXES}
            halves.append(
                [
                    g,
                    cond,
                    half_survival(cell["push"]),
                    half_survival(cell["slope"], +1),
                    half_survival(cell["slope"], -1),
                    half_survival(cell["roughness"]),
                ]
            )
    half_table = render.markdown_table(
        ["gait", "condition", "push (N s)", "slope uphill (deg)", "slope downhill (deg)", "roughness (mm)"], halves
    )
    curve_rows = [
        [
            p.gait,
            p.condition,
            p.axis,
            f"{p.level:g} {AXES[p.axis][2]}",
            f"{p.falls}/{p.n}",
            f"{p.fall_probability:.2f} [{p.fall_lo:.2f}, {p.fall_hi:.2f}]",
            fmt_ci(p.steps),
        ]
        for p in points
    ]
    curve_table = render.markdown_table(
        ["gait", "condition", "perturbation", "level", "falls", "fall probability [95 % CI]", "total steps"], curve_rows
    )
    r0 = rows[0]
    seeds = column(rows, "seed")
    setup = [
        *render.setup_lines(rows, gaits=True)[:-3],
        f"Each point: {trials} trials (seeds {int(seeds.min())}..{int(seeds.max())}, the same in every point), one "
        "perturbation swept at a time: a push of the level's impulse for 0.1 s at a random time in 2..6 s in a "
        "random horizontal direction; the ground tilted along the walking direction; or a seeded height field "
        "of 5 cm cells whose vertex heights span the level (flat within 12 cm of the start).",
        f"A fall: the torso below 60 % of its starting height or tilted beyond 0.8 rad; an episode ends after "
        f"{int(float(r0['max_steps']))} steps, a fall or {float(r0['max_time']):g} s.",
        "Fall probability intervals: 95 % Wilson score intervals; steps (capped at 15): 95 % percentile-bootstrap "
        "intervals, mean [lo, hi].",
    ]
    levels = {a: sorted({float(r["level"]) for r in select(rows, axis=a)}) for a in AXES}
    gait_specs = " ".join(unique(rows, "gait_spec")) if "gait_spec" in r0 else " ".join(unique(rows, "group"))
    reproduce = (
        f"cpgwalk experiment {NAME} --trials {trials} --seed {int(seeds.min())} --gaits {gait_specs}"
        + flag_if("--max-time", float(r0["max_time"]), Config.max_time)
        + "".join(f" --{a}-levels {' '.join(f'{v:g}' for v in lv)}" for a, lv in levels.items() if lv)
        + setup_flags(r0)
    )
    text = render.summary_markdown(
        title=TITLE,
        paper=(
            "The paper's Figs. 3 and 4 count steps before the robot falls; this experiment measures how much it "
            "takes to make each gait fall, with and without the lateral hip trajectory and the feedback."
        ),
        setup=setup,
        tables=[
            ("The level at which half the trials fall (interpolated)", half_table),
            ("Every point (falls of trials, fall probability, total steps with its 95 % interval)", curve_table),
        ],
        verdicts=[],
        extra_claims=claim_sentences(halves),
        notes=render.clearance_notes(rows),
        reproduce=reproduce,
        files=[TRIALS_CSV, CURVES_CSV, FIGURE_PNG, SUMMARY_MD, CONFIG_JSON],
    )
    summary = out / SUMMARY_MD
    summary.write_text(text, encoding="utf-8")
    files = {
        "trials": out / TRIALS_CSV,
        "curves": out / CURVES_CSV,
        "figure": fig_path,
        "summary": summary,
        "config": out / CONFIG_JSON,
    }
    return Result(NAME, out, files, rows, [], text)


def claim_sentences(halves: Sequence[Sequence[str]]) -> list[str]:
    """Per gait and switch: the 50 % levels with the switch as the gait has it and with it off."""
    out = []
    names = ("push (N s)", "uphill slope (deg)", "downhill slope (deg)", "roughness (mm)")
    by_gait: dict[str, dict[str, Sequence[str]]] = {}
    for h in halves:
        by_gait.setdefault(h[0], {})[h[1]] = h
    for g, conds in by_gait.items():
        base = conds.get("as is")
        for label in ("lateral off", "feedback off"):
            if base is None or label not in conds:
                continue
            off = conds[label]
            pairs = "; ".join(f"{n}: {a} vs {b}" for n, a, b in zip(names, base[2:], off[2:], strict=True))
            out.append(
                f"{g}, half of the trials fall as the gait is vs with the {label.split()[0]} switch off at: {pairs}."
            )
    return out
