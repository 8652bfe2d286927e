"""The ``engines`` benchmark (``cpgwalk bench engines``): cpgwalk's rapier simulation against MuJoCo on the same
robot, side by side.

1. Same robot: total mass in both engines (equal within 1e-6 kg); standing ``--stand-time`` s on the nominal
   posture, the eight sole forces of the last control period sum to m g in both (within 0.5 %), per-sensor
   loads compared.
2. One target trajectory: the servo targets of ``cpgwalk.walk(WalkParams.preset(PRESET), seed=SEED)`` (closed
   loop in cpgwalk at its default physics), one row per 8 ms control tick.
3. For each physics setting (``--dt`` list, and ``--physics`` profiles if cpgwalk has them) the same targets
   are replayed open loop in both engines, ``--repeats`` times, interleaved (cpgwalk, MuJoCo, cpgwalk, ...):
   cpgwalk through ``Simulation.replay`` (one Rust call, GIL released), MuJoCo as ``d.ctrl[:] = row;
   mj_step(m, d, nstep=8 ms / dt)`` per tick. Reported per engine: physics steps/s (median, min-max),
   real-time factor, the per-pair ratio cpgwalk / MuJoCo (median, min-max), and what the replay did, judged
   by cpgwalk's episode rules (an ``EpisodeJudge`` fed the per-tick mean sole forces): steps, whether and when
   it fell (torso below 0.6 of its start height or tilted more than 0.8 rad), distance walked along x by the
   torso.

Fairness: one thread each (rapier is built without its parallel feature; ``mj_step`` is single-threaded);
model building, resets and result conversion are outside the timed region; both timed regions record the
state per tick (cpgwalk's observations; MuJoCo's qpos). cpgwalk runs its default solver settings at the
given dt; MuJoCo runs its defaults (Euler integrator, Newton solver, pyramidal cone, default solref/solimp).
MuJoCo's sole forces are the mean over the tick's physics steps of each sensor geom's contact normal forces
(``mj_contactForce``), as cpgwalk's are the mean of impulse / dt: they come from an untimed second MuJoCo
pass that steps one physics step at a time, checked to end in the bit-identical state of the timed pass.
"""

from __future__ import annotations

import datetime
import gc
import os
import platform
import shutil
import subprocess
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from ..exceptions import InvalidParameterError
from ..mujoco.model import MujocoRobot, build, import_mujoco
from ..sim import END_FALL, EpisodeOptions, Model, Simulation, _params, physics_profile, walk

#: Default physics time steps, s.
DEFAULT_DTS: tuple[float, ...] = (0.001, 0.002, 0.004)
#: Control period of the replay, s (the rollout's tick).
CONTROL_PERIOD = _core.CONTROL_PERIOD
#: Tolerances of the same-robot check.
MASS_TOL_KG = 1e-6
SOLE_SUM_TOL = 0.005
#: The core's largest step target (``hsr_sim::episode::MAX_STEPS``): a replay has none.
NO_STEP_TARGET = 100_000

ENGINES = ("cpgwalk", "mujoco")


@dataclass(frozen=True)
class Setting:
    """One physics setting: a label, cpgwalk's ``Simulation`` keyword options."""

    label: str
    options: dict[str, Any]
    #: The profile's settings, for a ``--physics`` setting (``PHYSICS_PROFILES[name]``).
    profile: Any = None


# --- what a replay did ---


