"""The Gymnasium environments: API conformance, the same episode as cpgwalk.walk, rewards from eq. (15)'s terms,
ends, the vector form bit-identical to single environments, Rerun rendering, and bad input."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import cpgwalk

gym = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

from cpgwalk import envs  # noqa: E402

IDS = envs.ENV_IDS


@pytest.mark.parametrize("env_id", IDS)
def test_check_env_passes(env_id: str, tmp_path: Path) -> None:
    check_env(gym.make(env_id, rerun_dir=tmp_path, max_time=1.0).unwrapped)


def test_registered_on_import_with_their_vector_forms() -> None:
    for env_id, vec in zip(IDS, (envs.CPGWalkVectorEnv, envs.JointWalkVectorEnv), strict=True):
        assert env_id in gym.registry
        v = gym.make_vec(env_id, num_envs=2, max_time=0.1)
        assert isinstance(v, vec)
        v.close()


#: Gymnasium's two documented ways of reaching a third-party environment, each in a fresh interpreter.
_REGISTRATION_SNIPPETS = {
    "module prefix": 'import gymnasium as gym; print(gym.make("cpgwalk.envs:cpgwalk/CPGWalk-v0").spec.id)',
    "register_envs": (
        "import gymnasium as gym, cpgwalk; assert 'cpgwalk/CPGWalk-v0' not in gym.registry; "
        "import cpgwalk.envs; gym.register_envs(cpgwalk.envs); print(gym.make('cpgwalk/CPGWalk-v0').spec.id)"
    ),
}


@pytest.mark.parametrize("way", _REGISTRATION_SNIPPETS)
def test_registered_by_importing_cpgwalk_envs_not_cpgwalk(way: str) -> None:
    out = subprocess.run(
        [sys.executable, "-c", _REGISTRATION_SNIPPETS[way]], capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "cpgwalk/CPGWalk-v0"


def test_spaces_are_documented_sizes() -> None:
    cpg = gym.make(IDS[0]).unwrapped
    joint = gym.make(IDS[1]).unwrapped
    assert cpg.observation_space.shape == (51,) and cpg.action_space.shape == (8,)
    assert joint.observation_space.shape == (39,) and joint.action_space.shape == (12,)
    assert len(envs.OBSERVATION_NAMES) == 51
    assert envs.CPG_ACTION_NAMES == cpgwalk.DEFAULT_NAMES


def test_zero_residual_walks_the_base_gait_as_cpgwalk_walk() -> None:
    """A zero CPG action sets the base parameters every tick: the episode of cpgwalk.walk, bit for bit."""
    env = gym.make(IDS[0], max_time=2.0, perturbations="trials").unwrapped
    obs, _ = env.reset(seed=4)
    done = False
    while not done:
        obs, _, terminated, truncated, _ = env.step(np.zeros(8, np.float32))
        done = terminated or truncated
    r = env.rollout()
    w = cpgwalk.walk("walk", seed=4, max_time=2.0, steps=100_000, perturbations="trials", record_links=False)
    for k in ("joint_targets", "joint_angles", "sole_forces", "torso_pose", "oscillator"):
        np.testing.assert_array_equal(getattr(r, k), getattr(w, k), err_msg=k)
    # The last observation holds the last tick's state.
    np.testing.assert_array_equal(obs[:12], w.joint_angles[-1])
    np.testing.assert_array_equal(obs[31:39], w.sole_forces[-1].ravel())
    np.testing.assert_array_equal(obs[24:28], w.torso_pose[-1, 3:])


def test_rewards_sum_to_the_documented_terms() -> None:
    weights = {"forward_weight": 80.0, "lateral_weight": 30.0, "alive_bonus": 2.0}
    env = gym.make(IDS[0], max_time=3.0, **weights).unwrapped
    env.reset(seed=1)
    rng = np.random.default_rng(1)
    total, done = 0.0, False
    while not done:
        _, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 8).astype(np.float32))
        total += reward
        done = terminated or truncated
    r = env.rollout()
    dt = 0.008
    expected = (80.0 * r.metrics.distance - 30.0 * np.abs(r.perr).sum() * dt + 2.0 * dt * r.n_ticks) - (
        10.0 if r.end_reason == "fall" else 0.0
    )
    assert total == pytest.approx(expected, rel=1e-9, abs=1e-9)
    assert info["distance"] == pytest.approx(r.metrics.distance)


def test_the_cpg_action_sets_the_parameters_within_the_bounds() -> None:
    env = gym.make(IDS[0], action_mode="absolute").unwrapped
    env.reset(seed=0)
    env.step(np.ones(8, np.float32))
    p = env.current_params
    for name in envs.CPG_ACTION_NAMES:
        assert getattr(p, name) == pytest.approx(cpgwalk.DEFAULT_BOUNDS[name][1])
    env.step(-np.ones(8, np.float32) * 5)  # clipped into [-1, 1]
    p = env.current_params
    for name in envs.CPG_ACTION_NAMES:
        assert getattr(p, name) == pytest.approx(cpgwalk.DEFAULT_BOUNDS[name][0])
    res = gym.make(IDS[0], action_scale=0.5).unwrapped
    res.reset(seed=0)
    res.step(np.array([1, 0, 0, 0, 0, 0, 0, 0], np.float32))
    lo, hi = cpgwalk.DEFAULT_BOUNDS["ax"]
    assert res.current_params.ax == pytest.approx(4.0 + 0.5 * (hi - lo) / 2)


def test_standing_still_carries_the_weight_and_a_wild_policy_falls() -> None:
    env = gym.make(IDS[1], max_time=1.5).unwrapped
    env.reset(seed=0)
    done = False
    while not done:
        obs, reward, terminated, truncated, info = env.step(np.zeros(12, np.float32))
        done = terminated or truncated
    assert truncated and not terminated and info["end_reason"] == "time_limit"
    mg = cpgwalk.Model().total_mass * 9.81
    assert obs[31:39].sum() == pytest.approx(mg, rel=0.01)
    env.reset(seed=0)
    rewards = []
    for _ in range(2000):
        _, reward, terminated, truncated, info = env.step(np.ones(12, np.float32))
        rewards.append(reward)
        if terminated or truncated:
            break
    assert terminated and info["end_reason"] == "fall"
    assert rewards[-1] < -9.0  # the fall penalty, 10


def test_reset_is_reproducible_and_seeds_follow_a_sequence() -> None:
    env = gym.make(IDS[0], perturbations="trials").unwrapped
    a, _ = env.reset(seed=5)
    env.step(np.zeros(8, np.float32))
    b, info = env.reset(seed=5)
    np.testing.assert_array_equal(a, b)
    assert info["seed"] == 5
    _, nxt = env.reset()
    other = gym.make(IDS[0], perturbations="trials").unwrapped
    other.reset(seed=5)
    _, nxt2 = other.reset()
    assert nxt["seed"] == nxt2["seed"] != 5


def _single_runs(env_id: str, seed: int, actions: np.ndarray, **kw: object) -> tuple[np.ndarray, np.ndarray]:
    """Environment i of a vector env, as a single env with Gymnasium's next-step autoreset done by hand."""
    obs_rows, rewards = [], []
    for i in range(actions.shape[1]):
        env = gym.make(env_id, **kw).unwrapped
        o, _ = env.reset(seed=seed + i)
        so, sr, done = [o], [], False
        for a in actions[:, i]:
            if done:
                o, _ = env.reset()
                r, done = 0.0, False
            else:
                o, r, te, tr, _ = env.step(a)
                done = te or tr
            so.append(o)
            sr.append(r)
        obs_rows.append(so)
        rewards.append(sr)
    return np.array(obs_rows).transpose(1, 0, 2), np.array(rewards).T


