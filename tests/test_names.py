"""Names and defaults Python needs come from the core, once: the Python-facing lists equal the core's, and the
retired literals do not come back (a narrow text scan of python/cpgwalk)."""

from __future__ import annotations

import ast
import dataclasses
import re
from pathlib import Path

import pytest

import cpgwalk
from cpgwalk import _core, sim
from cpgwalk.cli import optimize as cli_optimize
from cpgwalk.experiments import common
from cpgwalk.mujoco import episode as mujoco_episode

PACKAGE = Path(cpgwalk.__file__).parent


def _sources() -> dict[Path, str]:
    return {p: p.read_text(encoding="utf-8") for p in PACKAGE.rglob("*.py")}


def test_metric_names_are_the_core_list_in_order() -> None:
    m = cpgwalk.walk("walk", steps=1, max_time=1.0).metrics
    assert m.keys() == list(m) == list(_core.METRIC_NAMES)
    # The stub declares one property per metric, in the core's order.
    stub = (PACKAGE / "_core.pyi").read_text(encoding="utf-8")
    body = stub[stub.index("class Metrics:") : stub.index("    def keys(self)")]
    props = re.findall(r"^    (\w+): float$", body, re.M)
    assert props == list(_core.METRIC_NAMES)
    values = [m[k] for k in _core.METRIC_NAMES]
    assert [getattr(m, k) for k in _core.METRIC_NAMES] == values


def test_history_columns_are_the_cores() -> None:
    assert cli_optimize.HISTORY_COLUMNS == tuple(_core.HISTORY_COLUMNS)


def test_end_reasons_are_the_cores() -> None:
    assert sim.END_REASONS == _core.END_REASONS
    named = (sim.END_STEPS, sim.END_FALL, sim.END_TIME_LIMIT, sim.END_NUMERICAL_FAILURE)
    assert {*named, sim.END_STALLED, sim.END_FALLING} == set(_core.END_REASONS)


def test_control_period_is_the_cores() -> None:
    assert _core.CONTROL_PERIOD == cpgwalk.Simulation().control_period
    assert _core.Controller().control_period == _core.CONTROL_PERIOD
    assert mujoco_episode.Settings().control_period == _core.CONTROL_PERIOD
    assert sim.EPISODE_DEFAULTS["control_period"] == _core.CONTROL_PERIOD


def test_walk_param_names_are_the_cores() -> None:
    p = sim.WalkParams.preset("walk")
    assert tuple(p.to_dict()) == _core.WALK_PARAM_NAMES
    assert set(common.PARAM_COLUMNS) <= set(_core.WALK_PARAM_NAMES)
    assert set(cpgwalk.PARAM_NAMES) <= set(_core.WALK_PARAM_NAMES)
    with pytest.raises(cpgwalk.ParameterTypeError, match="unknown walking parameter `AX`"):
        p.replace(AX=3.0)


def test_physics_profile_names_are_checked_by_the_core() -> None:
    assert sim.physics_profile("fast") == sim.PHYSICS_PROFILES["fast"]
    with pytest.raises(cpgwalk.InvalidParameterError, match=r"`physics`.*must be one of reference, accurate, fast"):
        sim.physics_profile("exact")


def test_episode_defaults_are_the_cores() -> None:
    d = _core.episode_defaults()
    assert sim.EPISODE_DEFAULTS == d
    # Every option has a core default, and the MuJoCo twin's settings default to them.
    assert {f.name for f in dataclasses.fields(sim.EpisodeOptions)} <= set(d)
    for f in dataclasses.fields(mujoco_episode.Settings):
        assert getattr(mujoco_episode.Settings(), f.name) == d[f.name], f.name
    # The defaults the EpisodeOptions docs state in brackets are the core's (numbers and bools).
    doc = sim.EpisodeOptions.__doc__ or ""
    entries = re.split(r"\n        (\w+): ", doc.split("Attributes:")[1])
    checked = 0
    for name, text in zip(entries[1::2], entries[2::2], strict=True):
        for bracket in re.findall(r"\[([^\]]*)\]", text):
            value = bracket.removeprefix("the profile's: ")
            if re.fullmatch(r"-?\d+(\.\d+)?", value):
                assert float(value) == pytest.approx(d[name]), name
                checked += 1
            elif value in ("True", "False"):
                assert (value == "True") == d[name], name
                checked += 1
            break
    assert checked >= 30


