"""Optimizers of the walking parameters behind one ask/tell protocol, so the driver runs any of them.

The walking-optimization driver (Rust, ``crates/hsr_sim/src/optimize/driver.rs``) simulates the candidates and
calls a Python optimizer object only for these steps, holding the GIL just for them:

- ``setup(bounds, seed)``: once, on a fresh run, before the first ``ask`` (not when a run resumes from a
  checkpoint). ``bounds`` is a float64 array ``(D, 2)``: ``(lo, hi)`` per optimized parameter in the search
  space's units (cm for AX, AY, AZ, Zc); ``seed`` is the run seed, an int >= 0. Optional for third-party
  objects; every built-in needs it.
- ``ask() -> array-like (n, D)``: the next population. ``n >= 1`` and may differ between calls; every value
  finite and inside ``bounds`` (the driver checks and refuses otherwise).
- ``tell(x, fitness)``: ``x`` the float64 ``(n, D)`` rows ``ask`` returned (as evaluated), ``fitness`` float64
  ``(n,)``, lower is better, always finite (eq. 15 of the walking objective: typically 1e3..3e5, a fall costs
  about 1e5).
- ``name`` (str attribute, optional, e.g. ``"cmaes"``) and ``settings() -> dict`` (optional, JSON-able: str, int,
  float, bool, None, lists, dicts): recorded in ``best.json`` and compared when a run resumes, so a checkpoint of
  another optimizer or of other settings is refused.
- Checkpoints: the driver pickles the whole object after every generation (``pickle.dumps(obj)``) and a resumed
  run unpickles it and goes on. An object pickled after generation ``g`` and unpickled continues bit-identically
  to the uninterrupted object (the same asks, given the same tells): each built-in owns its random state and
  never touches numpy's or Python's global RNG.

Built-ins (:data:`NAMES`, made by :func:`make`): ``"qea"``, the paper's QEA, native in Rust and selected by name
in :func:`cpgwalk.optimize` (not made here); ``"cmaes"``, CMA-ES (:mod:`.cmaes`, the ``cmaes`` package);
``"ga"``, pymoo's genetic algorithm (:mod:`.ga`, the ``optimizers`` extra); ``"random"``, uniform random search
(:mod:`.random_search`), the baseline any optimizer must beat.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from typing import Any, Protocol, runtime_checkable

from numpy.typing import ArrayLike, NDArray

from ..exceptions import InvalidParameterError, ParameterTypeError, _describe
from ._checks import positive_int

__all__ = ["NAMES", "AskTell", "check_ask_tell", "make"]

#: The optimizers by name; ``"qea"`` is the native one.
NAMES: tuple[str, ...] = ("qea", "cmaes", "ga", "random")

#: name -> (module, class, the option that ``population`` sets) of the Python built-ins, imported when made so
#: ``import cpgwalk`` needs neither cmaes nor pymoo.
_BUILTINS: dict[str, tuple[str, str, str]] = {
    "cmaes": (".cmaes", "CmaEs", "popsize"),
    "ga": (".ga", "GeneticAlgorithm", "pop_size"),
    "random": (".random_search", "RandomSearch", "batch"),
}


@runtime_checkable
class AskTell(Protocol):
    """What the driver calls (the module docstring has the contract); ``setup``, ``name`` and ``settings`` are
    optional for third-party objects, so only ``ask`` and ``tell`` are part of the protocol proper."""

    def ask(self) -> ArrayLike:
        """The next population ``(n, D)``, finite and inside the bounds."""
        ...

    def tell(self, x: NDArray[Any], fitness: NDArray[Any]) -> None:
        """The population ``x`` as asked and its fitness ``(n,)``, lower is better."""
        ...


def check_ask_tell(obj: object) -> object:
    """``obj`` if it has callable ``ask`` and ``tell``; else a :class:`ParameterTypeError` naming ``optimizer``."""
    missing = [m for m in ("ask", "tell") if not callable(getattr(obj, m, None))]
    if missing:
        raise ParameterTypeError(
            f"optimizer: expected an optimizer name ({', '.join(NAMES)}) or an object with callable ask() and "
            f"tell(), got {_describe(obj)} (no callable {' or '.join(missing)})"
        )
    return obj


def make(name: str, *, population: int | None = None, options: Mapping[str, Any] | None = None) -> Any:
    """The built-in optimizer ``name`` with ``options`` (its own keys; see each class) and the common
    ``population`` size (CMA-ES ``popsize``, GA ``pop_size``, random ``batch``; None: the optimizer's default).

    Raises:
        InvalidParameterError: an unknown name, ``"qea"`` (native: selected by name in ``cpgwalk.optimize``), or an
            invalid option value.
        ParameterTypeError: a name or options of the wrong type, an unknown option key.
        MissingExtraError: the optimizer's library is not installed (the message has the pip command).
    """
    if not isinstance(name, str):
        raise ParameterTypeError(f"optimizer: expected a str, one of {', '.join(NAMES)}, got {_describe(name)}")
    if name == "qea":
        raise InvalidParameterError(
            "invalid parameter `optimizer` = 'qea' (str): the QEA is native (Rust); select it by name in "
            "cpgwalk.optimize(optimizer='qea'), it has no Python object"
        )
    if name not in _BUILTINS:
        raise InvalidParameterError(f"invalid parameter `optimizer` = {_describe(name)}: one of {', '.join(NAMES)}")
    if options is None:
        options = {}
    if not isinstance(options, Mapping):
        raise ParameterTypeError(f"optimizer_options: expected a dict option -> value, got {_describe(options)}")
    module, cls_name, population_key = _BUILTINS[name]
    cls = getattr(importlib.import_module(module, __name__), cls_name)
    accepted: tuple[str, ...] = cls.OPTIONS
    for key in options:
        if key not in accepted:
            raise ParameterTypeError(
                f"optimizer_options: unknown option {_describe(key)} for optimizer {name!r}; accepted: "
                f"{', '.join(accepted)}"
            )
    kwargs = dict(options)
    if population is not None:
        if population_key in kwargs and kwargs[population_key] != population:
            raise InvalidParameterError(
                f"invalid parameter `population` = {_describe(population)}: optimizer_options[{population_key!r}] "
                f"= {_describe(kwargs[population_key])} says otherwise; give one of them"
            )
        kwargs[population_key] = positive_int("population", population)
    return cls(**kwargs)