def outcome(
    time_s: ArrayLike,
    sole_forces: ArrayLike,
    torso_pose: ArrayLike,
    start_pose: ArrayLike,
    model: Model | None = None,
) -> dict[str, Any]:
    """What a replay did, judged by cpgwalk's episode rules (``EpisodeOptions`` defaults, no step target, no
    time limit within the replay): an :class:`~cpgwalk.sim.EpisodeJudge` of ``model`` reads each tick's (2, 4)
    mean sole forces as an ideal sensor's reading. Returns the steps until the end, whether and when it fell,
    the largest tilt from the vertical until then, and the distance along x and the height at the end of the
    replay.

    Args:
        time_s: (T,) tick end times, s.
        sole_forces: (T, 2, 4) N.
        torso_pose: (T, 7) ``[x, y, z, qx, qy, qz, qw]``.
        start_pose: (7,) the torso at t = 0.
        model: The robot (its weight is the unit of the touchdown thresholds); default the built-in one.
    """
    t = np.asarray(time_s, dtype=np.float64)
    f = np.asarray(sole_forces, dtype=np.float64).reshape(-1, 2, 4)
    pose = np.asarray(torso_pose, dtype=np.float64).reshape(-1, 7)
    p0 = np.asarray(start_pose, dtype=np.float64)
    # One physics step per tick and the ideal sensor: the judge reads each row as it is.
    options = EpisodeOptions(
        dt=CONTROL_PERIOD,
        control_period=CONTROL_PERIOD,
        fsr_time_constant=0.0,
        fsr_saturation=0.0,
        steps=NO_STEP_TARGET,
        max_time=(t.shape[0] + 1) * CONTROL_PERIOD,
    )
    judge = _core.EpisodeJudge("walk", options, model, 0, start_pose=p0)
    max_tilt, fall_time = 0.0, None
    for k in range(t.shape[0]):
        judge.observe(float(t[k]), pose[k], f[k][None])
        max_tilt = max(max_tilt, judge.tilt)
        if judge.end_reason is not None:
            fall_time = float(t[k]) if judge.end_reason == END_FALL else None
            break
    return {
        "ticks": int(t.shape[0]),
        "steps": judge.steps,
        "distance_x": float(pose[-1, 0] - p0[0]) if len(pose) else 0.0,
        "fell": judge.end_reason == END_FALL,
        "fall_time": fall_time,
        "end_height": float(pose[-1, 2]) if len(pose) else float(p0[2]),
        "max_tilt": max_tilt,
    }


# --- the engines ---


def _simulation(model: Model | None, options: dict[str, Any]) -> Simulation:
    """A cpgwalk simulation with the given keyword options (``None`` values left out)."""
    return Simulation(model, **{k: v for k, v in options.items() if v is not None})


def _timed(fn: Any) -> tuple[Any, float, float]:
    """Runs ``fn()`` with the garbage collector off: its result, wall and process CPU time, s."""
    gc.collect()
    gc.disable()
    try:
        c0, t0 = time.process_time(), time.perf_counter()
        out = fn()
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    finally:
        gc.enable()
    return out, wall, cpu


def run_cpgwalk(model: Model | None, options: dict[str, Any], targets: NDArray[np.float64]) -> dict[str, Any]:
    """One timed replay in cpgwalk (construction untimed)."""
    sim = _simulation(model, options)
    out, wall, cpu = _timed(lambda: sim.replay(targets))
    substeps = round(sim.control_period / sim.dt)
    return {"out": out, "wall": wall, "cpu": cpu, "physics_steps": len(out.time) * substeps, "dt": sim.dt}


def run_mujoco(robot: MujocoRobot, targets: NDArray[np.float64], substeps: int) -> dict[str, Any]:
    """One timed replay in MuJoCo: per tick, set the targets and ``mj_step(m, d, nstep=substeps)``; the qpos
    after each tick is recorded (reset untimed)."""
    mj, m, d = robot.mujoco, robot.model, robot.data
    robot.reset()
    qpos = np.empty((targets.shape[0], m.nq))
    step = mj.mj_step

    def loop() -> None:
        for k in range(targets.shape[0]):
            d.ctrl[:] = targets[k]
            step(m, d, substeps)
            qpos[k] = d.qpos

    _, wall, cpu = _timed(loop)
    return {"qpos": qpos, "wall": wall, "cpu": cpu, "physics_steps": targets.shape[0] * substeps}


def record_mujoco(robot: MujocoRobot, targets: NDArray[np.float64], substeps: int) -> dict[str, Any]:
    """The untimed MuJoCo pass, one physics step at a time: per tick the mean sensor forces, torso pose, joint
    angles, and the final qpos (to compare with the timed pass)."""
    robot.reset()
    n = targets.shape[0]
    forces, poses, angles = np.empty((n, 2, 4)), np.empty((n, 7)), np.empty((n, 12))
    for k in range(n):
        forces[k] = robot.tick(targets[k], substeps)
        poses[k] = robot.torso_pose()
        angles[k] = robot.joint_angles()
    return {
        "time": (np.arange(n) + 1) * substeps * robot.dt,
        "sole_forces": forces,
        "torso_pose": poses,
        "joint_angles": angles,
        "final_qpos": np.array(robot.data.qpos),
    }


# --- 1. the same robot ---


