"""Gaits that transfer: the Fig. 5 search chosen on rapier alone against the same search with its best candidates
validated in MuJoCo, each resulting gait then walked in both engines (``cpgwalk sim2sim``'s trials).

For every seed the Fig. 5 search (ky 100 by default, :func:`cpgwalk.experiments.fig5.search_kwargs`) runs once
per mode: ``rapier``, whose result is the best of its ``rescore_top`` candidates re-scored on rapier's accurate
profile; ``mujoco``, the same search and candidates also simulated in MuJoCo, the result the one whose worse
engine is best (``cpgwalk.optimize(validate="mujoco")``: the two differ only in that choice);
``mujoco-search``, every search episode also simulated in MuJoCo and scored by the worse engine
(``validate="mujoco-search"``: another search). Each gait is
then compared in both engines on ``trials`` fresh seeds (``EVAL_SEED_OFFSET + i``, never searched on) with the
trials' perturbations: falls (Wilson 95 % interval), speed in each engine and their ratio. The target of the
issue: at most 1 fall in 20 MuJoCo trials and speeds within 15 % between the engines.

Run: ``cpgwalk experiment transfer --seeds 0 1 2 3 --out docs/results/transfer``.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from .. import provenance
from ..exceptions import InvalidParameterError
from ..optimize import optimize
from ..sim import EpisodeOptions
from . import fig5, sim2sim
from .common import write_csv
from .optruns import EVAL_SEED_OFFSET
from .stats import wilson_interval

#: The ways a search's result is chosen: rapier alone; its re-scored candidates validated in MuJoCo; and every
#: search episode scored by the worse of the two engines as well (``cpgwalk.optimize``'s ``validate``).
MODES = ("rapier", "mujoco", "mujoco-search")
#: What each mode chooses, in the report's words.
MODE_TEXT = {
    "rapier": "`rapier` takes the best of them",
    "mujoco": "`mujoco` the one whose worse engine is best after simulating them in MuJoCo on the same seeds",
    "mujoco-search": "`mujoco-search` the one whose worse engine is best (both simulated as for `mujoco`) after a "
    "search whose every episode was scored by the worse engine",
}
#: The target: most MuJoCo falls in 20 trials, and the largest relative speed difference between the engines.
TARGET_FALLS_PER_20, TARGET_SPEED_GAP = 1, 0.15

Log = Callable[[str], None]


@dataclass(frozen=True)
class Config:
    """The comparison's size: the Fig. 5 search set-up (``search``), ky, seeds, candidates validated, trials."""

    seeds: tuple[int, ...] = (0, 1, 2, 3)
    modes: tuple[str, ...] = MODES
    ky: float = 100.0
    rescore_top: int = 10
    rescore_episodes: int | None = None
    trials: int = 20
    search: fig5.Config = field(default_factory=fig5.Config)
    out: Path = Path("out/experiments/transfer")


def _gait_rows(comparison: sim2sim.Comparison, seed: int, mode: str, result: Any) -> dict[str, Any]:
    rows = comparison.rows
    row: dict[str, Any] = {"seed": seed, "mode": mode, "search_fun": result.fun, "rescore_fun": result.rescore_fun}
    validation = result.to_dict().get("validation")
    row["validation_fun"] = None if validation is None else validation["fun"]
    for engine in sim2sim.ENGINES:
        mine = [r for r in rows if r["engine"] == engine]
        row[f"{engine}_falls"] = int(sum(r["fell"] for r in mine))
        row[f"{engine}_trials"] = len(mine)
        row[f"{engine}_speed"] = float(np.mean([r["mean_speed"] for r in mine]))
        row[f"{engine}_perr_sum"] = float(np.mean([r["perr_sum"] for r in mine]))
    row["speed_ratio"] = row["mujoco_speed"] / row["rapier_speed"] if row["rapier_speed"] > 0 else float("nan")
    falls_ok = row["mujoco_falls"] * 20 <= TARGET_FALLS_PER_20 * row["mujoco_trials"]
    row["meets_target"] = bool(falls_ok and abs(row["speed_ratio"] - 1.0) <= TARGET_SPEED_GAP)
    row |= {k: v for k, v in result.params.to_dict().items() if isinstance(v, float)}
    return row


