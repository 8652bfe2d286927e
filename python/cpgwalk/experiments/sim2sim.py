"""``cpgwalk sim2sim``'s comparison: the same conditions and seeds in both engines, one row per trial and
engine, the side-by-side table with 95 % intervals, the figure, and the paper's claims judged per engine.

Trial ``i`` of a condition has seed ``seed + i`` in both engines. The rapier trial is ``cpgwalk.walk_many``
(the episodes of ``cpgwalk walk``); the MuJoCo trial is :func:`cpgwalk.mujoco.episode.mujoco_episode` on the ground
friction the rapier trial drew, so both engines start from the same oscillator state on the same ground, are
judged by the same rules (the core's episode judge, whose sensor model draws the same noise and dropout values
from the seed in both) and differ only in physics (see :mod:`cpgwalk.mujoco.episode`).
"""

from __future__ import annotations

import io
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import InvalidParameterError
from ..mujoco.episode import Episode, derived, mujoco_episode, settings_of
from ..mujoco.model import build
from ..sim import END_FALL, EpisodeOptions, Model, WalkParams, walk_many
from . import fig3, fig4, onoff
from .common import (
    PARAM_COLUMNS,
    Condition,
    Verdict,
    cost_of_transport,
    fmt_ci,
    fmt_num,
    judge_all,
    select,
    total_steps,
    weight_of,
)
from .stats import MeanCI, mean_ci, welch_difference, wilson_interval

ENGINES = ("rapier", "mujoco")
#: The compared quantities: (row column, heading).
METRICS = (
    ("total_steps", "steps"),
    ("sensor_steps", "steps the sensors counted"),
    ("distance", "distance (m)"),
    ("mean_speed", "speed (m/s)"),
    ("perr_mean_m", "lateral error per tick (m)"),
    ("perr_sum", "lateral error sum (m)"),
    ("fell", "falls"),
    ("force_rms_left_n", "left foot force RMS (N)"),
    ("force_rms_right_n", "right foot force RMS (N)"),
)
#: The paper's on/off experiments this command can rerun in both engines.
EXPERIMENTS: dict[str, onoff.OnOffSpec] = {"fig3": fig3.SPEC, "fig4": fig4.SPEC}
EXPERIMENT_GAITS: dict[str, tuple[str, ...]] = {"fig3": fig3.Config.gaits, "fig4": fig4.Config.gaits}

Log = Callable[[str], None]


@dataclass(frozen=True)
class Trace:
    """One trial's series kept for the figure: tick times (s), torso xy (m), per-foot summed readings (N)."""

    engine: str
    group: str
    condition: str
    seed: int
    time: np.ndarray
    xy: np.ndarray
    feet: np.ndarray


@dataclass(frozen=True)
class Comparison:
    """What :func:`run` produced: the per-trial rows, the traces and (for an experiment) the claims."""

    rows: list[dict[str, Any]]
    traces: list[Trace]
    conditions: list[Condition]
    verdicts: dict[str, list[Verdict]]
    wall_s: dict[str, float]


def experiment_conditions(name: str) -> list[Condition]:
    """The conditions of Fig. 3 or Fig. 4 (each gait with the switch on, then off)."""
    if name not in EXPERIMENTS:
        raise InvalidParameterError(
            f"invalid parameter `experiment` = {name!r}: must be one of {', '.join(EXPERIMENTS)}"
        )
    return onoff.conditions(EXPERIMENTS[name], EXPERIMENT_GAITS[name])


def _row(
    engine: str,
    c: Condition,
    trial: int,
    seed: int,
    end: str,
    metrics: Mapping[str, float],
    extra: dict[str, float],
    max_steps: int,
    weight_n: float,
) -> dict[str, Any]:
    row: dict[str, Any] = {"engine": engine, "group": c.group, "condition": c.label, "trial": trial, "seed": seed}
    row |= {"end_reason": end, "total_steps": total_steps(metrics, max_steps), "sensor_steps": int(metrics["steps"])}
    row["fell"] = int(end == END_FALL)
    row |= {k: float(metrics[k]) for k in ("distance", "mean_speed", "perr_sum", "perr_max", "T1", "duration")}
    row |= {k: float(metrics[k]) for k in ("walking_distance", "positive_work", "absolute_work")}
    row["cost_of_transport"] = cost_of_transport(metrics, weight_n)
    row["heading_drift_deg"] = abs(math.degrees(float(metrics["heading_drift"])))
    row |= extra
    row |= {k: getattr(c.params, k) for k in PARAM_COLUMNS}
    return row


