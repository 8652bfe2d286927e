"""Verdict stability: which of the verdicts of Figs. 3, 4 and 5 and Sec. 3.4 belong to the paper's method and
which to this robot's assumed numbers.

Every claim of Figs. 3, 4 and 5 and Sec. 3.4 is judged again with one assumption varied at a time over a stated
plausible range (:data:`ASSUMPTIONS`: the oscillator's beta and u0, the assumed AY and Zc, the reading of the w1,5
weight, the servo gain kp +-30 %, the sole sensor's time constant 0 / 10 / 20 ms, the ground friction, the
stance width, the minimum swing of a step, the ground contact's softness), each cell a full Fig. 3 or Fig. 4
run of ``trials`` seeds per condition (the same seeds in every cell), or a full Sec. 3.4 run (its k1..k3
optimizations on their own seeds, then ``trials`` re-evaluation seeds per condition), or a Fig. 5 run (ky 100
against 200, :data:`FIG5_RUNS` optimizations each, as the committed Fig. 5 searches). Fig. 5's cells are
optimizations, about 25 min each on 2 cores, so only the assumptions that move Figs. 3 and 4 most are run for
it (``fig5_variations``). The table says, claim by claim, its verdict in the baseline and in every cell, and
whether it holds under all, some or none of them.

Each cell is a folder of ``cells/`` written by the figure's own code; a finished cell (its ``summary.md``)
is not run again unless the code has changed what it computes (:func:`cpgwalk.provenance.staleness`), and a
Fig. 5 cell checkpoints every search, so the command resumes after a stop at any point. On a Ray cluster,
``--ray`` runs each cell's episodes on its workers.

The engine (MuJoCo instead of rapier) is a column of the table read from ``cpgwalk sim2sim --experiment`` runs
on the same seeds (docs/results/sim2sim); for Fig. 5, from the baseline cell's best gaits simulated in both engines
(:func:`fig5_engine`).
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import _core, provenance
from ..exceptions import InvalidParameterError
from . import fig3, fig4, fig5, optruns, render, sec34
from .common import SUMMARY_MD, TRIAL_SEED, Log, Verdict, check_count, write_config

NAME = "stability"
TITLE = "Verdict stability: Figs. 3, 4 and 5 and Sec. 3.4 with one assumption varied at a time"
SUMMARY = "the verdicts of Figs. 3, 4, 5 and Sec. 3.4 again with each assumed number varied over a plausible range"
#: Folder of the cells in ``out``.
CELLS_DIR = "cells"


@dataclass(frozen=True)
class Variation:
    """One cell's change from the baseline: a label, and what it sets.

    Attributes:
        assumption: The assumption varied (a row group of the table).
        label: The value, as the table shows it.
        gait_changes: ``(field, value)`` set on every gait.
        gait_scales: ``(field, factor)`` multiplying a field of every gait.
        option_changes: ``(EpisodeOptions field, value)`` of every trial.
        kp_scale: Servo gain factor (a model variant written into the cell), 1 for the built-in servos.
        hip_offset_y: Lateral distance of each hip joint from the hip centre, m (a model variant written into
            the cell; it moves the whole leg, so the gap between the standing soles changes by twice the
            change); ``None``: the built-in 35 mm (a 30 mm gap).
    """

    assumption: str
    label: str
    gait_changes: tuple[tuple[str, Any], ...] = ()
    gait_scales: tuple[tuple[str, float], ...] = ()
    option_changes: tuple[tuple[str, Any], ...] = ()
    kp_scale: float = 1.0
    hip_offset_y: float | None = None

    @property
    def key(self) -> str:
        """The cell's folder name part: ``assumption-label`` in file-name characters."""
        raw = f"{self.assumption}-{self.label}"
        return "".join(ch if ch.isalnum() or ch in "-._" else "_" for ch in raw)


