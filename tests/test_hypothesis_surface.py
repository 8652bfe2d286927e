"""Property-based test of the whole public surface: bad input is a named cpgwalk error, never anything else.

Every function in ``cpgwalk.__all__``, every public method of its classes, ``cpgwalk.experiments.get`` and the
command line are called with valid arguments, except that one of them (or none) is replaced by a hostile value:
a wrong type (None, str, bytes, list, dict, complex, tuple, an object, objects whose ``__float__`` or ``__repr__``
raise), NaN, +-inf, huge, tiny and negative numbers, numpy scalars, and numpy arrays of the wrong shape or dtype
(complex, str, bytes, datetime, object, bool). The property:

- the call succeeds, or raises a :class:`cpgwalk.CpgwalkError` whose message names the argument that was
  replaced, and no other exception nor a warning. (Another argument may be named when the valid values alone
  are refused too, or when the replacement was None, a default the other values need not go with; any of the
  arguments when none was replaced.)
- a numeric result that the documentation says is finite has no NaN or inf.

Cost: arguments that set an amount of work (steps, simulated time, generations, population, episode counts) are
valid when small; their hostile values are wrong types, non-finite, negative or absurd (refused up front), never
a large valid amount of work. Profiles (``CPGWALK_SURFACE_PROFILE``): ``ci`` (default: derandomized, a fixed set
of examples, about 45 s on two cores) and ``deep`` (10x the examples, random, for local bug hunts).
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import re
import subprocess
import sys
import warnings
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field, fields
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import cpgwalk
from cpgwalk import experiments
from cpgwalk.cli import main

settings.register_profile(
    "ci",
    deadline=None,
    derandomize=True,
    database=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much],
)
settings.register_profile("deep", settings.get_profile("ci"), derandomize=False)
PROFILE = os.environ.get("CPGWALK_SURFACE_PROFILE", "ci")
#: Examples per case relative to its ``examples`` (the ``deep`` profile multiplies them).
SCALE = 10 if PROFILE == "deep" else 1

URDF = Path(__file__).resolve().parents[1] / "assets" / "hsr9" / "hsr9.urdf"
SERVO = URDF.with_name("servo.json")
NAN, INF = math.nan, math.inf

# --- hostile values ----------------------------------------------------------------------------------------


class RaisingFloat:
    """A number-like whose conversions raise (``__float__``, ``__index__``) and whose repr raises too."""

    def __float__(self) -> float:
        raise RuntimeError("no float")

    def __index__(self) -> int:
        raise RuntimeError("no index")

    def __repr__(self) -> str:
        raise RuntimeError("no repr")


class HugeRepr:
    """An object with a 10^5-character repr (the message must stay short)."""

    def __repr__(self) -> str:
        return "x" * 100_000


EDGE_NUMBERS: tuple[Any, ...] = (
    NAN,
    INF,
    -INF,
    0.0,
    -0.0,
    -1.0,
    -1,
    0,
    1e308,
    -1e308,
    5e-324,
    1e-300,
    1e300,
    2**31,
    2**63,
    2**64,
    -(2**63) - 1,
    2**200,
    -(2**200),
    True,
    np.float64(NAN),
    np.float32(-1.5),
    np.int64(-7),
    np.uint64(2**64 - 1),
    np.bool_(False),
    np.complex128(1 + 1j),
)
#: Numbers that never ask for a large amount of work: for steps, time, generations, population, ...
CHEAP_EDGE_NUMBERS: tuple[Any, ...] = (NAN, INF, -INF, -1, -1.0, 0, 0.0, 1.5, -(2**63) - 1, -(2**200), 5e-324, True)

WRONG_TYPES = st.one_of(
    st.none(),
    st.text(max_size=4),
    st.binary(max_size=4),
    st.lists(st.integers(-3, 3), max_size=3),
    st.dictionaries(st.text(max_size=2), st.integers(-3, 3), max_size=2),
    st.complex_numbers(max_magnitude=1e3),
    st.tuples(),
    st.builds(object),
    st.builds(RaisingFloat),
    st.builds(HugeRepr),
    st.sampled_from(["nan", "1.0", "walk", "\x00", "é", " "]),
)
ARRAYS = st.one_of(
    hnp.arrays(
        dtype=st.one_of(hnp.floating_dtypes(), hnp.integer_dtypes(), hnp.complex_number_dtypes(), hnp.boolean_dtypes()),
        shape=hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=4),
    ),
    hnp.arrays(
        dtype=st.one_of(
            hnp.unicode_string_dtypes(max_len=2), hnp.byte_string_dtypes(max_len=2), hnp.datetime64_dtypes()
        ),
        shape=hnp.array_shapes(min_dims=1, max_dims=2, max_side=3),
    ),
    hnp.arrays(dtype=object, shape=st.integers(1, 4), elements=st.one_of(st.none(), st.text(max_size=2), st.floats())),
)
HOSTILE = st.one_of(WRONG_TYPES, st.sampled_from(EDGE_NUMBERS), st.floats(), st.integers(), ARRAYS)
#: Hostile values of an argument that sets an amount of work (see the module docstring).
CHEAP_HOSTILE = st.one_of(WRONG_TYPES, st.sampled_from(CHEAP_EDGE_NUMBERS), ARRAYS)


def hostile_list(element: st.SearchStrategy[Any] = HOSTILE) -> st.SearchStrategy[Any]:
    """HOSTILE, or a short list with a hostile element (for arguments that are lists)."""
    return st.one_of(HOSTILE, st.lists(element, min_size=1, max_size=2))


def floats(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


def maybe(s: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
    return st.one_of(st.none(), s)


def vectors(n: int, lo: float = -1.0, hi: float = 1.0) -> st.SearchStrategy[Any]:
    return st.one_of(
        hnp.arrays(np.float64, n, elements=floats(lo, hi)), st.lists(floats(lo, hi), min_size=n, max_size=n)
    )


@pytest.fixture(autouse=True)
def _in_a_temporary_directory(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Hostile paths (``checkpoint="1.0"``, ``save("walk")``) are written relative to the working directory."""
    monkeypatch.chdir(tmp_path)