def run(
    conditions: Sequence[Condition],
    *,
    trials: int,
    seed: int = 0,
    options: EpisodeOptions | None = None,
    steps: int | None = None,
    max_time: float | None = None,
    model: Model | None = None,
    threads: int | None = None,
    log: Log | None = None,
) -> Comparison:
    """Every condition's ``trials`` seeds in both engines (rapier first, in parallel; then MuJoCo one by one).

    Raises:
        InvalidParameterError: ``trials`` < 1, or an option the MuJoCo episode does not reproduce.
        MujocoMissingError: MuJoCo is not installed.
    """
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise InvalidParameterError(f"invalid parameter `trials` = {trials!r}: must be an integer >= 1")
    opts = replace(options or EpisodeOptions(), record_links=False)
    s = settings_of(opts, steps=steps, max_time=max_time)  # refuses what MuJoCo cannot do, before any work
    seeds = [seed + i for i in range(trials)]
    jobs = [(c, i, sd) for c in conditions for i, sd in enumerate(seeds)]
    t0 = time.perf_counter()
    rollouts = walk_many(
        [c.params for c, _, _ in jobs],
        seeds * len(conditions),
        steps=s.steps,
        max_time=s.max_time,
        threads=threads or 0,
        model=model,
        options=opts,
    )
    wall = {"rapier": time.perf_counter() - t0}
    if log:
        log(f"sim2sim: {len(jobs)} rapier episodes in {wall['rapier']:.1f} s")
    rows: list[dict[str, Any]] = []
    traces: list[Trace] = []
    for (c, i, sd), r in zip(jobs, rollouts, strict=True):
        extra = derived(r.time, r.perr, r.sole_forces, s.stand_time) | {"friction": float(r.conditions["friction"])}
        weight = weight_of(model, float(r.conditions["payload"]), s.gravity)
        rows.append(_row("rapier", c, i, sd, r.end_reason, dict(r.metrics), extra, s.steps, weight))
        traces.append(Trace("rapier", c.group, c.label, sd, r.time, r.torso_pose[:, :2], r.sole_forces.sum(axis=2)))
    t0 = time.perf_counter()
    robots: dict[tuple[float, float], Any] = {}
    for n, ((c, i, sd), r) in enumerate(zip(jobs, rollouts, strict=True)):
        mu = float(r.conditions["friction"])
        key = (c.params.zc_m, mu)
        if key not in robots:
            robots = {
                key: build(
                    model,
                    dt=s.dt,
                    friction=mu,
                    gravity=s.gravity,
                    stand_height=c.params.zc_m,
                    slope=(s.slope_pitch, s.slope_roll),
                )
            }
        t1 = time.perf_counter()
        e = mujoco_episode(
            c.params,
            seed=sd,
            options=opts,
            steps=s.steps,
            max_time=s.max_time,
            model=model,
            friction=mu,
            robot=robots[key],
        )
        extra = derived(e.time, e.perr, e.sole_forces, s.stand_time) | {"friction": e.friction}
        rows.append(_row("mujoco", c, i, sd, e.end_reason, e.metrics, extra, s.steps, e.weight))
        traces.append(_trace(e, c, sd))
        if log:
            log(
                f"sim2sim: MuJoCo {n + 1}/{len(jobs)} {c.group} / {c.label} seed {sd}: {e.end_reason}, "
                f"{int(e.metrics['steps'])} steps, {e.metrics['distance']:.3f} m in {time.perf_counter() - t1:.1f} s"
            )
    wall["mujoco"] = time.perf_counter() - t0
    return Comparison(rows, traces, list(conditions), {}, wall)


def _trace(e: Episode, c: Condition, seed: int) -> Trace:
    return Trace("mujoco", c.group, c.label, seed, e.time, e.torso_pose[:, :2], e.sole_forces.sum(axis=2))


# --- statistics --------------------------------------------------------------------------------------------


def _values(rows: Sequence[Mapping[str, Any]], metric: str) -> np.ndarray:
    return np.array([float(r[metric]) for r in rows], dtype=float)