#: The assumptions and their ranges. beta 2.5 and u0 1 are Matsuoka's usual values, not the paper's; AY 3 cm
#: and Zc 20 cm are assumed where the paper gives none; the printed w1,5 reading against the other one; kp from
#: OP3's servo model (MuJoCo Menagerie), +-30 %; the FSR's 10 ms response against an ideal and a slower sensor;
#: friction 1.0 against 0.6 and 1.4 (the trials jitter it by x U(0.8, 1.2) on top); the 30 mm gap between the
#: standing soles (which the paper does not give) against 20 and 40 mm; and the step's definition: a touchdown
#: after at least 0.1 s unloaded instead of 0.05 s (the true contact force chatters: at sec3.2 without feedback
#: the soles unload for 8-64 ms between bounces at seed 1000, and a 0.05 s rule counts the longest as steps);
#: the ground contact's softness, rapier's 60 Hz position correction, at half and twice that.
ASSUMPTIONS: tuple[Variation, ...] = (
    Variation("beta", "2.0", gait_changes=(("beta", 2.0),)),
    Variation("beta", "3.0", gait_changes=(("beta", 3.0),)),
    Variation("u0", "0.8", gait_changes=(("u0", 0.8),)),
    Variation("u0", "1.2", gait_changes=(("u0", 1.2),)),
    Variation("AY", "x0.67", gait_scales=(("ay", 2.0 / 3.0),)),
    Variation("AY", "x1.33", gait_scales=(("ay", 4.0 / 3.0),)),
    Variation("Zc", "-1 cm", gait_scales=(("zc", 0.95),)),
    Variation("Zc", "+1 cm", gait_scales=(("zc", 1.05),)),
    Variation("w1,5 reading", "w15", gait_changes=(("variant", "w15"),)),
    Variation("servo kp", "x0.7", kp_scale=0.7),
    Variation("servo kp", "x1.3", kp_scale=1.3),
    Variation("FSR time constant", "0 ms", option_changes=(("fsr_time_constant", 0.0),)),
    Variation("FSR time constant", "20 ms", option_changes=(("fsr_time_constant", 0.02),)),
    Variation("friction", "0.6", option_changes=(("friction", 0.6),)),
    Variation("friction", "1.4", option_changes=(("friction", 1.4),)),
    Variation("stance width", "20 mm", hip_offset_y=0.030),
    Variation("stance width", "40 mm", hip_offset_y=0.040),
    Variation("minimum swing", "0.1 s", option_changes=(("min_swing", 0.1),)),
    Variation("contact softness", "30 Hz", option_changes=(("contact_frequency", 30.0),)),
    Variation("contact softness", "120 Hz", option_changes=(("contact_frequency", 120.0),)),
)
BASELINE = Variation("baseline", "as assumed")
EXPERIMENTS = {"fig3": fig3, "fig4": fig4, "sec34": sec34, "fig5": fig5}
#: Fig. 5's cells: ky 100 against 200 (the paper's two points), this many optimizations each (seeds 0, 1, ...),
#: each the committed Fig. 5's search (CMA-ES, 45 generations of 10 in the walk gait's box, K = 3), its best
#: gait re-evaluated on ``FIG5_TRIALS`` perturbed episodes.
FIG5_RUNS = 10
FIG5_TRIALS = 10
FIG5_SEARCH = {"kys": (100.0, 200.0), "generations": 45, "population": 10, "optimizer": "cmaes"}
#: The assumptions Fig. 5 is run under, most first: those that moved most Fig. 3 and 4 verdicts (the engine, which
#: moved most, is :func:`fig5_engine`'s column; AY and Zc are optimized by Fig. 5, so their cell only moves the
#: centre of the search box).
FIG5_VARIATIONS = ("AY-x1.33", "beta-2.0", "servo_kp-x0.7", "friction-0.6")


@dataclass(frozen=True)
class Config:
    """The stability grid's size.

    Attributes:
        trials: Seeds per condition in every cell, >= 2 (the issue asks >= 20).
        seed: First trial seed.
        variations: The cells besides the baseline.
        experiments: Which of ``fig3``, ``fig4``, ``sec34``, ``fig5``.
        fig5_variations: The keys (:attr:`Variation.key`) of the variations Fig. 5 is run under.
        threads: Simulation threads (``None``: all cores).
        max_time: Episode time limit of every cell, s.
        out: Output directory.
        engines: The folder of the engine comparisons (``sim2sim/<experiment>``, from ``cpgwalk sim2sim
            --experiment``) whose MuJoCo verdicts are the table's engine column; ``None``: ``out``'s sibling
            ``sim2sim``. A comparison that is stale or ran other seeds is left out, and the report says so.
    """

    trials: int = 20
    seed: int = TRIAL_SEED
    variations: tuple[Variation, ...] = ASSUMPTIONS
    experiments: tuple[str, ...] = ("fig3", "fig4", "sec34", "fig5")
    fig5_variations: tuple[str, ...] = FIG5_VARIATIONS
    threads: int | None = None
    max_time: float = 20.0
    out: Path = Path("out/experiments/stability")
    engines: Path | None = None


