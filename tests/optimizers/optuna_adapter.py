"""A third-party optimizer through the driver's ask/tell protocol: Optuna's CMA-ES sampler (``CmaEsSampler``).

It shows that any library with an ask/tell interface plugs in without a change to cpgwalk: ``setup`` makes a
study on the box, ``ask`` asks it for one generation of trials (``study.ask`` with fixed distributions),
``tell`` reports their fitness (``study.tell``). The batch is the sampler's population, ``4 + floor(3 ln D)``,
so each tell completes one CMA-ES generation.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import optuna
from numpy.typing import ArrayLike, NDArray


class OptunaCmaEs:
    """Optuna's ``CmaEsSampler(seed=...)`` behind ``setup``/``ask``/``tell``."""

    name = "optuna-cmaes"

    def settings(self) -> dict[str, Any]:
        return {"sampler": "CmaEsSampler", "optuna": optuna.__version__}

    def setup(self, bounds: ArrayLike, seed: int) -> None:
        optuna.logging.set_verbosity(optuna.logging.WARNING)  # no line per trial
        b = np.asarray(bounds, dtype=np.float64)
        self._names = [f"x{i}" for i in range(len(b))]
        self._distributions: dict[str, optuna.distributions.BaseDistribution] = {
            n: optuna.distributions.FloatDistribution(float(lo), float(hi))
            for n, (lo, hi) in zip(self._names, b, strict=True)
        }
        # The sampler's first trial comes from its independent (random) sampler; it says so in a log line
        # only, which warn_independent_sampling=False keeps quiet.
        sampler = optuna.samplers.CmaEsSampler(seed=seed, warn_independent_sampling=False)
        self._study = optuna.create_study(sampler=sampler, direction="minimize")
        self._batch = 4 + int(np.floor(3 * np.log(len(b))))
        self._trials: list[optuna.trial.Trial] = []

    def ask(self) -> NDArray[np.float64]:
        if not self._trials:
            self._trials = [self._study.ask(self._distributions) for _ in range(self._batch)]
        return np.array([[t.params[n] for n in self._names] for t in self._trials], dtype=np.float64)

    def tell(self, x: ArrayLike, fitness: ArrayLike) -> None:
        for trial, value in zip(self._trials, np.asarray(fitness, dtype=np.float64), strict=True):
            self._study.tell(trial, float(value))
        self._trials = []