@pytest.mark.parametrize(("env_id", "width"), [(IDS[0], 8), (IDS[1], 12)])
def test_vector_env_is_bit_identical_to_single_envs_whatever_the_threads(env_id: str, width: int) -> None:
    n, ticks = 3, 260  # episodes of 1 s (125 ticks) end and autoreset twice
    actions = np.random.default_rng(2).uniform(-0.3, 0.3, (ticks, n, width)).astype(np.float32)
    single_obs, single_rewards = _single_runs(env_id, 20, actions, max_time=1.0)
    for threads in (1, 2):
        v = gym.make_vec(env_id, num_envs=n, max_time=1.0, threads=threads)
        obs, _ = v.reset(seed=20)
        rows, rewards, ends = [obs], [], 0
        for a in actions:
            obs, r, te, tr, _ = v.step(a)
            rows.append(obs)
            rewards.append(r)
            ends += int((te | tr).sum())
        np.testing.assert_array_equal(np.array(rows), single_obs)
        np.testing.assert_array_equal(np.array(rewards), single_rewards)
        assert ends == 2 * n


def test_rerun_render_saves_each_episode(tmp_path: Path) -> None:
    rr = pytest.importorskip("rerun")
    from rerun.chunk import RrdReader

    env = gym.make(IDS[0], render_mode="rerun", rerun_dir=tmp_path, max_time=0.5)
    for seed in (0, 1):
        env.reset(seed=seed)
        done = False
        while not done:
            _, _, te, tr, _ = env.step(np.zeros(8, np.float32))
            done = te or tr
    env.close()
    files = sorted(tmp_path.glob("episode_*.rrd"))
    assert [f.name for f in files] == ["episode_0000.rrd", "episode_0001.rrd"]
    entities = {c.entity_path for c in RrdReader(files[0]).store().stream().to_chunks()}
    assert any("sole_forces" in e for e in entities), entities
    assert rr is not None


