"""Every driver feature for every optimizer: the optimizers of :mod:`cpgwalk.optimizers` (and a third-party one,
Optuna's CMA-ES) run through :func:`cpgwalk.optimize` exactly as the QEA does: results bit-identical across
thread counts and processes, checkpoint and resume to the uninterrupted result, Ctrl-C, re-scoring and
re-evaluation, the robust fitness, the same ``best.json`` and ``history.csv``; and bad input refused by name
before any episode runs. Episodes are short (3 steps) to keep the file in CI time."""

from __future__ import annotations

import csv
import json
import os
import signal
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import cpgwalk
from cpgwalk import EpisodeOptions, optimize
from cpgwalk.cli import main
from cpgwalk.exceptions import InvalidParameterError, ParameterTypeError

from .optuna_adapter import OptunaCmaEs

#: The Python optimizers by name (the QEA's own tests are tests/test_optimize.py and tests/test_parallel.py).
PYTHON_OPTIMIZERS = ("cmaes", "ga", "random")
#: A short robust optimization: 3-step episodes, K = 2 perturbed episodes per candidate on fresh seeds per
#: generation, populations of 4, re-scoring and re-evaluation on.
RUN: dict[str, Any] = {
    "population": 4,
    "generations": 3,
    "steps": 3,
    "max_time": 3.0,
    "episodes_per_candidate": 2,
    "seed_schedule": "generation",
    "options": EpisodeOptions(perturbations="trials"),
    "rescore_top": 2,
    "reevaluate": 2,
    "seed": 5,
}


def same_result(a: cpgwalk.OptimizeResult, b: cpgwalk.OptimizeResult) -> None:
    """Bit-identical results: vector, fitness, history (but wall times), re-scoring, re-evaluation."""
    assert np.array_equal(a.x, b.x)
    assert a.fun == b.fun
    assert (a.nit, a.nfev, a.stop_reason) == (b.nit, b.nfev, b.stop_reason)
    for c in ("generation", "best", "mean", "worst", "nfev"):
        assert np.array_equal(getattr(a.history, c), getattr(b.history, c)), c
    assert [(r.search_fun, r.fun) for r in a.rescored] == [(r.search_fun, r.fun) for r in b.rescored]
    assert a.reevaluation_fun == b.reevaluation_fun


@pytest.fixture(scope="module", params=PYTHON_OPTIMIZERS)
def on_threads(request: pytest.FixtureRequest) -> tuple[str, cpgwalk.OptimizeResult]:
    name = request.param
    return name, optimize(optimizer=name, threads=2, **RUN)


def test_threads_and_processes_give_the_same_result(on_threads: tuple[str, cpgwalk.OptimizeResult]) -> None:
    name, two = on_threads
    same_result(two, optimize(optimizer=name, threads=1, **RUN))
    with ProcessPoolExecutor(2) as pool:
        same_result(two, optimize(optimizer=name, executor=pool, **RUN))
    assert two.settings["optimizer"] == name
    assert two.nfev == 12 and two.nit == 3 and two.stop_reason == "generations"


class Halt(Exception):
    pass


def test_checkpoint_and_resume_give_the_uninterrupted_result(
    on_threads: tuple[str, cpgwalk.OptimizeResult], tmp_path: Path
) -> None:
    name, full = on_threads
    ck = tmp_path / "checkpoint.json"

    def stop_after_two(record: cpgwalk.GenerationRecord) -> None:
        if record.generation == 1:
            raise Halt

    with pytest.raises(Halt):
        optimize(optimizer=name, checkpoint=ck, progress=stop_after_two, **RUN)
    saved = json.loads(ck.read_text())
    assert saved["run"]["generation"] == 2 and saved["optimizer"]["name"] == name
    same_result(full, optimize(optimizer=name, resume=ck, **RUN))
    # The run extended from the checkpoint of the finished one continues the same search.
    optimize(optimizer=name, checkpoint=ck, **RUN)
    longer = optimize(optimizer=name, resume=ck, **RUN | {"generations": 4})
    assert longer.nit == 4 and np.array_equal(longer.history.best[:3], full.history.best)
    same_result(longer, optimize(optimizer=name, threads=2, **RUN | {"generations": 4}))


@pytest.fixture
def python_ctrl_c() -> Iterator[None]:
    """Python's own Ctrl-C handler (a runner started in the background inherits SIGINT ignored)."""
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, old)