def side_by_side(rows: Sequence[Mapping[str, Any]], group: str, condition: str) -> list[dict[str, Any]]:
    """Per metric of :data:`METRICS`: each engine's mean and 95 % t interval (falls: count and Wilson
    interval of the rate), and the Welch 95 % interval of MuJoCo minus rapier."""
    out = []
    per = {e: select(rows, engine=e, group=group, condition=condition) for e in ENGINES}
    for metric, label in METRICS:
        if rows and metric not in rows[0]:  # rows of before contact step counting have no sensor_steps
            continue
        v = {e: _values(per[e], metric) for e in ENGINES}
        entry: dict[str, Any] = {"metric": metric, "label": label}
        for e in ENGINES:
            ci = mean_ci(v[e])
            entry[e] = {"n": ci.n, "mean": ci.mean, "lo": ci.lo, "hi": ci.hi}
            if metric == "fell":
                entry[e] |= {"count": int(v[e].sum()), "wilson": wilson_interval(int(v[e].sum()), len(v[e]))}
        d = welch_difference(v["mujoco"], v["rapier"])
        entry["difference"] = {"mean": d.diff, "lo": d.lo, "hi": d.hi}
        out.append(entry)
    return out


def _cell(entry: Mapping[str, Any], engine: str) -> str:
    x = entry[engine]
    if entry["metric"] == "fell":
        lo, hi = x["wilson"]
        return f"{x['count']}/{x['n']} [{lo:.2f}, {hi:.2f}]"
    return fmt_ci(MeanCI(x["n"], x["mean"], math.nan, x["lo"], x["hi"]))


def _diff(entry: Mapping[str, Any]) -> str:
    d = entry["difference"]
    if math.isnan(d["lo"]):
        return f"{fmt_num(d['mean'])} [n/a]"
    return f"{fmt_num(d['mean'])} [{fmt_num(d['lo'])}, {fmt_num(d['hi'])}]"


def table_markdown(rows: Sequence[Mapping[str, Any]], conditions: Sequence[Condition]) -> str:
    """One markdown table: per condition and metric, rapier, MuJoCo (mean ± 95 % CI) and MuJoCo - rapier."""
    lines = [
        "| gait | condition | quantity | rapier | MuJoCo | MuJoCo − rapier [95 % CI] |",
        "|---|---|---|---|---|---|",
    ]
    for c in _unique(conditions):
        for entry in side_by_side(rows, c.group, c.label):
            lines.append(
                f"| {c.group} | {c.label} | {entry['label']} | {_cell(entry, 'rapier')} | {_cell(entry, 'mujoco')} "
                f"| {_diff(entry)} |"
            )
    return "\n".join(lines)


def table_text(rows: Sequence[Mapping[str, Any]], conditions: Sequence[Condition]) -> str:
    """The same as :func:`table_markdown`, aligned for a terminal."""
    out = []
    for c in _unique(conditions):
        n = len(select(rows, engine="rapier", group=c.group, condition=c.label))
        out.append(f"{c.group} / {c.label} ({n} trials per engine; mean ± 95 % CI)")
        out.append(f"  {'quantity':<28} {'rapier':>24} {'MuJoCo':>24}   MuJoCo − rapier [95 % CI]")
        for entry in side_by_side(rows, c.group, c.label):
            out.append(
                f"  {entry['label']:<28} {_cell(entry, 'rapier'):>24} {_cell(entry, 'mujoco'):>24}   {_diff(entry)}"
            )
    return "\n".join(out)


def _unique(conditions: Sequence[Condition]) -> list[Condition]:
    seen: dict[tuple[str, str], Condition] = {}
    for c in conditions:
        seen.setdefault((c.group, c.label), c)
    return list(seen.values())


# --- the paper's claims ------------------------------------------------------------------------------------


def judge_claims(rows: Sequence[Mapping[str, Any]], experiment: str) -> dict[str, list[Verdict]]:
    """The claims of Fig. 3 or 4 (:func:`cpgwalk.experiments.onoff.claims`) judged on each engine's rows."""
    spec = EXPERIMENTS[experiment]
    out: dict[str, list[Verdict]] = {}
    for e in ENGINES:
        mine = [{k: str(v) for k, v in r.items()} for r in rows if r["engine"] == e]
        out[e] = judge_all(mine, [c for g in EXPERIMENT_GAITS[experiment] for c in onoff.claims(spec, g)])
    return out


#: What a verdict says about the claim: "no difference" (both samples one constant) is the degenerate case of
#: "not resolved" (the interval contains zero): in both the claim does not hold, so they agree.
CLAIM_CLASS = {"holds": "holds", "reversed": "reversed", "not resolved": "open", "no difference": "open"}


def same_way(a: Verdict, b: Verdict) -> bool:
    """Whether two verdicts on one claim come out the same way (:data:`CLAIM_CLASS`)."""
    return CLAIM_CLASS.get(a.outcome, a.outcome) == CLAIM_CLASS.get(b.outcome, b.outcome)