def test_bad_input_raises_named_errors() -> None:
    env = gym.make(IDS[0]).unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(np.zeros(7))
    with pytest.raises(ValueError, match="action"):
        env.step(np.full(8, np.nan))
    with pytest.raises(ValueError, match="render_mode"):
        envs.CPGWalkEnv(render_mode="human")
    with pytest.raises(ValueError, match="action_mode"):
        gym.make(IDS[0], action_mode="sideways")
    with pytest.raises(TypeError, match="unknown"):
        gym.make(IDS[0], no_such_option=1)
    with pytest.raises(ValueError, match="max_time"):
        gym.make(IDS[0], max_time=-1.0)
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=-1)
    with pytest.raises(ValueError, match="num_envs"):
        gym.make_vec(IDS[0], num_envs=0)
    v = gym.make_vec(IDS[0], num_envs=2)
    v.reset(seed=0)
    with pytest.raises(ValueError, match="actions"):
        v.step(np.zeros((3, 8)))


def test_joint_walk_driven_by_the_controller_walks_the_walk_episode() -> None:
    """The joint interface in the documented order: the Controller's targets as JointWalk actions
    (q = q_stand + 1.0 x a) and its sole forces read from the observation walk the episode of cpgwalk.walk."""
    env = gym.make(IDS[1], joint_scale=1.0, max_time=3.0).unwrapped
    obs, _ = env.reset(seed=3)
    ctl = cpgwalk.Controller("walk")
    ctl.reset(3)
    stand = ctl.stand_targets()
    done = False
    while not done:
        action = ctl.step(obs[31:39].reshape(2, 4)) - stand
        assert np.abs(action).max() <= 1.0
        obs, _, terminated, truncated, _ = env.step(action)
        done = terminated or truncated
    w = cpgwalk.walk("walk", seed=3, max_time=3.0, steps=100_000, record_links=False)
    r = env.rollout()
    np.testing.assert_allclose(r.joint_targets, w.joint_targets, rtol=0, atol=1e-12)
    assert r.metrics.steps == w.metrics.steps >= 3
    assert r.metrics.distance == pytest.approx(w.metrics.distance, abs=1e-6)
