"""The paper's gait trajectories (eqs. 1-8, no robot), written as CSV and PNG (``cpgwalk gait``).

Runs the pattern generator of a preset (``cpgwalk.GAIT_PRESETS``) without feedback and writes into ``out_dir``:

- ``gait.csv``: ``time_s, o1..o6, PLX_m, PRX_m, PLZ_m, PRZ_m, PCOHY_m``, one row per step (after the step);
- ``gait.png``: the oscillator outputs and the five trajectories (m) over time.

It measures the period and the paper's two phase conditions (X-Z lag, paper pi/2; Z-COHY lag, paper 0)
after a transient of five nominal periods, and whether the lifted foot swings forward (:class:`GaitReport`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..analysis import GaitPhases, gait_phases
from ..generator import GaitTrajectory, PatternGenerator

__all__ = ["CSV_COLUMNS", "GaitReport", "run_gait"]

#: Columns of ``gait.csv``.
CSV_COLUMNS = ("time_s", "o1", "o2", "o3", "o4", "o5", "o6", "PLX_m", "PRX_m", "PLZ_m", "PRZ_m", "PCOHY_m")
#: Period per unit A_tau, roughly (0.543 s printed, 0.513 s w15): sizes the default duration and transient.
NOMINAL_PERIOD_PER_A_TAU = 0.55
#: Nominal periods of transient discarded before measuring, and of the default duration.
TRANSIENT_PERIODS, DEFAULT_PERIODS = 5, 15


@dataclass(frozen=True)
class GaitReport:
    """What :func:`run_gait` wrote and measured.

    Attributes:
        preset: preset name. variant: weight reading.
        duration: simulated time, s. dt: step, s. rows: CSV rows.
        transient: time discarded before measuring, s.
        phases: measured period and lags, or None if the run was too short to measure.
        lifted_forward: fraction of the left foot's lifted time (PLZ < PRZ) during which PLX increases.
        csv_path, png_path: the files written.
    """

    preset: str
    variant: str
    duration: float
    dt: float
    rows: int
    transient: float
    phases: GaitPhases | None
    lifted_forward: float | None
    csv_path: Path
    png_path: Path

    def summary(self) -> str:
        """Human-readable lines: files, period and phase lags next to the paper's values."""
        lines = [
            f"gait: preset {self.preset}, weights {self.variant}, {self.duration:g} s at dt = {self.dt:g} s",
            f"  wrote {self.csv_path} ({self.rows} rows) and {self.png_path}",
        ]
        if self.phases is None:
            lines.append(f"  not measured: fewer than two whole periods after the {self.transient:g} s transient")
            return "\n".join(lines)
        p = self.phases
        lines += [
            f"  measured after {self.transient:g} s of transient:",
            f"    period            {p.period:.4f} s",
            f"    X-Z lag           {p.xz_lag_deg:7.2f} deg (Z = o3-o4 behind X = o1-o2; paper asks 90)",
            f"    Z-COHY lag        {p.z_cohy_lag_deg:7.2f} deg (COHY = o5-o6 behind Z; paper asks 0)",
        ]
        if self.lifted_forward is not None:
            direction = "forward" if self.lifted_forward > 0.5 else "backward"
            lines.append(
                f"    lifted left foot  swings {direction}: PLX increases {100 * self.lifted_forward:.0f}% of the lift"
            )
        return "\n".join(lines)


def write_csv(path: Path, traj: GaitTrajectory) -> None:
    """Write ``traj`` with :data:`CSV_COLUMNS`."""
    table = np.column_stack([traj.time, traj.oscillator, traj.commanded])
    np.savetxt(path, table, delimiter=",", header=",".join(CSV_COLUMNS), comments="", fmt="%.9g")


