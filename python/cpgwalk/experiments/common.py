"""What every experiment shares: seeded trials run in parallel, the trial CSV, and the paper's claims judged.

A *trial* is one episode of one *condition* (a gait and a switch setting) with one seed. Trials of a
condition differ only by their seed, which draws the perturbations of :class:`Perturbations` (all in the
simulation's :class:`~cpgwalk.sim.EpisodeOptions`); trial ``i`` of every condition uses the same seed, so
the conditions meet the same perturbations.
"""

from __future__ import annotations

import csv
import dataclasses
import functools
import json
import math
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from .. import _core
from ..exceptions import CpgwalkError, FileError, InvalidParameterError, _describe
from ..sim import END_FALL, PERTURBATIONS, PRESETS, EpisodeOptions, WalkParams, _params, walk_many
from .stats import (
    LEVEL,
    Difference,
    MeanCI,
    bootstrap_ci,
    bootstrap_difference,
    effect_size,
    holm,
    mean_ci,
    paired_difference,
    permutation_p,
    welch_difference,
    wilson_ci,
)

#: First trial seed of the experiments that evaluate presets: the `walk` preset was chosen on seeds 0-7
#: (docs/model/robot.md, Presets), so its evaluations start far from them.
TRIAL_SEED = 1000
#: The seeds the `walk` preset was chosen on.
PRESET_SELECTION_SEEDS = range(0, 8)


#: A progress sink: receives one line of text (the CLI prints it to stderr).
Log = Callable[[str], None]
#: Name of the trial table every experiment writes.
TRIALS_CSV = "trials.csv"
#: Name of the figure every experiment writes.
FIGURE_PNG = "figure.png"
#: Name of the markdown summary every experiment writes.
SUMMARY_MD = "summary.md"
#: Name of the experiment's configuration, as run.
CONFIG_JSON = "config.json"
#: Walking-parameter fields written with each trial: the core's :class:`WalkParams` fields up to ``feedback``
#: (the paper's eight, ``lateral`` and ``feedback``; ``variant``, ``beta`` and ``u0`` are not varied).
PARAM_COLUMNS = _core.WALK_PARAM_NAMES[: _core.WALK_PARAM_NAMES.index("feedback") + 1]
#: The network's constants of a trial's gait beside its parameters: the weight reading and Matsuoka's beta, u0.
NETWORK_COLUMNS = ("variant", "beta", "u0")
#: Derived per-trial columns: the paper's total steps (from contact, :func:`total_steps`), the steps the sole
#: sensors counted, the fall flag, the per-tick lateral error (m) and the heading drift in degrees. The speed is
#: the rollout's ``mean_speed`` (m/s).
DERIVED_COLUMNS = (
    "total_steps",
    "sensor_steps",
    "fell",
    "perr_mean_m",
    "heading_drift_deg",
    "froude",
    "cost_of_transport",
)
#: The least forward distance of the walking part for which a cost of transport is computed, m.
COT_MIN_DISTANCE_M = 0.01


def total_steps(metrics: Mapping[str, float], max_steps: int) -> int:
    """The paper's total number of steps, min(n, ``max_steps``), with n the touchdowns of the swing foot counted
    from the true contact forces (the metric ``contact_steps``): what the robot did, not what its sole sensors
    told the controller (their count, ``steps``, ends the episode and depends on the sensor model)."""
    return min(int(metrics["contact_steps"]), int(max_steps))


def cost_of_transport(metrics: Mapping[str, float], weight_n: float) -> float:
    """The mechanical cost of transport of an episode's walking part (after the stand and the ramp): the servos'
    positive work over the weight times the forward distance, positive_work / (m g d); NaN where the engine
    gives no work or the robot walked less than :data:`COT_MIN_DISTANCE_M` forward (the ratio is then
    meaningless). ``weight_n``: m g of the robot and its payload, N."""
    d, w = float(metrics["walking_distance"]), float(metrics["positive_work"])
    if not (d >= COT_MIN_DISTANCE_M and math.isfinite(w)):
        return math.nan
    return w / (weight_n * d)


