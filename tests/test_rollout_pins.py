"""Refactors change no result: each preset's rollout hashes to the value pinned in ``tests/data/rollout_pins.json``.

The hash is SHA-256 over every array of the rollout (name, dtype, shape and bytes, in name order), its end reason
and its metrics, so any change of a number, however small, shows. A change that is meant to move the physics
(a new solver, a new sensor model) rewrites the pins with ``python tests/test_rollout_pins.py --write`` and says
so in its commit; a refactor never does.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import numpy as np
import pytest

import cpgwalk

PINS = Path(__file__).parent / "data" / "rollout_pins.json"

#: (name, preset, seed, perturbation set): the four presets on the nominal episode, and ``walk`` under the
#: ``field`` perturbations (noise, dropout, delay, rough ground, servo spread, a push) so that every rule runs.
CASES = [
    ("walk", "walk", 0, "nominal"),
    ("sec3.1", "sec3.1", 0, "nominal"),
    ("sec3.2", "sec3.2", 0, "nominal"),
    ("sec3.4", "sec3.4", 0, "nominal"),
    ("walk-field", "walk", 3, "field"),
]


def rollout_hash(rollout: cpgwalk.Rollout) -> str:
    digest = hashlib.sha256()
    for name in sorted(n for n in dir(rollout) if not n.startswith("_")):
        value = getattr(rollout, name)
        if isinstance(value, np.ndarray):
            digest.update(f"{name}:{value.dtype.str}:{value.shape}".encode())
            digest.update(np.ascontiguousarray(value).tobytes())
    digest.update(rollout.end_reason.encode())
    digest.update(json.dumps(rollout.metrics.to_dict(), sort_keys=True).encode())
    return digest.hexdigest()


def case_hash(preset: str, seed: int, perturbations: str) -> str:
    return rollout_hash(cpgwalk.walk(preset, seed=seed, **cpgwalk.PERTURBATIONS[perturbations]))


@pytest.mark.parametrize(("name", "preset", "seed", "perturbations"), CASES, ids=[c[0] for c in CASES])
def test_rollout_matches_pin(name: str, preset: str, seed: int, perturbations: str) -> None:
    pins = json.loads(PINS.read_text())
    assert case_hash(preset, seed, perturbations) == pins[name]


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: python tests/test_rollout_pins.py --write")
    PINS.write_text(json.dumps({c[0]: case_hash(*c[1:]) for c in CASES}, indent=2) + "\n")
    print(PINS.read_text())
