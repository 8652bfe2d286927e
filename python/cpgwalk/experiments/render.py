"""The experiments' outputs besides the CSV: the figure in the paper's two-panel layout and the markdown summary."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .common import Verdict, column, fmt_ci, fmt_effect, fmt_num, fmt_p, perturbation_text, select, unique
from .stats import MeanCI

#: Bar colours, one per condition label in first-seen order (colour-blind safe, Okabe-Ito).
COLOURS = ("#0072B2", "#E69F00", "#009E73", "#CC79A7", "#56B4E9", "#D55E00", "#F0E442", "#000000")


@dataclass(frozen=True)
class Bar:
    """One bar of a panel: its group (x position), label (colour), interval per metric and the samples."""

    group: str
    label: str
    ci: Mapping[str, MeanCI]
    points: Mapping[str, np.ndarray]


def bar_figure(
    path: Path,
    bars: Sequence[Bar],
    panels: Sequence[tuple[str, str]],
    title: str,
    caption: str,
    ylims: Mapping[str, tuple[float, float]] | None = None,
) -> Path:
    """Writes the paper's layout: side-by-side panels (a), (b), ... of bars (mean) with 95 % CI whiskers and
    the individual samples as dots, bars grouped by ``group`` and coloured by ``label``; ``ylims`` fixes the
    y range of some panels (e.g. 0..15 steps)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    groups = list(dict.fromkeys(b.group for b in bars))
    labels = list(dict.fromkeys(b.label for b in bars))
    colour = {lab: COLOURS[i % len(COLOURS)] for i, lab in enumerate(labels)}
    per_group = max(sum(1 for b in bars if b.group == g) for g in groups)
    width = 0.8 / per_group
    fig = Figure(figsize=(5.0 * len(panels), 4.6), layout="constrained")
    FigureCanvasAgg(fig)
    rng = np.random.default_rng(0)  # horizontal jitter of the dots only
    for k, (metric, ylabel) in enumerate(panels):
        ax = fig.add_subplot(1, len(panels), k + 1)
        shown: set[str] = set()
        for gi, g in enumerate(groups):
            in_group = [b for b in bars if b.group == g]
            for j, b in enumerate(in_group):
                x = gi + (j - (len(in_group) - 1) / 2) * width
                ci = b.ci[metric]
                err = None
                if np.isfinite(ci.lo):
                    err = [[ci.mean - ci.lo], [ci.hi - ci.mean]]
                first = b.label not in shown
                shown.add(b.label)
                ax.bar(x, ci.mean, width * 0.9, color=colour[b.label], alpha=0.85, label=b.label if first else None)
                if err is not None:
                    ax.errorbar(x, ci.mean, yerr=err, color="black", capsize=4, lw=1.2)
                pts = np.asarray(b.points[metric], dtype=float)
                jitter = rng.uniform(-0.25, 0.25, pts.size) * width
                ax.scatter(x + jitter, pts, s=9, color="black", alpha=0.45, zorder=3, linewidths=0)
        if ylims and metric in ylims:
            ax.set_ylim(*ylims[metric])
        ax.set_xticks(range(len(groups)), groups)
        ax.set_ylabel(ylabel)
        ax.set_title(f"({chr(ord('a') + k)}) {ylabel}", fontsize=10)
        ax.axhline(0.0, color="0.3", lw=0.6)
        ax.grid(axis="y", alpha=0.3)
        if k == 0 and per_group > 1:
            ax.legend(fontsize=8, loc="best")
    fig.suptitle(f"{title}\n{caption}", fontsize=10)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A GitHub markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def stats_rows(
    stats: Sequence[tuple[Mapping[str, str], int, Mapping[str, MeanCI]]], metrics: Sequence[str]
) -> list[list[str]]:
    """Table rows ``[key values..., n, mean ± CI per metric]`` of :func:`~.common.group_stats` output."""
    return [[*where.values(), str(n), *(fmt_ci(ci[m]) for m in metrics)] for where, n, ci in stats]