def weight_of(model: str | None, payload_kg: float = 0.0, gravity: float = 9.81) -> float:
    """m g of the robot of ``model`` (``None``: the built-in one) with a payload, N."""
    return (_mass(model) + payload_kg) * gravity


@functools.lru_cache(maxsize=16)
def _mass(model: str | None) -> float:
    return float((_core.Model(model) if model else _core.Model()).total_mass)


_TRIALS = PERTURBATIONS["trials"]


@dataclass(frozen=True)
class Perturbations:
    """The differences between trials and the nominal robot on flat ground, drawn from each trial's seed by the
    simulation where random (the options of the same names of :class:`~cpgwalk.sim.EpisodeOptions`, which
    documents each). The defaults are the ``trials`` set of :data:`~cpgwalk.sim.PERTURBATIONS`;
    :meth:`named` gives another set.

    Attributes:
        init_perturbation: Amplitude of the uniform change of each oscillator inner state u_i at the start.
        sensor_noise: Standard deviation of the Gaussian noise on every sole-sensor reading, N (the robot
            weighs 37.8 N, about 4.7 N per sensor when standing).
        friction_jitter: The ground friction (1.0) is multiplied by a uniform draw in [1 - j, 1 + j].
        sensor_dropout: Probability that a sensor reading is lost in a tick.
        sensor_delay: Sensor delay, s.
        roughness: Height range of the uneven ground, m.
        slope_pitch: Ground slope along the walking direction, rad (> 0 uphill).
        slope_roll: Ground slope across it, rad (> 0 rising to the left).
        payload: Mass on the torso, kg.
        kp_spread: Relative spread of the servo gains.
        strength_spread: Relative spread of the servo torque limits.
        push_count: Random pushes per episode.
        push_impulse: Impulse of each, N s.
        push_impulse_spread: Its relative spread.
        push_duration: Duration of each, s.
        push_window: When they may start, ``(from, to)`` s.
    """

    init_perturbation: float = _TRIALS["init_perturbation"]
    sensor_noise: float = _TRIALS["sensor_noise"]
    friction_jitter: float = _TRIALS["friction_jitter"]
    sensor_dropout: float = _TRIALS["sensor_dropout"]
    sensor_delay: float = _TRIALS["sensor_delay"]
    roughness: float = _TRIALS["roughness"]
    slope_pitch: float = _TRIALS["slope_pitch"]
    slope_roll: float = _TRIALS["slope_roll"]
    payload: float = _TRIALS["payload"]
    kp_spread: float = _TRIALS["kp_spread"]
    strength_spread: float = _TRIALS["strength_spread"]
    push_count: int = _TRIALS["push_count"]
    push_impulse: float = _TRIALS["push_impulse"]
    push_impulse_spread: float = _TRIALS["push_impulse_spread"]
    push_duration: float = _TRIALS["push_duration"]
    push_window: tuple[float, float] = tuple(_TRIALS["push_window"])  # type: ignore[assignment]

    @classmethod
    def named(cls, name: str, **changes: Any) -> Perturbations:
        """The set ``name`` of :data:`~cpgwalk.sim.PERTURBATIONS`, with ``changes``."""
        if name not in PERTURBATIONS:
            raise InvalidParameterError(f"unknown perturbation set {name!r}: one of {', '.join(PERTURBATIONS)}")
        values = dict(PERTURBATIONS[name])
        values["push_window"] = tuple(values["push_window"])
        return cls(**(values | changes))

    def options(self) -> EpisodeOptions:
        """The episode options that apply these perturbations."""
        return EpisodeOptions(**dataclasses.asdict(self))

    def columns(self) -> dict[str, Any]:
        """The trial CSV's columns of these perturbations (``push_window`` as two columns)."""
        d = dataclasses.asdict(self)
        lo, hi = d.pop("push_window")
        return d | {"push_window_from": lo, "push_window_to": hi}


