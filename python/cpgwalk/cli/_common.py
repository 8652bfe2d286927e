"""What the ``cpgwalk`` commands share, so that a flag means the same in every command that has it.

The flags (``--params``, ``--model``, ``--physics``, ``--dt``, ``--threads``, ``--out``), reading walking
parameters from a preset name or a JSON file, the output-directory rule, opening a Rerun recording, and JSON
output. Command modules import this module and nothing of each other.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..exceptions import CpgwalkError

if TYPE_CHECKING:
    from ..sim import WalkParams

#: The parameters when ``--params`` is not given: ``cpgwalk.walk``'s default, a gait that walks.
DEFAULT_PARAMS = "walk"
#: Parent of every command's default output directory.
RUNS_DIR = Path("runs")
#: The output rule, stated in ``cpgwalk --help``.
OUT_RULE = (
    "Output: a command that writes files writes them into --out DIR, created if missing; the default is "
    f"{RUNS_DIR}/<command> ({RUNS_DIR}/experiment-<name> for an experiment). Rerun recordings go where "
    "--save/--spawn/--connect/--serve say."
)


class CliError(CpgwalkError):
    """A mistake only the command line can see (a flag's syntax, a parameter file's layout); reported like every
    other :class:`~cpgwalk.CpgwalkError`, as one line with exit status 2."""


def plain_help(text: str) -> str:
    """``text`` as argparse help that is not a template: argparse %-formats help strings (for ``%(default)s``), so
    a literal ``%`` ("95 % intervals") must be doubled or ``--help`` crashes. Help taken from data (a benchmark's or
    an experiment's summary) goes through this."""
    return text.replace("%", "%%")


def message(exc: BaseException) -> str:
    """An exception's text on one line, so that every error the CLI reports is one line."""
    text = exc.args[0] if isinstance(exc, KeyError) and exc.args else str(exc)
    return " ".join(str(text).split()) or type(exc).__name__


# --- flags -------------------------------------------------------------------------------------------------


def add_params(parser: argparse.ArgumentParser | Any, *, what: str = "walking parameters") -> None:
    """``--params PRESET|FILE``: one flag for both ways of naming a gait, read by :func:`load_params`."""
    from ..sim import PRESETS

    parser.add_argument(
        "--params",
        metavar="PRESET|FILE",
        default=DEFAULT_PARAMS,
        help=(
            f"{what}: a preset ({', '.join(PRESETS)}) or a JSON file of WalkParams fields, directly or under "
            f'"params" (an optimizer\'s best.json) (default: {DEFAULT_PARAMS})'
        ),
    )


def add_model(parser: argparse.ArgumentParser | Any) -> None:
    """``--model URDF``: the robot every episode of the command simulates."""
    parser.add_argument(
        "--model", type=Path, default=None, metavar="URDF", help="robot model, a URDF file (default: built-in hsr9)"
    )


def add_physics(
    parser: argparse.ArgumentParser | Any, *, default: str | None, what: str, dt_what: str | None = None
) -> None:
    """``--physics PROFILE`` and ``--dt S`` of the episodes ``what`` (``dt_what``) names; ``default`` None leaves
    the profile to the core (``accurate``)."""
    from ..sim import PHYSICS_PROFILES

    parser.add_argument(
        "--physics",
        default=default,
        metavar="PROFILE",
        help=f"physics profile of {what}: {', '.join(PHYSICS_PROFILES)} (default: {default or 'accurate'})",
    )
    parser.add_argument(
        "--dt",
        type=float,
        default=None,
        metavar="S",
        help=f"physics time step of {dt_what or what}, s, overriding the profile's (default: the profile's)",
    )


#: The perturbation flags: (flag, EpisodeOptions field, type, metavar, factor to SI, help). The CLI takes
#: slopes in degrees and roughness in millimetres (the units a reader of a robot's spec sheet uses); the
#: options are SI.
PERTURBATION_FLAGS: tuple[tuple[str, str, type, str, float, str], ...] = (
    (
        "--push-impulse",
        "push_impulse",
        float,
        "NS",
        1.0,
        "random pushes on the torso of this impulse, N s (one push if --push-count is not given)",
    ),
    ("--push-count", "push_count", int, "N", 1.0, "random pushes per episode, in random directions at random times"),
    (
        "--push-window",
        "push_window",
        float,
        "S",
        1.0,
        "two numbers: when a random push may start, from and to, s (default: 2 6)",
    ),
    (
        "--slope",
        "slope_pitch",
        float,
        "DEG",
        math.pi / 180.0,
        "ground slope along the walking direction, degrees, > 0 uphill",
    ),
    (
        "--slope-roll",
        "slope_roll",
        float,
        "DEG",
        math.pi / 180.0,
        "ground slope across it, degrees, > 0 rising to the left",
    ),
    ("--roughness", "roughness", float, "MM", 1e-3, "uneven ground: the height range of a seeded height field, mm"),
    ("--payload", "payload", float, "KG", 1.0, "a mass on the torso, kg"),
    ("--friction-jitter", "friction_jitter", float, "J", 1.0, "ground friction x U(1 - J, 1 + J)"),
    ("--sensor-noise", "sensor_noise", float, "N", 1.0, "Gaussian noise on each sole-sensor reading, N s.d."),
    ("--sensor-delay", "sensor_delay", float, "S", 1.0, "sole-sensor delay, s (whole control periods)"),
    ("--sensor-dropout", "sensor_dropout", float, "P", 1.0, "probability that a sensor reading is lost in a tick"),
    ("--kp-spread", "kp_spread", float, "S", 1.0, "servo gains x U(1 - S, 1 + S), per servo"),
    ("--strength-spread", "strength_spread", float, "S", 1.0, "servo torque limits x U(1 - S, 1 + S), per servo"),
)


def add_perturbations(parser: argparse.ArgumentParser | Any, *, default: str | None = None) -> None:
    """``--perturbations NAME`` and one flag per perturbation (:data:`PERTURBATION_FLAGS`), which override the
    set's values; every random one is drawn from the episode's seed."""
    from ..sim import PERTURBATIONS

    parser.add_argument(
        "--perturbations",
        default=None,
        metavar="NAME",
        help=f"a named perturbation set: {', '.join(PERTURBATIONS)} (default: {default or 'nominal'})",
    )
    for flag, _, kind, metavar, _, text in PERTURBATION_FLAGS:
        nargs = 2 if flag == "--push-window" else None
        parser.add_argument(flag, type=kind, nargs=nargs, default=None, metavar=metavar, help=text)


def perturbation_overrides(args: argparse.Namespace) -> dict[str, Any]:
    """The EpisodeOptions fields the perturbation flags set, in SI (``--push-impulse`` alone means one push)."""
    out: dict[str, Any] = {}
    for flag, field, _, _, factor, _ in PERTURBATION_FLAGS:
        value = getattr(args, flag[2:].replace("-", "_"), None)
        if value is None:
            continue
        if isinstance(value, list):
            out[field] = tuple(float(v) * factor for v in value)
        elif isinstance(value, int) and not isinstance(value, bool) and factor == 1.0:
            out[field] = value
        else:
            out[field] = float(value) * factor
    if "push_impulse" in out and "push_count" not in out:
        out["push_count"] = 1
    return out


def add_threads(parser: argparse.ArgumentParser | Any, *, what: str = "worker threads") -> None:
    """``--threads N``: 0 or absent is every core, as everywhere in cpgwalk."""
    parser.add_argument(
        "--threads", type=int, default=None, metavar="N", help=f"{what}; 0: all cores (default: all cores)"
    )


def add_ray(parser: argparse.ArgumentParser | Any) -> None:
    """``--ray [ADDRESS]``: simulate the optimizations' episodes on Ray actors (:mod:`cpgwalk.parallel`)."""
    parser.add_argument(
        "--ray",
        nargs="?",
        const="",
        default=None,
        metavar="ADDRESS",
        help=(
            "simulate the episodes on Ray actors, one core each (pip install 'cpgwalk[ray]'): on the cluster at "
            "ADDRESS (auto, ray://host:10001, ...), else RAY_ADDRESS, else a local Ray; the results are the same"
        ),
    )


def executor_of(args: argparse.Namespace) -> str | None:
    """The ``executor=`` argument of ``--ray [ADDRESS]`` (``None``: threads in this process)."""
    address = getattr(args, "ray", None)
    if address is None:
        return None
    if not address:
        return "ray"
    return address if address.startswith("ray://") else f"ray:{address}"


def default_out(command: str) -> Path:
    """The output directory of ``command`` when ``--out`` is not given (see :data:`OUT_RULE`)."""
    return RUNS_DIR / command


def add_out(parser: argparse.ArgumentParser | Any, command: str, *, what: str = "output directory") -> None:
    """``--out DIR`` with the default of :func:`default_out`."""
    default = default_out(command)
    parser.add_argument(
        "--out", type=Path, default=default, metavar="DIR", help=f"{what}, created if missing (default: {default})"
    )


def prepare_out(out: Path, results: tuple[str, ...] = (), *, force: bool = False, resume: bool = False) -> Path:
    """Creates ``out`` (and its parents) before a long run, so that a bad path fails first.

    A folder that already holds one of ``results`` (the files of a finished or interrupted run) is refused
    unless the run continues it (``resume``) or ``force`` says to replace them: a second run never silently
    overwrites the first.

    Raises:
        CliError: ``out`` holds results and neither ``resume`` nor ``force`` is set.
    """
    found = [r for r in results if (out / r).exists()]
    if found and not (force or resume):
        raise CliError(
            f"--out {out} already holds a run ({', '.join(found)}): choose another --out, or pass --force to "
            "replace it" + (" (or --resume its checkpoint.json to continue it)" if "checkpoint.json" in found else "")
        )
    out.mkdir(parents=True, exist_ok=True)
    return out


# --- walking parameters ------------------------------------------------------------------------------------


def load_params(spec: str) -> WalkParams:
    """The WalkParams ``--params`` names: a preset name, else a JSON file (see
    :func:`cpgwalk.experiments.common.params_from_file`).

    Raises:
        CliError: neither a preset nor a file. CpgwalkError: an unreadable or invalid parameter file.
    """
    from ..experiments.common import is_params_file, params_from_spec

    try:
        return params_from_spec(spec)
    except CpgwalkError as exc:
        if is_params_file(spec):
            raise  # the file's own error, naming it
        raise CliError(f"--params {spec}: no such file, and {message(exc)}") from None


# --- recordings --------------------------------------------------------------------------------------------


def open_recording(args: argparse.Namespace, app_id: str, blueprint: Callable[[], Any]) -> Any:
    """The Rerun recording the sink flags (or the command's default file) ask for, or None if none.

    ``blueprint`` is called only when there is a recording, so that a run without one never needs rerun-sdk.

    Raises:
        CliError: rerun-sdk is not installed.
    """
    from .. import viz

    if not (args.save or args.spawn or args.connect or args.serve or getattr(args, "sink_default_save", None)):
        return None
    try:
        rec = viz.open_sink(args, app_id, blueprint=blueprint())
    except ImportError as exc:
        raise CliError(message(exc)) from None
    where = viz.sink_description(args)
    if rec is not None and where:
        print(f"recording: {where}", file=sys.stderr)
    return rec


def close_recording(rec: Any, args: argparse.Namespace) -> None:
    """Finishes the recording (a saved file is complete when this returns)."""
    from .. import viz

    viz.close_sink(rec, args)


# --- JSON --------------------------------------------------------------------------------------------------


def metrics_dict(metrics: Mapping[str, Any] | Any) -> dict[str, Any]:
    """An episode's metrics as a plain dict, from a mapping or a record with ``to_dict()``."""
    to_dict = getattr(metrics, "to_dict", None)
    return dict(to_dict() if callable(to_dict) else metrics)


def jsonable(value: Any) -> Any:
    """``value`` with NumPy scalars and arrays as Python numbers and lists, non-finite floats as None (JSON has
    no NaN)."""
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        return jsonable(value.tolist())
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def dumps(value: Any, *, indent: int | None = 2) -> str:
    """``value`` as strict JSON text (see :func:`jsonable`)."""
    return json.dumps(jsonable(value), indent=indent, allow_nan=False)
