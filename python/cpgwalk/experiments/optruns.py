"""Optimization runs for the experiments (Fig. 5, Sec. 3.4): runs of :func:`cpgwalk.optimize` and the
records written about them (one row per run, the fitness history per generation)."""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import InvalidParameterError
from ..sim import WalkParams
from . import render
from .common import CONFIG_JSON, FIGURE_PNG, PARAM_COLUMNS, SUMMARY_MD, TRIALS_CSV, Log, column, select, unique

#: Name of the per-run table.
RUNS_CSV = "runs.csv"
#: Name of the per-generation fitness history table.
HISTORY_CSV = "history.csv"
#: Folder of the optimization runs' checkpoints (``<group key>-r<run>.json``), kept so that a stopped
#: experiment resumes.
RUNS_DIR = "runs"
#: Name of the convergence figure (best fitness per generation of every run).
CONVERGENCE_PNG = "convergence.png"
#: Seeds of the re-evaluation trials start here (+ the experiment seed), far from the optimizer's episode
#: seeds (run seed + 0 .. episodes_per_candidate - 1), so the best gaits are judged on episodes they were
#: not selected on.
EVAL_SEED_OFFSET = 10_000


@dataclass(frozen=True)
class RunOutcome:
    """One optimization run: its label, seed, result and wall time."""

    group: str
    run: int
    seed: int
    result: Any
    wall_s: float


def final_spread(checkpoint: Path) -> np.ndarray | None:
    """The search distribution's spread along each parameter (a fraction of its range) where the run of this
    checkpoint stopped, for an optimizer that has one (CMA-ES: ``spread()``); ``None`` without a checkpoint or
    without a spread. The checkpoint is unpickled: read only checkpoints you wrote (as resuming does)."""
    import base64
    import json
    import pickle

    if not Path(checkpoint).exists():
        return None
    state = json.loads(Path(checkpoint).read_text(encoding="utf-8"))["optimizer"]["state"]
    if not isinstance(state, str):  # a Rust optimizer's own state (the QEA's), not a pickled Python one
        return None
    opt = pickle.loads(base64.b64decode(state))
    spread = getattr(opt, "spread", None)
    return None if spread is None else spread()


def optimize_run(
    group: str, run: int, seed: int, log: Log | None = None, *, checkpoint: Path | None = None, **kwargs: Any
) -> RunOutcome:
    """One :func:`cpgwalk.optimize` run with ``seed`` and ``kwargs``, timed; ``log`` gets a line when done.

    With ``checkpoint`` the run writes it after every generation and resumes from it when it exists: a stopped
    experiment run again continues where it stopped, and a finished run's checkpoint gives its result back at
    the cost of its re-scoring only (the driver checks that the set-up is the same; the result equals that of
    an uninterrupted run). The wall time then counts every session the search ran in. A run stopped by Ctrl-C
    between generations returns with ``stop_reason == "stopped"``."""
    from ..optimize import optimize

    t0 = time.perf_counter()
    if checkpoint is not None:
        checkpoint.parent.mkdir(parents=True, exist_ok=True)
        kwargs |= {"checkpoint": checkpoint, "resume": checkpoint if checkpoint.exists() else None}
    last = [t0]

    def progress(_record: Any) -> None:
        last[0] = time.perf_counter()

    result = optimize(seed=seed, progress=progress, **kwargs)
    wall = time.perf_counter() - t0
    if checkpoint is not None and len(result.history.wall_time_s):
        # The history's wall times run on across sessions; the re-scoring and re-evaluation come after them.
        wall = float(result.history.wall_time_s[-1]) + (time.perf_counter() - last[0])
    o = RunOutcome(group, run, seed, result, wall)
    if log is not None:
        log(
            f"{group}, run {run} (seed {seed}): best fitness {result.fun:.1f} after {result.nfev} "
            f"candidates in {o.wall_s:.1f} s"
        )
    return o


def setup_kwargs(model: str | None, physics: str | None) -> dict[str, Any]:
    """The :func:`cpgwalk.optimize` arguments of an experiment's simulation set-up: the robot, and the
    re-scoring on the profile the trials run on (so that the best gait is chosen where it is measured)."""
    return {"model": model} | ({} if physics is None else {"rescore_physics": physics})