@dataclass(frozen=True)
class Condition:
    """One bar of a figure: a gait (``group``) under one setting (``label``), simulated with ``params``.

    ``extra`` columns are written with each of its trials (e.g. the optimization run it came from).
    """

    group: str
    label: str
    params: WalkParams
    extra: Mapping[str, Any] = field(default_factory=dict)


def check_count(name: str, value: int, minimum: int) -> None:
    """Raises InvalidParameterError naming ``name`` unless ``value`` is an int >= ``minimum``."""
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise InvalidParameterError(f"{name} must be an integer >= {minimum}, got {_describe(value)}")


def trial_seeds(seed: int, trials: int) -> list[int]:
    """The seeds of trials 0..trials-1: ``seed``, ``seed + 1``, ..."""
    return [seed + i for i in range(trials)]


def run_trials(
    experiment: str,
    conditions: Sequence[Condition],
    *,
    trials: int,
    seed: int,
    threads: int | None,
    steps: int,
    max_time: float,
    perturbations: Perturbations,
    log: Log | None = None,
    model: str | None = None,
    physics: str | None = None,
    dt: float | None = None,
    executor: Any = None,
    option_changes: Mapping[str, Any] | None = None,
) -> list[dict[str, Any]]:
    """Simulates ``trials`` episodes of every condition in one parallel batch (on ``executor``, see
    :mod:`cpgwalk.parallel`; the rows do not depend on it); one row per episode.

    Rows hold the experiment, group, condition, trial, seed, end reason, every metric of the rollout (SI
    units, as :attr:`~cpgwalk.rollout.Rollout.metrics`), the derived columns (``total_steps`` = the
    paper's min(n, 15) from contact, :func:`total_steps`; ``sensor_steps`` = the sole sensors' count;
    ``fell``; ``perr_mean_m`` = mean |Perr| per control tick after the standing phase, m;
    ``heading_drift_deg`` = |heading change| over the episode, degrees; ``froude`` = the Froude number of
    the speed, :func:`froude`), the walking parameters, the perturbations and the simulation set-up
    (``model``, ``physics``, ``dt``; empty for the core's defaults), and any ``option_changes`` (further
    :class:`~cpgwalk.sim.EpisodeOptions` fields of every trial, e.g. ``fsr_time_constant``). ``log`` receives
    one line when the batch is done.
    """
    check_count("trials", trials, 2)
    seeds = trial_seeds(seed, trials)
    jobs = [(c, i, s) for c in conditions for i, s in enumerate(seeds)]
    t0 = time.perf_counter()
    rollouts = walk_many(
        [c.params for c, _, _ in jobs],
        [s for _, _, s in jobs],
        steps=steps,
        max_time=max_time,
        threads=threads or 0,
        model=model,
        options=dataclasses.replace(perturbations.options(), physics=physics, dt=dt, **(option_changes or {})),
        executor=executor,
    )
    if log is not None:
        log(
            f"{experiment}: {len(jobs)} episodes ({len(conditions)} conditions x {trials} trials) simulated in "
            f"{time.perf_counter() - t0:.1f} s"
        )
    rows = []
    for (c, i, s), r in zip(jobs, rollouts, strict=True):
        m = dict(r.metrics)
        row: dict[str, Any] = {"experiment": experiment, "group": c.group, "condition": c.label, **c.extra}
        row |= {"trial": i, "seed": s, "end_reason": r.end_reason}
        row |= {
            "total_steps": total_steps(m, steps),
            "sensor_steps": int(m["steps"]),
            "fell": int(r.end_reason == END_FALL),
            "perr_mean_m": perr_mean(r.time, r.perr, m),
            "heading_drift_deg": abs(math.degrees(float(m["heading_drift"]))),
            "froude": froude(float(m["mean_speed"]), c.params.zc_m),
            "cost_of_transport": cost_of_transport(m, weight_of(model, float(r.conditions["payload"]))),
        }
        row |= m
        row |= {k: getattr(c.params, k) for k in (*PARAM_COLUMNS, *NETWORK_COLUMNS)}
        row |= perturbations.columns() | {"max_steps": steps, "max_time": max_time}
        row |= {"model": model or "", "physics": physics or "", "dt": "" if dt is None else dt}
        row |= dict(option_changes or {})
        rows.append(row)
    return rows