#: The built-in model's hip yaw joints, whose origins set the hip offset.
_HIP_JOINTS = ("l_hip_yaw", "r_hip_yaw")


def _with_hip_offset(urdf: str, hip_offset_y: float) -> str:
    """``urdf`` with both hip yaw joints at +-``hip_offset_y`` (m) from the hip centre: the legs move as a whole."""
    import xml.etree.ElementTree as ET

    root = ET.fromstring(urdf)
    for name in _HIP_JOINTS:
        origin = root.find(f"joint[@name='{name}']/origin")
        if origin is None:
            raise InvalidParameterError(f"stance width: the built-in model has no joint {name!r} with an origin")
        x, y, z = (float(t) for t in origin.get("xyz", "0 0 0").split())
        origin.set("xyz", f"{x:g} {math.copysign(hip_offset_y, y):g} {z:g}")
    return ET.tostring(root, encoding="unicode")


def _model_variant(folder: Path, v: Variation) -> str | None:
    """The built-in robot with the variation's servo gain and hip offset, written into ``folder``; its URDF path
    (``None``: the variation keeps the built-in model)."""
    if v.kp_scale == 1.0 and v.hip_offset_y is None:
        return None
    folder.mkdir(parents=True, exist_ok=True)
    text = _core.builtin_model_urdf("hsr9")
    if v.hip_offset_y is not None:
        text = _with_hip_offset(text, v.hip_offset_y)
    urdf = folder / "hsr9.urdf"
    urdf.write_text(text, encoding="utf-8")
    if v.kp_scale != 1.0:
        servo = _core.Simulation().servo_params
        kinds = set(servo["torque_model"])
        if kinds != {"constant"} or len({float(k) for k in servo["kp"]}) != 1:
            raise InvalidParameterError("servo kp: the built-in servos are no longer one constant-torque model")
        config: dict[str, Any] = {k: float(servo[k][0]) for k in ("kp", "kd", "armature", "damping", "friction")}
        config["kp"] *= v.kp_scale
        config |= {"torque_model": {"type": "constant"}, "joints": {}}
        (folder / "servo.json").write_text(json.dumps(config, indent=2) + "\n", encoding="utf-8")
    return str(urdf)


def cell_config(c: Config, experiment: str, v: Variation) -> Any:
    """The config of one cell: Fig. 3 / Fig. 4 on the grid's trial seeds and time limit; Sec. 3.4 (whose cells
    are optimizations) on its own optimization seeds and time limit, with the grid's trials per condition."""
    module = EXPERIMENTS[experiment]
    folder = Path(c.out) / CELLS_DIR / f"{experiment}-{v.key}"
    model = _model_variant(folder / "model", v)
    own: dict[str, Any] = {"seed": c.seed, "max_time": c.max_time, "trials": c.trials}
    if experiment == "sec34":
        own = {"trials": c.trials}
    elif experiment == "fig5":
        own = {"runs": FIG5_RUNS, "trials": FIG5_TRIALS, **FIG5_SEARCH}
    return dataclasses.replace(
        module.Config(),
        threads=c.threads,
        model=model,
        gait_changes=v.gait_changes,
        gait_scales=v.gait_scales,
        option_changes=v.option_changes,
        out=folder,
        **own,
    )