# --- the property ------------------------------------------------------------------------------------------


def _names(message: str, name: str) -> bool:
    """``message`` names ``name`` as a word (``x`` in "x: expected ..." or "`x[1]`", not in "max")."""
    return re.search(rf"(?<![A-Za-z0-9_]){re.escape(name)}(?![A-Za-z0-9_])", message) is not None


def _numbers(value: Any) -> Iterable[float]:
    """Every float in a (nested) result: floats, float arrays, tuples, lists and dict values."""
    if isinstance(value, (float, np.floating)):
        yield float(value)
    elif isinstance(value, np.ndarray) and value.dtype.kind == "f":
        yield from value.ravel().tolist()
    elif isinstance(value, (tuple, list)):
        for v in value:
            yield from _numbers(v)
    elif isinstance(value, Mapping):
        for v in value.values():
            yield from _numbers(v)


@dataclass(frozen=True)
class Case:
    """A call of the public surface: ``call(**kwargs)`` with a valid strategy per argument.

    ``hostile`` overrides the hostile values of an argument; ``mention`` the name its error message uses when
    it is not the argument's (an option dict's key); ``finite`` extracts the result's numbers that must be
    finite (``None``: no check); ``allowed`` are exceptions the protocol requires (a ``KeyError`` of a mapping).
    """

    name: str
    call: Callable[..., Any]
    valid: Mapping[str, st.SearchStrategy[Any]]
    hostile: Mapping[str, st.SearchStrategy[Any]] = field(default_factory=dict)
    examples: int = 40
    finite: Callable[[Any], Any] | None = lambda r: r
    allowed: tuple[type[BaseException], ...] = ()
    mention: Mapping[str, str] = field(default_factory=dict)


def _call(case: Case, kwargs: dict[str, Any]) -> Any:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return case.call(**kwargs)


def check(case: Case, kwargs: dict[str, Any], bad: str | None, valid: Any) -> None:
    """The property, for one call: ``kwargs`` are valid except ``bad``, replaced (its valid value: ``valid``)."""
    try:
        result = _call(case, kwargs)
    except cpgwalk.CpgwalkError as e:
        message = str(e)
        assert len(message) < 2000, f"a {len(message)}-character message"
        every = [case.mention.get(k, k) for k in kwargs]
        if any(_names(message, n) for n in ([case.mention.get(bad, bad)] if bad is not None else every)):
            return
        # Not named: fine only if the error is not the hostile value's, i.e. when the valid values alone are
        # refused too (drawn independently, they need not go together: falling_tilt >= fall_tilt), or when the
        # hostile value was None (a default, which the other values need not go with: `u` of 6 neurons and
        # weights=None); the message must still name an argument.
        assert bad is not None, f"{type(e).__name__}({message!r}) names none of {every}"
        if kwargs[bad] is not None:
            try:
                _call(case, {**kwargs, bad: valid})
            except cpgwalk.CpgwalkError:
                pass
            else:
                raise AssertionError(f"{type(e).__name__}({message!r}) does not name {bad!r}") from e
        assert any(_names(message, n) for n in every), f"{type(e).__name__}({message!r}) names none of {every}"
        return
    except case.allowed:
        return
    if case.finite is not None:
        bad_numbers = [x for x in _numbers(case.finite(result)) if not math.isfinite(x)]
        assert not bad_numbers, f"non-finite result {bad_numbers[:5]} of {case.name}({kwargs})"


# --- shared objects (made once) ----------------------------------------------------------------------------


@cache
def model() -> cpgwalk.Model:
    return cpgwalk.Model()


@cache
def rollout() -> cpgwalk.Rollout:
    return cpgwalk.walk(steps=1, max_time=0.3)


@cache
def optimize_result() -> cpgwalk.OptimizeResult:
    return cpgwalk.optimize(generations=1, population=2, steps=1, max_time=0.1, rescore_top=0, threads=1)


def _signal(period: float, dt: float = 0.01, duration: float = 4.0) -> np.ndarray:
    t = np.arange(0.0, duration, dt)
    return np.sin(2 * np.pi * t / period)


SIGNAL = _signal(0.5)
OSCILLATOR = np.stack([np.sin(2 * np.pi * np.arange(0, 4, 0.01) / 0.5 + k) for k in range(6)], axis=1)
PRESET = st.sampled_from(cpgwalk.PRESETS)
PROFILES = st.sampled_from(sorted(cpgwalk.PHYSICS_PROFILES))
MID = [sum(cpgwalk.DEFAULT_BOUNDS[n]) / 2 for n in cpgwalk.DEFAULT_NAMES]

# --- the cases ---------------------------------------------------------------------------------------------

