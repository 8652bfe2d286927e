"""``cpgwalk walk``: simulate one walking episode, print its metrics and record it for Rerun (see ``EPILOG``)."""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .cli import CliError

if TYPE_CHECKING:
    from .rollout import Rollout
    from .sim import WalkParams
    from .viz import ModelShapes

#: The recording written when no sink flag is given.
DEFAULT_RECORDING = "walk.rrd"
#: The gait when neither --preset nor --params is given: ``cpgwalk.walk``'s default, a gait that walks.
DEFAULT_PRESET = "walk"
#: Rerun application id of walk recordings.
APP_ID = "cpgwalk_walk"
DESCRIPTION = (
    "Simulate one walking episode of the CPG-driven robot, print its metrics and record it for the Rerun viewer."
)
EPILOG = """examples:
  cpgwalk walk                              # default gait; records walk.rrd, open it with: rerun walk.rrd
  cpgwalk walk --params best.json --spawn   # an optimizer result, straight into a viewer
  cpgwalk walk --no-lateral --json          # without the lateral hip trajectory, metrics as JSON
"""


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> argparse.ArgumentParser:
    """Register ``walk`` on the ``cpgwalk`` subcommand parsers."""
    from .viz.sink import add_sink_args

    p = sub.add_parser(
        "walk",
        help="simulate one walking episode, print its metrics and record it",
        description=DESCRIPTION,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    src = p.add_mutually_exclusive_group()
    src.add_argument("--preset", metavar="NAME", help=f"a named parameter set ({_preset_help()})")
    src.add_argument(
        "--params",
        metavar="FILE.json",
        type=Path,
        help='WalkParams fields as JSON, directly or under "params" (an optimizer\'s best.json)',
    )
    p.add_argument("--steps", type=int, default=15, help="end the episode after this many steps (default: 15)")
    p.add_argument("--seed", type=int, default=0, help="random seed of the episode (default: 0)")
    p.add_argument(
        "--max-time",
        type=float,
        default=None,
        metavar="S",
        help=f"simulated time limit, s (default: {_default_max_time()})",
    )
    p.add_argument("--model", type=Path, default=None, metavar="URDF", help="robot model (default: built-in hsr9)")
    p.add_argument(
        "--physics",
        default=None,
        metavar="PROFILE",
        help="physics profile: reference, accurate or fast (default: accurate)",
    )
    p.add_argument("--no-feedback", action="store_true", help="open loop: switch off the sole-force feedback")
    p.add_argument("--no-lateral", action="store_true", help="switch off the lateral hip trajectory (eq. 8)")
    p.add_argument("--json", action="store_true", help="print the result as JSON instead of a table")
    add_sink_args(p, default_save=DEFAULT_RECORDING)
    p.set_defaults(handler=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Run ``cpgwalk walk`` with parsed arguments; returns the exit status."""
    import cpgwalk

    from . import viz

    params = load_params(args)
    if args.steps < 1:
        raise CliError(f"--steps must be at least 1, got {args.steps}")
    if args.model is not None and not args.model.is_file():
        raise CliError(f"--model {args.model}: no such file")
    viz.check_sink_args(args)
    kwargs: dict[str, Any] = {"steps": args.steps, "seed": args.seed}
    if args.max_time is not None:
        kwargs["max_time"] = args.max_time
    if args.model is not None:
        kwargs["model"] = str(args.model)
    if args.physics is not None:
        kwargs["physics"] = args.physics

    t0 = time.perf_counter()
    rollout = cpgwalk.walk(params, **kwargs)
    sim_wall = time.perf_counter() - t0

    where = viz.sink_description(args)
    try:
        rec = viz.open_sink(args, APP_ID, blueprint=viz.make_blueprint())
    except ImportError as exc:
        raise CliError(str(exc)) from None
    if where:
        print(f"recording: {where}", file=sys.stderr)
    viz.log_rollout(rollout, rec, model=model_shapes_for(rollout, args.model))
    if args.json:
        print(json.dumps(result_dict(rollout, params, args), indent=2, allow_nan=False))
    else:
        print(metrics_table(rollout, sim_wall))
    viz.close_sink(rec, args)
    return 0


def load_params(args: argparse.Namespace) -> WalkParams:
    """The WalkParams of ``--preset``/``--params`` (default preset otherwise), with the on/off switches applied."""
    import cpgwalk

    if args.params is not None:
        params = params_from_file(args.params)
    else:
        name = args.preset or DEFAULT_PRESET
        try:
            params = cpgwalk.WalkParams.preset(name)
        except ValueError as exc:
            raise CliError(f"--preset {name}: {_message(exc)}") from None
    switches = {}
    if args.no_feedback:
        switches["feedback"] = False
    if args.no_lateral:
        switches["lateral"] = False
    return params.replace(**switches) if switches else params


def params_from_file(path: Path) -> WalkParams:
    """WalkParams from a JSON file holding its fields, directly or under a ``"params"`` key.

    Raises:
        CliError: the file is missing or unreadable, not JSON, not an object, or has unknown or invalid fields.
    """
    import cpgwalk

    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise CliError(f"--params {path}: cannot read: {exc.strerror or exc}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise CliError(f"--params {path}: not valid JSON: {exc}") from None
    if isinstance(data, dict) and isinstance(data.get("params"), dict):
        data = data["params"]
    if not isinstance(data, dict):
        raise CliError(f"--params {path}: expected a JSON object of WalkParams fields, got {type(data).__name__}")
    known = {f.name for f in dataclasses.fields(cpgwalk.WalkParams)}
    unknown = sorted(set(data) - known)
    if unknown:
        fields = ", ".join(sorted(known))
        raise CliError(f"--params {path}: unknown field(s) {', '.join(unknown)}; WalkParams has {fields}")
    try:
        return cpgwalk.WalkParams(**data).validate()
    except (TypeError, ValueError) as exc:
        raise CliError(f"--params {path}: {_message(exc)}") from None


def model_shapes_for(rollout: Rollout, model: Path | None) -> ModelShapes:
    """The drawable shapes of the model the episode ran: the ``--model`` file, else the rollout's model."""
    from . import viz

    return viz.load_model_shapes(model if model is not None else rollout.model_path)


def result_dict(rollout: Rollout, params: WalkParams, args: argparse.Namespace) -> dict[str, Any]:
    """What ``--json`` prints: the set-up, end reason, step events and metrics (non-finite numbers as null)."""
    return {
        "params": _jsonable(params.to_dict()),
        "seed": args.seed,
        "steps_requested": args.steps,
        "max_time_s": args.max_time if args.max_time is not None else _default_max_time(),
        "model": rollout.model_path,
        "end_reason": rollout.end_reason,
        "ticks": rollout.n_ticks,
        "sim_time_s": _jsonable(float(rollout.time[-1]) if rollout.n_ticks else 0.0),
        "step_times_s": _jsonable([float(t) for t in rollout.step_times]),
        "metrics": _jsonable(dict(rollout.metrics)),
        "recording": _recording_target(args),
    }


def metrics_table(rollout: Rollout, sim_wall_s: float) -> str:
    """The metrics as an aligned two-column table, with the end reason and the simulation speed."""
    sim_s = float(rollout.time[-1]) if rollout.n_ticks else 0.0
    rows = [("end reason", rollout.end_reason)]
    rows += [(k, _fmt(v)) for k, v in rollout.metrics.items()]
    speed = f"{sim_s / sim_wall_s:.0f}x real time" if sim_wall_s > 0 else "n/a"
    rows.append(("simulated", f"{sim_s:.3f} s in {sim_wall_s:.3f} s ({speed})"))
    width = max(len(k) for k, _ in rows)
    return "\n".join(f"{k:<{width}}  {v}" for k, v in rows)


def _recording_target(args: argparse.Namespace) -> str | None:
    if args.spawn:
        return "spawn"
    if args.connect:
        return str(args.connect)
    if args.serve:
        return "serve"
    return str(args.save or DEFAULT_RECORDING)


def _default_max_time() -> float:
    """``cpgwalk.walk``'s own time limit, s."""
    import inspect

    from .sim import walk

    return float(inspect.signature(walk).parameters["max_time"].default)


def _preset_help() -> str:
    from .sim import PRESETS

    return f"one of {', '.join(PRESETS)}; default {DEFAULT_PRESET}"


def _jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):  # numpy scalar
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _fmt(value: Any) -> str:
    if hasattr(value, "item"):
        value = value.item()
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def _message(exc: BaseException) -> str:
    """An exception's text on one line (KeyError's str() adds quotes)."""
    text = exc.args[0] if isinstance(exc, KeyError) and exc.args else str(exc)
    return " ".join(str(text).split())
