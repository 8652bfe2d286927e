"""MuJoCo as the validating engine of an optimization: the evaluator protocol of :mod:`cpgwalk.parallel`
(``evaluate(setup, x, seeds) -> dict``) answered with MuJoCo episodes instead of rapier ones.

:func:`cpgwalk.optimize` with ``validate="mujoco"`` hands the re-scored candidates to :func:`score_episodes`:
each is simulated in MuJoCo on the re-scoring's options and seeds (:func:`~cpgwalk.mujoco.episode.mujoco_episode`,
judged by the same episode judge) and scored by the same eq. (15) (``_core.setup_fitness``), and the result is
the candidate whose worse engine is best. So the search's choice does not rest on one contact model. The MuJoCo
episode draws its ground friction from its own seed (the rapier one from rapier's), on the same distribution.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .._core import score_episodes as rapier_episodes
from .._core import setup_candidate, setup_fitness, setup_model_source
from ..rollout import Metrics
from ..sim import EpisodeOptions
from .episode import mujoco_episode

#: The engine's name, recorded in ``best.json`` (``settings["validator"]``).
NAME = "mujoco"


def score_episodes(setup: str, x: np.ndarray, seeds: Sequence[int]) -> dict[str, Any]:
    """Row ``i`` of ``x`` on ``seeds[i]`` in MuJoCo, in the answer format of ``cpgwalk._core.score_episodes``."""
    from ..parallel import worker_model

    model = worker_model(setup_model_source(setup))
    out: dict[str, list[Any]] = {k: [] for k in ("fitness", "end_reason", "ticks", "metrics", "error")}
    for row, seed in zip(np.asarray(x, dtype=np.float64), seeds, strict=True):
        params, options = setup_candidate(setup, row.tolist(), model)
        options["early_stop"] = False  # MuJoCo's loop runs every episode to its end
        episode = mujoco_episode(params, seed=int(seed), options=EpisodeOptions(**options), model=model)
        metrics: Metrics = episode.judge_metrics
        out["fitness"].append(setup_fitness(setup, episode.end_reason, metrics, model))
        out["end_reason"].append(episode.end_reason)
        out["ticks"].append(len(episode.time))
        # NaN marks a metric MuJoCo's loop does not give (e.g. torque-limited steps); the record keeps 0.
        out["metrics"].append([0.0 if np.isnan(metrics[k]) else float(metrics[k]) for k in metrics.keys()])
        out["error"].append(None)
    metrics_array = np.asarray(out["metrics"], dtype=np.float64).reshape(len(seeds), -1)
    return {"seed": list(seeds), **out, "metrics": metrics_array}


def worse_of_engines(setup: str, x: np.ndarray, seeds: Sequence[int]) -> dict[str, Any]:
    """Row ``i`` of ``x`` on ``seeds[i]`` in rapier and in MuJoCo, each episode answered by the engine that scored it
    worse (its fitness, end reason and metrics): a search on this evaluator minimises the worse engine's fitness,
    so it cannot exploit one contact model. Rapier's episodes run on all cores, MuJoCo's one by one."""
    from ..parallel import worker_model

    model = worker_model(setup_model_source(setup))
    rapier = rapier_episodes(setup, x, list(seeds), model, threads=0)
    mujoco = score_episodes(setup, x, seeds)
    worse = np.asarray(mujoco["fitness"]) > np.asarray(rapier["fitness"])
    out: dict[str, Any] = {"seed": list(seeds)}
    for key in ("fitness", "end_reason", "ticks", "error"):
        out[key] = [m if w else r for r, m, w in zip(list(rapier[key]), list(mujoco[key]), worse, strict=True)]
    out["metrics"] = np.where(worse[:, None], mujoco["metrics"], np.asarray(rapier["metrics"]))
    return out