def run(config: Config | None = None, *, log: Log | None = None, executor: Any = None) -> Path:
    """Runs every unfinished cell, then writes the report; returns its path."""
    started = time.time()
    c = config or Config()
    check_count("trials", c.trials, 2)
    unknown = [e for e in c.experiments if e not in EXPERIMENTS]
    if unknown or not c.experiments:
        raise InvalidParameterError(f"experiments: {unknown or 'none'}; a subset of {', '.join(EXPERIMENTS)}")
    cells = [(e, v) for e in c.experiments for v in (BASELINE, *variations_of(c, e))]
    for i, (e, v) in enumerate(cells):
        cc = cell_config(c, e, v)
        if (Path(cc.out) / SUMMARY_MD).exists() and not provenance.staleness(cc.out):
            continue  # finished by the current code
        if log is not None:
            log(f"[{i + 1}/{len(cells)}] {e}: {v.assumption} {v.label}")
        if e == "fig5" and v is BASELINE:
            reuse_fig5_searches(cc, Path(c.out).parent / fig5.NAME, log)
        EXPERIMENTS[e].run(cc, executor=executor)
    if "fig5" in c.experiments:
        fig5_engine(c, log)
    path = report(Path(c.out), c)
    write_config(Path(c.out) / "config.json", c, started=started)
    return path


def variations_of(c: Config, experiment: str) -> tuple[Variation, ...]:
    """The variations ``experiment`` is run under: all of them; Fig. 5 those of ``fig5_variations`` that the grid
    has."""
    if experiment != "fig5":
        return c.variations
    by_key = {v.key: v for v in c.variations}
    known = by_key.keys() | {v.key for v in ASSUMPTIONS}
    unknown = [k for k in c.fig5_variations if k not in known]
    if unknown:
        raise InvalidParameterError(f"fig5_variations: {unknown} are not variations; one of {sorted(known)}")
    return tuple(by_key[k] for k in c.fig5_variations if k in by_key)


def reuse_fig5_searches(cell: fig5.Config, committed: Path, log: Log | None = None) -> int:
    """Copies the committed Fig. 5's checkpoints of the cell's searches (``committed/runs``) into the baseline
    cell, when that Fig. 5 is current and ran the same searches: the baseline's searches are then not run
    again (the driver checks each checkpoint's set-up on resume). Returns how many were copied."""
    import shutil

    config = committed / "config.json"
    if not config.exists() or provenance.staleness(committed):
        return 0
    done = json.loads(config.read_text(encoding="utf-8"))
    same = all(done.get(k) == getattr(cell, k) for k in ("kx", "generations", "population", "optimizer", "seed"))
    same = same and all(done.get(k) == getattr(cell, k) for k in ("search_box", "episodes_per_candidate"))
    if not same or not set(cell.kys) <= set(done.get("kys", ())) or done.get("runs", 0) < cell.runs:
        return 0
    copied = 0
    for ky in cell.kys:
        for r in range(cell.runs):
            src, dst = fig5._checkpoint_in(committed, ky, r), fig5.checkpoint_path(cell, ky, r)
            if src.exists() and not dst.exists():
                dst.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(src, dst)
                copied += 1
    if log is not None and copied:
        log(f"fig5 baseline: {copied} finished searches taken from {committed}")
    return copied


#: The Fig. 5 cell of the engine: the baseline's best gaits simulated in both engines.
FIG5_ENGINE_CELL = "fig5-engine-MuJoCo"