PARAM_FIELDS: dict[str, st.SearchStrategy[Any]] = {
    "ax": floats(1.0, 6.0),
    "ay": floats(1.0, 8.0),
    "az": floats(0.5, 2.0),
    "zc": floats(19.0, 21.0),
    "a_tau": floats(1.0, 3.0),
    "k1": floats(-0.5, 0.5),
    "k2": floats(-0.5, 0.5),
    "k3": floats(-1.0, 0.5),
    "lateral": st.booleans(),
    "feedback": st.booleans(),
    "variant": st.sampled_from(cpgwalk.WEIGHT_VARIANTS),
    "beta": floats(1.0, 4.0),
    "u0": floats(0.5, 2.0),
}
EPISODE_FIELDS: dict[str, st.SearchStrategy[Any]] = {
    "physics": maybe(PROFILES),
    "dt": maybe(st.sampled_from([0.001, 0.002])),
    "control_period": maybe(st.sampled_from([0.004, 0.008])),
    "solver_iterations": maybe(st.integers(1, 2)),
    "stabilization_iterations": maybe(st.integers(0, 1)),
    "servo_solver": maybe(st.sampled_from(["motor", "implicit"])),
    "collisions": maybe(st.sampled_from(["all", "feet"])),
    "perturbations": maybe(st.sampled_from(sorted(cpgwalk.PERTURBATIONS))),
    "friction": maybe(floats(0.5, 1.5)),
    "gravity": maybe(floats(5.0, 12.0)),
    "contact_frequency": maybe(floats(5.0, 500.0)),
    "sensor_noise": maybe(floats(0.0, 1.0)),
    "friction_jitter": maybe(floats(0.0, 0.2)),
    "init_perturbation": maybe(floats(0.0, 0.05)),
    "sensor_dropout": maybe(floats(0.0, 1.0)),
    "sensor_delay": maybe(st.sampled_from([0.0, 0.008, 0.016])),
    "fsr_time_constant": maybe(floats(0.0, 0.05)),
    "fsr_saturation": maybe(floats(0.0, 60.0)),
    "roughness": maybe(floats(0.0, 0.03)),
    "slope_pitch": maybe(floats(-0.1, 0.1)),
    "slope_roll": maybe(floats(-0.1, 0.1)),
    "payload": maybe(floats(0.0, 1.0)),
    "kp_spread": maybe(floats(0.0, 0.5)),
    "strength_spread": maybe(floats(0.0, 0.5)),
    "imu_rate": maybe(st.sampled_from([0.0, 125.0, 500.0])),
    "gyro_noise": maybe(floats(0.0, 0.01)),
    "gyro_bias": maybe(floats(0.0, 0.01)),
    "accel_noise": maybe(floats(0.0, 0.1)),
    "accel_bias": maybe(floats(0.0, 0.1)),
    "push_count": maybe(st.integers(0, 3)),
    "push_impulse": maybe(floats(0.0, 2.0)),
    "push_impulse_spread": maybe(floats(0.0, 1.0)),
    "push_duration": maybe(floats(0.01, 0.2)),
    "push_window": maybe(st.tuples(floats(0.0, 0.05), floats(0.05, 0.1))),
    "stand_time": maybe(floats(0.0, 0.2)),
    "ramp_time": maybe(floats(0.0, 0.3)),
    "fall_height": maybe(floats(0.3, 0.8)),
    "fall_tilt": maybe(floats(0.3, 1.2)),
    "max_speed": maybe(floats(50.0, 200.0)),
    "touchdown_on": maybe(floats(0.2, 0.4)),
    "touchdown_off": maybe(floats(0.05, 0.15)),
    "min_swing": maybe(floats(0.01, 0.1)),
    "record_links": maybe(st.booleans()),
    "pushes": st.lists(st.tuples(floats(0, 0.1), floats(0, 0.1), st.tuples(*[floats(-5, 5)] * 3)), max_size=2),
    "steps": st.integers(1, 2),
    "max_time": floats(0.02, 0.15),
    "early_stop": maybe(st.booleans()),
    "no_step_time": maybe(floats(0.5, 5.0)),
    "falling_tilt": maybe(floats(0.2, 1.0)),
    "gyro_balance": maybe(floats(0.0, 2.0)),
}
assert set(EPISODE_FIELDS) == {f.name for f in fields(cpgwalk.EpisodeOptions)}
CHEAP = {"steps": CHEAP_HOSTILE, "max_time": CHEAP_HOSTILE}
SIM_OPTIONS: dict[str, st.SearchStrategy[Any]] = {
    k: EPISODE_FIELDS[k]
    for k in (
        "physics",
        "dt",
        "control_period",
        "solver_iterations",
        "stabilization_iterations",
        "servo_solver",
        "collisions",
        "friction",
        "gravity",
        "contact_frequency",
        "sensor_noise",
        "friction_jitter",
        "sensor_dropout",
        "fsr_time_constant",
        "fsr_saturation",
        "roughness",
        "slope_pitch",
        "slope_roll",
        "payload",
        "kp_spread",
        "strength_spread",
        "imu_rate",
        "gyro_noise",
        "gyro_bias",
        "accel_noise",
        "accel_bias",
    )
} | {
    "stand_height": maybe(floats(0.18, 0.21)),
    "fixed_base": maybe(st.booleans()),
    "fixed_base_lift": maybe(floats(0, 0.1)),
}


def _metrics(r: cpgwalk.Rollout) -> list[float]:
    return list(r.metrics.to_dict().values())


def _network(
    variant: Any,
    tau: Any,
    tau_prime: Any,
    beta: Any,
    u0: Any,
    u: Any,
    v: Any,
    integrator: Any,
    n_steps: Any,
    dt: Any,
    feed: Any,
) -> Any:
    net = cpgwalk.MatsuokaNetwork(
        variant=variant, tau=tau, tau_prime=tau_prime, beta=beta, u0=u0, u=u, v=v, integrator=integrator
    )
    return net.run(n_steps, dt, feed), net.step(dt, feed), net.outputs, net.copy().u