def claims_table(verdicts: Sequence[Verdict]) -> str:
    """The claims of a summary as a table: the difference with its 95 % interval, the effect size, the raw and
    the Holm-adjusted permutation p, the verdict."""
    return markdown_table(
        ["claim", "difference [95 %]", "effect size", "p", "p (Holm)", "verdict"],
        [
            [
                v.claim.text,
                f"{fmt_num(v.difference.diff)} [{fmt_num(v.difference.lo)}, {fmt_num(v.difference.hi)}]",
                f"{'d_z' if v.difference.paired else 'g'} {fmt_effect(v.effect)}",
                fmt_p(v.p),
                fmt_p(v.p_adjusted),
                v.outcome,
            ]
            for v in verdicts
        ],
    )


def summary_markdown(
    *,
    title: str,
    paper: str,
    setup: Sequence[str],
    tables: Sequence[tuple[str, str]],
    verdicts: Sequence[Verdict],
    notes: Sequence[str],
    extra_claims: Sequence[str] = (),
    reproduce: str,
    files: Sequence[str],
) -> str:
    """The summary: the paper's claim, the set-up, the tables (heading, table), one sentence per claim
    (``verdicts``, then ``extra_claims`` already written), notes, and how to reproduce."""
    out = [f"# {title}", "", f"**The paper:** {paper}", "", "## Set-up", ""]
    out += [f"- {s}" for s in setup]
    for heading, table in tables:
        out += ["", f"## {heading}", "", table]
    out += ["", "## The paper's claims here", ""]
    if verdicts:
        out += [claims_table(verdicts), ""]
    out += [f"- {v.sentence()}" for v in verdicts]
    out += [f"- {s}" for s in extra_claims]
    if notes:
        out += ["", "## Notes", ""]
        out += [f"- {n}" for n in notes]
    out += ["", "## Reproduce", "", "```bash", reproduce, "```", ""]
    out += [f"Files: {', '.join(f'`{f}`' for f in files)}.", ""]
    return "\n".join(out)


def clearance_notes(rows: Sequence[Mapping[str, str]]) -> list[str]:
    """How many trials brought the feet closer than the distance at which the engine starts contact
    constraints between them (rapier's prediction distance: 2 mm + 0.5 m/s x dt, 2.5 mm at the `accurate`
    profile's 1 ms), and how many made them overlap, from each trial's ``foot_clearance_min``."""
    from ..sim import PHYSICS_PROFILES

    close, overlap, least = 0, 0, float("inf")
    for r in rows:
        c = float(r["foot_clearance_min"])
        if not np.isfinite(c):
            continue
        dt = float(r["dt"]) if r.get("dt") else float(PHYSICS_PROFILES[r.get("physics") or "accurate"]["dt"])
        close += c < 0.002 + 0.5 * dt
        overlap += c < 0.0
        least = min(least, c)
    if not np.isfinite(least):
        return []
    if close == 0:
        return [
            f"The feet stayed apart by more than the contact distance in every trial (closest {least * 1e3:.1f} mm)."
        ]
    return [
        f"In {close} of {len(rows)} trials the feet came closer than the contact distance (2 mm + 0.5 m/s x dt, "
        f"where the engine starts building contact constraints between the feet), {overlap} of them overlapping; "
        f"closest {least * 1e3:.2f} mm: those trials may include foot-on-foot contact."
    ]


def marking_time_notes(
    stats: Sequence[tuple[Mapping[str, str], int, Mapping[str, MeanCI]]], threshold_m_s: float = 0.01
) -> list[str]:
    """A note for each condition whose mean forward speed is below ``threshold_m_s``: its steps, if any, are
    taken in place (the step count counts touchdowns, not progress)."""
    notes = []
    for where, _, ci in stats:
        speed, steps = ci["mean_speed"].mean, ci["total_steps"].mean
        if speed < threshold_m_s:
            notes.append(
                f"{' / '.join(where.values())}: mean forward speed {fmt_num(speed)} m/s with {steps:.3f} steps: the "
                "robot does not walk forward (a step counts a touchdown of the swing foot, in place or not)."
            )
    return notes


