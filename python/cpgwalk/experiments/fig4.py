"""Fig. 4: the sole-force feedback pathways (eqs. 9-14) on vs off.

At the paper's AX 3.0, A_tau 1.5, AZ 1.2 (preset ``sec3.2``: AY 3 cm and Zc 20 cm assumed; the paper's
gains are not printed, so the ``walk`` gains k1, k2, k3 = -0.10, -0.05, -0.40 are used) and at ``walk``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from . import onoff
from .common import Log, Result

NAME = "fig4"
TITLE = "Fig. 4: sensory feedback on vs off"
SUMMARY = "feedback pathways (eqs. 9-14) on vs off at sec3.2 and walk: total steps and lateral error"

SPEC = onoff.OnOffSpec(
    name=NAME,
    title=TITLE,
    switch="feedback",
    subject="the feedback pathways",
    paper=(
        "Sec. 3.2, Fig. 4 (AX = 3.0, A_tau = 1.5, AZ = 1.2, faster than Sec. 3.1): with the sensory "
        "feedback pathways, the total number of steps increased and the position error along the lateral "
        "direction decreased."
    ),
    on_label="feedback on",
    off_label="feedback off",
)


@dataclass(frozen=True)
class Config(onoff.OnOffConfig):
    """Fig. 4's size and set-up; see :class:`~cpgwalk.experiments.onoff.OnOffConfig`."""

    gaits: tuple[str, ...] = ("sec3.2", "walk")
    out: Path = Path("out/experiments/fig4")


def run(config: Config | None = None, *, log: Log | None = None, executor: Any = None) -> Result:
    """Runs Fig. 4: every trial, then the CSV, figure and summary in ``config.out``; ``log`` receives
    progress lines; ``executor``: where the trials run (:mod:`cpgwalk.parallel`), the rows do not depend on it."""
    return onoff.run(SPEC, config or Config(), log, executor=executor)


def report(out: Path) -> Result:
    """Rewrites the figure and summary from ``out/trials.csv``."""
    return onoff.report_from_csv(SPEC, Path(out))