def same_robot(
    model: Model | None, stand_time: float = 2.0, dt: float = 0.001, stand_height: float | None = None
) -> dict[str, Any]:
    """Total mass and ``stand_time`` s of standing on the nominal posture (at ``stand_height`` m; ``None``: the
    core's default) in both engines."""
    sim = _simulation(model, {"dt": dt, "stand_height": stand_height})
    robot = build(model, dt=dt, stand_height=stand_height)
    substeps = round(sim.control_period / dt)
    ticks = max(1, round(stand_time / sim.control_period))
    posture = sim.stand_posture()
    g = 9.81
    out = sim.replay(np.tile(posture, (ticks, 1)))
    f_cpg = out.sole_forces[-1]
    f_mj = np.zeros((2, 4))
    for _ in range(ticks):
        f_mj = robot.tick(posture, substeps)
    m_cpg, m_mj = sim.total_mass, robot.total_mass
    sums = {"cpgwalk": float(f_cpg.sum()), "mujoco": float(f_mj.sum())}
    weight = {"cpgwalk": m_cpg * g, "mujoco": m_mj * g}
    rel = {e: sums[e] / weight[e] - 1.0 for e in ENGINES}
    ok_mass = abs(m_cpg - m_mj) <= MASS_TOL_KG
    ok_sums = all(abs(r) <= SOLE_SUM_TOL for r in rel.values())
    return {
        "dt": dt,
        "stand_height_m": stand_height,
        "stand_time": ticks * sim.control_period,
        "mass": {"cpgwalk": m_cpg, "mujoco": m_mj, "diff": m_cpg - m_mj},
        "weight": weight,
        "sole_sum": sums,
        "sole_sum_rel_error": rel,
        "sensors": {"cpgwalk": f_cpg.tolist(), "mujoco": f_mj.tolist()},
        "sensor_max_abs_diff": float(np.abs(f_cpg - f_mj).max()),
        "unsensed_mujoco": _unsensed_mujoco(robot),
        "same_mass": ok_mass,
        "sole_sums_ok": ok_sums,
        "ok": ok_mass and ok_sums,
    }


def _unsensed_mujoco(robot: MujocoRobot) -> float:
    """Ground normal force through anything but the sensors in MuJoCo's last step, N (0 standing)."""
    mj, m, d = robot.mujoco, robot.model, robot.data
    ground = mj.mj_name2id(m, mj.mjtObj.mjOBJ_GEOM, "ground")
    sensors = set(robot.sensor_geoms.ravel().tolist())
    f6 = np.zeros(6)
    total = 0.0
    for i in range(d.ncon):
        c = d.contact[i]
        pair = {int(c.geom1), int(c.geom2)}
        if ground in pair and not pair & sensors:
            mj.mj_contactForce(m, d, i, f6)
            total += f6[0]
    return total


# --- 3. the comparison ---


def _summary(values: Sequence[float]) -> dict[str, float]:
    v = np.asarray(values, dtype=np.float64)
    return {"median": float(np.median(v)), "min": float(v.min()), "max": float(v.max())}


