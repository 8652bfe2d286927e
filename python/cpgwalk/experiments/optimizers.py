"""The optimizer study: the paper's QEA, CMA-ES, the GA and random search at equal episode budgets on the robust
fitness, each result re-evaluated on fresh seeds.

Every run minimises eq. (15) (kx 500, ky 100, BP 1e5) of the paper's eight parameters within
:data:`~cpgwalk.optimize.DEFAULT_BOUNDS` with :func:`cpgwalk.optimize`: each candidate is the mean over K
perturbed episodes (``episodes_per_candidate``, the ``trials`` perturbation set by default), on fresh episode
seeds every generation (``seed_schedule="generation"``, so the search cannot fit one set of draws), on the
``fast`` physics with early ends of hopeless episodes. The ``rescore_top`` best candidates are re-scored on
``accurate`` with full episodes, and the result is re-evaluated on ``reevaluate`` fresh episodes (seeds no
search used) on ``accurate``: that re-evaluated fitness is what the optimizers are compared on. Each optimizer
has its own default population (the QEA the paper's 20, CMA-ES 4 + 3 ln 8 = 10, the GA 20, random search 20).

Episode accounting: a budget of B episodes is ``max_evaluations = B // K`` candidates; a generation runs only if
its whole population fits, so a run's search episodes are ``nfev * K <= B`` (a QEA run at B = 1000, K = 4 runs
12 generations of 20: 960 episodes; CMA-ES 25 of 10: 1000). The re-scoring (up to ``rescore_top * K``
episodes) and the re-evaluation (``reevaluate``) come on top, the same for every optimizer.

Seeds: seed index s is run seed ``s * SEED_STRIDE`` for every optimizer and budget, so the runs of seed s share
their episode seeds and perturbation draws (generation g draws seeds ``run seed + g K + 0 .. K - 1``) and their
re-evaluation seeds: they are compared paired by seed. The stride keeps the episode seeds of different seeds
apart. With the same seed, a run at 1,000 episodes is the start of the run at 4,000 (the budget only stops it).

The target is the ``walk`` preset's fitness on the same robust objective (same K, perturbations, physics and
early ends), computed on the seed's generation-0 episode seeds; a run's episodes to target are the first
``nfev * K`` at which its best search fitness so far is at or below it.

The study is checkpointed: each run writes ``runs/<optimizer>-<budget>-s<seed>/checkpoint.json`` after every
generation and ``record.json`` and ``best.json`` when done. Run again with the same configuration, a study skips
the finished runs (``best.json`` present), resumes an unfinished one from its checkpoint (the result equals that
of an uninterrupted run) and refuses a folder whose ``config.json`` has another set-up; the size (optimizers,
budgets, seeds) may change, so a study run at a smaller size is extended by reusing its finished runs.
:func:`report` rewrites ``runs.csv``, ``README.md`` and the figures from the run records alone.

Run: ``cpgwalk experiment optimizers --ray --out docs/results/optimizers`` (the full size: 1,000 episodes x 10
seeds and 4,000 x 5, for each of the four optimizers).
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import provenance
from ..exceptions import InvalidParameterError, _describe
from ..optimize import DEFAULT_NAMES, RESCORE_PHYSICS, SEARCH_PHYSICS, optimize, walking_objective
from ..optimizers import NAMES
from ..parallel import backend
from ..sim import PERTURBATIONS, EpisodeOptions, _params
from . import render
from .common import CONFIG_JSON, Log, check_count, write_csv
from .stats import PairedTest, holm, quartiles, wilcoxon_paired, wilson_interval

NAME = "optimizers"
TITLE = "The QEA, CMA-ES, the GA and random search at equal episode budgets"

#: The folder of the runs inside the study's output folder.
RUNS_DIR = "runs"
#: A run's checkpoint (written after every generation), record and result.
CHECKPOINT_JSON = "checkpoint.json"
RECORD_JSON = "record.json"
BEST_JSON = "best.json"
#: The report's files.
RUNS_CSV = "runs.csv"
README_MD = "README.md"
TIME_TO_TARGET_PNG = "time_to_target.png"
CONVERGENCE_PNG = "convergence.png"
#: Run seed of seed index s: s * SEED_STRIDE, so that the episode seeds of two seeds never meet (a run draws
#: fewer than a million search seeds, and its re-evaluation seeds are run seed + 2**32 + 0 ..).
SEED_STRIDE = 1_000_000
#: Format of record.json.
RECORD_FORMAT = "cpgwalk.optimizer-study-run/1"
#: Where the full-size study's report goes in the repository.
RESULTS_DIR = "docs/results/optimizers"
#: Config fields that do not change any result, so a study may resume with other values.
_FREE_FIELDS = ("out", "threads")
#: Config fields of the study's size: a study may be resumed larger or smaller (runs are keyed by optimizer,
#: budget and seed, and no run depends on the others); its config.json then says the new size.
_SIZE_FIELDS = ("optimizers", "budgets", "seeds")


@dataclass(frozen=True)
class Config:
    """The study's size and set-up.

    Attributes:
        optimizers: The optimizers compared (:data:`cpgwalk.optimizers.NAMES`).
        budgets: Search budgets, in episodes (a candidate costs ``episodes_per_candidate``).
        seeds: Seeds per budget (one entry per budget): seed indices 0 .. n - 1.
        episodes_per_candidate: K, the perturbed episodes a candidate's fitness averages.
        perturbations: The named perturbation set (:data:`cpgwalk.sim.PERTURBATIONS`) of every episode.
        seed_schedule: ``"generation"`` (fresh episode seeds every generation) or ``"run"`` (see
            :func:`cpgwalk.optimize`).
        steps: Episodes end after this many steps (the paper's 15).
        max_time: Episode time limit, s.
        rescore_top: Best distinct candidates re-scored on ``accurate`` with full episodes.
        reevaluate: Fresh episodes the result is re-evaluated on (``accurate``, full episodes), >= 1.
        population: One population size for every optimizer; ``None``: each optimizer's own default.
        threads: Simulation threads (``None``: all cores); results do not depend on it.
        out: Output folder.
    """

    optimizers: tuple[str, ...] = NAMES
    budgets: tuple[int, ...] = (1000, 4000)
    seeds: tuple[int, ...] = (10, 5)
    episodes_per_candidate: int = 4
    perturbations: str = "trials"
    seed_schedule: str = "generation"
    steps: int = 15
    max_time: float = 20.0
    rescore_top: int = 3
    reevaluate: int = 20
    population: int | None = None
    threads: int | None = None
    out: Path = field(default_factory=lambda: Path("runs/experiment-optimizers"))


@dataclass(frozen=True)
class Run:
    """One run of the study: an optimizer, a budget in episodes and a seed index."""

    optimizer: str
    budget: int
    seed: int

    @property
    def key(self) -> str:
        """The run's folder name, e.g. ``qea-1000-s3``."""
        return f"{self.optimizer}-{self.budget}-s{self.seed}"

    @property
    def run_seed(self) -> int:
        """The seed :func:`cpgwalk.optimize` gets."""
        return run_seed(self.seed)


def run_seed(seed: int) -> int:
    """The run seed of seed index ``seed`` (:data:`SEED_STRIDE`)."""
    return seed * SEED_STRIDE


def check(c: Config) -> None:
    """Raises InvalidParameterError naming the first invalid field of ``c``."""
    if not c.optimizers or len(set(c.optimizers)) != len(c.optimizers):
        raise InvalidParameterError(f"optimizers must be distinct names, got {_describe(c.optimizers)}")
    for name in c.optimizers:
        if name not in NAMES:
            raise InvalidParameterError(f"invalid optimizer {_describe(name)} in optimizers: one of {', '.join(NAMES)}")
    check_count("episodes_per_candidate", c.episodes_per_candidate, 1)
    if not c.budgets or len(c.budgets) != len(c.seeds):
        raise InvalidParameterError(
            f"seeds must give one count per budget: budgets {_describe(c.budgets)}, seeds {_describe(c.seeds)}"
        )
    if len(set(c.budgets)) != len(c.budgets):
        raise InvalidParameterError(f"budgets must be distinct, got {_describe(c.budgets)}")
    for b in c.budgets:
        check_count("budgets", b, c.episodes_per_candidate)
    for n in c.seeds:
        check_count("seeds", n, 1)
    if c.perturbations not in PERTURBATIONS:
        raise InvalidParameterError(
            f"invalid perturbations {_describe(c.perturbations)}: one of {', '.join(PERTURBATIONS)}"
        )
    if c.seed_schedule not in ("run", "generation"):
        raise InvalidParameterError(f"invalid seed_schedule {_describe(c.seed_schedule)}: 'run' or 'generation'")
    check_count("steps", c.steps, 1)
    check_count("rescore_top", c.rescore_top, 0)
    check_count("reevaluate", c.reevaluate, 1)
    if c.population is not None:
        check_count("population", c.population, 1)


def runs_of(c: Config) -> list[Run]:
    """Every run, budget by budget, seed by seed (so a stopped study has whole seeds to pair)."""
    return [Run(o, b, s) for b, n in zip(c.budgets, c.seeds, strict=True) for s in range(n) for o in c.optimizers]


def walk_vector() -> np.ndarray:
    """The ``walk`` preset as a search vector over :data:`~cpgwalk.optimize.DEFAULT_NAMES` (WalkParams and
    the search space share units: cm for ax, ay, az, zc)."""
    p = _params("walk")
    return np.array([float(getattr(p, n)) for n in DEFAULT_NAMES])


def _episode_options(c: Config) -> EpisodeOptions:
    return EpisodeOptions(perturbations=c.perturbations)


def target_fitness(c: Config, seed: int, executor: Any = None) -> float:
    """The ``walk`` preset's fitness on the search's objective of seed index ``seed``: the same K,
    perturbations, physics (``fast``) and early ends, on generation 0's episode seeds."""
    f = walking_objective(
        walk_vector()[None, :],
        episodes_per_candidate=c.episodes_per_candidate,
        steps=c.steps,
        max_time=c.max_time,
        seed=run_seed(seed),
        threads=c.threads,
        options=_episode_options(c),
        executor=executor,
    )
    return float(f[0])


def optimize_kwargs(c: Config, run: Run) -> dict[str, Any]:
    """The :func:`cpgwalk.optimize` arguments of ``run`` (without checkpoint, progress and executor): the budget
    as ``max_evaluations`` candidates, ``generations`` large enough never to bind."""
    candidates = run.budget // c.episodes_per_candidate
    return {
        "optimizer": run.optimizer,
        "population": c.population,
        "max_evaluations": candidates,
        "generations": candidates + 1,
        "seed": run.run_seed,
        "episodes_per_candidate": c.episodes_per_candidate,
        "steps": c.steps,
        "max_time": c.max_time,
        "options": _episode_options(c),
        "seed_schedule": c.seed_schedule,
        "rescore_top": c.rescore_top,
        "reevaluate": c.reevaluate,
        "threads": c.threads,
    }


# --- the study ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class StudyResult:
    """What :func:`run` did: the runs finished now, those skipped as finished before, whether it was stopped
    (Ctrl-C: rerun to resume), and the report (``None`` when stopped)."""

    out: Path
    finished: list[str]
    skipped: list[str]
    stopped: bool
    report: Report | None


def _config_dict(c: Config) -> dict[str, Any]:
    return json.loads(json.dumps(asdict(c), default=str))  # type: ignore[no-any-return]


def check_config(out: Path, c: Config) -> None:
    """Writes ``out/config.json``, or, if the folder holds a study already, checks that its set-up is that of
    ``c`` (``out`` and ``threads`` aside: they change no result) and writes the size of ``c`` (optimizers,
    budgets, seeds: the finished runs of the old size are kept and reused).

    Raises:
        InvalidParameterError: the folder's study has another configuration (naming the fields).
    """
    path = out / CONFIG_JSON
    new = _config_dict(c)
    if path.exists():
        old = json.loads(path.read_text(encoding="utf-8"))
        free = (*_FREE_FIELDS, *_SIZE_FIELDS)
        differ = [k for k in sorted(set(old) | set(new)) if k not in free and old.get(k) != new.get(k)]
        if differ:
            what = "; ".join(f"{k} = {old.get(k)!r} there, {new.get(k)!r} here" for k in differ)
            raise InvalidParameterError(
                f"{out} holds a study of another set-up ({what}): give the same settings to resume it (the "
                "optimizers, budgets and seeds may change), or another --out"
            )
        if all(old.get(k) == new.get(k) for k in _SIZE_FIELDS):
            return
    out.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(new, indent=2) + "\n", encoding="utf-8")


