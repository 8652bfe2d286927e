"""The ``envs`` benchmark (``cpgwalk bench envs``): environment steps per second of the Gymnasium environments,
one environment and vector environments of N worlds, against Gymnasium's own MuJoCo ``Humanoid-v5`` on the same
machine as the anchor.

Each round times, one after the other (so a change of machine load hits them alike): ``cpgwalk/CPGWalk-v0``
(``gymnasium.make``, a Python loop of ``step``), the vector env ``gymnasium.make_vec(..., num_envs=N)`` for
every N (Rust threads, one call per step of all N), and ``Humanoid-v5`` (``gymnasium.make``, the anchor;
MuJoCo, 5 physics steps of 3 ms per environment step). Every loop runs ``steps`` environment steps of
uniform random actions (seeded; episodes that end are reset, as a training loop would) after a warm-up of
10 steps. Reports per configuration the median environment steps/s (for a vector env: N x its vector steps)
with its min-max over the rounds, the simulated seconds per wall second (steps/s x the environment's
step duration: 8 ms here, 15 ms for Humanoid-v5), and the median per-round ratio to Humanoid-v5.
"""

from __future__ import annotations

import os
import statistics
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..exceptions import InvalidParameterError

#: Gymnasium's MuJoCo humanoid, the anchor.
ANCHOR = "Humanoid-v5"


def _gym() -> Any:
    try:
        import gymnasium
    except ImportError:
        raise ImportError('Gymnasium is not installed: `pip install "cpgwalk[gym]"`') from None
    from .. import envs

    gymnasium.register_envs(envs)

    return gymnasium


def _actions(space: Any, steps: int, seed: int) -> Any:
    """10 warm-up and ``steps`` timed actions, uniform in the Box ``space``."""
    rng = np.random.default_rng(seed)
    return rng.uniform(space.low, space.high, (steps + 10, *space.shape)).astype(space.dtype)


def _time_single(env: Any, steps: int, seed: int) -> float:
    """Environment steps/s of ``env`` (reset on every end)."""
    env.reset(seed=seed)
    actions = _actions(env.action_space, steps, seed)
    for a in actions[:10]:
        _, _, te, tr, _ = env.step(a)
        if te or tr:
            env.reset()
    t0 = time.perf_counter()
    for a in actions[10:]:
        _, _, te, tr, _ = env.step(a)
        if te or tr:
            env.reset()
    return steps / (time.perf_counter() - t0)


def _time_vector(venv: Any, steps: int, seed: int) -> float:
    """Environment steps/s of a vector env (N x vector steps per second; autoreset inside)."""
    venv.reset(seed=seed)
    actions = _actions(venv.action_space, steps, seed)
    for a in actions[:10]:
        venv.step(a)
    t0 = time.perf_counter()
    for a in actions[10:]:
        venv.step(a)
    return venv.num_envs * steps / (time.perf_counter() - t0)


def _stats(values: list[float]) -> dict[str, float]:
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}


def measure(
    num_envs: Sequence[int] = (2, 4, 8, 16),
    steps: int = 250,
    repeats: int = 5,
    env_id: str = "cpgwalk/CPGWalk-v0",
    physics: str | None = None,
    anchor: bool = True,
    seed: int = 0,
) -> dict[str, Any]:
    """Measures the configurations; :func:`format_report` shows the result.

    Args:
        num_envs: vector sizes N.
        steps: environment steps per timed loop (per world for the vector envs).
        repeats: interleaved rounds.
        env_id: ``cpgwalk/CPGWalk-v0`` or ``cpgwalk/JointWalk-v0``.
        physics: cpgwalk physics profile (None: the default, ``accurate``).
        anchor: time ``Humanoid-v5`` (needs ``gymnasium[mujoco]``, in the bench extra).
        seed: seed of the actions and episodes.
    """
    gym = _gym()
    if steps < 1 or repeats < 1:
        raise InvalidParameterError(f"invalid parameter `steps` = {steps} / `repeats` = {repeats}: must be >= 1")
    if any(n < 1 for n in num_envs):
        raise InvalidParameterError(f"invalid parameter `num_envs` = {list(num_envs)}: each must be >= 1")
    kwargs: dict[str, Any] = {} if physics is None else {"physics": physics}
    single = gym.make(env_id, **kwargs)
    vectors = {n: gym.make_vec(env_id, num_envs=n, **kwargs) for n in num_envs}
    humanoid = gym.make(ANCHOR) if anchor else None
    single.reset(seed=seed)
    env_dt = float(single.step(np.zeros(single.action_space.shape, single.action_space.dtype))[4]["time"])
    rates: dict[str, list[float]] = {"1 env": [], **{f"vector {n}": [] for n in num_envs}}
    if humanoid is not None:
        rates[ANCHOR] = []
    load_before = os.getloadavg()
    for k in range(repeats):
        rates["1 env"].append(_time_single(single, steps, seed + k))
        for n, v in vectors.items():
            rates[f"vector {n}"].append(_time_vector(v, steps, seed + k))
        if humanoid is not None:
            rates[ANCHOR].append(_time_single(humanoid, steps, seed + k))
    load_after = os.getloadavg()
    dts = {name: env_dt for name in rates}
    if humanoid is not None:
        dts[ANCHOR] = float(humanoid.unwrapped.dt)
    configs: dict[str, Any] = {}
    for name, values in rates.items():
        c: dict[str, Any] = {
            "steps_per_s": _stats(values),
            "env_dt_s": dts[name],
            "sim_s_per_wall_s": _stats([v * dts[name] for v in values]),
        }
        if humanoid is not None:
            c["ratio_to_anchor"] = _stats([a / b for a, b in zip(values, rates[ANCHOR], strict=True)])
        configs[name] = c
    for v in vectors.values():
        v.close()
    return {
        "env_id": env_id,
        "physics": physics or "accurate",
        "steps": steps,
        "repeats": repeats,
        "cores": os.cpu_count() or 1,
        "load_before": load_before,
        "load_after": load_after,
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "configs": configs,
    }


def format_report(res: dict[str, Any]) -> str:
    """The result of :func:`measure` as a line of set-up and a markdown table, one row per configuration."""
    lb, la = res["load_before"], res["load_after"]
    anchor = any("ratio_to_anchor" in c for c in res["configs"].values())
    lines = [
        f"{res['env_id']} (physics {res['physics']}), {res['steps']} random-action steps per loop, "
        f"{res['repeats']} interleaved rounds; {res['date']}; load average {lb[0]:.2f} before, {la[0]:.2f} after "
        f"({res['cores']} cores)",
        "| configuration | env steps/s, median (min-max) | simulated s per wall s |"
        + (f" ratio to {ANCHOR} |" if anchor else ""),
        "|---|---|---|" + ("---|" if anchor else ""),
    ]
    for name, c in res["configs"].items():
        s, w = c["steps_per_s"], c["sim_s_per_wall_s"]
        row = f"| {name} | {s['median']:.0f} ({s['min']:.0f}-{s['max']:.0f}) | {w['median']:.2f} |"
        if anchor:
            q = c["ratio_to_anchor"]
            row += f" {q['median']:.2f} ({q['min']:.2f}-{q['max']:.2f}) |"
        lines.append(row)
    return "\n".join(lines)
