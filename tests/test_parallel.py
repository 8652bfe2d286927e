"""Where the optimizer's episodes run (cpgwalk.parallel): threads, concurrent.futures executors and Ray actors
give the same result bit for bit at any worker count, also when a worker is killed mid-generation or a run is
resumed on another backend; a worker that cannot load the model fails the run at once with its own error."""

from __future__ import annotations

import dataclasses
import json
import os
import shutil
import signal
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import cpgwalk
from cpgwalk import parallel
from cpgwalk.exceptions import InvalidParameterError, MissingFileError, ModelError, ParameterTypeError
from cpgwalk.sim import EpisodeOptions

ray = pytest.importorskip("ray", reason="the ray extra is installed by the test command (scripts/test.sh)")

#: A small robust-fitness run: K = 2 perturbed episodes per candidate on fresh seeds per generation, with
#: re-scoring and re-evaluation, so every stage of a run goes through the evaluator.
RUN = dict(
    generations=3,
    population=4,
    steps=3,
    max_time=3.0,
    episodes_per_candidate=2,
    seed_schedule="generation",
    options=EpisodeOptions(perturbations="trials"),
    rescore_top=2,
    reevaluate=2,
    seed=5,
)


def same_result(a, b) -> None:
    """Bit-identical results: vector, fitness, history (but wall times), re-scoring, re-evaluation, metrics."""
    assert np.array_equal(a.x, b.x)
    assert a.fun == b.fun
    assert (a.nit, a.nfev, a.stop_reason) == (b.nit, b.nfev, b.stop_reason)
    for c in ("generation", "best", "mean", "worst", "nfev"):
        assert np.array_equal(getattr(a.history, c), getattr(b.history, c)), c
    assert dict(a.metrics) == dict(b.metrics)
    assert [(r.search_fun, r.fun) for r in a.rescored] == [(r.search_fun, r.fun) for r in b.rescored]
    assert a.reevaluation_fun == b.reevaluation_fun
    assert [e.fitness for e in a.reevaluation_episodes] == [e.fitness for e in b.reevaluation_episodes]
    assert a.settings == b.settings


@pytest.fixture(scope="module")
def on_threads():
    return cpgwalk.optimize(threads=2, **RUN)


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


@pytest.mark.parametrize("workers", [1, 2])
def test_a_process_pool_gives_the_threads_result(on_threads, workers):
    with ProcessPoolExecutor(workers) as pool:
        r = cpgwalk.optimize(executor=pool, **RUN)
    same_result(on_threads, r)


def test_a_thread_pool_executor_gives_the_threads_result(on_threads):
    with ThreadPoolExecutor(3) as pool:
        ev = parallel.ExecutorEvaluator(pool)
        r = cpgwalk.optimize(executor=ev, **RUN)
    same_result(on_threads, r)
    assert ev.tasks > RUN["generations"]  # every generation went out in sub-batches


@pytest.mark.parametrize("actors", [1, 2])
def test_ray_actors_give_the_threads_result(on_threads, local_ray, actors):
    with parallel.RayEvaluator(num_actors=actors) as ev:
        r = cpgwalk.optimize(executor=ev, **RUN)
        assert len(ev.actors) == actors
    same_result(on_threads, r)


def _dying_in(pid: int, fn):
    """``fn``, except that in the process ``pid`` it SIGKILLs that process first (sent to the actors by value)."""

    def call(*args):
        if os.getpid() == pid:
            os.kill(pid, signal.SIGKILL)
        return fn(*args)

    return call


class ActorDiesInNextGeneration(parallel.RayEvaluator):
    """Ray actors of which actor 0, once :meth:`arm` is called, is SIGKILLed by its first sub-batch of the
    next batch: it dies while it holds that generation's episodes, whatever the machine's speed."""

    victim: int | None = None

    def arm(self) -> int:
        self.victim = self.pids()[0]
        return self.victim

    def map(self, fn, calls, source):
        if self.victim is not None:
            fn, self.victim = _dying_in(self.victim, fn), None
        return super().map(fn, calls, source)