def fig5_engine(c: Config, log: Log | None = None) -> Path | None:
    """The engine column of Fig. 5: each of the baseline cell's best gaits on its re-evaluation seeds in rapier and
    in MuJoCo (``cpgwalk sim2sim``'s comparison: the same controller, judge, seeds and drawn friction), written to
    ``cells/fig5-engine-MuJoCo`` with a summary of Fig. 5's claims in each engine. The searches are not run in
    MuJoCo: the column says whether the gaits rapier's searches found keep Fig. 5's verdicts in the other engine.
    Returns the folder; ``None`` (and nothing written) without the baseline cell or without MuJoCo."""
    from ..mujoco.model import MujocoMissingError, import_mujoco
    from . import sim2sim
    from .common import Perturbations, write_csv

    folder = Path(c.out) / CELLS_DIR / FIG5_ENGINE_CELL
    base = cell_config(c, "fig5", BASELINE)
    if (folder / SUMMARY_MD).exists() and not provenance.staleness(folder):
        return folder
    if not (Path(base.out) / SUMMARY_MD).exists():
        return None
    try:
        import_mujoco()
    except MujocoMissingError:
        if log is not None:
            log("fig5 engine column: MuJoCo is not installed (the extra `mujoco`), not run")
        return None
    started = time.time()
    if log is not None:
        log("fig5: the engine (the baseline's best gaits in MuJoCo)")
    conditions = fig5.conditions_of(base, fig5.optimize_all(base))
    runs = {(k.group, k.label): k.extra["run"] for k in conditions}
    comparison = sim2sim.run(
        conditions,
        trials=base.trials,
        seed=optruns.EVAL_SEED_OFFSET + base.seed,
        options=Perturbations().options(),
        steps=base.steps,
        max_time=base.max_time,
        threads=c.threads,
        log=log,
    )
    rows = [r | {"run": runs[r["group"], r["condition"]]} for r in comparison.rows]
    write_csv(folder / "trials.csv", rows)
    write_config(folder / "config.json", dataclasses.replace(base, out=folder), started=started)
    fig5_engine_summary(folder, base)
    return folder


def fig5_engine_summary(folder: Path, base: fig5.Config) -> Path:
    """Writes the engine cell's ``summary.md`` from its ``trials.csv``: falls, speed and lateral error per ky and
    engine, and Fig. 5's claims judged in each engine."""
    from . import sim2sim
    from .common import column, fmt_ci, judge_all, read_csv
    from .stats import mean_ci, wilson_interval

    rows = read_csv(folder / "trials.csv")
    groups = list(dict.fromkeys(r["group"] for r in rows))
    verdicts = {e: judge_all([r for r in rows if r["engine"] == e], fig5.claims(groups)) for e in sim2sim.ENGINES}
    table = []
    for g in groups:
        for e in sim2sim.ENGINES:
            mine = [r for r in rows if r["group"] == g and r["engine"] == e]
            falls = sum(r["fell"] == "1" for r in mine)
            lo, hi = wilson_interval(falls, len(mine))
            runs = sorted({r["run"] for r in mine})
            per_run = {
                m: [float(np.mean(column([r for r in mine if r["run"] == k], m))) for k in runs]
                for m in ("mean_speed", "perr_mean_m")
            }
            table.append(
                [
                    g,
                    e,
                    f"{falls}/{len(mine)} [{lo:.2f}, {hi:.2f}]",
                    fmt_ci(mean_ci(np.array(per_run["mean_speed"]))),
                    fmt_ci(mean_ci(np.array(per_run["perr_mean_m"]))),
                ]
            )
    text = "\n".join(
        [
            "# Fig. 5's verdicts in both engines",
            "",
            f"The {len(rows) // (2 * base.trials)} best gaits of the baseline Fig. 5 cell (`{Path(base.out).name}`: ky "
            f"100 against 200, {base.runs} CMA-ES searches each in rapier), each on its {base.trials} re-evaluation "
            f"seeds from {optruns.EVAL_SEED_OFFSET + base.seed} (the `trials` perturbations) in rapier and in MuJoCo, "
            "as `cpgwalk sim2sim` compares them: the same controller, judge, seeds and drawn friction. The claims are "
            "Fig. 5's, judged as there (runs paired by seed, permutation tests, Holm over the claims). The searches "
            "themselves ran in rapier only.",
            "",
            "Falls (Wilson 95 %) over the trials; speed and lateral error per tick as means ± 95 % t intervals over "
            "the runs of each run's mean over its trials:",
            "",
            render.markdown_table(
                ["optimization", "engine", "falls", "speed (m/s)", "lateral error per tick (m)"], table
            ),
            "",
            sim2sim.claims_markdown(verdicts),
            "",
        ]
    )
    path = folder / SUMMARY_MD
    path.write_text(text, encoding="utf-8")
    return path


#: How a verdict comes out: the claim holds, the opposite holds, or neither.
_CLASS = {
    "holds": "holds",
    "reversed": "reversed",
    "not resolved": "open",
    "no difference": "open",
    "not measurable": "?",
}
_MARK = {"holds": "holds", "reversed": "reversed", "not resolved": "-", "no difference": "none", "not measurable": "?"}