def run(config: Config | None = None, *, log: Log | None = None, executor: Any = None) -> dict[str, Any]:
    """Both choices for every seed, each gait walked in both engines; writes ``gaits.csv``, ``trials.csv``,
    ``README.md`` and the gaits' ``best.json`` files into ``config.out``; returns the summary record."""
    c = config or Config()
    if c.trials < 1 or not c.seeds:
        raise InvalidParameterError(f"invalid parameter `trials` = {c.trials} or `seeds` = {c.seeds}: need >= 1")
    if not c.modes or any(m not in MODES for m in c.modes):
        raise InvalidParameterError(f"invalid parameter `modes` = {c.modes!r}: a non-empty subset of {MODES}")
    out = Path(c.out)
    out.mkdir(parents=True, exist_ok=True)
    started, t0 = time.time(), time.perf_counter()
    gaits, trials, tables = [], [], {}
    options = EpisodeOptions(perturbations="trials")
    for seed in c.seeds:
        for mode in c.modes:
            search = replace(
                c.search,
                rescore_top=c.rescore_top,
                rescore_episodes=c.rescore_episodes,
                validate=None if mode == "rapier" else mode,
            )
            t1 = time.perf_counter()
            result = optimize(seed=seed, executor=executor, **fig5.search_kwargs(search, c.ky))
            name = f"s{seed}-{mode}"
            result.save(out / f"{name}.json")
            condition = sim2sim.preset_condition(result.params, name)
            comparison = sim2sim.run([condition], trials=c.trials, seed=EVAL_SEED_OFFSET, options=options)
            row = _gait_rows(comparison, seed, mode, result) | {"wall_s": time.perf_counter() - t1}
            gaits.append(row)
            trials += [r | {"gait": name} for r in comparison.rows]
            tables[name] = sim2sim.table_markdown(comparison.rows, [condition])
            if log:
                log(
                    f"transfer: seed {seed}, {mode}: MuJoCo falls {row['mujoco_falls']}/{row['mujoco_trials']}, "
                    f"speed {row['rapier_speed']:.3f} / {row['mujoco_speed']:.3f} m/s in {row['wall_s']:.0f} s"
                )
    wall = time.perf_counter() - t0
    write_csv(out / "gaits.csv", gaits)
    write_csv(out / "trials.csv", trials)
    record = {"config": _jsonable(asdict(c)), "wall_s": wall, "gaits": gaits}
    (out / "transfer.json").write_text(json.dumps(record, indent=2, default=str) + "\n")
    (out / "README.md").write_text(report(c, gaits, tables, wall))
    provenance.write(out, c, started=started, model=c.search.model)
    return record


def _jsonable(d: Any) -> Any:
    return json.loads(json.dumps(d, default=str))


def report(c: Config, gaits: Sequence[dict[str, Any]], tables: dict[str, str], wall_s: float) -> str:
    """The Markdown report: per seed and choice, falls and speeds in both engines; totals; the tables."""
    lines = [
        "# Gaits that transfer: rapier's choice against MuJoCo-validated choice",
        "",
        f"`cpgwalk experiment transfer --seeds {' '.join(map(str, c.seeds))} --modes {' '.join(c.modes)} --ky {c.ky:g} "
        f"--rescore-top {c.rescore_top}"
        + ("" if c.rescore_episodes is None else f" --rescore-episodes {c.rescore_episodes}")
        + f" --trials {c.trials} --out {c.out}`",
        "",
        f"The Fig. 5 search (ky {c.ky:g}, {c.search.generations} generations of {c.search.population}, "
        f"K = {c.search.episodes_per_candidate} `{c.search.search_perturbations}` episodes per candidate, "
        f"{c.search.search_box} search box around `{c.search.base}`, optimizer `{c.search.optimizer}`) per seed, "
        f"its top {c.rescore_top} candidates re-scored on rapier `accurate` on "
        f"{c.rescore_episodes or c.search.episodes_per_candidate} episodes each; "
        + "; ".join(MODE_TEXT[m] for m in c.modes)
        + ". Each gait: "
        f"{c.trials} trials in both engines (`trials` perturbations, seeds {EVAL_SEED_OFFSET}..). "
        f"Target: at most {TARGET_FALLS_PER_20} MuJoCo fall in 20 and speeds within {TARGET_SPEED_GAP:.0%}.",
        f"Wall time: {wall_s:.0f} s.",
        "",
        "| seed | choice | rapier falls | MuJoCo falls [95 % CI] | speed rapier / MuJoCo (m/s) | ratio | target |",
        "|---|---|---|---|---|---|---|",
    ]
    for g in gaits:
        lo, hi = wilson_interval(g["mujoco_falls"], g["mujoco_trials"])
        lines.append(
            f"| {g['seed']} | {g['mode']} | {g['rapier_falls']}/{g['rapier_trials']} | "
            f"{g['mujoco_falls']}/{g['mujoco_trials']} [{lo:.2f}, {hi:.2f}] | "
            f"{g['rapier_speed']:.4f} / {g['mujoco_speed']:.4f} | {g['speed_ratio']:.3f} | "
            f"{'met' if g['meets_target'] else 'missed'} |"
        )
    lines += ["", "| choice | MuJoCo falls, all seeds [95 % CI] | gaits meeting the target |", "|---|---|---|"]
    for mode in c.modes:
        mine = [g for g in gaits if g["mode"] == mode]
        falls, n = sum(g["mujoco_falls"] for g in mine), sum(g["mujoco_trials"] for g in mine)
        lo, hi = wilson_interval(falls, n)
        met = sum(g["meets_target"] for g in mine)
        lines.append(f"| {mode} | {falls}/{n} [{lo:.2f}, {hi:.2f}] | {met}/{len(mine)} |")
    lines += ["", "## Each gait in both engines (mean ± 95 % CI over trials)", ""]
    for name, table in tables.items():
        lines += [f"### {name}", "", table, ""]
    return "\n".join(lines) + "\n"