#: What :func:`run` calls to optimize (a seam for tests that stop or count runs).
_optimize: Callable[..., Any] = optimize


def run(
    config: Config | None = None,
    *,
    log: Log | None = None,
    executor: Any = None,
    on_generation: Callable[[Run, Any], Any] | None = None,
) -> StudyResult:
    """Runs the study's unfinished runs into ``config.out`` (resuming any from its checkpoint), then writes the
    report.

    ``executor``: where the episodes run (:mod:`cpgwalk.parallel`; one evaluator serves every run; results do
    not depend on it). ``on_generation(run, record)`` is called after every generation; an exception it raises
    stops the study (the run's checkpoint is written) and propagates. Ctrl-C between generations stops it
    cleanly: the result has ``stopped`` and no report; the same call resumes it.

    Raises:
        InvalidParameterError: an invalid config, or ``out`` holding a study of another configuration.
    """
    started = time.time()
    c = config or Config()
    check(c)
    out = Path(c.out)
    check_config(out, c)
    finished: list[str] = []
    skipped: list[str] = []
    targets: dict[int, float] = {}
    todo = runs_of(c)
    with backend(executor) as evaluator:
        for i, r in enumerate(todo):
            folder = out / RUNS_DIR / r.key
            if (folder / BEST_JSON).exists():
                skipped.append(r.key)
                continue
            if r.seed not in targets:
                targets[r.seed] = target_fitness(c, r.seed, evaluator)
            if not _run_one(c, r, folder, targets[r.seed], evaluator, on_generation):
                if log is not None:
                    log(f"{r.key}: stopped; run the same command again to resume it from {folder / CHECKPOINT_JSON}")
                return StudyResult(out, finished, skipped, True, None)
            finished.append(r.key)
            if log is not None:
                best = json.loads((folder / BEST_JSON).read_text(encoding="utf-8"))
                rec = json.loads((folder / RECORD_JSON).read_text(encoding="utf-8"))
                log(
                    f"[{i + 1}/{len(todo)}] {r.key}: re-evaluated fitness {best['reevaluation']['fun']:.0f} "
                    f"(search {best['fun']:.0f}) after {best['nfev']} candidates, {rec['wall_s']:.0f} s"
                )
    if skipped and log is not None:
        log(f"skipped {len(skipped)} runs finished before")
    study = report(out)
    # Runs finished in earlier sessions keep the commit they ran at in their record.json ("code").
    provenance.write(out, c, started=started, extra={"runs_finished_now": finished, "runs_from_before": skipped})
    return StudyResult(out, finished, skipped, False, study)