def seed_disjointness(seeds: np.ndarray) -> str:
    """Whether the trial seeds avoid the seeds the `walk` preset was chosen on (an independent test of it)."""
    from .common import PRESET_SELECTION_SEEDS

    chosen = PRESET_SELECTION_SEEDS
    overlap = sorted({int(s) for s in seeds} & set(chosen))
    if not overlap:
        return (
            f"The trial seeds are disjoint from seeds {chosen.start}-{chosen.stop - 1}, on which the `walk` preset "
            "was chosen: its trials here are episodes it was not selected on."
        )
    return (
        f"The trial seeds include {len(overlap)} of seeds {chosen.start}-{chosen.stop - 1}, on which the `walk` "
        "preset was chosen: on those its trials are not an independent test of it."
    )


def setup_lines(rows: list, switch: str | None = None, gaits: bool = True) -> list[str]:
    """The set-up as read from the CSV: the gaits' parameters (if ``gaits``), the trials and their
    perturbations, the statistics.

    ``switch`` names the parameter the conditions differ in (printed as "on vs off").
    """
    r0 = rows[0]
    lines = []
    for g in unique(rows, "group") if gaits else []:
        p = select(rows, group=g)[0]
        sw = {k: ("on vs off" if k == switch else _onoff(p[k])) for k in ("lateral", "feedback")}
        lines.append(
            f"`{g}`: AX {float(p['ax']):g} cm, AY {float(p['ay']):g} cm, AZ {float(p['az']):g} cm, "
            f"Zc {float(p['zc']):g} cm, A_tau {float(p['a_tau']):g}, k1, k2, k3 = {float(p['k1']):g}, "
            f"{float(p['k2']):g}, {float(p['k3']):g}; lateral trajectory {sw['lateral']}, feedback {sw['feedback']}."
        )
    seeds = column(rows, "seed")
    lines.append(
        f"Trials differ by seed ({int(seeds.min())}..{int(seeds.max())}, the same seeds in every condition), which "
        f"draws: initial oscillator state u_i + U(-{float(r0['init_perturbation']):g}, "
        f"{float(r0['init_perturbation']):g}); Gaussian noise of {float(r0['sensor_noise']):g} N s.d. on each "
        f"sole-sensor reading; ground friction x U({1 - float(r0['friction_jitter']):g}, "
        f"{1 + float(r0['friction_jitter']):g})." + (f" Also: {extra}." if (extra := perturbation_text(r0)) else "")
    )
    lines.append(seed_disjointness(seeds))
    lines.append(
        f"An episode ends when its sole sensors have counted {int(float(r0['max_steps']))} steps (touchdowns), "
        f"at a fall, or after {float(r0['max_time']):g} s; total steps = min(n, {int(float(r0['max_steps']))})"
        + (
            ", n = touchdowns of the swing foot on the ground, counted from the contact forces (the sensors' own "
            "count, which the controller reads, is `sensor_steps` in the CSV; an episode its sensors end may have "
            "fewer contact steps)."
            if "sensor_steps" in r0
            else ", n = touchdowns counted from the sole sensors' reading (before contact step counting)."
        )
    )
    lines.append(
        "Intervals (95 %): Student t of the mean (mean ± t(0.975, n-1) s/√n) for unbounded quantities; Wilson "
        "for the share of trials that fell; percentile bootstrap (10,000 resamples) for step counts, which are "
        "capped, and for per-unit fall rates, written mean [lo, hi]. Claims: the difference of means with its "
        "95 % interval (of the paired differences where conditions share seeds or runs), a two-sided "
        "permutation test (sign flips of the paired differences, else relabelling), Holm's correction over "
        "all the claims of this summary, and the effect size (d_z paired, Hedges' g otherwise). A claim *holds* "
        "when its Holm-adjusted p is below 0.05 with the difference on the claimed side, is *reversed* when it "
        "is below 0.05 on the other side, and is *not resolved* otherwise."
    )
    lines.append(
        "Lateral position error Perr: the hip centre's lateral offset from the walking line; `perr_sum` sums "
        "|Perr| over the control ticks (8 ms) after the standing phase (m), `perr_mean_m` is its mean per "
        "tick (m), comparable between episodes of different lengths."
    )
    return lines


def _onoff(v: str) -> str:
    return "on" if v in ("1", "True", "true") else "off"
