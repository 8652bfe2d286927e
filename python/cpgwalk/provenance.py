"""Provenance of a results folder: which code, model, defaults, command and machine made it.

Every command that writes results (the experiments, the optimizer study, the transfer study, ``cpgwalk
sim2sim``) writes ``provenance.json`` beside them. :func:`staleness` compares a folder's record with the code
that runs now: the built-in model's fingerprint and every default that changes a result (the episode options'
defaults, the physics profiles, the perturbation sets, the presets, the optimizer's default names and bounds).
A folder whose numbers no longer come from the current code is stale; ``ARCHIVED.md`` in it, saying why it is
kept, marks it as knowingly kept (``tests/test_results_provenance.py`` fails on any other stale folder).
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import platform
import shlex
import subprocess
import sys
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from . import _core

#: The record's format tag.
FORMAT = "cpgwalk.provenance/1"
#: The record's file name in a results folder.
PROVENANCE_JSON = "provenance.json"
#: A stale folder kept on purpose says why in this file.
ARCHIVED_MD = "ARCHIVED.md"
#: Raised by one in any change that moves results without changing a recorded default (how a step is counted,
#: a contact model, a statistic of the summaries): every folder made before it then reads as stale.
RESULTS_REVISION = 1

_command: list[str] | None = None


def set_command(argv: Sequence[str], program: Sequence[str] = ("cpgwalk",)) -> None:
    """Records the command line the results are being made by: ``program`` and its arguments ``argv`` (the CLI
    calls it with its arguments; a script with ``("python", script)``)."""
    global _command
    _command = [*program, *argv]


def _git(*args: str) -> str | None:
    root = Path(__file__).resolve().parents[2]
    if not (root / ".git").exists():
        return None
    try:
        done = subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True, timeout=10, check=True)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout


def code_state() -> dict[str, Any]:
    """The cpgwalk version, and the git commit of the source tree with a dirty flag (tracked files changed,
    outside ``docs/results``);
    ``None`` for both outside a git checkout (an installed wheel)."""
    commit = _git("rev-parse", "HEAD")
    # Results being written into docs/results are not code: only changes elsewhere make the code dirty.
    status = (
        _git("status", "--porcelain", "--untracked-files=no", "--", ".", ":(exclude)docs/results") if commit else None
    )
    return {
        "version": _core.__version__,
        "commit": commit.strip() if commit else None,
        "dirty": None if status is None else bool(status.strip()),
    }


def _plain(value: Any) -> Any:
    """JSON's view of ``value`` (tuples as lists), so that a record read back compares equal."""
    return json.loads(json.dumps(value, default=str))


def result_defaults() -> dict[str, Any]:
    """Every default of the current code that changes a result when it changes."""
    from .sim import PRESETS, _params

    return _plain(
        {
            "model_fingerprint": _core.Model().fingerprint,
            "episode_defaults": _core.episode_defaults(),
            "physics_profiles": _core.physics_profiles(),
            "perturbation_sets": _core.perturbation_sets(),
            "presets": {n: _params(n).to_dict() for n in PRESETS},
            "optimize_defaults": _core.optimize_defaults(),
            "control_period_s": _core.CONTROL_PERIOD,
            "results_revision": RESULTS_REVISION,
        }
    )


def _cpu_model() -> str | None:
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or None


def machine() -> dict[str, Any]:
    """What the results were computed on: OS, CPU, cores, Python and the numerical libraries' versions."""
    import numpy

    return {
        "platform": platform.platform(),
        "cpu": _cpu_model(),
        "cores": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": numpy.__version__,
    }


def record(
    settings: Any, *, started: float, model: str | os.PathLike[str] | None = None, extra: Mapping[str, Any] = ()
) -> dict[str, Any]:
    """The provenance record of results whose run began at ``started`` (``time.time()``) with ``settings`` (a
    config dataclass or mapping; the resolved defaults are recorded beside it) on ``model`` (``None``: the
    built-in one)."""
    import dataclasses

    finished = time.time()
    if dataclasses.is_dataclass(settings) and not isinstance(settings, type):
        settings = dataclasses.asdict(settings)
    m = _core.Model() if model is None else _core.Model(model)
    return {
        "format": FORMAT,
        "code": code_state(),
        "command": shlex.join(_command) if _command is not None else None,
        "python_argv": None if _command is not None else list(sys.argv),
        "started_utc": _utc(started),
        "finished_utc": _utc(finished),
        "wall_s": round(finished - started, 3),
        "machine": machine(),
        "model": {"source": m.source, "fingerprint": m.fingerprint},
        "defaults": result_defaults(),
        "settings": _plain(settings),
        **_plain(dict(extra)),
    }