def local_box(base: WalkParams, names: Sequence[str], fraction: float) -> dict[str, tuple[float, float]]:
    """Bounds ``base`` value x (1 -+ ``fraction``) per name, intersected with the optimizer's default bounds:
    a local search around a gait that walks.

    Raises:
        ValueError: ``fraction`` not in (0, 1), or a name without a default bound.
    """
    from ..optimize import DEFAULT_BOUNDS

    if not 0.0 < fraction < 1.0:
        raise InvalidParameterError(f"search_box must be in (0, 1), got {fraction}")
    out = {}
    for n in names:
        if n not in DEFAULT_BOUNDS:
            raise InvalidParameterError(f"names: {n!r} is not optimizable (one of {', '.join(DEFAULT_BOUNDS)})")
        v = float(getattr(base, n))
        lo, hi = sorted((v * (1.0 - fraction), v * (1.0 + fraction)))
        dlo, dhi = DEFAULT_BOUNDS[n]
        out[n] = (max(lo, dlo), min(hi, dhi))
    return out


def run_row(o: RunOutcome, **extra: Any) -> dict[str, Any]:
    """The runs.csv row of a run: group, run, seed, ``extra``, found fitness (the result's ``fun``), why it
    stopped, the parameters, the optimizer's own metrics of its best candidate (prefixed ``opt_``),
    generations (``nit``), objective evaluations (``nfev``), wall time."""
    r = o.result
    p: WalkParams = r.params
    row: dict[str, Any] = {"group": o.group, "run": o.run, "opt_seed": o.seed, **extra}
    row |= {"optimizer": r.settings["optimizer"], "validator": r.settings["validator"] or ""}
    row |= {"fitness": float(r.fun), "stop_reason": r.stop_reason, "optimized": " ".join(r.names)}
    row |= {"bounds": "; ".join(f"{n} {lo:.4g}..{hi:.4g}" for n, (lo, hi) in r.bounds.items())}
    row |= {k: getattr(p, k) for k in PARAM_COLUMNS}
    row |= {f"opt_{k}": v for k, v in dict(r.metrics).items()}
    row |= {"generations": int(r.nit), "nfev": int(r.nfev)}
    row |= {"wall_s": o.wall_s}
    return row


def history_rows(o: RunOutcome) -> list[dict[str, Any]]:
    """One row per generation of a run: group, run, generation, best, mean, worst fitness, evaluations so
    far (``nfev``)."""
    h = o.result.history
    cols = {c: np.asarray(getattr(h, c)) for c in ("generation", "best", "mean", "worst", "nfev")}
    n = len(cols["generation"])
    return [{"group": o.group, "run": o.run, **{c: a[i].item() for c, a in cols.items()}} for i in range(n)]


def convergence_figure(path: Path, history: Sequence[Mapping[str, str]], title: str) -> Path:
    """Best fitness so far against generation, one line per run, coloured by group (log scale)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.5, 4.2), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    for gi, g in enumerate(unique(history, "group")):
        rows = select(history, group=g)
        for k, run in enumerate(unique(rows, "run")):
            rr = select(rows, run=run)
            colour = render.COLOURS[gi % len(render.COLOURS)]
            ax.plot(column(rr, "generation"), column(rr, "best"), color=colour, label=g if k == 0 else None)
    ax.set_yscale("log")
    ax.set_xlabel("generation")
    ax.set_ylabel("best fitness so far, eq. (15) (lower is better)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=10)
    fig.savefig(path, dpi=110)
    return path


def params_cell(row: Mapping[str, str], names: Sequence[str]) -> str:
    """The optimized parameters of a runs.csv row, e.g. ``AX 3.1 cm, k1 -0.12``."""
    label = {"ax": "AX", "ay": "AY", "az": "AZ", "zc": "Zc", "a_tau": "A_tau"}
    unit = {"ax": " cm", "ay": " cm", "az": " cm", "zc": " cm"}
    return ", ".join(f"{label.get(n, n)} {float(row[n]):.3g}{unit.get(n, '')}" for n in names)


#: The files an optimization experiment (fig5, sec34) writes, in the order its summary lists them.
OUTPUT_FILES = [TRIALS_CSV, RUNS_CSV, HISTORY_CSV, FIGURE_PNG, CONVERGENCE_PNG, SUMMARY_MD, CONFIG_JSON]


def write_summary(out: Path, text: str, figure: Path, convergence: Path) -> dict[str, Path]:
    """Writes ``summary.md`` and returns every output file of an optimization experiment by role."""
    summary = out / SUMMARY_MD
    summary.write_text(text, encoding="utf-8")
    return {
        "trials": out / TRIALS_CSV,
        "runs": out / RUNS_CSV,
        "history": out / HISTORY_CSV,
        "figure": figure,
        "convergence": convergence,
        "summary": summary,
        "config": out / CONFIG_JSON,
    }
