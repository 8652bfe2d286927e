"""Pushes swept by direction, impulse and gait phase: where and when a push knocks the walk over.

For each gait, each push direction (forward, backward, left, right, in the ground frame; the robot starts
walking along +x), each impulse (N s, applied over ``duration`` s on the torso) and each of ``phases`` start
times spread over one commanded gait period from ``push_at`` s, ``trials`` episodes (seeds S, S + 1, ...;
the same seeds in every cell) under the ``trials`` perturbations, plus the same seeds unpushed as the
control. Per cell: the fall rate with its Wilson interval and the change of torso velocity the push caused,
measured against the unpushed episode of the same seed (mean velocity over ``window`` s after the push, along
the push direction). The gait phase of each push is read off its own episode: the time since the last upward
crossing of the commanded left-ankle sagittal position PLX, over the period of that signal.

The push is also given as the whole-body velocity kick it equals, impulse / mass: the unit in which learned
humanoid controllers are trained against pushes (MuJoCo Playground's Berkeley Humanoid and T1 tasks kick the
base by 0.1-2.0 m/s every 5-10 s).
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

from .._core import CONTROL_PERIOD
from ..analysis import upward_crossings
from ..exceptions import InvalidParameterError
from ..sim import END_FALL, Model, walk_many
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
    fmt_ci,
    read_csv,
    save_summary,
    select,
    tail_lines,
    trial_seeds,
    unique,
    write_config,
    write_csv,
)
from .robustness import gait_name, load_gait
from .stats import mean_ci, wilson_ci

NAME = "pushes"
TITLE = "Pushes by direction, impulse and gait phase"
SUMMARY = "fall rate and torso velocity change against push direction, impulse and gait phase"
#: Unit vectors of the push directions, ground frame (the robot walks along +x).
DIRECTIONS: dict[str, tuple[float, float, float]] = {
    "forward": (1.0, 0.0, 0.0),
    "backward": (-1.0, 0.0, 0.0),
    "left": (0.0, 1.0, 0.0),
    "right": (0.0, -1.0, 0.0),
}
#: Episodes are not cut by a step count (the largest step target the core takes).
NO_STEP_LIMIT = 100_000
#: The published reference: base-velocity kicks of learned humanoid controllers' training, m/s.
PLAYGROUND_KICKS_M_S = (0.1, 2.0)


@dataclass(frozen=True)
class Config:
    """The push sweep's size and set-up.

    Attributes:
        gaits: Presets or ``best.json`` files.
        directions: Push directions (keys of :data:`DIRECTIONS`).
        impulses: Push impulses, N s (> 0).
        phases: Push start times per period: ``push_at + k / phases`` of the gait's commanded period.
        trials: Episodes per cell (and unpushed controls), >= 2.
        push_at: When the first push starts, s (after the standing phase and the ramp).
        duration: How long a push lasts, s.
        window: The velocity change is the mean over this long after the push, s.
        max_time: Episodes end after this long, s (a fall after it is not seen).
        seed: First trial seed.
        perturbations: What a trial's seed perturbs (no random pushes; the sweep's push is added).
        threads: Simulation threads (``None``: all cores); results do not depend on it.
        model: URDF of the robot (``None``: the built-in one).
        physics: Physics profile (``None``: the core's default).
        dt: Physics time step, s (``None``: the profile's).
        out: Output directory.
    """

    gaits: tuple[str, ...] = ("walk",)
    directions: tuple[str, ...] = tuple(DIRECTIONS)
    impulses: tuple[float, ...] = (0.5, 1.0, 1.5, 2.0)
    phases: int = 4
    trials: int = 5
    push_at: float = 4.0
    duration: float = 0.1
    window: float = 0.3
    max_time: float = 8.0
    seed: int = TRIAL_SEED
    perturbations: Perturbations = field(default_factory=Perturbations)
    threads: int | None = None
    model: str | None = None
    physics: str | None = None
    dt: float | None = None
    out: Path = Path("out/experiments/pushes")


def _check(c: Config) -> None:
    check_count("trials", c.trials, 2)
    check_count("phases", c.phases, 1)
    bad = [d for d in c.directions if d not in DIRECTIONS]
    if bad or not c.directions:
        raise InvalidParameterError(f"directions: {bad or 'none'}; each one of {', '.join(DIRECTIONS)}")
    if not c.impulses or any(not (math.isfinite(j) and j > 0) for j in c.impulses):
        raise InvalidParameterError(f"impulses must be positive numbers of N s, got {c.impulses}")
    if not (0 < c.duration and c.push_at + c.duration + c.window < c.max_time):
        raise InvalidParameterError(
            f"need 0 < duration and push_at + duration + window < max_time, got {c.push_at}, {c.duration}, "
            f"{c.window}, {c.max_time}"
        )


def _velocity(r: Any, t0: float, t1: float) -> np.ndarray:
    """The torso's mean horizontal velocity from ``t0`` to ``t1``, m/s (NaN if the episode ended before)."""
    t = np.asarray(r.time)
    if t[-1] < t1:
        return np.full(2, math.nan)
    i0, i1 = int(np.searchsorted(t, t0)), int(np.searchsorted(t, t1))
    p = np.asarray(r.torso_pose)[:, :2]
    return (p[i1] - p[i0]) / (t[i1] - t[i0])


def _phase(r: Any, t_push: float) -> float:
    """The gait phase at ``t_push`` in [0, 1): time since the last upward crossing of the commanded PLX over
    the mean spacing of its crossings (NaN without two crossings before the push)."""
    t = np.asarray(r.time)
    plx = np.asarray(r.commanded)[:, 0]
    crossings = t[0] + upward_crossings(plx, CONTROL_PERIOD)
    before = crossings[crossings <= t_push]
    if before.size < 2:
        return math.nan
    period = float(np.mean(np.diff(crossings)))
    return float((t_push - before[-1]) / period % 1.0)


def run(config: Config | None = None, *, log: Log | None = None, executor: Any = None) -> Result:
    """Simulates the controls and every pushed cell, writes the CSV and config, then the figure and summary."""
    started = time.time()
    c = config or Config()
    _check(c)
    seeds = trial_seeds(c.seed, c.trials)
    mass = (Model() if c.model is None else Model(c.model)).total_mass
    base = dataclasses.replace(c.perturbations.options(), physics=c.physics, dt=c.dt)
    rows: list[dict[str, Any]] = []
    t0 = time.perf_counter()
    for spec in c.gaits:
        params = load_gait(spec)
        period = params.commanded_gait()["period"]
        common = {"steps": NO_STEP_LIMIT, "max_time": c.max_time, "threads": c.threads or 0, "model": c.model}
        common["executor"] = executor
        controls = walk_many([params] * len(seeds), seeds, options=base, **common)
        for direction in c.directions:
            u = np.array(DIRECTIONS[direction])
            for impulse in c.impulses:
                force = tuple(float(x) for x in u * impulse / c.duration)
                for k in range(c.phases):
                    t_push = c.push_at + k / c.phases * period
                    opts = dataclasses.replace(base, pushes=((t_push, c.duration, force),))
                    pushed = walk_many([params] * len(seeds), seeds, options=opts, **common)
                    after = (t_push + c.duration, t_push + c.duration + c.window)
                    for s, r, ctrl in zip(seeds, pushed, controls, strict=True):
                        dv = _velocity(r, *after) - _velocity(ctrl, *after)
                        rows.append(
                            {
                                "experiment": NAME,
                                "group": gait_name(spec),
                                "direction": direction,
                                "impulse": impulse,
                                "kick_m_s": impulse / mass,
                                "phase_slot": k,
                                "push_time": t_push,
                                "phase": _phase(r, t_push),
                                "seed": s,
                                "end_reason": r.end_reason,
                                "fell": int(r.end_reason == END_FALL),
                                "fell_before_push": int(r.end_reason == END_FALL and r.time[-1] < t_push),
                                "control_fell": int(ctrl.end_reason == END_FALL),
                                "delta_v_along": float(dv @ u[:2]),
                                "delta_v_across": float(dv @ np.array([-u[1], u[0]])),
                                "duration": float(r.time[-1]),
                                "push_duration": c.duration,
                                "window": c.window,
                                "max_time": c.max_time,
                                "mass_kg": mass,
                            }
                        )
    if log is not None:
        log(f"{NAME}: {len(rows)} pushed episodes and their controls in {time.perf_counter() - t0:.1f} s")
    out = Path(c.out)
    write_csv(out / TRIALS_CSV, rows)
    write_config(out / CONFIG_JSON, c, started=started)
    return report_from_csv(out)


def half_fall_impulse(points: Sequence[tuple[float, float]]) -> str:
    """The impulse at which half the trials fall, by linear interpolation between (impulse, fall rate) points
    in increasing impulse (``> max`` if it is never reached, ``<= min`` if the smallest already does)."""
    pts = sorted(points)
    if pts[0][1] >= 0.5:
        return f"<= {pts[0][0]:g}"
    for (j0, f0), (j1, f1) in itertools.pairwise(pts):
        if f1 >= 0.5:
            return f"{j0 + (0.5 - f0) / (f1 - f0) * (j1 - j0):.2f}"
    return f"> {pts[-1][0]:g}"


def figure(path: Path, rows: Sequence[Mapping[str, str]]) -> Path:
    """Fall rate against impulse per direction (Wilson whiskers), and against the measured gait phase."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10.0, 3.8), layout="constrained")
    FigureCanvasAgg(fig)
    ax, bx = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    for i, d in enumerate(unique(rows, "direction")):
        colour = render.COLOURS[i % len(render.COLOURS)]
        mine = select(rows, direction=d)
        js = sorted({float(r["impulse"]) for r in mine})
        cis = [wilson_ci(column([r for r in mine if float(r["impulse"]) == j], "fell")) for j in js]
        ax.errorbar(
            js,
            [c.mean for c in cis],
            yerr=[[c.mean - c.lo for c in cis], [c.hi - c.mean for c in cis]],
            color=colour,
            marker="o",
            capsize=3,
            label=d,
        )
        ph = column(mine, "phase")
        fell = column(mine, "fell")
        ok = np.isfinite(ph)
        jitter = (i - 1.5) * 0.01
        bx.scatter(ph[ok], fell[ok] + jitter, s=8, alpha=0.4, color=colour, label=d)
    ax.set_xlabel("push impulse (N s)")
    ax.set_ylabel("fall rate [Wilson 95 %]")
    ax.set_ylim(-0.05, 1.05)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    bx.set_xlabel("gait phase at the push (0: upward crossing of PLX)")
    bx.set_ylabel("fell (1) or not (0)")
    bx.grid(alpha=0.3)
    fig.suptitle(TITLE, fontsize=10)
    fig.savefig(path, dpi=110)
    return path


def report_from_csv(out: Path) -> Result:
    """Reads ``out/trials.csv`` and writes the figure and ``summary.md`` computed from it alone."""
    out = Path(out)
    rows = read_csv(out / TRIALS_CSV)
    fig = figure(out / FIGURE_PNG, rows)
    r0 = rows[0]
    mass = float(r0["mass_kg"])
    table_rows, half = [], []
    for g in unique(rows, "group"):
        for d in unique(select(rows, group=g), "direction"):
            mine = select(rows, group=g, direction=d)
            pts = []
            for j in sorted({float(r["impulse"]) for r in mine}):
                cell = [r for r in mine if float(r["impulse"]) == j]
                falls = wilson_ci(column(cell, "fell"))
                dv = mean_ci(column(cell, "delta_v_along")[np.isfinite(column(cell, "delta_v_along"))])
                pts.append((j, falls.mean))
                table_rows.append(
                    [g, d, f"{j:g}", f"{j / mass:.3f}", str(falls.n), fmt_ci(falls), fmt_ci(dv) if dv.n else "n/a"]
                )
            half.append([g, d, half_fall_impulse(pts)])
    phase_rows = []
    for k in sorted({int(r["phase_slot"]) for r in rows}):
        cell = [r for r in rows if int(r["phase_slot"]) == k]
        ph = column(cell, "phase")
        phase_rows.append(
            [
                str(k),
                f"{np.nanmedian(ph):.2f}" if np.isfinite(ph).any() else "n/a",
                fmt_ci(wilson_ci(column(cell, "fell"))),
            ]
        )
    first_cell = select(rows, group=r0["group"], direction=r0["direction"], impulse=r0["impulse"], phase_slot="0")
    controls_fell = int(column(first_cell, "control_fell").sum())
    lo_kick, hi_kick = PLAYGROUND_KICKS_M_S
    text = "\n".join(
        [
            f"# {TITLE}",
            "",
            "## Set-up",
            "",
            f"- One push per episode on the torso, {float(r0['push_duration']):g} s long, in the ground frame's "
            "forward (+x, the walking direction), backward, left or right; start times spread over one "
            "commanded gait period; the same seeds in every cell and unpushed as the control "
            f"({controls_fell} of the controls fell). Episodes end at {float(r0['max_time']):g} s.",
            f"- Torso velocity change: the pushed episode's mean torso velocity over {float(r0['window']):g} s "
            "after the push minus the control's over the same time, along the push direction (m/s). "
            f"Whole-body kick = impulse / mass ({mass:.2f} kg).",
            "- Fall rates with 95 % Wilson intervals; velocity changes with 95 % t intervals over the trials "
            "that did not end before the window closed.",
            "",
            "## Fall rate and velocity change by direction and impulse",
            "",
            render.markdown_table(
                ["gait", "direction", "impulse (N s)", "kick (m/s)", "trials", "fall rate [95 %]", "torso Δv (m/s)"],
                table_rows,
            ),
            "",
            "## The impulse at which half the trials fall",
            "",
            render.markdown_table(["gait", "direction", "impulse (N s)"], half),
            "",
            "## Fall rate by push time within the period",
            "",
            render.markdown_table(["slot", "measured phase, median", "fall rate [95 %]"], phase_rows),
            "",
            "## Against the field",
            "",
            f"- MuJoCo Playground trains learned humanoid controllers against base-velocity kicks of {lo_kick:g}-"
            f"{hi_kick:g} m/s; for this {mass:.2f} kg robot a whole-body kick of {lo_kick:g} m/s is "
            f"{lo_kick * mass:.2f} N s and {hi_kick:g} m/s is {hi_kick * mass:.1f} N s. The kicks here span "
            f"{min(float(r['kick_m_s']) for r in rows):.2f}-{max(float(r['kick_m_s']) for r in rows):.2f} m/s.",
            "",
            *tail_lines(
                f"cpgwalk experiment pushes --trials {len(first_cell)}",
                figure=True,
            ),
        ]
    )
    return save_summary(NAME, out, text, rows, fig)


def report(out: Path) -> Result:
    """Rewrites the figure and summary from the CSV in ``out``."""
    return report_from_csv(out)