def test_an_actor_killed_mid_generation_has_its_episodes_rerun(on_threads, local_ray):
    with ActorDiesInNextGeneration(num_actors=2) as ev:
        killed: list[int] = []

        def kill_in_generation_2(record) -> None:
            # Generation 1 is told: actor 0 dies in its first sub-batch of generation 2.
            if record.generation == 1 and not killed:
                killed.append(ev.arm())

        r = cpgwalk.optimize(executor=ev, progress=kill_in_generation_2, **RUN)
        assert killed and ev.retries >= 1
        assert killed[0] not in ev.pids()  # replaced by a fresh actor
    same_result(on_threads, r)


def _orphan_model(tmp_path: Path) -> cpgwalk.Model:
    """A model the driver loaded from a file that no longer exists, so no worker can load it."""
    urdf = Path(__file__).resolve().parents[1] / "assets" / "hsr9" / "hsr9.urdf"
    folder = tmp_path / "robot"
    shutil.copytree(urdf.parent, folder)
    model = cpgwalk.Model(str(folder / "hsr9.urdf"))
    shutil.rmtree(folder)
    return model


def test_a_worker_that_cannot_load_the_model_fails_the_run_at_once(tmp_path, local_ray):
    model = _orphan_model(tmp_path)
    with parallel.RayEvaluator(num_actors=2) as ev, pytest.raises(MissingFileError, match=r"hsr9\.urdf"):
        cpgwalk.optimize(model=model, executor=ev, **RUN)
    assert (ev.tasks, ev.retries) == (0, 0)  # at once: the first actor's load failed, no episode was sent
    with ProcessPoolExecutor(2) as pool, pytest.raises(MissingFileError, match=r"hsr9\.urdf"):
        on_pool = parallel.ExecutorEvaluator(pool)
        cpgwalk.optimize(model=model, executor=on_pool, **RUN)
    assert 0 < on_pool.tasks <= RUN["population"] * RUN["episodes_per_candidate"]  # at once: in generation 0


def test_a_model_from_text_is_refused_by_workers():
    text = (Path(__file__).resolve().parents[1] / "assets" / "hsr9" / "hsr9.urdf").read_text()
    model = cpgwalk.Model.from_string(text)
    with ThreadPoolExecutor(1) as pool, pytest.raises(ModelError, match="string"):
        cpgwalk.optimize(model=model, executor=pool, **RUN)


def test_a_worker_with_another_model_is_refused():
    model = cpgwalk.Model()
    other = cpgwalk.Model(
        servo='{"kp": 21.2, "kd": 0, "armature": 0.045, "damping": 1.084, "friction": 0.03, '
        '"torque_model": {"type": "constant"}}'
    )
    assert other.fingerprint != model.fingerprint
    seen: list[str] = []

    def capture(setup, xs, seeds):
        seen.append(setup)
        return cpgwalk._core.score_episodes(setup, xs, list(seeds), model, threads=1)

    cpgwalk.walking_objective(
        np.asarray([[4.0, 5.0, 0.9, 19.8, 1.4, -0.1, -0.05, -0.4]]), executor=capture, steps=1, max_time=0.5
    )
    with pytest.raises(ModelError, match="differs from the driver"):
        cpgwalk._core.score_episodes(seen[0], np.zeros((1, 8)), [0], other)


@pytest.mark.parametrize("backend", ["processes", "ray"])
def test_a_run_resumes_from_its_checkpoint_on_another_backend(tmp_path, local_ray, backend):
    cp = tmp_path / "checkpoint.json"
    full = cpgwalk.optimize(threads=1, **(RUN | {"generations": 4}))
    cpgwalk.optimize(threads=1, checkpoint=cp, **(RUN | {"generations": 2}))
    if backend == "processes":
        with ProcessPoolExecutor(2) as pool:
            resumed = cpgwalk.optimize(executor=pool, resume=cp, **(RUN | {"generations": 4}))
    else:
        with parallel.RayEvaluator(num_actors=2) as ev:
            resumed = cpgwalk.optimize(executor=ev, resume=cp, **(RUN | {"generations": 4}))
    same_result(full, resumed)