# --- the retired literals ------------------------------------------------------------------------------


def test_no_retyped_control_period() -> None:
    hits = [str(p) for p, text in _sources().items() if re.search(r"\b0\.008\b|\b8e-3\b", text)]
    assert hits == []


def test_no_hand_written_name_checks() -> None:
    # "must be one of" lists of profile names are the core's (PhysicsProfile); the only Python one left
    # lists the sim2sim experiments, which Python owns.
    hits = [p.relative_to(PACKAGE).as_posix() for p, text in _sources().items() if "must be one of" in text]
    assert hits == ["experiments/sim2sim.py"]


def test_preset_coercion_is_written_once() -> None:
    # Code (not docs) that makes WalkParams from a preset name: only cpgwalk.sim._params.
    def calls(text: str) -> bool:
        return any(
            isinstance(n, ast.Call)
            and isinstance(n.func, ast.Attribute)
            and n.func.attr == "preset"
            and "WalkParams" in ast.unparse(n.func.value)
            for n in ast.walk(ast.parse(text))
        )

    hits = [p.relative_to(PACKAGE).as_posix() for p, text in _sources().items() if calls(text)]
    assert hits == ["sim.py"]
    assert [p.name for p, text in _sources().items() if "not a WalkParams nor a preset" in text] == ["sim.py"]


def test_end_reason_literals_live_in_sim() -> None:
    pattern = re.compile(r"""==\s*["'](steps|fall|time_limit|numerical_failure|stalled|falling)["']""")
    hits = [p.relative_to(PACKAGE).as_posix() for p, text in _sources().items() if pattern.search(text)]
    assert hits == []


def test_env_names_and_defaults_are_the_cores() -> None:
    import inspect

    from cpgwalk import envs

    assert envs.CPG_ACTION_NAMES == cpgwalk.DEFAULT_NAMES == _core.CPG_ACTION_NAMES
    assert envs.OBSERVATION_NAMES == _core.OBSERVATION_NAMES
    assert envs.ENV_DEFAULTS == _core.env_defaults()
    for cls in (envs.CPGWalkEnv, envs.JointWalkVectorEnv):
        sig = inspect.signature(cls.__init__)
        for name, value in _core.env_defaults().items():
            assert sig.parameters[name].default == value, (cls, name)


def test_the_controller_range_checks_are_the_cores() -> None:
    # The same messages as an episode's options give (the binding keeps no copy of the check).
    for field, bad in (("control_period", 0.0), ("control_period", 2.0), ("init_perturbation", -1.0)):
        with pytest.raises(cpgwalk.InvalidParameterError) as controller:
            cpgwalk.Controller(**{field: bad})
        with pytest.raises(cpgwalk.InvalidParameterError) as options:
            _core.check_episode_options({field: bad, "dt": 0.001} if field == "control_period" else {field: bad})
        assert str(controller.value) == str(options.value)


def test_the_optimizer_set_up_crosses_as_one_tagged_record() -> None:
    import json

    import numpy as np

    seen: list[str] = []

    def capture(setup, xs, seeds):
        seen.append(setup)
        return _core.score_episodes(setup, xs, list(seeds), _core.Model(), threads=1)

    x = np.asarray([[4.0, 5.0, 0.9, 19.8, 1.4, -0.1, -0.05, -0.4]])
    direct = cpgwalk.walking_objective(x, steps=1, max_time=0.5)
    remote = cpgwalk.walking_objective(x, steps=1, max_time=0.5, executor=capture)
    assert np.array_equal(np.asarray(direct), np.asarray(remote))
    record = json.loads(seen[0])
    assert record["format"] == "cpgwalk.objective-setup/1"
    assert _core.setup_model_source(seen[0]) == record["model"] == "builtin:hsr9"
    with pytest.raises(cpgwalk.InvalidParameterError, match=r"setup.*format"):
        _core.setup_model_source(json.dumps(record | {"format": "cpgwalk.objective-setup/0"}))
    with pytest.raises(cpgwalk.InvalidParameterError, match=r"setup.*unknown field"):
        _core.setup_model_source(json.dumps(record | {"extra": 1}))
