"""The one place that imports rerun, lazily, so ``import cpgwalk`` works without the ``viz`` extra."""

from __future__ import annotations

from typing import Any

from ..exceptions import InvalidParameterError, MissingExtraError

#: What to install when rerun is missing.
INSTALL_HINT = "cpgwalk's Rerun logging needs rerun-sdk 0.41: pip install 'cpgwalk[viz]'"


def import_rerun() -> Any:
    """Return the ``rerun`` module.

    Raises:
        MissingExtraError: rerun-sdk is not installed (the message says how to install it).
    """
    try:
        import rerun
    except ImportError as exc:
        raise MissingExtraError(INSTALL_HINT) from exc
    return rerun


def resolve_recording(rec: Any) -> Any:
    """``rec`` itself, else the active (thread-local or global) recording.

    Raises:
        InvalidParameterError: ``rec`` is None and no recording is active.
    """
    rr = import_rerun()
    if rec is None:
        rec = rr.get_data_recording()
    if rec is None:
        raise InvalidParameterError("no Rerun recording: pass rec=rr.RecordingStream(...) or call rr.init(...) first")
    return rec