def _run_one(
    c: Config,
    r: Run,
    folder: Path,
    target: float,
    evaluator: Any,
    on_generation: Callable[[Run, Any], Any] | None,
) -> bool:
    """One run into ``folder``, resumed from its checkpoint if there is one; False if it was stopped."""
    folder.mkdir(parents=True, exist_ok=True)
    checkpoint = folder / CHECKPOINT_JSON
    last = [time.perf_counter()]

    def progress(record: Any) -> None:
        last[0] = time.perf_counter()
        if on_generation is not None:
            on_generation(r, record)

    result = _optimize(
        **optimize_kwargs(c, r),
        checkpoint=checkpoint,
        resume=checkpoint if checkpoint.exists() else None,
        progress=progress,
        executor=evaluator,
    )
    if result.stop_reason == "stopped":
        return False
    h = result.history
    # The history's wall times run on across resumed sessions; the re-scoring and re-evaluation come after.
    wall = float(h.wall_time_s[-1]) + (time.perf_counter() - last[0])
    record = {
        "format": RECORD_FORMAT,
        "optimizer": r.optimizer,
        "budget_episodes": r.budget,
        "seed": r.seed,
        "run_seed": r.run_seed,
        "episodes_per_candidate": c.episodes_per_candidate,
        "target": target,
        "wall_s": wall,
        "code": provenance.code_state(),
        "history": {k: np.asarray(getattr(h, k)).tolist() for k in ("best", "mean", "worst", "nfev")},
    }
    (folder / RECORD_JSON).write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
    result.save(folder / BEST_JSON)  # last: its presence marks the run finished
    return True