def compare(
    model: Model | None,
    targets: NDArray[np.float64],
    setting: Setting,
    repeats: int,
    start_pose: NDArray[np.float64],
) -> dict[str, Any]:
    """Replays ``targets`` in both engines ``repeats`` times, interleaved; rates, ratio and outcomes."""
    probe = _simulation(model, setting.options)
    dt, cp = probe.dt, probe.control_period
    substeps = round(cp / dt)
    robot = build(model, dt=dt, stand_height=setting.options.get("stand_height"))
    recorded = record_mujoco(robot, targets, substeps)
    runs: dict[str, list[dict[str, Any]]] = {e: [] for e in ENGINES}
    for _ in range(repeats):
        runs["cpgwalk"].append(run_cpgwalk(model, setting.options, targets))
        runs["mujoco"].append(run_mujoco(robot, targets, substeps))
    res: dict[str, Any] = {
        "label": setting.label,
        "options": setting.options,
        "profile": setting.profile,
        "dt": dt,
        "substeps": substeps,
    }
    for e in ENGINES:
        r = runs[e]
        rates = [x["physics_steps"] / x["wall"] for x in r]
        sim_time = [x["physics_steps"] * dt for x in r]
        res[e] = {
            "physics_steps": r[0]["physics_steps"],
            "steps_per_s": _summary(rates),
            "real_time_factor": _summary([s / x["wall"] for s, x in zip(sim_time, r, strict=True)]),
            "us_per_step": _summary([1e6 * x["wall"] / x["physics_steps"] for x in r]),
            "cpu_over_wall": _summary([x["cpu"] / x["wall"] for x in r]),
            "samples_steps_per_s": rates,
        }
    ratios = [
        (c["physics_steps"] / c["wall"]) / (m["physics_steps"] / m["wall"])
        for c, m in zip(runs["cpgwalk"], runs["mujoco"], strict=True)
    ]
    res["ratio_cpgwalk_over_mujoco"] = _summary(ratios) | {"samples": ratios}
    # What the replays did, and that every repeat did the same.
    c0 = runs["cpgwalk"][0]["out"]
    res["cpgwalk"]["end_reason"] = str(c0.end_reason)
    res["cpgwalk"]["message"] = str(c0.message)
    res["cpgwalk"]["outcome"] = outcome(c0.time, c0.sole_forces, c0.torso_pose, start_pose, model)
    res["cpgwalk"]["repeats_identical"] = all(
        np.array_equal(x["out"].torso_pose, c0.torso_pose) for x in runs["cpgwalk"]
    )
    res["mujoco"]["outcome"] = outcome(
        recorded["time"], recorded["sole_forces"], recorded["torso_pose"], start_pose, model
    )
    q0 = runs["mujoco"][0]["qpos"]
    res["mujoco"]["repeats_identical"] = all(np.array_equal(x["qpos"], q0) for x in runs["mujoco"])
    res["mujoco"]["force_pass_matches_timed_pass"] = bool(np.array_equal(recorded["final_qpos"], q0[-1]))
    res["mujoco"]["finite"] = bool(np.isfinite(q0).all())
    res["peak_sensor_force"] = {
        "cpgwalk": float(np.max(c0.sole_forces)) if len(c0.time) else 0.0,
        "mujoco": float(np.max(recorded["sole_forces"])) if len(recorded["time"]) else 0.0,
    }
    res["peak_foot_force"] = {
        "cpgwalk": float(np.max(c0.sole_forces.sum(axis=2))) if len(c0.time) else 0.0,
        "mujoco": float(np.max(recorded["sole_forces"].sum(axis=2))) if len(recorded["time"]) else 0.0,
    }
    return res


# --- the report ---


def _settings(dts: Sequence[float] | None, physics: Sequence[str] | None) -> list[Setting]:
    settings = [Setting(f"dt {dt * 1e3:g} ms", {"dt": float(dt)}) for dt in (dts or [])]
    for name in physics or []:
        settings.append(Setting(f"physics {name}", {"physics": name}, physics_profile(name)))
    if not settings:
        settings = [Setting(f"dt {dt * 1e3:g} ms", {"dt": dt}) for dt in DEFAULT_DTS]
    return settings


def _load() -> dict[str, Any]:
    uptime = ""
    if shutil.which("uptime"):
        try:
            uptime = subprocess.run(["uptime"], capture_output=True, text=True, timeout=5).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            uptime = ""
    la = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
    return {
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC"),
        "uptime": uptime,
        "load_average": list(la),
    }


