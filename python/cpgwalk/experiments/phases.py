"""The paper's phase conditions measured in closed loop while walking, beside the open-loop network.

Section 2.2 designs the network so that the ankle's vertical oscillation Z = o3 - o4 lags its sagittal one
X = o1 - o2 by pi/2 (a semi-elliptic swing) and the hip's lateral COHY = o5 - o6 is in phase with Z. The open
loop (the network alone, no robot) meets them by construction of the weights; with the sole-force feedback of
eqs. (9)-(14) the robot's contacts enter the network and can shift them. Per gait: the open-loop period and
lags; over ``trials`` walking episodes, the same lags of the network's outputs in closed loop, the lag of the
commanded left ankle PLZ behind PLX (eqs. 4-7) and the same lag of the left ankle's measured path in the
pelvis frame, signed as PLZ (what the leg did). Lags over the walking part of the
episode (after the standing phase and the ramp), in degrees, as the circular mean with a t interval.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..analysis import gait_phases, phase_lag
from ..exceptions import InvalidParameterError
from ..generator import PatternGenerator
from ..sim import walk_many
from . import render
from .common import (
    CONFIG_JSON,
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
from .stats import mean_ci

NAME = "phases"
TITLE = "Phase conditions of Sec. 2.2, open loop and closed loop"
SUMMARY = "the X-Z and Z-COHY phase lags of the network and of the ankle, open loop and while walking"
#: The paper's targets, degrees.
PAPER_XZ_DEG, PAPER_Z_COHY_DEG = 90.0, 0.0
#: The open loop runs at least this long, s.
OPEN_LOOP_S = 30.0
#: Measured after this long (standing phase 0.5 s and ramp 1 s, then a settling second), s.
SETTLE_S = 2.5


@dataclass(frozen=True)
class Config:
    """The phase measurement's size and set-up.

    Attributes:
        gaits: Presets or ``best.json`` files.
        trials: Walking episodes per gait, >= 2.
        seed: First trial seed.
        max_time: Episode length, s (the lags are measured from :data:`SETTLE_S` to the end).
        perturbations: What a trial's seed perturbs.
        threads: Simulation threads (``None``: all cores); results do not depend on it.
        model: URDF of the robot (``None``: the built-in one).
        out: Output directory.
    """

    gaits: tuple[str, ...] = ("walk", "sec3.1", "sec3.2", "sec3.4")
    trials: int = 20
    seed: int = TRIAL_SEED
    max_time: float = 10.0
    perturbations: Perturbations = field(default_factory=Perturbations)
    threads: int | None = None
    model: str | None = None
    out: Path = Path("out/experiments/phases")


def open_loop(params: Any, duration: float) -> dict[str, float]:
    """The network alone with the gait's parameters for ``duration`` (at least :data:`OPEN_LOOP_S`) s: period
    (s) and lags (degrees) after :data:`SETTLE_S`."""
    g = PatternGenerator(
        ax=params.ax,
        ay=params.ay,
        az=params.az,
        zc=params.zc,
        a_tau=params.a_tau,
        lateral=params.lateral,
        variant=params.variant,
        beta=params.beta,
        u0=params.u0,
    )
    traj = g.run(max(duration, OPEN_LOOP_S))  # slow gaits (A_tau 4: 2.2 s periods) need whole periods
    start = int(SETTLE_S / traj.dt)
    p = gait_phases(traj.oscillator[start:], traj.dt)
    return {"period": p.period, "xz_lag_deg": math.degrees(p.xz_lag), "z_cohy_lag_deg": math.degrees(p.z_cohy_lag)}


def closed_loop(r: Any) -> dict[str, float]:
    """One walking episode's period and lags (NaN when it was too short to hold two periods after settling)."""
    t = np.asarray(r.time)
    keep = t >= SETTLE_S
    names = ("period", "xz_lag_deg", "z_cohy_lag_deg", "commanded_xz_lag_deg", "ankle_xz_lag_deg")
    nan = dict.fromkeys(names, math.nan)
    if keep.sum() < 3:
        return nan
    dt = float(t[1] - t[0])
    try:
        p = gait_phases(np.asarray(r.oscillator)[keep], dt)
        commanded = np.asarray(r.commanded)[keep]
        ankle = np.asarray(r.ankle_positions)[keep, 0, :]
        commanded_lag = phase_lag(commanded[:, 0], commanded[:, 2], dt)
        # PLZ runs opposite to the ankle's height in the pelvis frame (their correlation is about -0.9 on
        # `walk`): the measured path is signed as PLZ so that both lags read the same way.
        ankle_lag = phase_lag(ankle[:, 0], -ankle[:, 2], dt)
    except InvalidParameterError:
        return nan
    return {
        "period": p.period,
        "xz_lag_deg": math.degrees(p.xz_lag),
        "z_cohy_lag_deg": math.degrees(p.z_cohy_lag),
        "commanded_xz_lag_deg": math.degrees(commanded_lag),
        "ankle_xz_lag_deg": math.degrees(ankle_lag),
    }