def plot(path: Path, traj: GaitTrajectory, title: str, transient: float) -> None:
    """Write a PNG of the outputs and trajectories (Agg canvas, no global pyplot state)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(12, 8.5), layout="constrained")
    FigureCanvasAgg(fig)
    ax_o, ax_x, ax_z = fig.subplots(3, 1, sharex=True)
    t = traj.time
    for i in range(6):
        # o5, o6 dashed: with the paper's weights they coincide with o3, o4 on the limit cycle.
        ax_o.plot(t, traj.oscillator[:, i], lw=1.0, ls="--" if i >= 4 else "-", label=f"o{i + 1}")
    ax_o.set_ylabel("oscillator output o_i (-)")
    ax_x.plot(t, traj.plx, label="PLX (left ankle)")
    ax_x.plot(t, traj.prx, label="PRX (right ankle)")
    ax_x.plot(t, traj.pcohy, label="PCOHY (hip centre,\n+ = toward right foot)")
    ax_x.set_ylabel("sagittal / lateral (m)")
    ax_z.plot(t, traj.plz, label="PLZ (left)")
    ax_z.plot(t, traj.prz, label="PRZ (right)")
    ax_z.set_ylabel("hip to ankle, vertical (m)\n(smaller = foot lifted)")
    ax_z.set_xlabel("time (s)")
    for ax in (ax_o, ax_x, ax_z):
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
        ax.axvspan(0.0, transient, color="0.9", zorder=0)
        ax.grid(alpha=0.3)
    fig.suptitle(title, fontsize=10)
    fig.savefig(path, dpi=100)


def lifted_forward_fraction(traj: GaitTrajectory, start: int) -> float | None:
    """Fraction of the samples with the left foot lifted (PLZ < PRZ, i.e. PLZ < Zc) during which PLX increases."""
    lifted = traj.plz[start:-1] < traj.prz[start:-1]
    if not lifted.any():
        return None
    increasing = np.diff(traj.plx[start:]) > 0.0
    return float(np.mean(increasing[lifted]))


def run_gait(
    preset: str = "sec3.1",
    duration: float | None = None,
    dt: float | None = None,
    out_dir: str | Path = "out/gait",
    variant: str | None = None,
    lateral: bool | None = None,
) -> GaitReport:
    """Generate a preset's gait, write ``gait.csv`` and ``gait.png`` into ``out_dir`` and measure it.

    Args:
        preset: a key of ``GAIT_PRESETS``.
        duration: simulated time, s; default 15 nominal periods (0.55 A_tau s each).
        dt: step, s [``PatternGenerator.run``'s, 1 ms].
        out_dir: created if missing.
        variant: weight reading, ``"printed"`` [default] or ``"w15"``.
        lateral: override the preset's eq. (8) switch.

    Raises:
        InvalidParameterError: unknown preset or variant, invalid duration or dt. OSError: cannot write.
    """
    g = PatternGenerator.preset(preset, variant=variant, lateral=lateral)
    period_guess = NOMINAL_PERIOD_PER_A_TAU * g.a_tau
    if duration is None:
        duration = round(DEFAULT_PERIODS * period_guess, 1)
    traj = g.run(duration, dt)
    transient = min(TRANSIENT_PERIODS * period_guess, 0.5 * duration)
    start = min(math.ceil(transient / traj.dt), len(traj) - 1)
    try:
        phases: GaitPhases | None = gait_phases(traj.oscillator[start:], traj.dt)
    except ValueError:
        phases = None
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    csv_path, png_path = out / "gait.csv", out / "gait.png"
    write_csv(csv_path, traj)
    title = (
        f"cpgwalk gait: preset {preset} (AX {g.ax:g}, AY {g.ay:g}, AZ {g.az:g}, Zc {g.zc:g} cm, "
        f"A_tau {g.a_tau:g}, lateral {'on' if g.lateral else 'off'}), {g.variant} weights, no feedback"
    )
    if phases is not None:
        title += (
            f"\nperiod {phases.period:.3f} s, X-Z lag {phases.xz_lag_deg:.1f} deg (paper 90), "
            f"Z-COHY lag {phases.z_cohy_lag_deg:.1f} deg (paper 0); shaded: transient"
        )
    plot(png_path, traj, title, transient)
    return GaitReport(
        preset=preset,
        variant=str(g.variant),
        duration=duration,
        dt=traj.dt,
        rows=len(traj),
        transient=transient,
        phases=phases,
        lifted_forward=lifted_forward_fraction(traj, start),
        csv_path=csv_path,
        png_path=png_path,
    )