def froude(speed_m_s: float, leg_length_m: float, gravity: float = 9.81) -> float:
    """The Froude number v |v| / (g L) of a walking speed, with the hip height Zc as the leg length L: the
    dimensionless speed that compares gaits across body sizes (humans walk at about 0.25, switch to running
    near 0.5); signed, so backward drift stays negative."""
    return speed_m_s * abs(speed_m_s) / (gravity * leg_length_m)


def perr_mean(time: np.ndarray, perr: np.ndarray | None, metrics: Mapping[str, float]) -> float:
    """Mean |Perr| per control tick after the standing phase, m: the core's ``perr_sum`` per tick summed.

    The standing phase ends at ``duration - T1`` (the core's definition of T1).
    """
    if perr is None or len(perr) == 0:
        return 0.0
    stand = float(metrics["duration"]) - float(metrics["T1"])
    walking = np.abs(np.asarray(perr)[np.asarray(time) > stand + 1e-12])
    return float(walking.mean()) if walking.size else 0.0


# --- gaits from files -------------------------------------------------------------------------------------


def is_params_file(spec: str) -> bool:
    """Whether a ``--params``/``gait`` spec names a JSON file rather than a preset."""
    path = Path(spec)
    return spec not in PRESETS and (path.suffix.lower() == ".json" or path.exists())


def params_from_spec(spec: str, name: str = "params") -> WalkParams:
    """A preset by name, else the parameters of a JSON file (:func:`params_from_file`).

    Raises:
        InvalidParameterError: neither a preset nor a file (naming ``name`` and listing the presets), or an
            invalid file. FileError: an unreadable file.
    """
    return params_from_file(Path(spec)) if is_params_file(spec) else _params(spec, name)


def params_from_file(path: Path) -> WalkParams:
    """WalkParams from a JSON file holding its fields, directly or under a ``"params"`` key (best.json).

    The messages name the file as ``--params PATH``, the flag that reads it in the CLI.

    Raises:
        FileError: the file is missing or unreadable. InvalidParameterError: not JSON, not an object, or
            unknown or invalid fields.
    """
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise FileError(f"--params {path}: cannot read: {exc.strerror or exc}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise InvalidParameterError(f"--params {path}: not valid JSON: {exc}") from None
    if isinstance(data, dict) and isinstance(data.get("params"), dict):
        data = data["params"]
    if not isinstance(data, dict):
        raise InvalidParameterError(
            f"--params {path}: expected a JSON object of WalkParams fields, got {type(data).__name__}"
        )
    try:
        return WalkParams.from_dict(data)
    except CpgwalkError as exc:
        raise InvalidParameterError(f"--params {path}: {' '.join(str(exc).split()) or type(exc).__name__}") from None


# --- CSV ---------------------------------------------------------------------------------------------------


def write_csv(path: Path, rows: Sequence[Mapping[str, Any]]) -> Path:
    """Writes ``rows`` (the union of their keys as columns, in first-seen order); floats in repr precision."""
    columns: dict[str, None] = {}
    for row in rows:
        columns.update(dict.fromkeys(row))
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=list(columns), lineterminator="\n")
        w.writeheader()
        w.writerows({k: _cell(v) for k, v in row.items()} for row in rows)
    return path


def _cell(v: Any) -> Any:
    if isinstance(v, bool):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    return v