def _network_weights(weights: Any, a_tau: Any, u: Any, v: Any, n_steps: Any) -> Any:
    net = cpgwalk.MatsuokaNetwork.from_a_tau(a_tau, weights=weights)
    net.set_state(u, v)
    net.reset()
    return net.run(n_steps, 0.01)


def _generator(**kw: Any) -> Any:
    duration, dt, feed, u, v = (kw.pop(k) for k in ("duration", "dt", "feed", "u", "v"))
    g = cpgwalk.PatternGenerator(**kw)
    run = g.run(duration, dt)
    g.set_state(u, v)
    return run.commanded, run.oscillator, g.step(0.001 if dt is None else dt, feed), g.command


def _generator_preset(**kw: Any) -> Any:
    g = cpgwalk.PatternGenerator.preset(**kw)
    return g.run(0.05).commanded


def _qea(bounds: Any, fitness: Any, stop_reason: Any, **kw: Any) -> Any:
    q = cpgwalk.QEA(bounds, population=4, **kw)
    x = q.ask()
    q.tell(fitness)
    r = q.result(stop_reason)
    q2 = cpgwalk.QEA.from_state_json(q.state_json())
    return x, r.x, r.fun, q2.bounds, q.theta


@cache
def qea_state() -> str:
    q = cpgwalk.QEA([(0.0, 1.0), (-1.0, 1.0)], population=2)
    q.tell(np.zeros(2))
    return q.state_json()


def _qea_run(generations: Any, max_evaluations: Any, target: Any, f: Any) -> Any:
    q = cpgwalk.QEA([(0.0, 1.0), (-1.0, 1.0)], population=2)
    q.run(f, generations=generations, max_evaluations=max_evaluations, target=target)
    return q.best


def _simulation(
    model: Any, seed: Any, force: Any, joint_targets: Any, targets: Any, max_speed: Any, **options: Any
) -> Any:
    sim = cpgwalk.Simulation(model, **options)
    sim.reset(seed)
    sim.apply_force(force)
    o = sim.step(joint_targets)
    sim.clear_forces()
    r = sim.replay(targets, max_speed)
    return o.joint_angles, o.sole_forces, o.torso_pose, r.joint_angles, sim.servo_torques(), sim.link_poses()


def _controller(seed: Any, sole_forces: Any, time: Any, new_params: Any, **kw: Any) -> Any:
    c = cpgwalk.Controller(**kw)
    c.reset(seed)
    q = c.step(sole_forces, time=time)
    c.set_params(new_params)
    return q, c.step(sole_forces), c.u, c.v, c.command, c.feed, c.stand_targets()


def _env(seed: Any, action: Any, **kw: Any) -> Any:
    from cpgwalk import envs

    env = envs.CPGWalkEnv(**kw)
    obs, _ = env.reset(seed=seed)
    after, reward, *_ = env.step(action)
    return obs, after, reward


def _walking_objective(**kw: Any) -> Any:
    return cpgwalk.walking_objective(**kw, steps=1, max_time=0.05, threads=1)


def _optimize(**kw: Any) -> Any:
    r = cpgwalk.optimize(**kw, generations=1, steps=1, max_time=0.05, threads=1)
    return [r.fun, *r.x]


def _result_json(indent: Any) -> Any:
    return optimize_result().to_json(indent)


def _result_save(path: Any) -> Any:
    return optimize_result().save(path)


def _metrics_item(key: Any) -> Any:
    m = rollout().metrics
    return m[key], key in m


def _rollout_replace(end_reason: Any, model_path: Any) -> Any:
    return rollout().replace(end_reason=end_reason, model_path=model_path)