# --- the report --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RunRecord:
    """A finished run as the report reads it from ``best.json`` and ``record.json``."""

    optimizer: str
    budget: int
    seed: int
    episodes_per_candidate: int
    search_fun: float
    reevaluation_fun: float
    falls: int
    reevaluation_episodes: int
    mean_speed: float
    perr_sum: float
    steps: float
    nfev: int
    target: float
    wall_s: float
    best: tuple[float, ...]
    episodes: tuple[int, ...]

    @property
    def episodes_to_target(self) -> int | None:
        """The first search episode count at which the best fitness so far is at or below the target."""
        return next((e for e, b in zip(self.episodes, self.best, strict=True) if b <= self.target), None)

    def best_at(self, episodes: int) -> float:
        """The best search fitness after ``episodes`` search episodes (NaN before the first generation ends)."""
        seen = [b for e, b in zip(self.episodes, self.best, strict=True) if e <= episodes]
        return seen[-1] if seen else math.nan


def load_runs(out: Path, keys: Sequence[str] | None = None) -> list[RunRecord]:
    """The finished runs of the study in ``out`` (``runs/*/best.json`` and its ``record.json``); only those
    named in ``keys`` (:attr:`Run.key`) if given."""
    records = []
    for best_path in sorted((Path(out) / RUNS_DIR).glob(f"*/{BEST_JSON}")):
        if keys is not None and best_path.parent.name not in keys:
            continue
        best = json.loads(best_path.read_text(encoding="utf-8"))
        rec = json.loads((best_path.parent / RECORD_JSON).read_text(encoding="utf-8"))
        ree = best["reevaluation"]
        n = len(ree["episodes"])
        k = int(rec["episodes_per_candidate"])
        h = rec["history"]
        records.append(
            RunRecord(
                optimizer=rec["optimizer"],
                budget=int(rec["budget_episodes"]),
                seed=int(rec["seed"]),
                episodes_per_candidate=k,
                search_fun=float(best["fun"]),
                reevaluation_fun=float(ree["fun"]),
                falls=round(float(ree["fall_rate"]) * n),
                reevaluation_episodes=n,
                mean_speed=float(ree["metrics"]["mean_speed"]),
                perr_sum=float(ree["metrics"]["perr_sum"]),
                steps=float(ree["metrics"]["steps"]),
                nfev=int(best["nfev"]),
                target=float(rec["target"]),
                wall_s=float(rec["wall_s"]),
                best=tuple(float(b) for b in h["best"]),
                episodes=tuple(int(e) * k for e in h["nfev"]),
            )
        )
    return records