def read_csv(path: Path) -> list[dict[str, str]]:
    """The rows of a CSV written by :func:`write_csv`, as strings."""
    with Path(path).open(newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def column(rows: Iterable[Mapping[str, str]], name: str) -> np.ndarray:
    """Column ``name`` of ``rows`` as floats.

    Raises:
        ValueError: the rows have no such column (a CSV of another experiment or version).
    """
    try:
        return np.array([float(r[name]) for r in rows], dtype=float)
    except KeyError:
        raise ValueError(f"the CSV has no column {name!r}") from None


def unique(rows: Iterable[Mapping[str, str]], name: str) -> list[str]:
    """The distinct values of column ``name``, in first-seen order."""
    return list(dict.fromkeys(r[name] for r in rows))


def select(rows: Iterable[Mapping[str, str]], **where: str) -> list[Mapping[str, str]]:
    """The rows whose columns equal ``where``."""
    return [r for r in rows if all(r[k] == v for k, v in where.items())]


def write_config(path: Path, config: Any, *, started: float, extra: Mapping[str, Any] = ()) -> Path:
    """Writes a config dataclass as JSON (paths and tuples as strings and lists), and beside it the folder's
    ``provenance.json`` (:mod:`cpgwalk.provenance`: the code, model, defaults, command, wall time since
    ``started``, a ``time.time()``, and machine; ``extra`` entries added to it)."""
    from .. import provenance

    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(dataclasses.asdict(config), indent=2, default=str) + "\n", encoding="utf-8")
    provenance.write(path.parent, config, started=started, model=getattr(config, "model", None), extra=extra)
    return path


# --- claims ------------------------------------------------------------------------------------------------

Outcome = Literal["holds", "reversed", "not resolved", "no difference", "not measurable"]


@dataclass(frozen=True)
class Claim:
    """A claim of the paper: the mean of ``metric`` is larger under ``high`` than under ``low``.

    ``high`` and ``low`` are filters on the CSV columns (e.g. ``{"group": "walk", "condition": "lateral on"}``);
    ``unit`` names a column whose trials are averaged first, so the samples are, e.g., optimization runs;
    ``paired``: the units of ``high`` and ``low`` with the same value are pairs (runs that share a seed), and
    the interval is that of the paired differences.
    """

    text: str
    metric: str
    metric_label: str
    high: Mapping[str, str]
    low: Mapping[str, str]
    unit: str | None = None
    paired: bool = False


#: Metrics bounded or capped by construction (a fall is 0 or 1, steps are capped at the episode's target): their
#: intervals are Wilson's (a share of trials) or percentile-bootstrap ones, which stay in the valid range.
BOUNDED_METRICS = frozenset({"total_steps", "sensor_steps", "steps", "contact_steps", "fell"})
#: Family-wise error rate of the verdicts of one summary (Holm's correction over its claims).
ALPHA = 1.0 - LEVEL


@dataclass(frozen=True)
class Verdict:
    """A claim judged on the measured samples: the difference mean(high) - mean(low) with its 95 % interval (t,
    or bootstrap for a bounded metric; paired where the claim's units are pairs), the two-sided permutation p
    value, its Holm adjustment over the claims judged together, and the standardized effect size (d_z paired,
    Hedges' g otherwise). The outcome is read off the adjusted p and the sign of the difference."""

    claim: Claim
    difference: Difference
    outcome: Outcome
    p: float = math.nan
    p_adjusted: float = math.nan
    effect: float = math.nan
    family: int = 1

    def sentence(self) -> str:
        """The claim, the verdict in bold and the numbers, as one markdown sentence."""
        c, d = self.claim, self.difference
        what = {
            "holds": "**holds here**",
            "reversed": "**does not hold here: the opposite is measured**",
            "not resolved": "**is not resolved here** (the difference is within the 95 % interval of zero)",
            "no difference": "**does not hold here: no difference at all**",
            "not measurable": "**cannot be judged** (fewer than two samples per condition)",
        }[self.outcome]
        if self.outcome == "not resolved":
            what = f"**is not resolved here** (Holm-adjusted {_p_is(self.p_adjusted)})"
        unit = f"{c.unit}s" if c.unit else "trials"
        method = "bootstrap" if d.method == "bootstrap" else ("t" if d.paired else "Welch")
        kind = f"{method}, paired over the {d.a.n} {unit}" if d.paired else method
        family = f" over the {self.family} claims of this summary" if self.family > 1 else ""
        return (
            f"{c.text}: {what}. {c.metric_label}: {_label(c.high)} {fmt_ci(d.a)} vs {_label(c.low)} "
            f"{fmt_ci(d.b)} (over n = {d.a.n} and {d.b.n} {unit}); difference "
            f"{fmt_num(d.diff)}, 95 % interval ({kind}) [{fmt_num(d.lo)}, {fmt_num(d.hi)}]; effect size "
            f"{'d_z' if d.paired else 'g'} = {fmt_effect(self.effect)}; permutation {_p_is(self.p)}, "
            f"Holm-adjusted {_p_is(self.p_adjusted)}{family}."
        )