CASES: list[Case] = [
    # --- oscillator ---
    Case("paper_weights", cpgwalk.paper_weights, {"variant": maybe(st.sampled_from(cpgwalk.WEIGHT_VARIANTS))}),
    Case(
        "MatsuokaNetwork",
        _network,
        {
            "variant": maybe(st.sampled_from(cpgwalk.WEIGHT_VARIANTS)),
            "tau": floats(0.05, 0.5),
            "tau_prime": floats(0.05, 0.5),
            "beta": floats(0.0, 4.0),
            "u0": floats(-2.0, 2.0),
            "u": maybe(vectors(6)),
            "v": maybe(vectors(6)),
            "integrator": maybe(st.sampled_from(["rk4", "euler"])),
            "n_steps": st.integers(0, 20),
            "dt": floats(1e-4, 1e-2),
            "feed": maybe(vectors(6)),
        },
        examples=60,
    ),
    Case(
        "MatsuokaNetwork.from_a_tau",
        _network_weights,
        {
            "weights": hnp.arrays(np.float64, (2, 2), elements=floats(-3, 3)),
            "a_tau": floats(0.5, 3.0),
            "u": st.just(np.full(2, 0.1)),
            "v": st.just(np.zeros(2)),
            "n_steps": st.integers(0, 10),
        },
    ),
    # --- generator ---
    Case(
        "PatternGenerator",
        _generator,
        {
            "ax": floats(-5, 5),
            "ay": floats(-5, 5),
            "az": floats(-2, 2),
            "zc": floats(15, 21),
            "a_tau": floats(0.5, 3),
            "lateral": st.booleans(),
            "variant": maybe(st.sampled_from(cpgwalk.WEIGHT_VARIANTS)),
            "beta": floats(1, 4),
            "u0": floats(0.5, 2),
            "integrator": maybe(st.sampled_from(["rk4", "euler"])),
            "duration": floats(0.01, 0.2),
            "dt": maybe(floats(1e-3, 1e-2)),
            "feed": maybe(vectors(6)),
            "u": vectors(6),
            "v": vectors(6),
        },
        hostile={"duration": CHEAP_HOSTILE},
        examples=60,
    ),
    Case(
        "PatternGenerator.preset",
        _generator_preset,
        {
            "name": st.sampled_from(sorted(cpgwalk.GAIT_PRESETS)),
            "ax": maybe(floats(-5, 5)),
            "zc": maybe(floats(15, 21)),
            "a_tau": maybe(floats(0.5, 3)),
            "lateral": maybe(st.booleans()),
            "weights": maybe(st.just(cpgwalk.paper_weights())),
            "beta": floats(1, 4),
        },
    ),
    # --- feedback ---
    Case(
        "feedback",
        cpgwalk.feedback,
        {
            "fsr_left": vectors(4, 0, 50),
            "fsr_right": vectors(4, 0, 50),
            "k1": floats(-2, 2),
            "k2": floats(-2, 2),
            "k3": floats(-2, 2),
        },
        examples=80,
    ),
    Case("derived_forces", cpgwalk.derived_forces, {"fsr_left": vectors(4, 0, 50), "fsr_right": vectors(4, 0, 50)}),
    # --- ik ---
    Case(
        "leg_ik",
        cpgwalk.leg_ik,
        {
            "ankle_pos": st.tuples(floats(-0.03, 0.03), floats(0.0, 0.07), floats(-0.2, -0.16)).map(list),
            "side": st.sampled_from(["left", "right", "l", "R"]),
            "foot_rotation": maybe(st.just(np.eye(3))),
            "geometry": maybe(st.just(cpgwalk.LegGeometry())),
        },
        examples=80,
    ),
    Case(
        "leg_fk",
        cpgwalk.leg_fk,
        {
            "joints": st.one_of(vectors(6), hnp.arrays(np.float64, (3, 6), elements=floats(-1, 1))),
            "side": st.sampled_from(["left", "right"]),
            "geometry": maybe(st.just(cpgwalk.LegGeometry())),
            "point": maybe(st.sampled_from(["ankle", "sole"])),
            "return_rotation": st.booleans(),
        },
        examples=80,
    ),
    Case(
        "LegGeometry",
        lambda **kw: cpgwalk.leg_fk(np.zeros(6), "left", geometry=cpgwalk.LegGeometry(**kw)),
        {
            "hip_offset_y": floats(0, 0.1),
            "thigh": floats(0.05, 0.2),
            "shank": floats(0.05, 0.2),
            "ankle_height": floats(0, 0.05),
        },
    ),
    Case("leg_joint_limits", cpgwalk.leg_joint_limits, {}, examples=1),
    # --- analysis ---
    Case("analysis.period", cpgwalk.analysis.period, {"x": st.just(SIGNAL), "dt": floats(1e-3, 0.1)}),
    Case(
        "analysis.phase_lag",
        cpgwalk.analysis.phase_lag,
        {"a": st.just(SIGNAL), "b": st.just(np.roll(SIGNAL, 7)), "dt": floats(1e-3, 0.1)},
    ),
    Case(
        "analysis.upward_crossings", cpgwalk.analysis.upward_crossings, {"x": st.just(SIGNAL), "dt": floats(1e-3, 0.1)}
    ),
    Case(
        "analysis.gait_phases",
        cpgwalk.analysis.gait_phases,
        {"oscillator": st.just(OSCILLATOR), "dt": floats(1e-3, 0.1)},
        finite=lambda r: [r.period, r.xz_lag, r.z_cohy_lag],
    ),
    # --- qea ---
    Case(
        "QEA",
        _qea,
        {
            "bounds": st.lists(st.tuples(floats(-10, 0), floats(0.5, 10)), min_size=1, max_size=3),
            "fitness": hnp.arrays(np.float64, 4, elements=st.floats(allow_nan=True)),
            "stop_reason": st.sampled_from(["target", "generations", "evaluations", "stopped"]),
            "bits": st.integers(1, 52),
            "seed": st.integers(0, 2**64 - 1),
            "delta": floats(1e-3, 1.5),
            "local_group": st.integers(1, 4),
            "local_period": maybe(st.integers(1, 5)),
            "global_period": maybe(st.integers(1, 100)),
            "h_epsilon": maybe(floats(1e-3, 0.49)),
            "gray": st.booleans(),
        },
        finite=lambda r: r[0],
        examples=60,
    ),
    Case(
        "QEA.run",
        _qea_run,
        {
            "generations": maybe(st.integers(1, 3)),
            "max_evaluations": st.integers(2, 6),
            "target": maybe(floats(-1, 1)),
            "f": st.just(lambda x: float(np.sum(x))),
        },
        hostile={
            "generations": CHEAP_HOSTILE,
            "max_evaluations": CHEAP_HOSTILE,
            "f": st.one_of(HOSTILE, st.builds(lambda v: lambda x: v, HOSTILE)),
        },
        finite=None,
    ),
    Case(
        "QEA.from_state_json",
        lambda state: cpgwalk.QEA.from_state_json(state).ask(),
        {"state": st.just(qea_state())},
        hostile={"state": st.one_of(HOSTILE, st.builds(lambda s, n: s[:n], st.just(qea_state()), st.integers(0, 400)))},
    ),
    Case(
        "qea_minimize",
        lambda **kw: cpgwalk.qea_minimize(**kw).x,
        {
            "f": st.just(lambda x: float(np.sum(x**2))),
            "bounds": st.lists(st.tuples(floats(-10, 0), floats(0.5, 10)), min_size=1, max_size=2),
            "generations": st.integers(1, 3),
            "max_evaluations": maybe(st.integers(10, 20)),
            "population": st.integers(1, 4),
            "bits": st.integers(1, 20),
            "seed": st.integers(0, 100),
            "gray": st.booleans(),
        },
        hostile={
            "generations": CHEAP_HOSTILE,
            "population": CHEAP_HOSTILE,
            "max_evaluations": CHEAP_HOSTILE,
            "f": st.one_of(HOSTILE, st.builds(lambda v: lambda x: v, HOSTILE)),
        },
    ),
    # --- walking parameters ---
    Case("WalkParams", lambda **kw: cpgwalk.WalkParams(**kw).to_dict(), PARAM_FIELDS, examples=60, finite=None),
    Case("WalkParams.from_dict", lambda **kw: cpgwalk.WalkParams.from_dict(kw), PARAM_FIELDS, finite=None),
    Case(
        "WalkParams.replace",
        lambda **kw: cpgwalk.WalkParams.preset("walk").replace(**kw),
        {k: PARAM_FIELDS[k] for k in ("ax", "zc", "k3", "lateral", "variant", "u0")},
        finite=None,
    ),
    Case("WalkParams.preset", cpgwalk.WalkParams.preset, {"name": PRESET}, finite=None),
    Case(
        "WalkParams.commanded_gait",
        lambda control_period: cpgwalk.WalkParams.preset("walk").commanded_gait(control_period),
        {"control_period": st.sampled_from([0.004, 0.008, 0.016])},
    ),
    # --- models and simulations ---
    Case(
        "Model",
        lambda **kw: cpgwalk.Model(**kw).joint_limits,
        {"urdf": maybe(st.sampled_from([str(URDF), URDF])), "servo": maybe(st.sampled_from([str(SERVO), SERVO]))},
        examples=30,
    ),
    Case(
        "Model.from_string",
        lambda **kw: cpgwalk.Model.from_string(**kw).total_mass,
        {"text": st.just(URDF.read_text()), "servo": maybe(st.just(SERVO.read_text()))},
        examples=30,
    ),
    Case(
        "Simulation",
        _simulation,
        {
            "model": maybe(st.just(model())),
            "seed": st.integers(0, 2**64 - 1),
            "force": vectors(3, -5, 5),
            "joint_targets": vectors(12, -0.3, 0.3),
            "targets": hnp.arrays(np.float64, (2, 12), elements=floats(-0.3, 0.3)),
            "max_speed": floats(10, 200),
            **SIM_OPTIONS,
        },
        hostile={"model": hostile_list()},
        mention={"targets": "joint_targets"},
        examples=60,
    ),
    Case(
        "Controller",
        _controller,
        {
            "params": maybe(st.one_of(PRESET, st.just(cpgwalk.WalkParams.preset("walk")))),
            "model": maybe(st.just(model())),
            "control_period": floats(1e-3, 0.05),
            "stand_time": floats(0.0, 1.0),
            "ramp_time": floats(0.0, 2.0),
            "init_perturbation": floats(0.0, 0.1),
            "seed": st.integers(0, 2**64 - 1),
            "sole_forces": hnp.arrays(np.float64, (2, 4), elements=floats(0.0, 30.0)),
            "time": st.one_of(st.none(), st.just(0.0)),
            "new_params": PRESET,
        },
        hostile={"model": hostile_list()},
        mention={"new_params": "params"},
        examples=60,
    ),
    Case(
        "envs.CPGWalkEnv",
        _env,
        {
            "params": st.one_of(PRESET, st.just(cpgwalk.WalkParams.preset("walk"))),
            "max_time": floats(0.02, 0.1),
            "action_mode": st.sampled_from(["residual", "absolute"]),
            "action_scale": floats(0.0, 1.0),
            "forward_weight": floats(-100.0, 100.0),
            "lateral_weight": floats(-100.0, 100.0),
            "fall_penalty": floats(0.0, 100.0),
            "alive_bonus": floats(-1.0, 1.0),
            "seed": st.integers(0, 2**64 - 1),
            "action": vectors(8, -2.0, 2.0),
        },
        hostile=CHEAP | {"model": hostile_list()},
        examples=30,
    ),
    Case(
        "walk",
        lambda **kw: cpgwalk.walk(**kw),
        {
            "params": st.one_of(PRESET, st.just(cpgwalk.WalkParams.preset("walk"))),
            "steps": st.integers(1, 2),
            "max_time": floats(0.02, 0.15),
            "seed": st.integers(0, 2**64 - 1),
            "model": maybe(st.sampled_from([model(), str(URDF), URDF])),
            "options": maybe(st.just(cpgwalk.EpisodeOptions())),
            "physics": maybe(PROFILES),
            "friction": maybe(floats(0.5, 1.5)),
        },
        hostile=CHEAP,
        finite=_metrics,
        examples=30,
    ),
    Case(
        "walk(options=EpisodeOptions(...))",
        lambda **kw: cpgwalk.walk("walk", options=cpgwalk.EpisodeOptions(**kw)),
        EPISODE_FIELDS,
        hostile=CHEAP | {"pushes": hostile_list(st.one_of(HOSTILE, st.tuples(HOSTILE, HOSTILE, HOSTILE)))},
        finite=_metrics,
        examples=60,
    ),
    Case(
        "walk_many",
        lambda **kw: cpgwalk.walk_many(**kw, steps=1, max_time=0.05),
        {
            "params": st.lists(st.one_of(PRESET, st.just(cpgwalk.WalkParams.preset("walk"))), min_size=2, max_size=2),
            "seeds": st.just([0, 1]),
            "threads": maybe(st.integers(1, 2)),
            "model": maybe(st.just(model())),
            "options": maybe(st.just(cpgwalk.EpisodeOptions(record_links=False))),
            "executor": st.none(),
        },
        hostile={"params": hostile_list(), "seeds": hostile_list()},
        finite=lambda rs: [_metrics(r) for r in rs],
        examples=30,
    ),
    Case(
        "Metrics[key]",
        _metrics_item,
        {"key": st.sampled_from(cpgwalk.Metrics.keys(rollout().metrics))},
        allowed=(KeyError,),
    ),
    Case(
        "Rollout.replace",
        _rollout_replace,
        {"end_reason": st.just("steps"), "model_path": st.just(str(URDF))},
        finite=None,
    ),
    # --- optimization ---
    Case(
        "walking_objective",
        _walking_objective,
        {
            "x": st.just([MID]),
            "params": maybe(PRESET),
            "kx": maybe(floats(0, 1000)),
            "ky": maybe(floats(0, 500)),
            "fall_penalty": maybe(floats(0, 1e6)),
            "episodes_per_candidate": maybe(st.integers(1, 2)),
            "physics": maybe(PROFILES),
            "early_stop": maybe(st.booleans()),
            "seed": st.integers(0, 2**63),
            "model": maybe(st.just(model())),
            "options": maybe(st.just(cpgwalk.EpisodeOptions())),
            "names": st.none(),
            "bounds": st.none(),
        },
        hostile={"episodes_per_candidate": CHEAP_HOSTILE, "names": hostile_list(), "bounds": hostile_list()},
        examples=40,
    ),
    Case(
        "optimize",
        _optimize,
        {
            "population": st.integers(1, 3),
            "kx": maybe(floats(0, 1000)),
            "fall_penalty": maybe(floats(0, 1e6)),
            "seed": st.integers(0, 2**63),
            "params": maybe(st.one_of(PRESET, st.just(cpgwalk.WalkParams.preset("walk")))),
            "names": maybe(st.lists(st.sampled_from(cpgwalk.PARAM_NAMES), min_size=1, max_size=3, unique=True)),
            "bounds": maybe(st.just({"ax": (2.0, 5.0)})),
            "episodes_per_candidate": maybe(st.integers(1, 2)),
            "physics": maybe(PROFILES),
            "early_stop": maybe(st.booleans()),
            "rescore_top": st.integers(0, 1),
            "rescore_physics": st.just("fast"),
            "reevaluate": st.integers(0, 1),
            "bits": maybe(st.integers(2, 16)),
            "qea_options": maybe(st.just({"delta": 0.05, "gray": True})),
            "progress": maybe(st.just(lambda r: None)),
            "options": maybe(st.just(cpgwalk.EpisodeOptions())),
            "model": maybe(st.just(model())),
            "seed_schedule": st.sampled_from(["run", "generation"]),
            "checkpoint": st.none(),
            "resume": st.none(),
            "executor": st.none(),
        },
        hostile={
            "population": CHEAP_HOSTILE,
            "episodes_per_candidate": CHEAP_HOSTILE,
            "rescore_top": CHEAP_HOSTILE,
            "reevaluate": CHEAP_HOSTILE,
            "names": hostile_list(),
            "bounds": st.one_of(HOSTILE, st.dictionaries(st.sampled_from(["ax", "nope", ""]), HOSTILE, max_size=1)),
            "qea_options": st.one_of(
                HOSTILE, st.dictionaries(st.sampled_from(["delta", "target", "x"]), HOSTILE, max_size=1)
            ),
            "progress": st.one_of(HOSTILE, st.builds(lambda v: lambda r: v, HOSTILE)),
        },
        examples=40,
    ),
    Case("OptimizeResult.to_json", _result_json, {"indent": maybe(st.integers(0, 8))}, finite=None),
    Case("OptimizeResult.save", _result_save, {"path": st.just("best.json")}, finite=None),
    # --- experiments ---
    Case("experiments.get", experiments.get, {"name": st.sampled_from(sorted(experiments.EXPERIMENTS))}, finite=None),
]


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_bad_input_is_a_cpgwalk_error_naming_the_argument(case: Case) -> None:
    names = list(case.valid)

    @settings(settings.get_profile(PROFILE), max_examples=case.examples * SCALE)
    @given(st.data())
    def run(data: st.DataObject) -> None:
        kwargs = {k: data.draw(s, label=k) for k, s in case.valid.items()}
        bad = data.draw(st.one_of(st.none(), st.sampled_from(names)) if names else st.none(), label="hostile")
        valid = kwargs.get(bad)
        if bad is not None:
            kwargs[bad] = data.draw(case.hostile.get(bad, HOSTILE), label=f"hostile {bad}")
        check(case, kwargs, bad, valid)

    run()