def measure(
    *,
    preset: str = "walk",
    seed: int = 0,
    model: str | os.PathLike[str] | None = None,
    dts: Sequence[float] | None = None,
    physics: Sequence[str] | None = None,
    repeats: int = 5,
    ticks: int | None = None,
    stand_time: float = 2.0,
) -> dict[str, Any]:
    """The whole comparison (see the module doc); :func:`format_report` shows it.

    Args:
        preset: Walking preset whose episode makes the targets.
        seed: Seed of that episode.
        model: URDF path (``None``: the built-in robot).
        dts: Physics time steps to compare, s; with neither ``dts`` nor ``physics``: :data:`DEFAULT_DTS`.
        physics: cpgwalk physics profiles to compare as well (MuJoCo runs at their dt).
        repeats: Timed replays per engine and setting.
        ticks: Replay only the first ``ticks`` control ticks (``None``: the whole episode).
        stand_time: Standing time of the same-robot check, s.

    Raises:
        InvalidParameterError: ``repeats`` or ``ticks`` < 1, ``stand_time`` <= 0, an unknown profile.
        MujocoMissingError: MuJoCo is not installed.
    """
    for name, v in (("repeats", repeats), ("ticks", ticks)):
        if v is not None and v < 1:
            raise InvalidParameterError(f"invalid parameter `{name}` = {v}: must be >= 1")
    if not stand_time > 0:
        raise InvalidParameterError(f"invalid parameter `stand_time` = {stand_time}: must be > 0")
    settings = _settings(dts, physics)
    mj = import_mujoco()
    robot_model = None if model is None else Model(model)
    before = _load()
    params = _params(preset, "preset")
    # An episode starts standing at its gait's Zc: both engines start there.
    start = {"stand_height": params.zc_m}
    check = same_robot(robot_model, stand_time=stand_time, stand_height=params.zc_m)
    # With --ticks, the episode itself only needs to run that long (it is deterministic: same first rows).
    max_time = 20.0 if ticks is None else min(20.0, (ticks + 0.5) * CONTROL_PERIOD)
    r = walk(params, seed=seed, model=robot_model, max_time=max_time)
    targets = np.ascontiguousarray(r.joint_targets, dtype=np.float64)
    if ticks is not None:
        targets = targets[:ticks]
    start_pose = np.asarray(_simulation(robot_model, start).observe().torso_pose)
    # The replay at the episode's own physics must reproduce the closed-loop episode.
    rep = _simulation(robot_model, start).replay(targets)
    n = len(rep.time)
    reproduces = bool(np.array_equal(rep.torso_pose, r.torso_pose[:n]))
    trajectory = {
        "preset": preset,
        "seed": seed,
        "ticks": int(targets.shape[0]),
        "control_period": CONTROL_PERIOD,
        "duration": float(targets.shape[0] * CONTROL_PERIOD),
        "closed_loop": {
            "end_reason": r.end_reason,
            "steps": int(r.metrics["steps"]),
            "distance": float(r.metrics["distance"]),
        },
        "replay_reproduces_closed_loop": reproduces,
    }
    settings = [Setting(s.label, s.options | start, s.profile) for s in settings]
    results = [compare(robot_model, targets, s, repeats, start_pose) for s in settings]
    after = _load()
    return {
        "check": check,
        "trajectory": trajectory,
        "results": results,
        "repeats": repeats,
        "environment": {
            "cpgwalk": _core.__version__,
            "mujoco": mj.__version__,
            "python": platform.python_version(),
            "machine": platform.machine(),
            "cpus": os.cpu_count(),
            "model": "builtin:hsr9" if robot_model is None else robot_model.source,
            "before": before,
            "after": after,
        },
        "fairness": FAIRNESS,
    }


FAIRNESS = (
    "one thread per engine; timed: the replay only (cpgwalk: Simulation.replay, one Rust call with the GIL "
    "released, recording observations; MuJoCo: per tick d.ctrl[:] = row, mj_step(m, d, nstep), qpos copied); "
    "cpgwalk: its default solver settings at the given dt (a --physics profile: the profile's settings; MuJoCo "
    "then runs the same model at the profile's dt); MuJoCo: its defaults (Euler integrator with implicit "
    "joint damping, Newton solver, pyramidal cone, default solref/solimp); sole forces in both: per-sensor mean "
    "normal force over the 8 ms control period (MuJoCo's from an untimed pass that steps one physics step at a "
    "time, checked to end bit-identical to the timed pass)"
)


def _fmt_rate(s: dict[str, float]) -> str:
    return f"{s['median']:>9,.0f} [{s['min']:,.0f}-{s['max']:,.0f}]"