def _verdicts(folder: Path, experiment: str) -> list[Verdict]:
    return list(EXPERIMENTS[experiment].report(folder).verdicts)


def _engine_verdicts(c: Config, out: Path, experiment: str) -> tuple[list[Verdict] | None, str]:
    """The MuJoCo verdicts of ``experiment``'s claims from its engine comparison, if it is current and ran this
    grid's seeds; and a sentence on where they come from or why they are left out."""
    from .common import read_csv
    from .sim2sim import judge_claims

    if experiment == "fig5":
        return _fig5_engine_verdicts(out)
    folder = Path(c.engines) if c.engines is not None else Path(out).parent / "sim2sim"
    folder = folder / experiment
    csv = folder / "trials.csv"
    if not csv.exists():
        return None, f"{experiment}: no engine comparison in {folder}"
    stale = provenance.staleness(folder)
    if stale:
        return None, f"{experiment}: the engine comparison in {folder} is stale ({stale[0]}), left out"
    rows = read_csv(csv)
    seeds = {int(r["seed"]) for r in rows if r["engine"] == "mujoco"}
    want = set(range(c.seed, c.seed + c.trials))
    if seeds != want:
        return None, f"{experiment}: the engine comparison in {folder} ran other seeds, left out"
    return judge_claims(rows, experiment)["mujoco"], f"{experiment}: MuJoCo verdicts from {folder}, the same seeds"


def _fig5_engine_verdicts(out: Path) -> tuple[list[Verdict] | None, str]:
    """Fig. 5's claims judged on the MuJoCo episodes of :func:`fig5_engine`'s cell, if it is current."""
    from .common import judge_all, read_csv

    folder = Path(out) / CELLS_DIR / FIG5_ENGINE_CELL
    if not (folder / SUMMARY_MD).exists():
        return None, f"fig5: no engine cell in {folder}"
    stale = provenance.staleness(folder)
    if stale:
        return None, f"fig5: the engine cell {folder} is stale ({stale[0]}), left out"
    rows = [r for r in read_csv(folder / "trials.csv") if r["engine"] == "mujoco"]
    groups = list(dict.fromkeys(r["group"] for r in rows))
    return judge_all(rows, fig5.claims(groups)), (
        f"fig5: MuJoCo verdicts from {folder}: the baseline's best gaits on the same seeds (the searches ran in rapier)"
    )


def stability_of(outcomes: Sequence[str]) -> str:
    """``all`` when the claim holds in every cell, ``none`` when in none, else ``some``."""
    held = sum(o == "holds" for o in outcomes)
    return "all" if held == len(outcomes) else "none" if held == 0 else "some"