def test_walking_objective_on_an_executor_is_the_threads_objective():
    x = np.array([[4.0, 5.0, 0.9, 20.0, 1.4, -0.1, -0.05, -0.4], [3.0, 4.0, 0.8, 19.5, 1.2, -0.1, -0.05, -0.4]])
    kw = dict(steps=3, max_time=3.0, episodes_per_candidate=2, options=EpisodeOptions(perturbations="trials"))
    here = cpgwalk.walking_objective(x, **kw)
    with ProcessPoolExecutor(2) as pool:
        there = cpgwalk.walking_objective(x, executor=pool, **kw)
    assert np.array_equal(here, there)


def test_the_seed_schedule_is_recorded_and_checked_on_resume(tmp_path):
    cp = tmp_path / "checkpoint.json"
    run = RUN | {"generations": 2, "rescore_top": 0, "reevaluate": 0}
    a = cpgwalk.optimize(checkpoint=cp, **run)
    assert a.settings["seed_schedule"] == "generation"
    b = cpgwalk.optimize(**(run | {"seed_schedule": "run"}))
    assert b.settings["seed_schedule"] == "run"
    # Generation 0 is the same under both schedules; generation 1 is scored on other seeds.
    assert a.history.best[0] == b.history.best[0]
    with pytest.raises(InvalidParameterError, match="seed_schedule"):
        cpgwalk.optimize(resume=cp, **(run | {"generations": 3, "seed_schedule": "run"}))
    with pytest.raises(InvalidParameterError, match="seed_schedule"):
        cpgwalk.optimize(**(run | {"seed_schedule": "epoch"}))


def test_bad_executor_arguments_are_named():
    with pytest.raises(ParameterTypeError, match="executor"):
        cpgwalk.optimize(executor=5, **RUN)
    with pytest.raises(InvalidParameterError, match="num_actors"):
        parallel.RayEvaluator(num_actors=0)
    with pytest.raises(InvalidParameterError, match="max_retries"):
        parallel.RayEvaluator(max_retries=-1)


def test_rollouts_pickle_and_walk_many_runs_on_an_executor():
    import pickle

    params, seeds = ["walk", "sec3.1", "walk"], [1, 2, 3]
    kw = dict(steps=3, max_time=3.0, options=EpisodeOptions(perturbations="trials"))
    here = cpgwalk.walk_many(params, seeds, **kw)
    r = pickle.loads(pickle.dumps(here[0]))
    assert not r.time.flags.writeable and r.end_reason == here[0].end_reason and r.params == here[0].params
    with ProcessPoolExecutor(2) as pool:
        there = cpgwalk.walk_many(params, seeds, executor=pool, **kw)
    for a, b in zip(here, there, strict=True):
        assert dict(a.metrics) == dict(b.metrics)
        for f in ("time", "oscillator", "joint_angles", "sole_forces", "torso_pose", "perr", "step_times"):
            assert np.array_equal(getattr(a, f), getattr(b, f)), f


def test_an_experiment_gives_the_same_rows_on_ray(tmp_path, local_ray):
    from cpgwalk.experiments import fig3

    cfg = fig3.Config(trials=2, steps=3, max_time=3.0, out=tmp_path / "threads")
    a = fig3.run(cfg)
    with parallel.RayEvaluator(num_actors=2) as ev:
        b = fig3.run(dataclasses.replace(cfg, out=tmp_path / "ray"), executor=ev)
    assert (tmp_path / "threads" / "trials.csv").read_text() == (tmp_path / "ray" / "trials.csv").read_text()
    assert [v.outcome for v in a.verdicts] == [v.outcome for v in b.verdicts]


