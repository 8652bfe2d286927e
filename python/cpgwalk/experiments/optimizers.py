"""QEA against CMA-ES on the same walking objective, with the same evaluation budget and seeds.

Both minimise eq. (15) of one 15-step episode per candidate over the paper's eight parameters within
:data:`~cpgwalk.optimize.DEFAULT_BOUNDS`, through the same Rust objective (:func:`cpgwalk.optimize` for the QEA,
:func:`cpgwalk.walking_objective` for CMA-ES, which is the same code path). For run seed ``s`` both score
candidates on episode seed ``s``, the QEA draws from seed ``s`` and CMA-ES (pycma, the ``cma`` package) from
seed ``s``. CMA-ES runs in the box scaled to [0, 1]^8 (start at the centre, sigma0 = 0.3, pycma's
BoundTransform keeping candidates inside, its default population 4 + 3 ln 8 = 10); the QEA with the paper's
population 20 and the papers' defaults otherwise (16 bits, delta 0.01 pi). The budget is counted in
objective evaluations; the record is the best fitness found after each population.

Run: ``cpgwalk experiment optimizers --budget 200 --seeds 1 2 3 --out docs`` (writes ``qea_vs_cma.json`` and
``qea_vs_cma.png`` and prints a Markdown table; :func:`study` is that run as a function).
"""

from __future__ import annotations

import json
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..optimize import DEFAULT_BOUNDS, DEFAULT_NAMES, optimize, walking_objective

__all__ = ["Curve", "compare", "run_cma", "run_qea", "study"]


@dataclass
class Curve:
    """Best fitness so far against evaluations, for one optimizer and seed."""

    method: str
    seed: int
    evaluations: list[int] = field(default_factory=list)
    best: list[float] = field(default_factory=list)
    x: list[float] = field(default_factory=list)
    wall_s: float = 0.0

    def best_at(self, budget: int) -> float:
        """Best fitness within the first ``budget`` evaluations (inf if none)."""
        vals = [b for e, b in zip(self.evaluations, self.best, strict=True) if e <= budget]
        return min(vals) if vals else float("inf")


def _bounds() -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    b = np.array([DEFAULT_BOUNDS[n] for n in DEFAULT_NAMES])
    return b[:, 0], b[:, 1]


def run_qea(budget: int, seed: int, population: int = 20, threads: int | None = None) -> Curve:
    """The QEA (:func:`cpgwalk.optimize`) with ``budget // population`` generations."""
    t0 = time.perf_counter()
    r = optimize(population=population, generations=max(budget // population, 1), seed=seed, threads=threads)
    c = Curve("QEA", seed, [int(e) for e in r.history.nfev], [float(b) for b in r.history.best])
    c.x = [float(v) for v in r.x]
    c.wall_s = time.perf_counter() - t0
    return c


def run_cma(
    budget: int, seed: int, sigma0: float = 0.3, popsize: int | None = None, threads: int | None = None
) -> Curve:
    """pycma's CMA-ES in the unit box mapped linearly onto the bounds, evaluated in Rust in parallel."""
    try:
        import cma
    except ImportError as exc:  # pragma: no cover - dev dependency
        raise ImportError("the CMA-ES comparison needs pycma: pip install cma") from exc
    lo, hi = _bounds()
    d = len(lo)
    opts: dict[str, Any] = {"bounds": [0.0, 1.0], "seed": seed, "verbose": -9, "maxfevals": budget}
    if popsize is not None:
        opts["popsize"] = popsize
    es = cma.CMAEvolutionStrategy([0.5] * d, sigma0, opts)
    c = Curve("CMA-ES", seed)
    t0 = time.perf_counter()
    evaluations, best, best_x = 0, float("inf"), np.zeros(d)
    while evaluations < budget:
        u = np.clip(np.asarray(es.ask()), 0.0, 1.0)[: budget - evaluations]
        x = lo + u * (hi - lo)
        f = walking_objective(x, seed=seed, threads=threads)
        if len(u) == es.popsize:
            es.tell(list(u), f.tolist())
        evaluations += len(u)
        i = int(np.argmin(f))
        if f[i] < best:
            best, best_x = float(f[i]), x[i]
        c.evaluations.append(evaluations)
        c.best.append(best)
    c.x = [float(v) for v in best_x]
    c.wall_s = time.perf_counter() - t0
    return c


def compare(budget: int, seeds: Sequence[int], threads: int | None = None) -> list[Curve]:
    """Both optimizers on every seed."""
    out = []
    for s in seeds:
        out.append(run_qea(budget, s, threads=threads))
        out.append(run_cma(budget, s, threads=threads))
    return out


def table(curves: list[Curve], budget: int) -> str:
    """A Markdown table: best fitness after a quarter, half and all of the budget, per method and seed."""
    marks = [budget // 4, budget // 2, budget]
    head = "| method | seed | " + " | ".join(f"best after {m} eval." for m in marks) + " | wall time (s) |"
    lines = [head, "|" + "---|" * (len(marks) + 3)]
    for c in curves:
        cells = " | ".join(f"{c.best_at(m):.0f}" for m in marks)
        lines.append(f"| {c.method} | {c.seed} | {cells} | {c.wall_s:.0f} |")
    for method in dict.fromkeys(c.method for c in curves):
        mine = [c for c in curves if c.method == method]
        cells = " | ".join(f"{np.median([c.best_at(m) for c in mine]):.0f}" for m in marks)
        lines.append(f"| **{method} median** | | {cells} | {np.median([c.wall_s for c in mine]):.0f} |")
    return "\n".join(lines)


def plot(curves: list[Curve], path: Path, title: str) -> Path:
    """Best fitness so far against evaluations: one thin line per seed, the median thick (log scale)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7, 4.2), dpi=120)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    colors = {"QEA": "#2ea043", "CMA-ES": "#4285f4"}
    for method, color in colors.items():
        mine = [c for c in curves if c.method == method]
        if not mine:
            continue
        for c in mine:
            ax.step(c.evaluations, c.best, where="post", color=color, alpha=0.35, lw=1)
        grid = sorted({e for c in mine for e in c.evaluations})
        med = [np.median([c.best_at(e) for c in mine]) for e in grid]
        ax.step(grid, med, where="post", color=color, lw=2.2, label=f"{method} (median of {len(mine)} seeds)")
    ax.set_yscale("log")
    ax.set_xlabel("objective evaluations (15-step episodes)")
    ax.set_ylabel("best fitness so far (eq. 15)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    return path


def study(budget: int, seeds: Sequence[int], threads: int | None, out: Path) -> str:
    """Both optimizers on every seed, written into ``out`` (``qea_vs_cma.json``, ``qea_vs_cma.png``); returns the
    Markdown table and the total wall time, to print."""
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    curves = compare(budget, seeds, threads)
    wall = time.perf_counter() - t0
    (out / "qea_vs_cma.json").write_text(
        json.dumps({"budget": budget, "seeds": seeds, "wall_s": wall, "runs": [asdict(c) for c in curves]})
    )
    title = f"QEA (population 20) vs CMA-ES (popsize 10), {budget} evaluations, seeds {seeds}"
    plot(curves, out / "qea_vs_cma.png", title)
    return f"{table(curves, budget)}\n\ntotal wall time {wall:.0f} s"
