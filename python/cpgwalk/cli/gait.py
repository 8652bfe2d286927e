"""``cpgwalk gait``: the pattern generator alone (no robot): its trajectories as CSV and PNG, and their phases."""

from __future__ import annotations

import argparse

from . import _common


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> argparse.ArgumentParser:
    """Register ``gait`` on the ``cpgwalk`` subcommand parsers."""
    from ..generator import GAIT_PRESETS
    from ..oscillator import WEIGHT_VARIANTS

    p = sub.add_parser(
        "gait",
        help="generate the paper's gait trajectories as CSV and PNG",
        description="Generate the paper's gait trajectories (eqs. 1-8, no robot) and write gait.csv and gait.png.",
    )
    p.add_argument(
        "--preset", default="sec3.1", choices=sorted(GAIT_PRESETS), help="the paper's parameter set (default: sec3.1)"
    )
    p.add_argument(
        "--variant", default=WEIGHT_VARIANTS[0], choices=WEIGHT_VARIANTS, help="weight reading (default: printed)"
    )
    p.add_argument("--duration", type=float, default=None, metavar="S", help="seconds (default: 15 periods)")
    p.add_argument("--dt", type=float, default=None, metavar="S", help="step of the generator, s (default: 0.001)")
    _common.add_out(p, "gait", what="directory of gait.csv and gait.png")
    p.add_argument("--no-lateral", action="store_true", help="switch off the lateral hip trajectory (eq. 8)")
    p.set_defaults(handler=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Run ``cpgwalk gait``."""
    from ..experiments.gait import run_gait

    report = run_gait(
        preset=args.preset,
        duration=args.duration,
        dt=args.dt,
        out_dir=args.out,
        variant=args.variant,
        lateral=False if args.no_lateral else None,
    )
    print(report.summary())
    return 0