def run_rows(records: Sequence[RunRecord]) -> list[dict[str, Any]]:
    """The rows of ``runs.csv``: one per run."""
    return [
        {
            "optimizer": r.optimizer,
            "budget": r.budget,
            "seed": r.seed,
            "search_fun": r.search_fun,
            "reevaluation_fun": r.reevaluation_fun,
            "fall_rate": r.falls / r.reevaluation_episodes,
            "falls": r.falls,
            "reevaluation_episodes": r.reevaluation_episodes,
            "mean_speed_m_s": r.mean_speed,
            "perr_sum_m": r.perr_sum,
            "steps": r.steps,
            "target": r.target,
            "episodes_to_target": "" if r.episodes_to_target is None else r.episodes_to_target,
            "nfev": r.nfev,
            "search_episodes": r.nfev * r.episodes_per_candidate,
            "wall_s": r.wall_s,
        }
        for r in records
    ]


@dataclass(frozen=True)
class Summary:
    """One optimizer at one budget: the numbers of the README's table."""

    optimizer: str
    budget: int
    runs: int
    fitness: tuple[float, float, float]
    falls: int
    episodes: int
    fall_interval: tuple[float, float]
    median_speed: float
    median_perr_sum: float
    reached: int
    median_episodes_to_target: float
    median_wall_s: float


def summarize(records: Sequence[RunRecord], optimizer: str, budget: int) -> Summary:
    """The table row of ``optimizer`` at ``budget``: quartiles of the re-evaluated fitness, the pooled fall
    rate with its Wilson 95 % interval, medians of speed and lateral error, and the runs reaching the target."""
    mine = [r for r in records if r.optimizer == optimizer and r.budget == budget]
    falls = sum(r.falls for r in mine)
    episodes = sum(r.reevaluation_episodes for r in mine)
    reached = [r.episodes_to_target for r in mine if r.episodes_to_target is not None]
    return Summary(
        optimizer,
        budget,
        len(mine),
        quartiles([r.reevaluation_fun for r in mine]),
        falls,
        episodes,
        wilson_interval(falls, episodes),
        float(np.median([r.mean_speed for r in mine])) if mine else math.nan,
        float(np.median([r.perr_sum for r in mine])) if mine else math.nan,
        len(reached),
        float(np.median(reached)) if reached else math.nan,
        float(np.median([r.wall_s for r in mine])) if mine else math.nan,
    )


@dataclass(frozen=True)
class Comparison:
    """Two optimizers at one budget, paired by seed: Wilcoxon's test of the re-evaluated fitness a - b and its
    Holm-adjusted p value over the budget's pairs."""

    budget: int
    a: str
    b: str
    test: PairedTest
    p_holm: float


def compare(records: Sequence[RunRecord], optimizers: Sequence[str], budget: int) -> list[Comparison]:
    """Every pair of ``optimizers`` at ``budget`` on the seeds both finished, Holm-corrected over the pairs."""
    fun = {(r.optimizer, r.seed): r.reevaluation_fun for r in records if r.budget == budget}
    pairs = [(a, b) for i, a in enumerate(optimizers) for b in optimizers[i + 1 :]]
    tests = []
    for a, b in pairs:
        seeds = sorted(s for (o, s) in fun if o == a and (b, s) in fun)
        tests.append(wilcoxon_paired([fun[a, s] for s in seeds], [fun[b, s] for s in seeds]))
    adjusted = holm([t.p for t in tests])
    return [Comparison(budget, a, b, t, p) for (a, b), t, p in zip(pairs, tests, adjusted, strict=True)]