@pytest.mark.skipif(os.name != "posix", reason="SIGINT delivery")
@pytest.mark.parametrize("name", PYTHON_OPTIMIZERS)
def test_ctrl_c_stops_cleanly_with_the_best_so_far(name: str, python_ctrl_c: None) -> None:
    def interrupt_after_generation_1(record: cpgwalk.GenerationRecord) -> None:
        if record.generation == 1:
            os.kill(os.getpid(), signal.SIGINT)

    r = optimize(optimizer=name, progress=interrupt_after_generation_1, **RUN | {"generations": 30})
    assert r.stop_reason == "stopped" and r.nit == 2
    assert r.rescored[0].search_fun == r.history.best[-1]


class InterruptedOptimizer:
    """Random search whose ``ask`` is interrupted (Ctrl-C) in generation 2: the stop happens inside the
    optimizer's own Python code, not between generations."""

    name = "interrupted"

    def setup(self, bounds: np.ndarray, seed: int) -> None:
        self.bounds, self.rng, self.asks = bounds, np.random.default_rng(seed), 0

    def ask(self) -> np.ndarray:
        self.asks += 1
        if self.asks == 3:
            raise KeyboardInterrupt
        lo, hi = self.bounds[:, 0], self.bounds[:, 1]
        return lo + self.rng.random((3, len(lo))) * (hi - lo)

    def tell(self, x: np.ndarray, fitness: np.ndarray) -> None:
        pass


def test_ctrl_c_inside_the_optimizer_stops_cleanly() -> None:
    r = optimize(optimizer=InterruptedOptimizer(), **{k: v for k, v in RUN.items() if k != "population"})
    assert r.stop_reason == "stopped" and r.nit == 2 and r.nfev == 6


def test_rescoring_reevaluation_and_the_records_are_the_qeas(
    on_threads: tuple[str, cpgwalk.OptimizeResult], tmp_path: Path
) -> None:
    name, r = on_threads
    qea = optimize(**RUN)
    # The re-scored candidates: distinct, best search fitness first, the first the search's best.
    search = [c.search_fun for c in r.rescored]
    assert len(r.rescored) == 2 and search == sorted(search) and search[0] == r.history.best[-1]
    assert len({tuple(c.x) for c in r.rescored}) == 2
    assert r.rescore_fun == min(c.fun for c in r.rescored)
    # Re-evaluated on fresh seeds with the search's perturbations.
    assert r.reevaluation_fun is not None and len(r.reevaluation_episodes) == 2
    assert [e.seed for e in r.reevaluation_episodes] == [e.seed for e in qea.reevaluation_episodes]
    assert not {e.seed for e in r.reevaluation_episodes} & set(r.settings["episode_seeds"])
    # best.json has the QEA's keys; the optimizer is recorded with its settings.
    mine, theirs = r.to_dict(), qea.to_dict()
    assert mine.keys() == theirs.keys() and mine["settings"].keys() == theirs["settings"].keys()
    assert mine["settings"]["optimizer"] == name and theirs["settings"]["optimizer"] == "qea"
    assert isinstance(mine["settings"]["optimizer_settings"], dict)
    assert r.resolution.tolist() == [0.0] * 8  # continuous: no encoding floor
    assert json.loads(Path(r.save(tmp_path / "best.json")).read_text()) == mine