def test_cli_optimize_on_ray_writes_the_threads_result(tmp_path, local_ray, capsys):
    from cpgwalk.cli import main

    args = ["optimize", "--generations", "2", "--population", "3", "--steps", "3", "--max-time", "3", "--quiet"]
    args += ["--episodes-per-candidate", "2", "--perturbations", "trials", "--seed-schedule", "generation"]
    assert main([*args, "--out", str(tmp_path / "a")]) == 0
    assert main([*args, "--out", str(tmp_path / "b"), "--ray"]) == 0
    a, b = (json.loads((tmp_path / d / "best.json").read_text()) for d in "ab")
    assert a == b
    assert a["settings"]["seed_schedule"] == "generation"
    ha, hb = (
        [line.rsplit(",", 1)[0] for line in (tmp_path / d / "history.csv").read_text().splitlines()] for d in "ab"
    )
    assert ha == hb and ha[0].endswith("nfev")  # every column but the wall time


def test_actors_that_cannot_be_placed_fail_instead_of_hanging(local_ray):
    with (
        parallel.RayEvaluator(num_actors=3, start_timeout=5.0) as ev,
        pytest.raises(cpgwalk.SimulationError, match="did not start"),
    ):
        cpgwalk.optimize(executor=ev, **RUN)


class CtrlCOnFirstResult(ProcessPoolExecutor):
    """A process pool that, once armed, sends this process SIGINT (Ctrl-C) when the first sub-batch submitted
    after that has been simulated: the driver is then inside that batch, submitting or waiting for the rest."""

    armed = False

    def submit(self, fn, /, *args, **kwargs):
        future = super().submit(fn, *args, **kwargs)
        if self.armed:
            self.armed = False
            future.add_done_callback(lambda _: os.kill(os.getpid(), signal.SIGINT))
        return future


def test_ctrl_c_during_a_generation_on_workers_resumes_from_the_checkpoint(tmp_path, on_threads, python_ctrl_c):
    cp = tmp_path / "checkpoint.json"
    run = RUN | {"generations": 4}
    full = cpgwalk.optimize(threads=2, **run)

    # Ctrl-C once the workers have simulated the first sub-batch of generation 2 (the run's own progress,
    # not a timer): the driver, inside that generation's batch (submitting or waiting for the rest in
    # Python), raises KeyboardInterrupt; the checkpoint holds generations 0 and 1, and resuming from it gives
    # the uninterrupted result.
    with CtrlCOnFirstResult(2) as pool:

        def interrupt_in_generation_2(record) -> None:
            if record.generation == 1:
                pool.armed = True

        with pytest.raises(KeyboardInterrupt):
            cpgwalk.optimize(executor=pool, checkpoint=cp, progress=interrupt_in_generation_2, **run)
    assert json.loads(cp.read_text())["run"]["generation"] == 2
    with ProcessPoolExecutor(2) as pool:
        resumed = cpgwalk.optimize(executor=pool, resume=cp, **run)
    same_result(full, resumed)


@pytest.fixture
def python_ctrl_c():
    """Python's own Ctrl-C handler for the test: a test runner started in the background by a
    non-interactive shell inherits SIGINT ignored, and then no KeyboardInterrupt is ever raised."""
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, old)


def test_another_optimizer_on_ray_gives_the_threads_result(local_ray):
    """CMA-ES (a Python optimizer) with its episodes on Ray actors: the threads' result, bit for bit."""
    here = cpgwalk.optimize(optimizer="cmaes", threads=2, **RUN)
    with parallel.RayEvaluator(num_actors=2) as ev:
        there = cpgwalk.optimize(optimizer="cmaes", executor=ev, **RUN)
    same_result(here, there)
    assert there.settings["optimizer"] == "cmaes"