@dataclass(frozen=True)
class Report:
    """The report's files by role and the README's markdown."""

    files: Mapping[str, Path]
    text: str


def _num(x: float, fmt: str = ".0f") -> str:
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, fmt)


def _p(p: float) -> str:
    return "n/a" if math.isnan(p) else f"{p:.3g}"


def command(c: Config | Mapping[str, Any], out: str | Path) -> str:
    """The ``cpgwalk experiment optimizers`` command of the study ``c`` (flags where it differs from the
    defaults) into ``out``."""
    d = c if isinstance(c, Mapping) else _config_dict(c)
    dflt = _config_dict(Config())
    flags = {
        "optimizers": "--optimizers",
        "budgets": "--budgets",
        "seeds": "--seeds",
        "episodes_per_candidate": "--episodes-per-candidate",
        "perturbations": "--perturbations",
        "seed_schedule": "--seed-schedule",
        "steps": "--steps",
        "max_time": "--max-time",
        "rescore_top": "--rescore-top",
        "reevaluate": "--reevaluate",
        "population": "--population",
    }
    parts = ["cpgwalk experiment optimizers"]
    for key, flag in flags.items():
        v = d.get(key)
        if v != dflt[key] and v is not None:
            parts.append(f"{flag} {' '.join(_flag_value(x) for x in v) if isinstance(v, list) else _flag_value(v)}")
    return " ".join(parts) + f" --ray --out {out}"


def _flag_value(v: Any) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def report(out: Path) -> Report:
    """Writes ``runs.csv``, ``README.md``, ``time_to_target.png`` and ``convergence.png`` from the run records
    in ``out`` (its ``config.json`` and ``runs/*/best.json``, ``record.json``) alone."""
    out = Path(out)
    config = json.loads((out / CONFIG_JSON).read_text(encoding="utf-8"))
    size = Config(
        optimizers=tuple(config["optimizers"]), budgets=tuple(config["budgets"]), seeds=tuple(config["seeds"])
    )
    keys = [r.key for r in runs_of(size)]
    records = load_runs(out, keys)
    optimizers = [o for o in config["optimizers"] if any(r.optimizer == o for r in records)]
    budgets = [b for b in config["budgets"] if any(r.budget == b for r in records)]
    expected = len(keys)
    files = {
        "runs": write_csv(out / RUNS_CSV, run_rows(records)),
        "time_to_target": time_to_target_figure(out / TIME_TO_TARGET_PNG, records, optimizers, budgets),
        "convergence": convergence_figure(out / CONVERGENCE_PNG, records, optimizers, budgets),
    }
    text = readme_text(config, records, optimizers, budgets, expected, out)
    readme = out / README_MD
    readme.write_text(text, encoding="utf-8")
    files["readme"] = readme
    files["config"] = out / CONFIG_JSON
    return Report(files, text)