def write(
    folder: str | os.PathLike[str],
    settings: Any,
    *,
    started: float,
    model: str | os.PathLike[str] | None = None,
    extra: Mapping[str, Any] = (),
) -> Path:
    """Writes :func:`record` as ``provenance.json`` in ``folder``; returns its path."""
    path = Path(folder) / PROVENANCE_JSON
    path.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(record(settings, started=started, model=model, extra=extra), indent=2) + "\n"
    path.write_text(text, encoding="utf-8")
    return path


def _utc(t: float) -> str:
    return _dt.datetime.fromtimestamp(t, _dt.timezone.utc).isoformat(timespec="seconds")


def read(folder: str | os.PathLike[str]) -> dict[str, Any] | None:
    """The folder's provenance record, or ``None`` if it has none."""
    path = Path(folder) / PROVENANCE_JSON
    if not path.exists():
        return None
    return json.loads(path.read_text(encoding="utf-8"))


#: Defaults added after results were recorded, each with the value that gives exactly what the code did before
#: it existed (the rollout pins test that): a record without the key is not stale for it while the current default
#: is that value. ``contact_frequency`` made rapier's ground contact softness (its 60 Hz default) an option; the
#: torso IMU's options change no motion (the IMU only reads, from a random stream of its own); the gyro balance
#: is off at 0.
ADDED_DEFAULTS: dict[str, Any] = {
    "episode_defaults.contact_frequency": 60.0,
    "episode_defaults.imu_rate": 0.0,
    "episode_defaults.gyro_noise": 0.0,
    "episode_defaults.gyro_bias": 0.0,
    "episode_defaults.accel_noise": 0.0,
    "episode_defaults.accel_bias": 0.0,
    "episode_defaults.gyro_balance": 0.0,
}


def _differences(then: Any, now: Any, where: str) -> list[str]:
    if isinstance(then, dict) and isinstance(now, dict):
        out = []
        for k in sorted(set(then) | set(now)):
            key = f"{where}.{k}" if where else k
            if k not in then and key in ADDED_DEFAULTS and now[k] == ADDED_DEFAULTS[key]:
                continue  # an option added later, at the value of the code before it
            if k not in then:
                out.append(f"{key}: new since the run ({now[k]!r})")
            elif k not in now:
                out.append(f"{key}: gone since the run (was {then[k]!r})")
            else:
                out += _differences(then[k], now[k], key)
        return out
    return [] if then == now else [f"{where}: {then!r} at the run, {now!r} now"]


def staleness(folder: str | os.PathLike[str]) -> list[str]:
    """Why the results in ``folder`` no longer come from the current code: no provenance record, or each
    default (and the built-in model's fingerprint, for results of the built-in model) that differs; empty if
    the folder is current."""
    rec = read(folder)
    if rec is None:
        return [f"no {PROVENANCE_JSON}: the results do not record what made them"]
    if rec.get("format") != FORMAT:
        return [f"{PROVENANCE_JSON}: format {rec.get('format')!r}, expected {FORMAT!r}"]
    now = result_defaults()
    then = dict(rec["defaults"])
    then.setdefault("results_revision", 1)  # records of before the revision existed are revision 1
    if rec["model"]["source"] != "builtin:hsr9":
        # A results folder of another URDF: the built-in model's changes do not move it.
        then.pop("model_fingerprint", None)
        now.pop("model_fingerprint", None)
    return _differences(then, now, "") + sensor_step_counts(folder)


def sensor_step_counts(folder: str | os.PathLike[str]) -> list[str]:
    """The folder's tables whose ``total_steps`` were counted from the sole sensors: written before steps were
    counted from contact (their rows have no ``sensor_steps`` beside it). Every other number in them is what
    the current code computes; their step counts are not."""
    out = []
    for csv in sorted(Path(folder).glob("*.csv")):
        with csv.open(encoding="utf-8") as f:
            header = f.readline().strip().split(",")
        if "total_steps" in header and "sensor_steps" not in header:
            out.append(f"{csv.name}: total_steps counted from the sole sensors, not from contact")
    return out


def archived_reason(folder: str | os.PathLike[str]) -> str | None:
    """The reason ``ARCHIVED.md`` gives for keeping a stale folder, or ``None`` if there is none."""
    path = Path(folder) / ARCHIVED_MD
    if not path.exists():
        return None
    return path.read_text(encoding="utf-8").strip() or None