def claims_markdown(verdicts: Mapping[str, Sequence[Verdict]]) -> str:
    """Per claim: the verdict in each engine, the difference and its interval, and whether they agree."""
    lines = [
        "| claim | rapier: difference [95 % CI] | MuJoCo: difference [95 % CI] | same way? |",
        "|---|---|---|---|",
    ]
    for a, b in zip(verdicts["rapier"], verdicts["mujoco"], strict=True):
        same = "yes" if same_way(a, b) else "**no**"
        lines.append(f"| {a.claim.text} | {_verdict(a)} | {_verdict(b)} | {same} |")
    return "\n".join(lines)


def _verdict(v: Verdict) -> str:
    d = v.difference
    interval = "n/a" if math.isnan(d.lo) else f"[{fmt_num(d.lo)}, {fmt_num(d.hi)}]"
    return f"**{v.outcome}**: {fmt_num(d.diff)} {interval}"


def claim_lines(verdicts: Mapping[str, Sequence[Verdict]]) -> list[str]:
    """One terminal line per claim and engine."""
    out = []
    for a, b in zip(verdicts["rapier"], verdicts["mujoco"], strict=True):
        same = "same way" if same_way(a, b) else "DIFFERENT"
        out.append(f"{a.claim.text}: rapier {a.outcome}, MuJoCo {b.outcome} ({same})")
    return out


def claim_dicts(verdicts: Mapping[str, Sequence[Verdict]]) -> list[dict[str, Any]]:
    """The claims as plain data (for ``--json``)."""
    out = []
    for a, b in zip(verdicts["rapier"], verdicts["mujoco"], strict=True):
        entry: dict[str, Any] = {"claim": a.claim.text, "metric": a.claim.metric}
        for e, v in (("rapier", a), ("mujoco", b)):
            d = v.difference
            entry[e] = {"outcome": v.outcome, "difference": d.diff, "lo": d.lo, "hi": d.hi}
        entry["same_way"] = same_way(a, b)
        out.append(entry)
    return out


# --- the figure --------------------------------------------------------------------------------------------

COLOURS = {"rapier": "#0072B2", "mujoco": "#D55E00"}
LABELS = {"rapier": "cpgwalk (rapier)", "mujoco": "MuJoCo"}


def figure(path: Path, traces: Sequence[Trace], conditions: Sequence[Condition], title: str) -> Path:
    """One row per condition: the torso paths of every trial seen from above (both engines), and the sole-force
    traces (per foot, summed over its four sensors) of the condition's first seed in each engine."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    conds = _unique(conditions)
    fig = Figure(figsize=(15.0, 3.6 * len(conds) + 0.6), layout="constrained")
    FigureCanvasAgg(fig)
    fig.suptitle(title)
    for k, c in enumerate(conds):
        mine = [t for t in traces if t.group == c.group and t.condition == c.label]
        ax = fig.add_subplot(len(conds), 3, 3 * k + 1)
        for e in ENGINES:
            for j, t in enumerate(x for x in mine if x.engine == e):
                ax.plot(
                    t.xy[:, 0], t.xy[:, 1], color=COLOURS[e], lw=0.8, alpha=0.7, label=LABELS[e] if j == 0 else None
                )
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title(f"{c.group} / {c.label}: torso paths from above", fontsize=10)
        ax.legend(fontsize=8)
        first = min((t.seed for t in mine), default=0)
        for j, e in enumerate(ENGINES):
            ax = fig.add_subplot(len(conds), 3, 3 * k + 2 + j)
            for t in mine:
                if t.engine == e and t.seed == first:
                    ax.plot(t.time, t.feet[:, 0], color="#0072B2", lw=0.8, label="left foot")
                    ax.plot(t.time, t.feet[:, 1], color="#D55E00", lw=0.8, label="right foot")
            ax.set_xlabel("time (s)")
            ax.set_ylabel("sole force (N)")
            ax.set_title(f"{LABELS[e]}, seed {first}: sole force per foot", fontsize=10)
            ax.legend(fontsize=8, loc="upper right")
    path.parent.mkdir(parents=True, exist_ok=True)
    # Dense line plots of 40 trials: a 256-colour palette keeps them readable at under half the bytes of RGBA.
    from PIL import Image

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    Image.open(buf).convert("RGB").quantize(256).save(path, optimize=True)
    return path


def preset_condition(params: WalkParams, name: str) -> Condition:
    """A single gait as a condition (group = its name)."""
    return Condition(name, "as is", params)