def readme_text(
    config: Mapping[str, Any],
    records: Sequence[RunRecord],
    optimizers: Sequence[str],
    budgets: Sequence[int],
    expected: int,
    out: Path,
) -> str:
    """The README's markdown (see :func:`report`)."""
    k = int(config["episodes_per_candidate"])
    lines = [f"# {TITLE}", ""]
    lines += [
        "Which optimizer to use on the robust walking fitness? At equal search budgets in episodes, each "
        "optimizer's result is re-evaluated on fresh episodes and compared paired by seed. Written by "
        f"`cpgwalk experiment optimizers` from the run records in `{RUNS_DIR}/` alone.",
        "",
        f"Finished runs: {len(records)} of {expected}"
        + ("" if len(records) == expected else " (the study is not complete: the tables cover the finished runs)")
        + ".",
        "",
        "## Set-up",
        "",
        f"- Objective: eq. (15) (kx 500, ky 100, BP 1e5) over {', '.join(DEFAULT_NAMES)} within the default "
        "bounds (cm for ax, ay, az, zc); every other field from the `walk` preset.",
        f"- Robust fitness: the mean over K = {k} episodes per candidate with the `{config['perturbations']}` "
        f"perturbations, {config['steps']} steps, time limit {config['max_time']:g} s, on the `{SEARCH_PHYSICS}` "
        f"physics with early ends of hopeless episodes; seed schedule `{config['seed_schedule']}`"
        + (
            " (fresh episode seeds every generation, shared by its candidates)."
            if config["seed_schedule"] == "generation"
            else "."
        ),
        f"- The {config['rescore_top']} best distinct candidates re-scored on `{RESCORE_PHYSICS}` with full "
        f"episodes; the result re-evaluated on {config['reevaluate']} fresh episodes on `{RESCORE_PHYSICS}` "
        "(seeds no search used), the numbers below.",
        "- Candidates per generation (each optimizer's default unless --population): "
        + ", ".join(f"{o} {_population(records, o)}" for o in optimizers)
        + ".",
        f"- Seeds: seed index s is run seed s x {SEED_STRIDE:,} for every optimizer and budget, so the runs of "
        "one seed meet the same episode draws and re-evaluation episodes: tests are paired by seed. The run at "
        "the smaller budget is the start of the run at the larger one with the same seed.",
        f"- Episode accounting: a budget of B episodes is B // {k} candidates (`max_evaluations`); a generation "
        f"runs only if it fits, so a run's search simulates nfev x {k} <= B episodes (`search_episodes` in "
        f"`{RUNS_CSV}`). On top, equal for every optimizer: up to {config['rescore_top']} x {k} re-scoring and "
        f"{config['reevaluate']} re-evaluation episodes per run, and {k} target episodes per seed.",
        f"- Target: the `walk` preset's fitness on the same robust objective (K = {k}, the same perturbations, "
        f"physics and early ends), on each seed's generation-0 episode seeds (median over seeds "
        f"{_num(float(np.median([r.target for r in records])) if records else math.nan)}). With the "
        "`generation` schedule, later generations score their candidates on other draws, so reaching the target "
        "means a candidate scored at or below the `walk` preset's generation-0 score on its own generation's "
        "draws: easier draws can help, harder ones delay it. Episodes to target: the first nfev x K at which "
        "the best search fitness so far is at or below the target.",
        "",
    ]
    for b in budgets:
        rows = []
        for o in optimizers:
            s = summarize(records, o, b)
            if s.runs == 0:  # a study stopped before this optimizer's first run at this budget
                rows.append([o, "0", *("-" for _ in range(7))])
                continue
            q1, q2, q3 = s.fitness
            lo, hi = s.fall_interval
            rows.append(
                [
                    o,
                    str(s.runs),
                    f"{_num(q2)} [{_num(q1)}, {_num(q3)}]",
                    f"{s.falls}/{s.episodes} = {_num(s.falls / s.episodes, '.3f')} "
                    f"[{_num(lo, '.3f')}, {_num(hi, '.3f')}]",
                    _num(s.median_speed, ".4f"),
                    _num(s.median_perr_sum, ".3f"),
                    f"{s.reached}/{s.runs}",
                    _num(s.median_episodes_to_target),
                    _num(s.median_wall_s),
                ]
            )
        lines += [
            f"## Budget {b} episodes",
            "",
            render.markdown_table(
                [
                    "optimizer",
                    "runs",
                    "re-evaluated fitness, median [IQR]",
                    "falls / episodes [Wilson 95 %]",
                    "speed (m/s), median",
                    "lateral error sum (m), median",
                    "reached target",
                    "episodes to target, median of those reaching it",
                    "wall time per run (s), median",
                ],
                rows,
            ),
            "",
            "Paired by seed, on the re-evaluated fitness (lower is better): Wilcoxon signed-rank test "
            "(two-sided), median of the differences a - b, Holm's correction over the pairs of this budget.",
            "",
            render.markdown_table(
                ["a", "b", "pairs", "median difference a - b", "p", "p (Holm)"],
                [
                    [cmp.a, cmp.b, str(cmp.test.n), _num(cmp.test.median_difference), _p(cmp.test.p), _p(cmp.p_holm)]
                    for cmp in compare(records, optimizers, b)
                ],
            ),
            "",
        ]
        pairs = min((sum(1 for r in records if r.budget == b and r.optimizer == o) for o in optimizers), default=0)
        if 0 < pairs <= 5:
            lines += [
                f"With {pairs} pairs the smallest two-sided signed-rank p is 2 / 2^{pairs} = {2 / 2**pairs:.4g}: "
                "this budget's tests cannot reach p < 0.05 whatever the data.",
                "",
            ]
    total = sum(r.wall_s for r in records)
    lines += [
        f"![Share of runs at or below the target against search episodes]({TIME_TO_TARGET_PNG})",
        "",
        f"![Median best search fitness so far against search episodes, IQR bands]({CONVERGENCE_PNG})",
        "",
        "## Wall time and commands",
        "",
        f"Wall time of the runs: {total:.0f} s ({total / 3600:.2f} h) summed over the finished runs and every "
        "session they ran in (a run's generations, re-scoring and re-evaluation; the target episodes and the "
        "work an interruption discarded are not counted).",
        "",
        "This study:",
        "",
        "```bash",
        command(config, out),
        "```",
        "",
        "The full size (1,000 episodes x 10 seeds and 4,000 x 5, each optimizer):",
        "",
        "```bash",
        command(Config(), RESULTS_DIR),
        "```",
        "",
        "Stopped at any point (Ctrl-C), the same command resumes it; `--report` rewrites this page from the records.",
        "",
        "## Files",
        "",
        f"- `{RUNS_CSV}`: one row per run (search and re-evaluated fitness, fall rate, speed, lateral error, "
        "episodes to target, nfev, wall time).",
        f"- `{TIME_TO_TARGET_PNG}`: share of runs at or below the target against search episodes.",
        f"- `{CONVERGENCE_PNG}`: median best search fitness so far against search episodes, IQR bands.",
        f"- `{RUNS_DIR}/<optimizer>-<budget>-s<seed>/`: `{BEST_JSON}` (the result; `cpgwalk walk --params` "
        f"replays it), `{RECORD_JSON}` (history, target, wall time), `{CHECKPOINT_JSON}`.",
        f"- `{CONFIG_JSON}`: the configuration.",
        "",
    ]
    return "\n".join(lines)