def fmt_p(p: float) -> str:
    """A p value with 2 significant digits (``< 0.0001`` below it, ``n/a`` for NaN)."""
    if math.isnan(p):
        return "n/a"
    return "< 0.0001" if p < 1e-4 else f"{p:.2g}"


def _p_is(p: float) -> str:
    text = fmt_p(p)
    return f"p {text}" if text.startswith("<") else f"p = {text}"


def fmt_effect(e: float) -> str:
    """An effect size with 2 decimals (``n/a`` for NaN)."""
    return "n/a" if math.isnan(e) else f"{e:.2f}"


def _label(where: Mapping[str, str]) -> str:
    return " / ".join(where.values())


def samples(rows: Sequence[Mapping[str, str]], metric: str, where: Mapping[str, str], unit: str | None) -> np.ndarray:
    """The values of ``metric`` in the rows matching ``where``; averaged per ``unit`` value (in the sorted
    order of the unit values) if given."""
    chosen = select(rows, **where)
    if unit is None:
        return column(chosen, metric)
    return np.array([column(select(chosen, **{unit: u}), metric).mean() for u in sorted(unique(chosen, unit))])


def judge(rows: Sequence[Mapping[str, str]], claim: Claim, level: float = LEVEL) -> Verdict:
    """The verdict on ``claim`` alone (a family of one; :func:`judge_all` judges a summary's claims together):
    holds if the two-sided permutation p of mean(high) - mean(low) is below 5 % and the difference is positive,
    reversed if it is below 5 % and negative, not resolved otherwise; no difference if both samples are one
    constant (or, paired, every difference is zero)."""
    hi = samples(rows, claim.metric, claim.high, claim.unit)
    lo = samples(rows, claim.metric, claim.low, claim.unit)
    if claim.paired:
        if claim.unit is None:
            raise ValueError(f"claim {claim.text!r}: paired needs a unit")
        units_hi = sorted(unique(select(rows, **claim.high), claim.unit))
        units_lo = sorted(unique(select(rows, **claim.low), claim.unit))
        if units_hi != units_lo:
            raise ValueError(f"claim {claim.text!r}: unpaired {claim.unit}s {units_hi} vs {units_lo}")
    bounded = claim.metric in BOUNDED_METRICS
    if bounded:
        d = bootstrap_difference(hi, lo, paired=claim.paired, level=level)
    elif claim.paired:
        d = paired_difference(hi, lo, level)
    else:
        d = welch_difference(hi, lo, level)
    p = permutation_p(hi, lo, paired=claim.paired)
    return _decide(Verdict(claim, d, "not resolved", p, p, effect_size(hi, lo, paired=claim.paired)))


def _decide(v: Verdict) -> Verdict:
    """The outcome of ``v`` from its adjusted p value and the sign of its difference."""
    d = v.difference
    outcome: Outcome
    if math.isnan(d.lo) or math.isnan(v.p_adjusted):
        outcome = "not measurable"
    elif d.df == 0 and d.diff == 0.0:
        outcome = "no difference"
    elif v.p_adjusted < ALPHA:
        outcome = "holds" if d.diff > 0.0 else "reversed"
    else:
        outcome = "not resolved"
    return dataclasses.replace(v, outcome=outcome)