def report(out: Path, c: Config | None = None) -> Path:
    """Writes ``README.md``: claim by claim, the verdict in the baseline and in every finished cell."""
    c = c or Config()
    head = [
        "experiment",
        "claim",
        "baseline",
        *(f"{v.assumption} {v.label}" for v in c.variations),
        "engine MuJoCo",
        "holds under",
    ]
    rows = []
    done = 0
    engine_notes = []
    # per column (a variation, or the engine): claims judged, and those whose verdict differs from the baseline's
    moved: dict[str, list[int]] = {h: [0, 0] for h in head[3:-1]}
    for e in c.experiments:
        base_dir = Path(out) / CELLS_DIR / f"{e}-{BASELINE.key}"
        if not (base_dir / SUMMARY_MD).exists():
            continue
        base = _verdicts(base_dir, e)
        cells = []
        for v in c.variations:
            folder = Path(out) / CELLS_DIR / f"{e}-{v.key}"
            cells.append(_verdicts(folder, e) if (folder / SUMMARY_MD).exists() else None)
        done += 1 + sum(x is not None for x in cells)
        engine, note = _engine_verdicts(c, Path(out), e)
        engine_notes.append(note)
        by_claim = {v.claim.text: v for v in engine or ()}
        for k, b in enumerate(base):
            outcomes = [b.outcome] + [x[k].outcome for x in cells if x is not None]
            m = by_claim.get(b.claim.text)
            if m is not None:
                outcomes.append(m.outcome)
            for h, x in zip(head[3:-1], [*(None if x is None else x[k] for x in cells), m], strict=True):
                if x is not None:
                    moved[h][0] += 1
                    moved[h][1] += _CLASS[x.outcome] != _CLASS[b.outcome]
            rows.append(
                [
                    e,
                    b.claim.text,
                    _MARK[b.outcome],
                    *("" if x is None else _MARK[x[k].outcome] for x in cells),
                    "" if m is None else _MARK[m.outcome],
                    f"{stability_of(outcomes)} (holds {sum(o == 'holds' for o in outcomes)}, reversed "
                    f"{sum(o == 'reversed' for o in outcomes)} of {len(outcomes)})",
                ]
            )
    total = sum(1 + len(variations_of(c, e)) for e in c.experiments)
    fig5_cells = ", ".join(f"{v.assumption} {v.label}" for v in variations_of(c, "fig5"))
    ranges = "; ".join(
        f"{a}: " + ", ".join(v.label for v in c.variations if v.assumption == a)
        for a in dict.fromkeys(v.assumption for v in c.variations)
    )
    text = "\n".join(
        [
            f"# {TITLE}",
            "",
            f"Cells finished: {done} of {total}"
            + ("" if done == total else " (the table covers the finished ones)")
            + f". Each cell: a full run of its figure, {c.trials} seeds per condition from seed {c.seed}, the same "
            "seeds in every cell (Sec. 3.4: its own k1..k3 optimizations, then "
            f"{c.trials} re-evaluation seeds per condition from {optruns.EVAL_SEED_OFFSET + sec34.Config().seed}; "
            f"Fig. 5: ky 100 against 200, {FIG5_RUNS} CMA-ES searches each on seeds 0-{FIG5_RUNS - 1}, each best "
            f"gait on {FIG5_TRIALS} re-evaluation seeds from {optruns.EVAL_SEED_OFFSET}, the runs paired by seed); "
            "verdicts by the figure's own rule (permutation tests, Holm over its claims).",
            "",
            *(
                [
                    f"Fig. 5's cells are optimizations (about 25 min each on 2 cores), so Fig. 5 runs only under the "
                    f"assumptions that moved most Fig. 3 and 4 verdicts: {fig5_cells}; its other cells are empty by "
                    "design. Its engine column judges the baseline's best gaits simulated in MuJoCo (the searches "
                    "ran in rapier). AY is one of the parameters Fig. 5 optimizes: its cell moves the centre of the "
                    "search box."
                ]
                if "fig5" in c.experiments
                else []
            ),
            "",
            f"Varied, one at a time, against the baseline: {ranges}; and the engine (MuJoCo instead of rapier, "
            "the same controller, judge and seeds: `cpgwalk sim2sim --experiment`).",
            "",
            *(f"- {n}" for n in engine_notes),
            "",
            "`holds` / `reversed`: the claim holds / the opposite is resolved; `-`: not resolved; `none`: no "
            "difference at all; empty: the cell has not run. *Holds under*: `all` cells (the baseline and the engine "
            "included), `some` or `none`, with the counts of cells where the claim holds and where its opposite "
            "is resolved.",
            "",
            render.markdown_table(head, rows) if rows else "(no baseline cell has finished yet)",
            "",
            "## Which assumptions move the verdicts",
            "",
            "Per cell, the claims whose verdict comes out another way than in the baseline (holds, reversed, or "
            "neither: not resolved or no difference), of the claims the cell judged; most first.",
            "",
            render.markdown_table(
                ["cell", "verdicts changed"],
                [
                    [h, f"{n} of {j}"]
                    for h, (j, n) in sorted(moved.items(), key=lambda kv: -kv[1][1] / max(kv[1][0], 1))
                    if j
                ],
            )
            if any(j for j, _ in moved.values())
            else "(no cell has finished yet)",
            "",
            "## Reproduce",
            "",
            "```bash",
            f"cpgwalk experiment stability --trials {c.trials} --out {out}",
            "```",
            "",
            "Stopped at any point, the same command resumes it (finished cells are kept); `--ray` runs the "
            "trials on a Ray cluster.",
            "",
        ]
    )
    path = Path(out) / "README.md"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path