def _population(records: Sequence[RunRecord], optimizer: str) -> str:
    firsts = sorted({r.episodes[0] // r.episodes_per_candidate for r in records if r.optimizer == optimizer})
    return "/".join(str(f) for f in firsts)


def _figure(budgets: Sequence[int]) -> tuple[Any, list[Any]]:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    n = max(len(budgets), 1)
    fig = Figure(figsize=(5.2 * n, 4.0), layout="constrained")
    FigureCanvasAgg(fig)
    return fig, [fig.add_subplot(1, n, i + 1) for i in range(n)]


def time_to_target_figure(
    path: Path, records: Sequence[RunRecord], optimizers: Sequence[str], budgets: Sequence[int]
) -> Path:
    """Share of runs at or below the target against search episodes, one line per optimizer, per budget."""
    fig, axes = _figure(budgets)
    for ax, b in zip(axes, budgets, strict=False):
        for i, o in enumerate(optimizers):
            mine = [r for r in records if r.budget == b and r.optimizer == o]
            if not mine:
                continue
            hits = sorted(e for r in mine if (e := r.episodes_to_target) is not None)
            x = [0, *hits, b]
            y = [0.0, *((j + 1) / len(mine) for j in range(len(hits))), len(hits) / len(mine)]
            ax.step(x, y, where="post", color=render.COLOURS[i % len(render.COLOURS)], label=f"{o} ({len(mine)} runs)")
        ax.set_xlim(0, b)
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel("search episodes")
        ax.set_ylabel("share of runs at or below the walk preset's fitness")
        ax.set_title(f"budget {b} episodes", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.savefig(path, dpi=110)
    return path


def convergence_figure(
    path: Path, records: Sequence[RunRecord], optimizers: Sequence[str], budgets: Sequence[int]
) -> Path:
    """Median best search fitness so far against search episodes, with the IQR band, per optimizer and budget
    (log scale; the dashed line is the median target)."""
    fig, axes = _figure(budgets)
    for ax, b in zip(axes, budgets, strict=False):
        grid = sorted({e for r in records if r.budget == b for e in r.episodes})
        for i, o in enumerate(optimizers):
            mine = [r for r in records if r.budget == b and r.optimizer == o]
            if not mine or not grid:
                continue
            values = np.array([[r.best_at(e) for e in grid] for r in mine])
            keep = ~np.all(np.isnan(values), axis=0)
            x = np.array(grid)[keep]
            q1, q2, q3 = (np.nanpercentile(values[:, keep], q, axis=0) for q in (25.0, 50.0, 75.0))
            colour = render.COLOURS[i % len(render.COLOURS)]
            ax.step(x, q2, where="post", color=colour, label=f"{o} ({len(mine)} runs)")
            ax.fill_between(x, q1, q3, step="post", color=colour, alpha=0.2)
        targets = [r.target for r in records if r.budget == b]
        if targets:
            ax.axhline(float(np.median(targets)), color="k", ls="--", lw=1, label="walk preset (median target)")
        ax.set_yscale("log")
        ax.set_xlim(0, b)
        ax.set_xlabel("search episodes")
        ax.set_ylabel("best search fitness so far, eq. (15)")
        ax.set_title(f"budget {b} episodes", fontsize=10)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.savefig(path, dpi=110)
    return path