def format_report(res: dict[str, Any]) -> str:
    """The readable report."""
    c = res["check"]
    lines = []
    env = res["environment"]
    lines.append(
        f"bench engines: cpgwalk {env['cpgwalk']} (rapier3d-f64) vs MuJoCo {env['mujoco']}, "
        f"model {env['model']}, {env['cpus']} CPUs, Python {env['python']}"
    )
    verdict = "SAME ROBOT" if c["ok"] else "NOT THE SAME ROBOT"
    lines.append(f"1. {verdict}:")
    m = c["mass"]
    lines.append(
        f"   total mass: cpgwalk {m['cpgwalk']:.9f} kg, MuJoCo {m['mujoco']:.9f} kg "
        f"(diff {m['diff']:.1e} kg, tolerance {MASS_TOL_KG:g}: {'ok' if c['same_mass'] else 'FAIL'})"
    )
    s, rel = c["sole_sum"], c["sole_sum_rel_error"]
    zc = "default" if c["stand_height_m"] is None else f"{c['stand_height_m']:g} m"
    lines.append(
        f"   standing {c['stand_time']:g} s (Zc {zc}) at dt {c['dt'] * 1e3:g} ms, "
        "sum of the 8 sole forces / m g - 1: "
        f"cpgwalk {rel['cpgwalk']:+.2e} ({s['cpgwalk']:.4f} N), MuJoCo {rel['mujoco']:+.2e} ({s['mujoco']:.4f} N) "
        f"(tolerance {SOLE_SUM_TOL:.1%}: {'ok' if c['sole_sums_ok'] else 'FAIL'})"
    )
    names = ["FL", "FR", "BL", "BR"]
    for foot, label in enumerate(("left ", "right")):
        a, b = c["sensors"]["cpgwalk"][foot], c["sensors"]["mujoco"][foot]
        cells = "  ".join(f"{n} {x:6.3f}/{y:6.3f}" for n, x, y in zip(names, a, b, strict=True))
        lines.append(f"   per sensor, {label} foot, cpgwalk/MuJoCo N: {cells}")
    lines.append(f"   largest per-sensor difference {c['sensor_max_abs_diff']:.3f} N")
    t = res["trajectory"]
    cl = t["closed_loop"]
    lines.append(
        f"2. targets: walk preset {t['preset']!r}, seed {t['seed']}: {t['ticks']} ticks x {t['control_period'] * 1e3:g}"
        f" ms = {t['duration']:.3f} s (closed loop in cpgwalk: {cl['steps']} steps, {cl['distance']:.3f} m, "
        f"{cl['end_reason']}; open-loop replay at its physics reproduces it bit for bit: "
        f"{'yes' if t['replay_reproduces_closed_loop'] else 'NO'})"
    )
    lines.append(
        f"3. replay, {res['repeats']} repeats interleaved; physics steps/s median [min-max], "
        "real-time factor (median), us/step (median),\n   process CPU time / wall time (about 1: one busy thread, "
        "not descheduled):"
    )
    header = (
        f"   {'setting':<18} {'engine':<8} {'steps/s median [min-max]':>28} {'RTF':>7} {'us/step':>8} "
        f"{'cpu/wall':>8} {'steps':>5} {'x dist':>8} {'fell':>12}"
    )
    lines.append(header)
    lines.append("   " + "-" * (len(header) - 3))
    for r in res["results"]:
        for e, label in (("cpgwalk", "cpgwalk"), ("mujoco", "MuJoCo")):
            x = r[e]
            o = x["outcome"]
            fell = f"yes at {o['fall_time']:.2f} s" if o["fell"] else "no"
            setting = r["label"] if e == "cpgwalk" else ""
            lines.append(
                f"   {setting:<18} {label:<8} {_fmt_rate(x['steps_per_s']):>28} "
                f"{x['real_time_factor']['median']:>6.1f}x {x['us_per_step']['median']:>8.1f} "
                f"{x['cpu_over_wall']['median']:>8.2f} {o['steps']:>5} {o['distance_x']:>7.3f}m {fell:>12}"
            )
        q = r["ratio_cpgwalk_over_mujoco"]
        notes = []
        if r["cpgwalk"]["end_reason"] != "completed":
            notes.append(f"cpgwalk stopped: {r['cpgwalk']['message']}")
        if not r["mujoco"]["finite"]:
            notes.append("MuJoCo state not finite")
        if not (r["cpgwalk"]["repeats_identical"] and r["mujoco"]["repeats_identical"]):
            notes.append("repeats differ")
        if not r["mujoco"]["force_pass_matches_timed_pass"]:
            notes.append("MuJoCo force pass differs from timed pass")
        pk, pf = r["peak_sensor_force"], r["peak_foot_force"]
        lines.append(
            f"   {'':<18} {'ratio':<8} cpgwalk/MuJoCo {q['median']:.3f} [{q['min']:.3f}-{q['max']:.3f}]; "
            f"peak sensor {pk['cpgwalk']:.1f}/{pk['mujoco']:.1f} N, peak foot {pf['cpgwalk']:.1f}/{pf['mujoco']:.1f} N"
            + ("; " + "; ".join(notes) if notes else "")
        )
        if isinstance(r.get("profile"), dict):
            items = ", ".join(f"{k} {v}" for k, v in r["profile"].items())
            lines.append(f"   {'':<18} {'profile':<8} {items}")
    lines.append(f"fair play: {res['fairness']}")
    for when in ("before", "after"):
        b = env[when]
        la = ", ".join(f"{x:.2f}" for x in b["load_average"])
        lines.append(f"{when}: {b['date']}; load average {la}; uptime: {b['uptime']}")
    return "\n".join(lines)