def test_every_public_callable_has_a_case() -> None:
    """A new public function or class of ``cpgwalk.__all__`` needs a case here (or a reason to have none)."""
    covered = {c.name.split(".")[0].split("(")[0].split("[")[0] for c in CASES}
    # Records (made by the library, no constructor, no method with arguments); EpisodeOptions is the
    # walk(options=EpisodeOptions(...)) case.
    exempt = {"GaitPreset", "GaitTrajectory", "History", "QeaResult", "Observation", "GenerationRecord"}
    exempt |= {"EpisodeOptions"}
    missing = []
    for name in cpgwalk.__all__:
        obj = getattr(cpgwalk, name)
        if not callable(obj) or name in exempt or (isinstance(obj, type) and issubclass(obj, BaseException)):
            continue
        if name not in covered:
            missing.append(name)
    assert not missing, f"no surface case for {missing}"


# --- the command line --------------------------------------------------------------------------------------

#: Flag values that are wrong for every flag they are given to, or only cheap when right.
HOSTILE_FLAG_VALUES = st.sampled_from(["x", "", " ", "nan", "inf", "-inf", "-1", "0", "1e400", "-1e400", "1.5e-320"])
HOSTILE_FLAG_VALUES |= st.text(max_size=4)

CLI_CASES: dict[str, tuple[list[str], list[str]]] = {
    # command and its fixed cheap arguments, then the flags that take a value
    "walk": (
        ["walk", "--steps", "1", "--max-time", "0.05", "--json"],
        ["--steps", "--seed", "--max-time", "--params", "--model", "--physics", "--dt", "--perturbations"],
    ),
    "optimize": (
        ["optimize", "--generations", "1", "--population", "2", "--steps", "1", "--max-time", "0.05", "--quiet"],
        ["--kx", "--fall-penalty", "--generations", "--population", "--bits", "--seed", "--names", "--steps"],
    ),
    "gait": (["gait", "--duration", "0.05"], ["--preset", "--variant", "--duration", "--dt"]),
    "experiment": (
        ["experiment", "fig3", "--trials", "2", "--max-time", "0.05"],
        ["--trials", "--seed", "--threads", "--max-time", "--model", "--physics", "--dt"],
    ),
}


