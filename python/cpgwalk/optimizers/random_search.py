"""Uniform random search in the box: the baseline any optimizer must beat at the same number of episodes.

Each batch is drawn independently and uniformly from the bounds with the optimizer's own
``numpy.random.Generator(PCG64(seed))``, which pickles with its state, so a checkpoint resumes exactly and
numpy's global RNG is untouched. ``tell`` learns nothing: the driver keeps the best candidate.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import InvalidParameterError
from . import _checks

__all__ = ["RandomSearch"]


class RandomSearch:
    """Uniform random search through the driver's ask/tell protocol (see :mod:`cpgwalk.optimizers`).

    Args:
        batch: candidates per ask (default 20, the paper's QEA population).
    """

    name = "random"
    OPTIONS: tuple[str, ...] = ("batch",)

    def __init__(self, batch: int = 20) -> None:
        self.batch = _checks.positive_int(_checks.option_name("batch"), batch)
        self._rng: np.random.Generator | None = None
        self._asked: NDArray[np.float64] | None = None

    def settings(self) -> dict[str, Any]:
        """The options, JSON-able."""
        return {"batch": self.batch}

    def setup(self, bounds: ArrayLike, seed: int) -> None:
        """Starts a run in ``bounds`` ``(D, 2)`` with the run ``seed``."""
        b = _checks.bounds(bounds)
        self._lo, self._hi = b[:, 0].copy(), b[:, 1].copy()
        self._rng = np.random.Generator(np.random.PCG64(_checks.seed(seed)))
        self._asked = None

    def ask(self) -> NDArray[np.float64]:
        """``batch`` uniform candidates ``(batch, D)`` (the same rows again if asked twice without a tell)."""
        if self._rng is None:
            raise InvalidParameterError("ask: call setup(bounds, seed) first")
        if self._asked is None:
            u = self._rng.random((self.batch, len(self._lo)))
            self._asked = _checks.in_box(u, self._lo, self._hi)
        return self._asked.copy()

    def tell(self, x: ArrayLike, fitness: ArrayLike) -> None:
        """Checks the rows are the ones asked; random search learns nothing from them."""
        _checks.told(x, fitness, self._asked)
        self._asked = None
