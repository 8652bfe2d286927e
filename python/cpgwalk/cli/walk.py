"""``cpgwalk walk``: simulate one walking episode, print its metrics and record it for Rerun (see ``EPILOG``)."""

from __future__ import annotations

import argparse
import os
import sys
import time
from typing import TYPE_CHECKING, Any

from . import _common

if TYPE_CHECKING:
    from ..rollout import Rollout
    from ..sim import WalkParams

#: The recording's file name in ``--out`` when no sink flag is given.
RECORDING = "walk.rrd"
#: The keys of a push in ``--json`` (the columns of ``Rollout.pushes``).
PUSH_KEYS = ("time_s", "duration_s", "fx_n", "fy_n", "fz_n")
#: Rerun application id of walk recordings.
APP_ID = "cpgwalk_walk"
DESCRIPTION = (
    "Simulate one walking episode of the CPG-driven robot, print its metrics and record it for the Rerun viewer."
)
EPILOG = f"""examples:
  cpgwalk walk                              # default gait; records {_common.default_out("walk")}/{RECORDING}
  cpgwalk walk --params best.json --spawn   # an optimizer result, straight into a viewer
  cpgwalk walk --params sec3.1 --no-lateral --json   # a preset without the lateral hip trajectory, as JSON
  cpgwalk walk --push-impulse 1.5 --roughness 5      # a random 1.5 N s push on 5 mm rough ground
"""


class _DeprecatedPreset(argparse.Action):
    """``--preset NAME``, the flag's name before ``--params`` took presets too: still accepted, with a warning."""

    def __call__(
        self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: Any, _: Any = None
    ) -> None:
        print(f"{parser.prog}: warning: --preset is deprecated; use --params {values}", file=sys.stderr)
        namespace.params = values


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> argparse.ArgumentParser:
    """Register ``walk`` on the ``cpgwalk`` subcommand parsers."""
    from ..viz.sink import add_sink_args

    p = sub.add_parser(
        "walk",
        help="simulate one walking episode, print its metrics and record it",
        description=DESCRIPTION,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    src = p.add_mutually_exclusive_group()
    _common.add_params(src)
    src.add_argument(
        "--preset", metavar="NAME", action=_DeprecatedPreset, default=argparse.SUPPRESS, help="deprecated: --params"
    )
    p.add_argument("--steps", type=int, default=15, help="end the episode after this many steps (default: 15)")
    p.add_argument("--seed", type=int, default=0, help="random seed of the episode (default: 0)")
    p.add_argument("--max-time", type=float, default=None, metavar="S", help="simulated time limit, s (default: 20)")
    _common.add_model(p)
    _common.add_physics(p, default=None, what="the episode")
    _common.add_perturbations(p)
    p.add_argument("--no-feedback", action="store_true", help="open loop: switch off the sole-force feedback")
    p.add_argument("--no-lateral", action="store_true", help="switch off the lateral hip trajectory (eq. 8)")
    p.add_argument("--json", action="store_true", help="print the result as JSON instead of a table")
    _common.add_out(p, "walk", what=f"directory of the recording {RECORDING} when no recording flag is given")
    add_sink_args(p, default_save=f"DIR/{RECORDING}")
    p.set_defaults(handler=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Run ``cpgwalk walk`` with parsed arguments; returns the exit status."""
    from .. import viz
    from ..sim import walk

    params = _switched(_common.load_params(args.params), args)
    to_out = not (args.save or args.spawn or args.connect or args.serve)
    args.sink_default_save = str(args.out / RECORDING) if to_out else None
    if not to_out:
        viz.check_sink_args(args)
    overrides = {
        k: getattr(args, k) for k in ("max_time", "physics", "dt", "perturbations") if getattr(args, k) is not None
    } | _common.perturbation_overrides(args)
    model = None if args.model is None else os.fspath(args.model)

    t0 = time.perf_counter()
    rollout = walk(params, steps=args.steps, seed=args.seed, model=model, **overrides)
    sim_wall = time.perf_counter() - t0

    if to_out:
        _common.prepare_out(args.out)
    rec = _common.open_recording(args, APP_ID, viz.make_blueprint)
    viz.log_rollout(rollout, rec, model=viz.load_model_shapes(model or rollout.model_path))
    if args.json:
        print(_common.dumps(result_dict(rollout, params, args)))
    else:
        print(metrics_table(rollout, sim_wall))
    _common.close_recording(rec, args)
    return 0


def _switched(params: WalkParams, args: argparse.Namespace) -> WalkParams:
    """``params`` with ``--no-feedback``/``--no-lateral`` applied."""
    switches = {k: False for k, off in (("feedback", args.no_feedback), ("lateral", args.no_lateral)) if off}
    return params.replace(**switches) if switches else params


def result_dict(rollout: Rollout, params: WalkParams, args: argparse.Namespace) -> dict[str, Any]:
    """What ``--json`` prints: the set-up (None: the core's default), end reason, step events and metrics."""
    return {
        "params": params.to_dict(),
        "seed": args.seed,
        "steps_requested": args.steps,
        "max_time_s": args.max_time,
        "physics": args.physics,
        "dt": args.dt,
        "model": rollout.model_path,
        "end_reason": rollout.end_reason,
        "ticks": rollout.n_ticks,
        "sim_time_s": float(rollout.time[-1]) if rollout.n_ticks else 0.0,
        "step_times_s": [float(t) for t in rollout.step_times],
        "metrics": _common.metrics_dict(rollout.metrics),
        "pushes": [dict(zip(PUSH_KEYS, map(float, p), strict=True)) for p in rollout.pushes],
        "conditions": rollout.conditions,
        "recording": _recording_target(args),
    }


def metrics_table(rollout: Rollout, sim_wall_s: float) -> str:
    """The metrics as an aligned two-column table, with the end reason and the simulation speed."""
    sim_s = float(rollout.time[-1]) if rollout.n_ticks else 0.0
    rows = [("end reason", rollout.end_reason)]
    rows += [(k, _fmt(v)) for k, v in _common.metrics_dict(rollout.metrics).items()]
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
    return str(args.save or args.sink_default_save)


def _fmt(value: Any) -> str:
    if hasattr(value, "item"):
        value = value.item()
    return f"{value:.4g}" if isinstance(value, float) else str(value)