def judge_all(rows: Sequence[Mapping[str, str]], claims: Sequence[Claim], level: float = LEVEL) -> list[Verdict]:
    """Every claim judged (:func:`judge`), with Holm's correction of the p values over all of them: the family
    of claims one summary states, so that its verdicts together keep a 5 % family-wise error."""
    verdicts = [judge(rows, c, level) for c in claims]
    adjusted = holm([v.p for v in verdicts])
    return [
        _decide(dataclasses.replace(v, p_adjusted=a, family=len(verdicts)))
        for v, a in zip(verdicts, adjusted, strict=True)
    ]


def end_reasons(rows: Sequence[Mapping[str, str]]) -> str:
    """How the episodes ended, e.g. ``steps 18, fall 2``."""
    reasons = unique(rows, "end_reason")
    return ", ".join(f"{r} {sum(1 for x in rows if x['end_reason'] == r)}" for r in reasons)


def steps_ylim(rows: Sequence[Mapping[str, str]]) -> dict[str, tuple[float, float]]:
    """The y range of a total-steps panel: 0 to the episodes' step limit."""
    return {"total_steps": (0.0, float(column(rows, "max_steps").max()) + 0.5)}


def flag_if(flag: str, value: float, default: float) -> str:
    """`` --flag value`` for a reproduce command line when ``value`` is not the default, else ``""``."""
    return "" if value == default else f" {flag} {value:g}"


def setup_flags(row: Mapping[str, str]) -> str:
    """`` --model M --physics P --dt S`` and the perturbation flags for a reproduce command line: the set-up a
    trial row records where it is not the default (``""`` for a CSV written before these columns)."""
    return "".join(f" --{k} {row[k]}" for k in ("model", "physics", "dt") if row.get(k)) + perturbation_flags(row)


#: The perturbations beyond the ``trials`` set, as (column, CLI flag, CLI units per SI unit, text).
EXTRA_PERTURBATIONS = (
    ("push_impulse", "--push-impulse", 1.0, "random pushes of {} N s"),
    ("push_count", "--push-count", 1.0, "{} per episode"),
    ("slope_pitch", "--slope", 180.0 / math.pi, "ground slope {} degrees"),
    ("slope_roll", "--slope-roll", 180.0 / math.pi, "ground roll {} degrees"),
    ("roughness", "--roughness", 1e3, "rough ground of {} mm"),
    ("payload", "--payload", 1.0, "a payload of {} kg"),
    ("sensor_delay", "--sensor-delay", 1.0, "sensor delay {} s"),
    ("sensor_dropout", "--sensor-dropout", 1.0, "sensor dropout {}"),
    ("kp_spread", "--kp-spread", 1.0, "servo kp spread {}"),
    ("strength_spread", "--strength-spread", 1.0, "servo strength spread {}"),
)


def _extra(row: Mapping[str, Any]) -> list[tuple[str, float, str]]:
    """The extra perturbations a row has (a push only with a count), in CLI units."""
    out = []
    pushes = float(row.get("push_count") or 0) > 0
    for col, flag, unit, text in EXTRA_PERTURBATIONS:
        v = float(row.get(col) or 0.0)
        default = 1.0 if col == "push_count" else 0.0
        if col.startswith("push") and not pushes:
            continue
        if v != default:
            out.append((flag, v * unit, text))
    return out


def perturbation_flags(row: Mapping[str, Any]) -> str:
    """The CLI flags of the perturbations beyond the ``trials`` set that a trial row records."""
    return "".join(f" {flag} {v:g}" for flag, v, _ in _extra(row))


def perturbation_text(row: Mapping[str, Any]) -> str:
    """The perturbations beyond the ``trials`` set, in words (``""`` if none)."""
    return "; ".join(text.format(f"{v:g}") for _, v, text in _extra(row))


def decimals(*values: float) -> int:
    """Decimals that show 4 significant digits of the largest finite |value|, between 3 and 6: SI lengths
    and speeds of a few millimetres keep their digits."""
    top = max((abs(v) for v in values if math.isfinite(v)), default=0.0)
    return 3 if top == 0.0 else min(6, max(3, 3 - math.floor(math.log10(top))))


