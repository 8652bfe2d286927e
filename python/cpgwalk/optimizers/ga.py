"""A genetic algorithm from pymoo (``pymoo.algorithms.soo.nonconvex.ga.GA``) through pymoo's own ask/tell.

pymoo's defaults: uniform random initial population in the box, binary tournament selection, simulated binary
crossover (SBX) and polynomial mutation (both keep children inside the bounds), survival of the fittest of
parents and children, and elimination of duplicate children. The default ``pop_size`` is 20, the paper's QEA
population, so the two compare at an equal budget per generation.

Randomness: pymoo 0.6.2 draws everything from the algorithm's own ``numpy.random.Generator``
(``Algorithm.setup``: ``self.random_state = np.random.default_rng(self.seed)``), passed down to every operator
as ``random_state=``; it is pickled with the algorithm, so a checkpoint resumes exactly, and numpy's global RNG
is untouched. The problem handed to pymoo only carries the box: the driver evaluates the candidates, and the
fitness is put into pymoo's population with its ``StaticProblem``, the documented ask/tell route.

Fewer candidates than ``pop_size``: when duplicate elimination leaves mating short after pymoo's 100 tries,
``ask`` returns what it has (the driver accepts any ``n >= 1``); when it leaves nothing (the population has
collapsed onto one point), pymoo would stop, and the adapter restarts the GA from a fresh random population
(seeded from the run seed and the restart index) instead, so a run always gets its generations.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import InvalidParameterError, MissingExtraError
from . import _checks

try:
    from pymoo.algorithms.soo.nonconvex.ga import GA, comp_by_cv_and_fitness  # type: ignore[import-untyped]
    from pymoo.core.evaluator import Evaluator  # type: ignore[import-untyped]
    from pymoo.core.problem import Problem  # type: ignore[import-untyped]
    from pymoo.core.termination import NoTermination  # type: ignore[import-untyped]
    from pymoo.operators.selection.tournament import TournamentSelection  # type: ignore[import-untyped]
    from pymoo.problems.static import StaticProblem  # type: ignore[import-untyped]
except ImportError as exc:  # the optimizers extra is optional
    raise MissingExtraError(
        'the GA needs the `optimizers` extra: pip install "cpgwalk[optimizers]" (or pip install "pymoo>=0.6.2")'
    ) from exc

__all__ = ["GeneticAlgorithm"]


def _compare(pop: Any, pairs: Any, random_state: Any = None, **kwargs: Any) -> Any:
    """pymoo's GA tournament (``comp_by_cv_and_fitness``: the feasible, then the fitter, wins) under a module-level
    name: pymoo's own is wrapped by its ``default_random_state`` decorator in a local function, which pickle
    cannot name, so a GA built with it could not be checkpointed."""
    return comp_by_cv_and_fitness(pop, pairs, random_state=random_state, **kwargs)


class _Box(Problem):
    """The search box for pymoo, one objective; never evaluated by pymoo (the driver simulates)."""

    def __init__(self, lo: NDArray[np.float64], hi: NDArray[np.float64]) -> None:
        super().__init__(n_var=len(lo), n_obj=1, xl=lo, xu=hi)


class GeneticAlgorithm:
    """pymoo's GA through the driver's ask/tell protocol (see :mod:`cpgwalk.optimizers`).

    Args:
        pop_size: the population (and children per generation); default 20, the paper's QEA population.
        eliminate_duplicates: drop children equal to a member or to each other (pymoo's default, True).
    """

    name = "ga"
    OPTIONS: tuple[str, ...] = ("pop_size", "eliminate_duplicates")

    def __init__(self, pop_size: int = 20, eliminate_duplicates: bool = True) -> None:
        self.pop_size = _checks.positive_int(_checks.option_name("pop_size"), pop_size)
        self.eliminate_duplicates = _checks.boolean(_checks.option_name("eliminate_duplicates"), eliminate_duplicates)
        self._algorithm: Any = None
        self._asked: Any = None  # the pymoo population pending a tell
        self.restart = 0  # restarts done so far

    def settings(self) -> dict[str, Any]:
        """The options, JSON-able."""
        return {"pop_size": self.pop_size, "eliminate_duplicates": self.eliminate_duplicates}

    def setup(self, bounds: ArrayLike, seed: int) -> None:
        """Starts a run in ``bounds`` ``(D, 2)`` with the run ``seed``."""
        b = _checks.bounds(bounds)
        self._problem = _Box(b[:, 0].copy(), b[:, 1].copy())
        self._seed = _checks.seed(seed)
        self.restart = 0
        self._asked = None
        self._algorithm = self._new_algorithm()

    def _new_algorithm(self) -> Any:
        algorithm = GA(
            pop_size=self.pop_size,
            selection=TournamentSelection(func_comp=_compare),  # pymoo's default tournament, picklable
            eliminate_duplicates=self.eliminate_duplicates,
        )
        algorithm.setup(
            self._problem, seed=_checks.seed_for(self._seed, self.restart), termination=NoTermination(), verbose=False
        )
        return algorithm

    def ask(self) -> NDArray[np.float64]:
        """The generation's candidates ``(n, D)``, ``1 <= n <= pop_size`` (the same rows again if asked twice
        without a tell)."""
        if self._algorithm is None:
            raise InvalidParameterError("ask: call setup(bounds, seed) first")
        if self._asked is None:
            pop = self._algorithm.ask()
            while pop is None or len(pop) == 0:  # no unique child left: start afresh
                self.restart += 1
                self._algorithm = self._new_algorithm()
                pop = self._algorithm.ask()
            pop.set("X", np.clip(pop.get("X"), self._problem.xl, self._problem.xu))
            self._asked = pop
        return np.array(self._asked.get("X"), dtype=np.float64)

    def tell(self, x: ArrayLike, fitness: ArrayLike) -> None:
        """Hands pymoo the fitness (lower is better) of the rows ``ask`` returned; survival picks the next
        population."""
        asked = None if self._asked is None else np.asarray(self._asked.get("X"), dtype=np.float64)
        f = _checks.told(x, fitness, asked)
        Evaluator().eval(StaticProblem(self._problem, F=f[:, None]), self._asked)
        self._algorithm.tell(infills=self._asked)
        self._asked = None
