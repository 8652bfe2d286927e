"""Log an optimization's history (fitness per generation) to Rerun on the ``generation`` timeline.

Entities: ``/optimization/fitness/{best,mean,worst}`` (eq. 15, lower is better), ``/optimization/nfev``
(cumulative objective evaluations), ``/optimization/wall_time_s`` (s). One ``send_columns`` per entity, so the
whole history or, during a live run, the latest generations (a history of a few rows) go out the same way.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from .._core import HISTORY_COLUMNS
from ..exceptions import InvalidParameterError
from ._rerun import import_rerun, resolve_recording

#: The optimization timeline: generation number (a sequence).
GENERATION_TIMELINE = "generation"
OPTIMIZATION = "/optimization"
_FITNESS = {"best": (46, 160, 67), "mean": (66, 133, 244), "worst": (219, 68, 55)}


def log_optimization(history: Mapping[str, Any] | Any, rec: Any = None) -> None:
    """Log fitness curves (best/mean/worst), evaluations and wall time over generations.

    Args:
        history: per-generation arrays named as ``HISTORY_COLUMNS`` (``generation``, ``best``, ``mean``,
            ``worst``, ``nfev``, ``wall_time_s``): a :class:`~cpgwalk.History`, a mapping or any object with those
            attributes (``generation`` required; any of the others may be missing).
        rec: the ``rerun.RecordingStream``; None logs to the active recording.

    Raises:
        InvalidParameterError: ``generation`` is missing, or a column's length differs from it.
        ImportError: rerun-sdk is not installed.
    """
    rr = import_rerun()
    rec = resolve_recording(rec)
    fields = {name: _get(history, name) for name in HISTORY_COLUMNS}
    gen = fields.pop("generation")
    if gen is None:
        raise InvalidParameterError("optimization history has no 'generation' array")
    gen = np.asarray(gen, dtype=np.int64).reshape(-1)
    for name, values in fields.items():
        if values is not None and np.shape(values) != gen.shape:
            raise InvalidParameterError(
                f"optimization history: {name!r} has shape {np.shape(values)}, 'generation' {gen.shape}"
            )
    index = [rr.TimeColumn(GENERATION_TIMELINE, sequence=gen)]
    for name, values in fields.items():
        if values is None:
            continue
        entity = f"{OPTIMIZATION}/fitness/{name}" if name in _FITNESS else f"{OPTIMIZATION}/{name}"
        cols = rr.Scalars.columns(scalars=np.asarray(values, dtype=np.float64))
        rr.send_columns(entity, indexes=index, columns=cols, recording=rec)
        if name in _FITNESS:
            rr.log(entity, rr.SeriesLines(names=[name], colors=[_FITNESS[name]]), static=True, recording=rec)


def _get(history: Mapping[str, Any] | Any, name: str) -> Any:
    if isinstance(history, Mapping):
        return history.get(name)
    return getattr(history, name, None)
