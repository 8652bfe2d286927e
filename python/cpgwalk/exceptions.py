"""The exceptions of cpgwalk: every error the package raises is a :class:`CpgwalkError`.

Each class also subclasses the built-in exception a Python user would expect (``ValueError`` for a bad value,
``TypeError`` for a wrong type, ...), so ``except ValueError`` keeps working. Messages name the offending
argument and its value. The Rust extension raises these same classes (``crates/py_cpg/src/errors.rs``); this
module imports nothing, so the extension can load it while ``cpgwalk`` itself is still importing.
"""

__all__ = [
    "CpgwalkError",
    "FileError",
    "InvalidParameterError",
    "MissingExtraError",
    "MissingFileError",
    "ModelError",
    "ParameterTypeError",
    "SimulationError",
    "UnreachableError",
    "ViewerConnectionError",
]


class CpgwalkError(Exception):
    """The base class of every error cpgwalk raises."""

    def add_note(self, note: str, /) -> None:
        """Adds ``note``, except PyO3's note on an argument the extension could not convert, ``while processing
        'name'``, which becomes the start of the message instead: the conversion (``crates/py_cpg/src/conv.rs``,
        ``arg``) does not know the argument's name, PyO3 does, so ``str(error)`` reads ``name: expected a str,
        got 0.0 (float)``."""
        prefix, suffix = "while processing '", "'"
        if note.startswith(prefix) and note.endswith(suffix) and len(self.args) == 1 and isinstance(self.args[0], str):
            self.args = (f"{note[len(prefix) : -len(suffix)]}: {self.args[0]}",)
            return
        try:
            super().add_note(note)
        except AttributeError:  # Python 3.10: no notes
            pass


class InvalidParameterError(CpgwalkError, ValueError):
    """An argument out of range, not finite, of the wrong shape, or an unknown name."""


class ParameterTypeError(CpgwalkError, TypeError):
    """An argument of the wrong type, or an unknown option."""


class UnreachableError(InvalidParameterError):
    """An IK target outside the leg's workspace."""


class ModelError(CpgwalkError, ValueError):
    """A robot model (URDF or servo config) that cannot be simulated: missing joint or sensor, invalid
    numbers, unreadable file content."""


class MissingFileError(CpgwalkError, FileNotFoundError):
    """A file that cpgwalk was asked to read does not exist."""


class MissingExtraError(CpgwalkError, ImportError):
    """An optional dependency (an extra such as ``cpgwalk[viz]``) that is not installed."""


class ViewerConnectionError(CpgwalkError, ConnectionError):
    """A recording that did not reach the Rerun viewer."""


class FileError(CpgwalkError, OSError):
    """A file that cannot be read or written."""


class SimulationError(CpgwalkError, RuntimeError):
    """A simulation or integration whose state stopped being finite."""


def _describe(value: object) -> str:
    """``value`` for an error message as the extension shows one (``describe`` in ``crates/py_cpg/src/conv.rs``):
    its repr, cut at 80 characters, and its type: ``0.0 (float)``, ``array([1.+1.j]) (numpy.ndarray)``."""
    try:
        text = repr(value)
    except Exception:
        text = "<no repr>"
    if len(text) > 80:
        text = text[:77] + "..."
    t = type(value)
    name = t.__qualname__ if t.__module__ in ("builtins", "__main__") else f"{t.__module__}.{t.__qualname__}"
    return f"{text} ({name})"
