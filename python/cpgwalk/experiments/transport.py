"""Cost of transport of each gait: the servos' mechanical work per weight and distance walked.

Each gait walks ``trials`` episodes in the closed loop of :class:`cpgwalk.Simulation` and
:class:`cpgwalk.Controller` (the loop ``cpgwalk.walk`` runs, stepped from Python so that the servo torques
can be read), without perturbations beyond the seed's sensor noise and friction jitter. Every control period
(8 ms) the servo loops' torques tau = clamp(kp (q* - q) - kd qdot) and the joint velocities qdot give each
joint's mechanical power tau_i qdot_i; the positive parts, joint by joint (a servo does not get back the work
another one absorbs), integrated over the walking part of the episode are the positive mechanical work W+,
the absolute values the total work |W|. The mechanical cost of transport is
W+ / (m g d), with d the torso's forward distance over the same time; |W| / (m g d) beside it.

The power is sampled once per control period, at its end: impacts within a period are not resolved, so the
numbers are an estimate. For scale, Collins et al. (Science 307:1082, 2005) report mechanical costs of
transport of about 0.05 for human walking and 1.6 for Honda's ASIMO.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..controller import Controller
from ..exceptions import InvalidParameterError
from ..sim import Model, Simulation
from . import render
from .common import (
    CONFIG_JSON,
    TRIAL_SEED,
    TRIALS_CSV,
    Log,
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
from .stats import mean_ci

NAME = "transport"
TITLE = "Cost of transport: the servos' mechanical work per weight and distance"
SUMMARY = "mechanical cost of transport of each gait from the servo torques and joint speeds"
#: The work is counted after the standing phase (0.5 s) and the ramp (1 s), s.
WALK_FROM_S = 1.5
#: An episode counts as fallen when the torso drops below this share of its standing height.
FALL_SHARE = 0.6


@dataclass(frozen=True)
class Config:
    """The cost-of-transport measurement's size.

    Attributes:
        gaits: Presets or ``best.json`` files.
        trials: Episodes per gait, >= 2.
        seed: First trial seed.
        max_time: Episode length, s (> 1.5 + 2).
        threads: Not used: the loop is stepped one episode at a time.
        model: URDF of the robot (``None``: the built-in one).
        physics: Physics profile (``None``: the core's default).
        dt: Physics time step, s (``None``: the profile's).
        out: Output directory.
    """

    gaits: tuple[str, ...] = ("walk", "sec3.2")
    trials: int = 5
    seed: int = TRIAL_SEED
    max_time: float = 10.0
    threads: int | None = None
    model: str | None = None
    physics: str | None = None
    dt: float | None = None
    out: Path = Path("out/experiments/transport")


def episode(params: Any, seed: int, duration: float, c: Config | None = None) -> dict[str, float]:
    """One closed-loop episode: positive and absolute servo work (J), forward distance (m), speed (m/s), the
    costs of transport, and whether it fell (the work and distance stop at the fall)."""
    c = c or Config()
    model = None if c.model is None else Model(c.model)
    mass = (model or Model()).total_mass
    setup = {k: v for k, v in (("physics", c.physics), ("dt", c.dt)) if v is not None}
    sim = Simulation(model, stand_height=params.zc_m, **setup)
    ctl = Controller(params)
    sim.reset(seed)
    ctl.reset(seed)
    obs = sim.observe()
    z0 = float(obs.torso_pose[2])
    forces = obs.sole_forces
    w_pos = w_abs = 0.0
    x0 = t0 = None
    fell = False
    while sim.time < duration - 1e-9:
        before = obs.time
        obs = sim.step(ctl.step(forces, time=sim.time))
        forces = obs.sole_forces
        if obs.torso_pose[2] < FALL_SHARE * z0:
            fell = True
            break
        if obs.time < WALK_FROM_S:
            continue
        if x0 is None:  # the window starts here: work and distance count from this tick on
            x0, t0 = float(obs.torso_pose[0]), float(obs.time)
            continue
        # The power at the end of the control period, held over it.
        power = sim.servo_torques() * obs.joint_velocities  # per joint, W
        dt = float(obs.time - before)
        w_pos += float(np.clip(power, 0.0, None).sum()) * dt
        w_abs += float(np.abs(power).sum()) * dt
    last = obs
    if x0 is None:
        nan = dict.fromkeys(("w_pos", "w_abs", "distance", "speed", "cot", "cot_abs"), math.nan)
        return {"fell": int(fell), **nan, "walked_s": 0.0}
    d = float(last.torso_pose[0]) - x0
    walked = float(last.time) - t0
    weight_distance = mass * 9.81 * d
    return {
        "fell": int(fell),
        "w_pos": w_pos,
        "w_abs": w_abs,
        "distance": d,
        "speed": d / walked if walked > 0 else math.nan,
        "cot": w_pos / weight_distance if d > 0.01 else math.nan,
        "cot_abs": w_abs / weight_distance if d > 0.01 else math.nan,
        "walked_s": walked,
    }


def run(config: Config | None = None, *, log: Log | None = None, executor: Any = None) -> Result:
    """Walks every gait's episodes, writes the CSV and config, then the summary (``executor`` is not used:
    the loop is stepped here)."""
    started = time.time()
    c = config or Config()
    check_count("trials", c.trials, 2)
    if not c.gaits or not c.max_time > WALK_FROM_S + 2.0:
        raise InvalidParameterError(f"need gaits and max_time > {WALK_FROM_S + 2.0:g} s, got {c.gaits}, {c.max_time}")
    rows = []
    t0 = time.perf_counter()
    for spec in c.gaits:
        params = load_gait(spec)
        for s in trial_seeds(c.seed, c.trials):
            row = {"group": gait_name(spec), "seed": s, "duration": c.max_time}
            rows.append(row | episode(params, s, c.max_time, c))
    if log is not None:
        log(f"{NAME}: {len(rows)} episodes in {time.perf_counter() - t0:.1f} s")
    out = Path(c.out)
    write_csv(out / TRIALS_CSV, rows)
    write_config(out / CONFIG_JSON, c, started=started)
    return report_from_csv(out)


def report_from_csv(out: Path) -> Result:
    """Reads ``out/trials.csv`` and writes ``summary.md`` computed from it alone."""
    out = Path(out)
    rows = read_csv(out / TRIALS_CSV)
    table = []
    for g in unique(rows, "group"):
        mine = select(rows, group=g)
        ok = [r for r in mine if r["fell"] == "0" and math.isfinite(float(r["cot"]))]
        table.append(
            [
                g,
                f"{len(ok)}/{len(mine)}",
                fmt_ci(mean_ci(column(ok, "speed"))) if ok else "n/a",
                fmt_ci(mean_ci(column(ok, "w_pos"))) if ok else "n/a",
                fmt_ci(mean_ci(column(ok, "cot"))) if ok else "n/a",
                fmt_ci(mean_ci(column(ok, "cot_abs"))) if ok else "n/a",
            ]
        )
    r0 = rows[0]
    n = len(select(rows, group=r0["group"]))
    text = "\n".join(
        [
            f"# {TITLE}",
            "",
            "## Set-up",
            "",
            f"- {n} episodes per gait of {float(r0['duration']):g} s in the Simulation + Controller loop (seeds from "
            "the experiments' trial seed: sensor noise and friction jitter only). Work from the servo loops' "
            f"torques and the joint speeds, sampled every 8 ms, counted from {WALK_FROM_S:g} s; distance: the "
            "torso's forward travel over the same time.",
            "- Mechanical cost of transport = positive work / (m g d); |work| / (m g d) beside it; means ± 95 % t "
            "intervals over the episodes that walked forward without falling. An estimate: impacts within a "
            "control period are not resolved.",
            "- For scale (Collins et al., Science 307:1082, 2005): about 0.05 for human walking, 1.6 for ASIMO.",
            "",
            "## Cost of transport",
            "",
            render.markdown_table(
                [
                    "gait",
                    "episodes counted",
                    "speed (m/s)",
                    "positive work (J)",
                    "CoT, positive work",
                    "CoT, absolute work",
                ],
                table,
            ),
            "",
            *tail_lines(
                f"cpgwalk experiment transport --trials {n}",
                figure=False,
            ),
        ]
    )
    return save_summary(NAME, out, text, rows)


def report(out: Path) -> Result:
    """Rewrites the summary from the CSV in ``out``."""
    return report_from_csv(out)