def fmt_num(x: float) -> str:
    """``x`` in fixed point with :func:`decimals` digits."""
    return f"{x:.{decimals(x)}f}"


def fmt_ci(ci: MeanCI) -> str:
    """``mean ± half-width`` of a t interval, ``mean [lo, hi]`` of a Wilson or bootstrap one, with the same
    :func:`decimals` (``± n/a`` for fewer than two samples)."""
    if ci.n == 0:
        return "n/a"
    if ci.n < 2 and ci.method == "t":
        return f"{fmt_num(ci.mean)} ± n/a"
    if ci.method != "t":
        if math.isnan(ci.lo):
            return f"{fmt_num(ci.mean)} [n/a]"
        d = decimals(ci.mean, ci.hi - ci.lo)
        return f"{ci.mean:.{d}f} [{ci.lo:.{d}f}, {ci.hi:.{d}f}]"
    d = decimals(ci.mean, ci.half_width)
    return f"{ci.mean:.{d}f} ± {ci.half_width:.{d}f}"


def interval_of(values: Sequence[float] | np.ndarray, metric: str, *, per_unit: bool = False) -> MeanCI:
    """The mean of ``values`` with the interval its metric takes: Wilson for the share of trials that fell,
    percentile bootstrap for the other bounded metrics (and for fall rates averaged per unit), t otherwise."""
    if metric in BOUNDED_METRICS:
        return wilson_ci(values) if metric == "fell" and not per_unit else bootstrap_ci(values)
    return mean_ci(values)


def group_stats(
    rows: Sequence[Mapping[str, str]], keys: Sequence[str], metrics: Sequence[str], unit: str | None = None
) -> list[tuple[dict[str, str], int, dict[str, MeanCI]]]:
    """For each distinct combination of ``keys`` (first-seen order): the filter, the trial count, and the
    mean and 95 % interval of each metric (:func:`interval_of`; over ``unit`` means if given)."""
    combos = list(dict.fromkeys(tuple(r[k] for k in keys) for r in rows))
    out = []
    for combo in combos:
        where = dict(zip(keys, combo, strict=True))
        n = len(select(rows, **where))
        cis = {m: interval_of(samples(rows, m, where, unit), m, per_unit=unit is not None) for m in metrics}
        out.append((where, n, cis))
    return out


def tail_lines(command: str, *, figure: bool) -> list[str]:
    """The end of a summary: the command that reproduces it, and its files."""
    files = [TRIALS_CSV, *([FIGURE_PNG] if figure else []), SUMMARY_MD, CONFIG_JSON]
    return ["## Reproduce", "", "```bash", command, "```", "", "Files: " + ", ".join(f"`{f}`" for f in files) + ".", ""]


def save_summary(
    name: str, out: Path, text: str, rows: Sequence[Mapping[str, str]], figure: Path | None = None
) -> Result:
    """Writes ``summary.md`` into ``out`` and returns the experiment's :class:`Result` (its files: the trials,
    the figure if there is one, the summary and the config; no claims)."""
    summary = out / SUMMARY_MD
    summary.write_text(text, encoding="utf-8")
    files = {"trials": out / TRIALS_CSV, **({"figure": figure} if figure is not None else {})}
    files |= {"summary": summary, "config": out / CONFIG_JSON}
    return Result(name, out, files, rows, [], text)


# --- result ------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Result:
    """What an experiment produced: its output files (by role: ``trials``, ``figure``, ``summary``, ...), the
    rows of its trial CSV, the verdict on each of the paper's claims and the summary's markdown."""

    name: str
    out_dir: Path
    files: Mapping[str, Path]
    rows: Sequence[Mapping[str, str]]
    verdicts: Sequence[Verdict]
    summary: str

    def text(self) -> str:
        """A console report: one line per verdict, then the files."""
        lines = [f"{self.name}: {v.claim.text} -> {v.outcome}" for v in self.verdicts]
        lines += [f"{role}: {path}" for role, path in self.files.items()]
        return "\n".join(lines)