@pytest.mark.parametrize("command", sorted(CLI_CASES))
def test_cli_bad_flag_values_are_one_line_errors_with_status_2(command: str, tmp_path: Path) -> None:
    fixed, flags = CLI_CASES[command]

    @settings(settings.get_profile(PROFILE), max_examples=12 * SCALE)
    @given(flag=st.sampled_from(flags), value=HOSTILE_FLAG_VALUES)
    def run(flag: str, value: str) -> None:
        argv = [*fixed, "--out", str(tmp_path / "out"), "--force", flag, value]
        if command in ("walk", "gait"):
            argv.remove("--force")
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            try:
                status = main(argv)
            except SystemExit as exc:  # argparse's own errors
                status = exc.code
        if status == 0:
            return
        lines = err.getvalue().strip().splitlines()
        assert status == 2, (argv, err.getvalue())
        # argparse's usage errors print the usage first (the project's choice), then the one error line.
        assert lines and re.match(rf"cpgwalk {command}( \w+)?: error: ", lines[-1]), (argv, err.getvalue())
        assert "Traceback" not in err.getvalue()

    run()


@pytest.mark.parametrize(
    "args",
    [
        ["walk", "--steps", "x"],
        ["walk", "--steps", "-3"],
        ["walk", "--max-time", "nan"],
        ["optimize", "--population", "1e400"],
    ],
)
def test_the_installed_command_prints_one_line_and_exits_2(args: list[str], tmp_path: Path) -> None:
    out = subprocess.run(
        [sys.executable, "-m", "cpgwalk", *args, "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 2, out
    assert "Traceback" not in out.stderr
    assert out.stderr.strip().splitlines()[-1].startswith(f"cpgwalk {args[0]}: error: "), out.stderr


# --- the binding's signatures ------------------------------------------------------------------------------

BINDING = Path(__file__).resolve().parents[1] / "crates" / "py_cpg" / "src"
#: Argument types that accept every object (converted later, with the argument's name) or are not arguments.
_ANY = re.compile(r"(Option<)?&?(Bound<'\w+, PyAny>|Py<PyAny>)>?|Python<'\w+>|&(mut )?self|Py<Self>|&Bound<'\w+, Self>")


def _binding_arguments() -> Iterable[tuple[str, str]]:
    """``(file:function, declaration)`` of every argument of a #[pyfunction] or #[pymethods] fn, but the
    ``**kwargs`` (a dict of str keys, which cannot have the wrong type)."""
    for path in sorted(BINDING.glob("*.rs")):
        text = path.read_text()
        for m in re.finditer(r"\bfn\s+(\w+)(?:<[^>]*>)?\s*\((.*?)\)\s*(?:->[^{]*)?\{", text, re.S):
            before = text[: m.start()]
            attributes = before[max(before.rfind("\n\n"), before.rfind("{\n")) :]  # doc and attributes
            methods = before.rfind("#[pymethods]")
            if "#[pyfunction]" not in attributes and not methods > max(-1, before.rfind("\n}\n")):
                continue
            kwargs = set(re.findall(r"\*\*(\w+)", attributes))
            for decl in re.split(r",\s*(?![^<(]*[>)])", m.group(2)):
                arg = re.search(r"(\w+)\s*:\s*(.+)$", decl.strip(), re.S)
                if arg is not None and arg.group(1) not in kwargs:
                    yield f"{path.name}:{m.group(1)}", decl.strip()


def test_every_typed_binding_argument_is_read_by_conv_arg() -> None:
    """A typed argument of the extension must be read by ``#[pyo3(from_py_with = arg)]`` (``conv::arg``), or
    a wrong type reaches Python as PyO3's own TypeError, which is no CpgwalkError and does not name it."""
    arguments = list(_binding_arguments())
    assert len(arguments) > 150  # the parser still finds the signatures
    missing = [
        f"{where} {decl}"
        for where, decl in arguments
        if "from_py_with" not in decl and not _ANY.fullmatch(decl.split(":", 1)[1].strip())
    ]
    assert not missing, "arguments without #[pyo3(from_py_with = arg)]:\n" + "\n".join(missing)