@pytest.mark.parametrize("name", PYTHON_OPTIMIZERS)
def test_the_command_writes_the_same_files(name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    args = ["optimize", "--generations", "2", "--population", "4", "--steps", "3", "--max-time", "3", "--quiet"]
    assert main([*args, "--optimizer", name, "--out", str(tmp_path / name)]) == 0
    assert main([*args, "--out", str(tmp_path / "qea")]) == 0
    capsys.readouterr()
    for f in ("best.json", "history.csv", "fitness.png", "checkpoint.json"):
        assert (tmp_path / name / f).is_file(), f
    with (tmp_path / name / "history.csv").open() as a, (tmp_path / "qea" / "history.csv").open() as b:
        assert next(csv.reader(a)) == next(csv.reader(b))
    best = json.loads((tmp_path / name / "best.json").read_text())
    assert best["settings"]["optimizer"] == name and best["nfev"] == 8


def test_a_third_party_optimizer_runs_through_the_seam(tmp_path: Path) -> None:
    run = {k: v for k, v in RUN.items() if k != "population"}
    a = optimize(optimizer=OptunaCmaEs(), checkpoint=tmp_path / "ck.json", **run)
    b = optimize(optimizer=OptunaCmaEs(), **run)
    same_result(a, b)  # seeded: the same search
    assert a.settings["optimizer"] == "optuna-cmaes"
    assert a.nfev == 3 * 10  # three generations of Optuna's CMA-ES population, 4 + floor(3 ln 8)
    assert a.rescore_fun is not None and np.isfinite(a.fun)


class NoTell:
    def ask(self) -> np.ndarray:
        return np.zeros((1, 8))


class Outside:
    name = "outside"

    def ask(self) -> np.ndarray:
        return np.full((2, 8), 1e3)

    def tell(self, x: np.ndarray, fitness: np.ndarray) -> None:
        pass


class NoEpisodes(ThreadPoolExecutor):
    """An executor that fails the test if the run simulates anything."""

    def submit(self, *args: Any, **kwargs: Any) -> Any:
        pytest.fail("an episode ran before the bad input was refused")


def test_bad_input_is_refused_by_name_before_any_episode(tmp_path: Path) -> None:
    with NoEpisodes(1) as none:
        short = {"generations": 2, "steps": 3, "max_time": 3.0, "executor": none}
        with pytest.raises(InvalidParameterError, match=r"`optimizer` = 'cma' \(str\): one of qea, cmaes, ga"):
            optimize(optimizer="cma", **short)
        with pytest.raises(ParameterTypeError, match=r"optimizer: .*NoTell.*no callable tell"):
            optimize(optimizer=NoTell(), **short)
        with pytest.raises(InvalidParameterError, match=r"`bits` = 8: an option of the QEA, not .*cmaes"):
            optimize(optimizer="cmaes", bits=8, **short)
        with pytest.raises(InvalidParameterError, match=r"`qea_options` = .*delta.*not of the optimizer \"ga\""):
            optimize(optimizer="ga", qea_options={"delta": 0.1}, **short)
        with pytest.raises(InvalidParameterError, match=r"`optimizer_options` = .*not for the QEA"):
            optimize(optimizer_options={"sigma0": 0.2}, **short)
        with pytest.raises(ParameterTypeError, match=r"unknown option 'bits' \(str\) for optimizer 'cmaes'"):
            optimize(optimizer="cmaes", optimizer_options={"bits": 8}, **short)
        with pytest.raises(InvalidParameterError, match=r"`population` = 4 .*only for an optimizer given by name"):
            optimize(optimizer=Outside(), population=4, **short)
    # A candidate outside the space is refused naming the optimizer (after the ask, before its episodes).
    with NoEpisodes(1) as none, pytest.raises(InvalidParameterError, match=r"`optimizer` = outside.*outside the"):
        optimize(optimizer=Outside(), generations=2, steps=3, max_time=3.0, executor=none)
    # A checkpoint written by another optimizer, or by the same one with other settings.
    ck = tmp_path / "qea.json"
    optimize(generations=1, population=4, steps=3, max_time=3.0, checkpoint=ck)
    with NoEpisodes(1) as none:
        short = {"generations": 2, "steps": 3, "max_time": 3.0, "executor": none, "resume": ck}
        with pytest.raises(InvalidParameterError, match=r"different optimizer: qea; this run: cmaes"):
            optimize(optimizer="cmaes", **short)
    ck2 = tmp_path / "cmaes.json"
    optimize(optimizer="cmaes", generations=1, steps=3, max_time=3.0, checkpoint=ck2)
    with NoEpisodes(1) as none:
        short = {"generations": 2, "steps": 3, "max_time": 3.0, "executor": none, "resume": ck2}
        with pytest.raises(InvalidParameterError, match=r"different optimizer settings"):
            optimize(optimizer="cmaes", optimizer_options={"sigma0": 0.1}, **short)


class Failing:
    name = "failing"

    def ask(self) -> np.ndarray:
        raise RuntimeError("the optimizer's own bug")

    def tell(self, x: np.ndarray, fitness: np.ndarray) -> None:
        pass


def test_an_exception_in_the_optimizer_is_raised_as_it_is() -> None:
    with pytest.raises(RuntimeError, match="the optimizer's own bug"):
        optimize(optimizer=Failing(), generations=2, steps=3, max_time=3.0)
