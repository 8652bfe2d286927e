"""``cpgwalk bench envs`` at a small size (not timing-asserted): every configuration is timed on real steps, the
ratios are the per-round quotients, and the CLI prints the table or the JSON."""

from __future__ import annotations

import json

import pytest

pytest.importorskip("gymnasium")
pytest.importorskip("mujoco")

from cpgwalk.bench.envs import ANCHOR, format_report, measure
from cpgwalk.cli import main


def test_measure_times_every_configuration_against_the_anchor() -> None:
    res = measure(num_envs=[2], steps=5, repeats=2)
    assert list(res["configs"]) == ["1 env", "vector 2", ANCHOR]
    for c in res["configs"].values():
        s = c["steps_per_s"]
        assert 0 < s["min"] <= s["median"] <= s["max"]
        assert c["sim_s_per_wall_s"]["median"] == pytest.approx(s["median"] * c["env_dt_s"])
    assert res["configs"]["1 env"]["env_dt_s"] == pytest.approx(0.008)
    assert res["configs"][ANCHOR]["env_dt_s"] == pytest.approx(0.015)
    assert res["configs"][ANCHOR]["ratio_to_anchor"]["median"] == pytest.approx(1.0)
    assert "| vector 2 |" in format_report(res)


def test_cli_prints_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "envs", "--steps", "3", "--repeats", "1", "--num-envs", "2", "--no-anchor", "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert set(res["configs"]) == {"1 env", "vector 2"}
    with pytest.raises(ValueError, match="num_envs"):
        measure(num_envs=[0], steps=1, repeats=1, anchor=False)