def run(config: Config | None = None, *, log: Log | None = None, executor: Any = None) -> Result:
    """Measures every gait open and closed loop, writes the CSV and config, then the summary."""
    started = time.time()
    c = config or Config()
    check_count("trials", c.trials, 2)
    if not c.gaits:
        raise InvalidParameterError("gaits must name at least one gait")
    if not c.max_time > SETTLE_S + 2.0:
        raise InvalidParameterError(f"max_time must exceed {SETTLE_S + 2.0:g} s, got {c.max_time}")
    seeds = trial_seeds(c.seed, c.trials)
    rows: list[dict[str, Any]] = []
    t0 = time.perf_counter()
    for spec in c.gaits:
        params = load_gait(spec)
        ol = open_loop(params, c.max_time)
        rows.append({"group": gait_name(spec), "loop": "open", "seed": "", "end_reason": "", **ol})
        rollouts = walk_many(
            [params] * len(seeds),
            seeds,
            steps=100_000,
            max_time=c.max_time,
            threads=c.threads or 0,
            model=c.model,
            options=c.perturbations.options(),
            executor=executor,
        )
        for s, r in zip(seeds, rollouts, strict=True):
            rows.append(
                {"group": gait_name(spec), "loop": "closed", "seed": s, "end_reason": r.end_reason, **closed_loop(r)}
            )
    if log is not None:
        log(f"{NAME}: {len(c.gaits) * c.trials} episodes in {time.perf_counter() - t0:.1f} s")
    for r in rows:
        r.setdefault("commanded_xz_lag_deg", math.nan)
        r.setdefault("ankle_xz_lag_deg", math.nan)
        r["max_time"] = c.max_time
    out = Path(c.out)
    write_csv(out / TRIALS_CSV, rows)
    write_config(out / CONFIG_JSON, c, started=started)
    return report_from_csv(out)


def circular_mean_ci(deg: np.ndarray) -> Any:
    """The circular mean of angles in degrees, with the t interval of the deviations from it (fine for the
    tight spreads here; the interval is not wrapped)."""
    x = deg[np.isfinite(deg)]
    if x.size == 0:
        return mean_ci(x)
    centre = math.degrees(math.atan2(np.sin(np.radians(x)).mean(), np.cos(np.radians(x)).mean()))
    deviations = (x - centre + 180.0) % 360.0 - 180.0
    ci = mean_ci(deviations)
    return type(ci)(ci.n, centre + ci.mean, ci.sd, centre + ci.lo, centre + ci.hi)


def report_from_csv(out: Path) -> Result:
    """Reads ``out/trials.csv`` and writes ``summary.md`` computed from it alone."""
    out = Path(out)
    rows = read_csv(out / TRIALS_CSV)
    table = []
    for g in unique(rows, "group"):
        ol = select(rows, group=g, loop="open")[0]
        closed = select(rows, group=g, loop="closed")
        measured = int(np.isfinite(column(closed, "xz_lag_deg")).sum())
        table.append(
            [
                g,
                f"{float(ol['period']):.3f}",
                fmt_ci(mean_ci(column(closed, "period")[np.isfinite(column(closed, "period"))])),
                f"{float(ol['xz_lag_deg']):.1f}",
                fmt_ci(circular_mean_ci(column(closed, "xz_lag_deg"))),
                fmt_ci(circular_mean_ci(column(closed, "commanded_xz_lag_deg"))),
                fmt_ci(circular_mean_ci(column(closed, "ankle_xz_lag_deg"))),
                f"{float(ol['z_cohy_lag_deg']):.1f}",
                fmt_ci(circular_mean_ci(column(closed, "z_cohy_lag_deg"))),
                f"{measured}/{len(closed)}",
            ]
        )
    r0 = rows[0]
    n = len(select(rows, group=r0["group"], loop="closed"))
    text = "\n".join(
        [
            f"# {TITLE}",
            "",
            "**The paper:** Sec. 2.2: the ankle's vertical oscillation lags the sagittal one by pi/2 (90 deg) and "
            "the hip's lateral one is in phase with the vertical (0 deg); the weights are chosen to satisfy them.",
            "",
            "## Set-up",
            "",
            f"- Open loop: the network with each gait's parameters alone for {float(r0['max_time']):g} s; closed "
            f"loop: {n} walking episodes per gait (seeds from the experiments' trial seed, `trials` "
            "perturbations, no step limit), the network's outputs as they ran, the commanded left ankle (PLX, PLZ) "
            "and its measured path in the pelvis frame (its height signed as PLZ, which runs opposite to it). "
            f"Everything measured after {SETTLE_S:g} s; lags of the fundamental over whole "
            "periods (`cpgwalk.analysis`), degrees.",
            "- Closed-loop values: circular mean ± 95 % t interval over the episodes that held two whole periods.",
            "",
            "## Period and lags",
            "",
            render.markdown_table(
                [
                    "gait",
                    "period open (s)",
                    "period closed (s)",
                    "X-Z open (deg)",
                    "X-Z closed (deg)",
                    "PLX-PLZ commanded (deg)",
                    "ankle x-z measured (deg)",
                    "Z-COHY open (deg)",
                    "Z-COHY closed (deg)",
                    "episodes measured",
                ],
                table,
            ),
            "",
            f"The paper's targets: X-Z {PAPER_XZ_DEG:g} deg, Z-COHY {PAPER_Z_COHY_DEG:g} deg.",
            "",
            *tail_lines(
                f"cpgwalk experiment phases --trials {n} --max-time {float(r0['max_time']):g}",
                figure=False,
            ),
        ]
    )
    return save_summary(NAME, out, text, rows)


def report(out: Path) -> Result:
    """Rewrites the summary from the CSV in ``out``."""
    return report_from_csv(out)
