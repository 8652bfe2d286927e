"""The paper's experiments (Figs. 3-5, Sec. 3.4) as functions, each writing a trial CSV, a figure and a summary.

The paper's experiments, and ``robustness`` (survival curves under pushes, slopes and rough ground).
Each experiment is one module with a ``Config`` dataclass, ``run(config) -> Result`` and ``report(out_dir)``
(which rewrites the figure and summary from the CSVs alone). :data:`EXPERIMENTS` lists them for the
``cpgwalk experiment`` command.

The package also holds the studies that are not the paper's figures: :mod:`.gait` (``cpgwalk gait``),
:mod:`.sim2sim` (``cpgwalk sim2sim``'s comparison) and :mod:`.optimizers` (``cpgwalk experiment optimizers``).

Example:
    >>> from cpgwalk.experiments import fig3
    >>> result = fig3.run(fig3.Config(trials=5, out="out/fig3"))  # doctest: +SKIP
    >>> print(result.text())  # doctest: +SKIP
"""

from __future__ import annotations

from dataclasses import dataclass
from types import ModuleType
from typing import Any

from ..exceptions import InvalidParameterError, ParameterTypeError, _describe
from . import fig3, fig4, fig5, phases, pushes, robustness, sec34, survival, transport
from .common import Log, Perturbations, Result

__all__ = ["EXPERIMENTS", "Experiment", "Perturbations", "Result", "get"]


@dataclass(frozen=True)
class Experiment:
    """A registered experiment: its name, a one-line summary and its module."""

    name: str
    summary: str
    module: ModuleType

    @property
    def config_type(self) -> type:
        """The experiment's ``Config`` dataclass."""
        return self.module.Config  # type: ignore[no-any-return]

    def run(self, config: Any = None, *, log: Log | None = None, executor: Any = None) -> Result:
        """Runs the experiment with ``config`` (``None``: the default size); ``log`` receives progress lines;
        ``executor`` is where the episodes run, the optimizations' and the trials' (:mod:`cpgwalk.parallel`);
        the results do not depend on it."""
        return self.module.run(config, log=log, executor=executor)  # type: ignore[no-any-return]


#: The experiments, by name, in the paper's order.
EXPERIMENTS: dict[str, Experiment] = {
    m.NAME: Experiment(m.NAME, m.SUMMARY, m)
    for m in (fig3, fig4, fig5, sec34, robustness, survival, pushes, phases, transport)
}


def get(name: str) -> Experiment:
    """The experiment called ``name``.

    Raises:
        InvalidParameterError: no such experiment (the message lists them). ParameterTypeError: not a str.
    """
    if not isinstance(name, str):
        raise ParameterTypeError(f"name: expected an experiment's name (str), got {_describe(name)}")
    try:
        return EXPERIMENTS[name]
    except KeyError:
        raise InvalidParameterError(f"unknown experiment `name` = {name!r}: one of {', '.join(EXPERIMENTS)}") from None
