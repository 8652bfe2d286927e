"""CMA-ES (Hansen's covariance matrix adaptation evolution strategy) from the ``cmaes`` package, in the unit box.

Why ``cmaes`` (CyberAgent's, ``from cmaes import CMA``) and not pycma (``cma``): pycma's ``seed`` option seeds
numpy's *global* RNG (``np.random.seed(opts['seed'])`` in ``CMAEvolutionStrategy.__init__``) and samples from
it, so concurrent runs share one RNG and a pickled optimizer does not carry its random state; ``cmaes`` draws
from a ``numpy.random.RandomState`` held by the instance (``self._rng``) and takes box bounds natively
(``bounds=``: resample up to ``n_max_resampling`` times, then clip), and it is what Optuna's
``CmaEsSampler`` uses. One catch, handled here: ``CMA.__getstate__`` drops that RandomState and ``__setstate__``
puts a fresh *unseeded* one in its place, so a pickled ``CMA`` alone would not resume exactly. The adapter
therefore reseeds it (``CMA.reseed_rng``) at every generation from the run seed, the restart index and the
generation, so each population depends on the run seed and the fitness told so far only. A second catch: ``CMA`` pickles
its covariance matrix as the upper triangle, but after an update it is not bitwise symmetric, so the restored
matrix differs in the last bits; the adapter pickles the matrix itself too and puts it back.

The search runs in the unit box: CMA-ES sees ``u`` in ``[0, 1]^D`` (``bounds=[[0, 1]] * D``), the driver sees
``x = lo + u (hi - lo)`` in the parameters' own units (cm for AX, AY, AZ, Zc), so ``sigma0`` is a fraction of
each parameter's range and no parameter dominates by its units. ``tell`` hands CMA-ES the ``u`` rows it asked
(kept, not re-derived from ``x``), in one call of exactly ``popsize`` solutions, as ``CMA.tell`` requires.

Restarts (``restarts``, off by default): IPOP-CMA-ES (Auger and Hansen 2005): when ``CMA.should_stop()`` says
the search has converged or stalled, start again with the population doubled and a fresh uniform mean, at most
``restarts`` times.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import InvalidParameterError, MissingExtraError, _describe
from . import _checks

try:
    from cmaes import CMA  # type: ignore[import-untyped]
except ImportError as exc:  # a default dependency, but an install may lack it
    raise MissingExtraError(
        'CMA-ES needs the `cmaes` package (a dependency of cpgwalk): pip install "cmaes>=0.11"'
    ) from exc

__all__ = ["CmaEs"]

#: Seed streams (:func:`._checks.seed_for`): a restart's fresh mean, and a generation's samples.
_MEAN, _SAMPLES = 1, 2


class CmaEs:
    """CMA-ES through the driver's ask/tell protocol (see :mod:`cpgwalk.optimizers`).

    Args:
        sigma0: initial step size as a fraction of each parameter's range (default 0.3).
        popsize: candidates per generation; None: cmaes's default ``4 + floor(3 ln D)``.
        mean: start point in the parameters' units (inside the bounds); None: the centre of the box.
        lr_adapt: cmaes's learning-rate adaptation (Nomura et al. 2023), for noisy or multimodal objectives.
        restarts: at most this many IPOP restarts (population doubled each time); 0: none.
    """

    name = "cmaes"
    OPTIONS: tuple[str, ...] = ("sigma0", "popsize", "mean", "lr_adapt", "restarts")

    def __init__(
        self,
        sigma0: float = 0.3,
        popsize: int | None = None,
        mean: ArrayLike | None = None,
        lr_adapt: bool = False,
        restarts: int = 0,
    ) -> None:
        name = _checks.option_name
        self.sigma0 = _checks.positive_float(name("sigma0"), sigma0)
        self.popsize = None if popsize is None else _checks.positive_int(name("popsize"), popsize)
        self.mean = None if mean is None else _checks.point(name("mean"), mean)
        self.lr_adapt = _checks.boolean(name("lr_adapt"), lr_adapt)
        self.restarts = _checks.count(name("restarts"), restarts)
        self._cma: Any = None
        self._asked: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None  # (u, x) pending a tell
        self.restart = 0  # restarts done so far

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        if self._cma is not None:  # CMA's own pickle keeps only C's upper triangle (see the module docstring)
            state["_cma_cov"] = np.array(self._cma._C, copy=True)
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        cov = state.pop("_cma_cov", None)
        self.__dict__.update(state)
        if cov is not None:
            self._cma._C = cov

    def settings(self) -> dict[str, Any]:
        """The options, JSON-able (``popsize`` None: cmaes's default for the dimension)."""
        return {
            "sigma0": self.sigma0,
            "popsize": self.popsize,
            "mean": None if self.mean is None else list(self.mean),
            "lr_adapt": self.lr_adapt,
            "restarts": self.restarts,
        }

    def spread(self) -> NDArray[np.float64] | None:
        """The search distribution's standard deviation along each parameter, as a fraction of its range
        (``sigma * sqrt(diag C)`` in the unit box; ``sigma0`` at the start): how far the search still looks around
        its mean. ``None`` before :meth:`setup`."""
        if self._cma is None:
            return None
        return np.asarray(self._cma._sigma * np.sqrt(np.diag(self._cma._C)), dtype=np.float64)

    def setup(self, bounds: ArrayLike, seed: int) -> None:
        """Starts a run in ``bounds`` ``(D, 2)`` with the run ``seed``."""
        b = _checks.bounds(bounds)
        self._lo, self._hi = b[:, 0].copy(), b[:, 1].copy()
        self._seed = _checks.seed(seed)
        if self.mean is None:
            u0 = np.full(len(b), 0.5)
        else:
            m = np.asarray(self.mean)
            if m.shape != (len(b),) or np.any(m < self._lo) or np.any(m > self._hi):
                raise InvalidParameterError(
                    f"invalid parameter `{_checks.option_name('mean')}` = {_describe(self.mean)}: must have "
                    f"{len(b)} values inside the bounds {b.tolist()}"
                )
            u0 = np.clip((m - self._lo) / (self._hi - self._lo), 0.0, 1.0)
        self.restart = 0
        self._asked = None
        self._cma = self._new_cma(u0, self.popsize)

    def _new_cma(self, u0: NDArray[np.float64], popsize: int | None) -> Any:
        return CMA(
            mean=u0,
            sigma=self.sigma0,
            bounds=np.tile([0.0, 1.0], (len(u0), 1)),
            seed=_checks.seed_for(self._seed, _SAMPLES, self.restart),
            population_size=popsize,
            lr_adapt=self.lr_adapt,
        )

    def ask(self) -> NDArray[np.float64]:
        """The generation's ``popsize`` candidates ``(popsize, D)`` in the parameters' units (the same rows again
        if asked twice without a tell)."""
        if self._cma is None:
            raise InvalidParameterError("ask: call setup(bounds, seed) first")
        if self._asked is None:
            self._cma.reseed_rng(_checks.seed_for(self._seed, _SAMPLES, self.restart, self._cma.generation))
            u = np.array([self._cma.ask() for _ in range(self._cma.population_size)], dtype=np.float64)
            self._asked = (u, _checks.in_box(u, self._lo, self._hi))
        return self._asked[1].copy()

    def tell(self, x: ArrayLike, fitness: ArrayLike) -> None:
        """Updates the distribution with the fitness (lower is better) of the rows ``ask`` returned."""
        f = _checks.told(x, fitness, None if self._asked is None else self._asked[1])
        assert self._asked is not None
        u = self._asked[0]
        self._cma.tell([(u[i], float(f[i])) for i in range(len(f))])
        self._asked = None
        if self.restart < self.restarts and self._cma.should_stop():
            self.restart += 1
            fresh = np.random.default_rng(_checks.seed_for(self._seed, _MEAN, self.restart)).random(len(self._lo))
            self._cma = self._new_cma(fresh, 2 * self._cma.population_size)
