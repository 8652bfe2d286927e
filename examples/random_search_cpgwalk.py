"""Improve a linear policy on ``cpgwalk/CPGWalk-v0`` with augmented random search, and plot its reward curve against
the open-loop ``walk`` preset's (a zero action walks the preset).

Augmented random search (Mania, Guy & Recht, 2018, "Simple random search provides a competitive approach to
reinforcement learning", ARS V1-t): the policy is a = clip(M s, -1, 1) on the observation s scaled by fixed
per-component scales; each iteration draws ``directions`` Gaussian perturbations delta, scores M + nu delta and
M - nu delta on the same episodes (common seeds), keeps the ``top`` best directions and steps M along their reward
differences, scaled by the spread of the rewards used. All 2 x ``directions`` x ``episodes`` rollouts of an
iteration run in one vector environment (Rust threads).

Not part of CI (minutes of simulation). Run from a checkout with the gym extra installed::

    python examples/random_search_cpgwalk.py --iterations 30 --out es_run

and look at ``es_run/reward_curve.png`` and ``es_run/history.csv``. ``--evaluate es_run/policy.npy`` scores a
saved policy and the zero action (the preset) on the test seeds, episode by episode.
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

import cpgwalk.envs
from cpgwalk import provenance

gym.register_envs(cpgwalk.envs)  # importing cpgwalk.envs registers cpgwalk/CPGWalk-v0

ENV_ID = "cpgwalk/CPGWalk-v0"


def observation_scale(env_kwargs: dict[str, object]) -> np.ndarray:
    """Per-component scales that bring the observation to order 1: angles 1 rad, speeds 10 rad/s, the quaternion 1,
    gyro 5 rad/s, forces a quarter of the body weight, oscillator states 1."""
    mg = cpgwalk.Model().total_mass * 9.81
    return np.concatenate(
        [np.full(12, 1.0), np.full(12, 10.0), np.ones(4), np.full(3, 5.0), np.full(8, mg / 4), np.ones(12)]
    )


def evaluate(policies: np.ndarray, seeds: list[int], scale: np.ndarray, env_kwargs: dict[str, object]) -> np.ndarray:
    """Episode returns of every policy (P, 8, 51) on every seed: one vector env of P x len(seeds) worlds."""
    p, e = len(policies), len(seeds)
    venv = gym.make_vec(ENV_ID, num_envs=p * e, **env_kwargs)
    obs, _ = venv.reset(seed=[s for _ in range(p) for s in seeds])
    m = np.repeat(policies, e, axis=0)  # world w runs policy w // e
    returns = np.zeros(p * e)
    alive = np.ones(p * e, dtype=bool)
    while alive.any():
        actions = np.clip(np.einsum("wij,wj->wi", m, obs / scale), -1.0, 1.0).astype(np.float32)
        obs, rewards, terminated, truncated, _ = venv.step(actions)
        returns += np.where(alive, rewards, 0.0)
        alive &= ~(terminated | truncated)  # each world's first episode only (autoreset afterwards)
    venv.close()
    return returns.reshape(p, e).mean(axis=1)


def report(policy: np.ndarray, seeds: list[int], scale: np.ndarray, env_kwargs: dict[str, object]) -> None:
    """Prints return, distance, steps, end, lateral error and the mean parameters set, for the zero action and
    ``policy``, on each of ``seeds``."""
    for name, m in (("zero action (preset)", np.zeros_like(policy)), ("policy", policy)):
        for seed in seeds:
            env = gym.make(ENV_ID, **env_kwargs).unwrapped
            obs, _ = env.reset(seed=seed)
            total, params, done = 0.0, [], False
            while not done:
                obs, reward, terminated, truncated, _ = env.step(
                    np.clip(m @ (obs / scale), -1.0, 1.0).astype(np.float32)
                )
                total += reward
                params.append([getattr(env.current_params, k) for k in cpgwalk.envs.CPG_ACTION_NAMES])
                done = terminated or truncated
            r = env.rollout()
            mean = dict(zip(cpgwalk.envs.CPG_ACTION_NAMES, np.mean(params, axis=0).round(3).tolist(), strict=True))
            print(
                f"{name}, seed {seed}: return {total:.2f}, distance {r.metrics.distance:.3f} m, "
                f"{r.metrics.steps:.0f} steps, {r.end_reason}, |Perr| {100 * np.abs(r.perr).mean():.2f} cm; {mean}"
            )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--iterations", type=int, default=30)
    ap.add_argument("--directions", type=int, default=4, help="perturbation directions per iteration")
    ap.add_argument("--top", type=int, default=2, help="best directions used in the update")
    ap.add_argument("--episodes", type=int, default=2, help="episodes (seeds) per policy evaluation")
    ap.add_argument("--step-size", type=float, default=0.02)
    ap.add_argument("--noise", type=float, default=0.03, help="exploration noise nu")
    ap.add_argument("--max-time", type=float, default=5.0, help="episode length, s")
    ap.add_argument("--perturbations", default="trials", help="EpisodeOptions perturbation set")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=Path("es_run"))
    ap.add_argument("--evaluate", type=Path, default=None, metavar="POLICY.npy", help="score a saved policy, then stop")
    args = ap.parse_args()

    env_kwargs: dict[str, object] = {"max_time": args.max_time, "perturbations": args.perturbations}
    rng = np.random.default_rng(args.seed)
    scale = observation_scale(env_kwargs)
    test_seeds = [10_000 + k for k in range(4)]
    if args.evaluate is not None:
        report(np.load(args.evaluate), test_seeds, scale, env_kwargs)
        return
    m = np.zeros((8, 51))
    args.out.mkdir(parents=True, exist_ok=True)
    started = time.time()
    rows = []
    baseline = float(evaluate(np.zeros((1, 8, 51)), test_seeds, scale, env_kwargs)[0])
    print(f"open-loop walk preset (zero action): return {baseline:.2f} on test seeds {test_seeds}")
    t0 = time.perf_counter()
    for it in range(args.iterations):
        seeds = [int(s) for s in rng.integers(0, 2**31, args.episodes)]
        deltas = rng.standard_normal((args.directions, 8, 51))
        candidates = np.concatenate([m + args.noise * deltas, m - args.noise * deltas])
        r = evaluate(candidates, seeds, scale, env_kwargs)
        plus, minus = r[: args.directions], r[args.directions :]
        best = np.argsort(-np.maximum(plus, minus))[: args.top]
        sigma = np.concatenate([plus[best], minus[best]]).std() or 1.0
        m = m + args.step_size / (args.top * sigma) * np.einsum("k,kij->ij", plus[best] - minus[best], deltas[best])
        test = float(evaluate(m[None], test_seeds, scale, env_kwargs)[0])
        rows.append({"iteration": it + 1, "train_mean": float(r.mean()), "test_return": test, "baseline": baseline})
        print(
            f"iteration {it + 1:3d}: train mean {r.mean():7.2f}, policy on test seeds {test:7.2f} "
            f"(preset {baseline:.2f}); {time.perf_counter() - t0:.0f} s"
        )

    with open(args.out / "history.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    np.save(args.out / "policy.npy", m)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5))
    its = [r["iteration"] for r in rows]
    ax.plot(its, [r["test_return"] for r in rows], "o-", label="linear policy (test seeds)")
    ax.plot(its, [r["train_mean"] for r in rows], ".", alpha=0.5, label="perturbed policies (training seeds)")
    ax.axhline(baseline, color="k", ls="--", label="open-loop walk preset")
    ax.set_xlabel("iteration")
    ax.set_ylabel(f"episode return ({args.max_time:g} s)")
    ax.set_title(f"ARS on {ENV_ID}, {args.perturbations} perturbations")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out / "reward_curve.png", dpi=120)
    provenance.set_command(sys.argv[1:], program=("python", "examples/random_search_cpgwalk.py"))
    provenance.write(args.out, {k: str(v) for k, v in vars(args).items()}, started=started)
    print(f"wrote {args.out / 'reward_curve.png'}, {args.out / 'history.csv'}, {args.out / 'policy.npy'}")


if __name__ == "__main__":
    main()
