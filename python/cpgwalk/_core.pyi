"""Type stubs of the compiled extension ``cpgwalk._core`` (built from ``crates/py_cpg``).

Units: SI (m, s, rad, N) unless a docstring says otherwise. Bad input raises ``ValueError`` naming the
argument; wrong types raise ``TypeError``.
"""

__version__: str

# --- oscillator ---
import typing

def paper_weights(variant: str | None = None) -> NDArray[np.float64]:
    """The paper's 6x6 weight matrix (section 2.2), ``W[i, j]`` = weight of neuron j's output on neuron i.

    Args:
        variant: ``"printed"`` (default: as printed) or ``"w15"`` (w1,5 in place of w1,4).

    Raises:
        ValueError: unknown variant. TypeError: not a str.
    """

def matsuoka_defaults() -> dict[str, float]:
    """Defaults and constants: a_tau, tau (s), tau_prime (s), beta, u0, tau_per_a_tau, tau_prime_per_a_tau."""

def default_initial_state(n: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The deterministic initial state (u, v) of an n-neuron network: u = 0.1 on even (0-based) neurons.

    Raises:
        ValueError: n < 1.
    """

@typing.final
class MatsuokaNetwork:
    """A network of N Matsuoka neurons (eqs. 1-3) with state (u, v); the public wrapper is
    ``cpgwalk.MatsuokaNetwork``.

    Args:
        weights: (N, N) array (``W[i, j]`` = weight of neuron j on neuron i), ``"printed"``, ``"w15"``, or
            None (printed).
        tau: time constant of u, s (> 0). tau_prime: time constant of v, s (> 0).
        beta: self-inhibition weight (>= 0). u0: tonic input (finite).
        u, v: initial state (N,) each; default: u = 0.1 on even (0-based) neurons, v = 0.
        integrator: ``"rk4"`` (default) or ``"euler"``.

    Raises:
        ValueError: invalid values or shapes, naming the argument. TypeError: wrong types.
    """

    def __new__(
        cls,
        weights: ArrayLike | str | None = None,
        *,
        tau: float = ...,
        tau_prime: float = ...,
        beta: float = ...,
        u0: float = ...,
        u: ArrayLike | None = None,
        v: ArrayLike | None = None,
        integrator: str | None = None,
    ) -> MatsuokaNetwork: ...
    @staticmethod
    def from_a_tau(
        a_tau: float,
        weights: ArrayLike | str | None = None,
        *,
        beta: float = ...,
        u0: float = ...,
        u: ArrayLike | None = None,
        v: ArrayLike | None = None,
        integrator: str | None = None,
    ) -> MatsuokaNetwork:
        """tau = 0.105 a_tau s, tau' = 0.132 a_tau s (a_tau > 0)."""

    def step(self, dt: float, feed: ArrayLike | None = None) -> NDArray[np.float64]:
        """One step of dt s (> 0) with feed (N,) held over it; returns the outputs (N,)."""

    def run(self, n_steps: int, dt: float, feed: ArrayLike | None = None) -> NDArray[np.float64]:
        """n_steps steps of dt s (GIL released); feed None, (N,) or (n_steps, N). Returns (n_steps, N) outputs."""

    def set_state(self, u: ArrayLike, v: ArrayLike) -> None:
        """Replace the state, (N,) each, finite."""

    def reset(self) -> None:
        """Back to the default initial state."""

    def copy(self) -> MatsuokaNetwork:
        """An independent copy."""

    @property
    def u(self) -> NDArray[np.float64]:
        """Inner states (N,)."""

    @property
    def v(self) -> NDArray[np.float64]:
        """Self-inhibition states (N,)."""

    @property
    def outputs(self) -> NDArray[np.float64]:
        """Outputs max(0, u) (N,)."""

    @property
    def weights(self) -> NDArray[np.float64]:
        """(N, N) weights."""

    @property
    def n(self) -> int:
        """Number of neurons."""

    @property
    def tau(self) -> float:
        """Time constant of u, s."""

    @property
    def tau_prime(self) -> float:
        """Time constant of v, s."""

    @property
    def beta(self) -> float:
        """Self-inhibition weight."""

    @property
    def u0(self) -> float:
        """Tonic input."""

    @property
    def integrator(self) -> str:
        """``"rk4"`` or ``"euler"``."""

    def __len__(self) -> int: ...

# --- generator ---
def gait_presets() -> list[dict[str, Any]]:
    """The paper's parameter sets: name, description, ax, ay, az, zc (cm), a_tau, lateral."""

@typing.final
class PatternGenerator:
    """The 6-neuron network driving eqs. (4)-(8); the public wrapper is ``cpgwalk.PatternGenerator``.

    Args:
        ax, ay, az: amplitudes AX, AY, AZ, cm (finite). zc: Zc, cm (> 0). a_tau: A_tau (> 0).
        lateral: eq. (8) on (False: PCOHY = 0). weights: ``"printed"``, ``"w15"``, (6, 6) array or None.
        beta, u0, u, v, integrator: as for ``MatsuokaNetwork``.

    Raises:
        ValueError: invalid values or shapes, naming the argument. TypeError: wrong types.
    """

    def __new__(
        cls,
        ax: float,
        ay: float,
        az: float,
        zc: float,
        a_tau: float,
        *,
        lateral: bool = True,
        weights: ArrayLike | str | None = None,
        beta: float = ...,
        u0: float = ...,
        u: ArrayLike | None = None,
        v: ArrayLike | None = None,
        integrator: str | None = None,
    ) -> PatternGenerator: ...
    def run(self, duration: float, dt: float) -> dict[str, NDArray[np.float64]]:
        """floor(duration / dt) steps without feed (GIL released): time (T,) s, outputs (T, 6), plx, prx, plz,
        prz, pcohy (T,) m."""

    def step(self, dt: float, feed: ArrayLike | None = None) -> NDArray[np.float64]:
        """One step of dt s with feed (6,); returns (5,) PLX, PRX, PLZ, PRZ, PCOHY, m."""

    def set_state(self, u: ArrayLike, v: ArrayLike) -> None:
        """Replace the oscillator state, (6,) each."""

    @property
    def command(self) -> NDArray[np.float64]:
        """(5,) PLX, PRX, PLZ, PRZ, PCOHY of the current state, m."""

    @property
    def outputs(self) -> NDArray[np.float64]:
        """(6,) oscillator outputs."""

    @property
    def u(self) -> NDArray[np.float64]:
        """(6,) inner states."""

    @property
    def v(self) -> NDArray[np.float64]:
        """(6,) self-inhibition states."""

    @property
    def weights(self) -> NDArray[np.float64]:
        """(6, 6) weights."""

    @property
    def time(self) -> float:
        """Time since construction, s."""

    @property
    def ax(self) -> float:
        """AX, cm."""

    @property
    def ay(self) -> float:
        """AY, cm."""

    @property
    def az(self) -> float:
        """AZ, cm."""

    @property
    def zc(self) -> float:
        """Zc, cm."""

    @property
    def lateral(self) -> bool:
        """Whether eq. (8) is on."""

    @property
    def a_tau(self) -> float:
        """A_tau."""

    @property
    def tau(self) -> float:
        """tau, s."""

    @property
    def tau_prime(self) -> float:
        """tau', s."""

    @property
    def beta(self) -> float:
        """Self-inhibition weight."""

    @property
    def u0(self) -> float:
        """Tonic input."""

    @property
    def integrator(self) -> str:
        """``"rk4"`` or ``"euler"``."""

# --- feedback ---
def feedback(fsr_left: ArrayLike, fsr_right: ArrayLike, k1: float, k2: float, k3: float) -> NDArray[np.float64]:
    """Feed1..Feed6 (6,) of eqs. (9)-(14) from two (4,) sole readings (front_left, front_right, back_left,
    back_right) and the gains.

    Raises:
        ValueError: wrong shapes or non-finite values, naming the argument.
    """

def derived_forces(fsr_left: ArrayLike, fsr_right: ArrayLike) -> dict[str, float]:
    """FL, FR, FLf, FLb, FRf, FRb, FLl, FLr, FRl, FRr from two (4,) sole readings."""

# --- ik ---
from typing import Literal, Protocol, overload  # noqa: E402  (section imports; see the markers)

import numpy as np  # noqa: E402
from numpy.typing import ArrayLike, NDArray  # noqa: E402

class _LegGeometryLike(Protocol):
    """Any object with these float attributes (metres), e.g. ``cpgwalk.LegGeometry``."""

    @property
    def hip_offset_y(self) -> float: ...
    @property
    def thigh(self) -> float: ...
    @property
    def shank(self) -> float: ...
    @property
    def ankle_height(self) -> float: ...

LEG_JOINT_NAMES: tuple[str, ...]
"""hip_yaw, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll: the column order of every joint array."""

def leg_ik(
    ankle_pos: ArrayLike,
    side: str,
    foot_rotation: ArrayLike | None = None,
    geometry: _LegGeometryLike | None = None,
) -> NDArray[np.float64]:
    """Closed-form leg IK (knee-forward branch), one target or a batch (GIL released for batches).

    Args:
        ankle_pos: (3,) or (n, 3) ankle joint centre in the pelvis frame, m.
        side: "left"/"right"/"l"/"r" (any case).
        foot_rotation: (3, 3) or (n, 3, 3) foot orientation in the pelvis frame; None = level.
        geometry: leg lengths, m; None = the default (HSR-IX-like) leg.

    Returns:
        (6,) or (n, 6) joint angles, rad.

    Raises:
        UnreachableError: target out of reach (message names the side and the row).
        ValueError: wrong shape, NaN/inf, non-rotation matrix, unknown side, invalid geometry.
        TypeError: non-numeric input.
    """

@overload
def leg_fk(
    joints: ArrayLike,
    side: str,
    geometry: _LegGeometryLike | None = None,
    point: str | None = None,
    return_rotation: Literal[False] = False,
) -> NDArray[np.float64]: ...
@overload
def leg_fk(
    joints: ArrayLike,
    side: str,
    geometry: _LegGeometryLike | None,
    point: str | None,
    return_rotation: Literal[True],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Leg FK: ankle centre (or sole, ``point="sole"``) positions, m, and optionally foot rotations.

    Args:
        joints: (6,) or (n, 6) joint angles, rad.
        side: "left"/"right"/"l"/"r" (any case).
        geometry: leg lengths, m; None = the default leg.
        point: "ankle" (None) or "sole".
        return_rotation: also return (3, 3) or (n, 3, 3) foot orientations.

    Returns:
        (3,) or (n, 3) positions, m (and the rotations).

    Raises:
        ValueError: wrong shape, NaN/inf, unknown side or point, invalid geometry.
        TypeError: non-numeric input.
    """

@overload
def leg_fk(
    joints: ArrayLike,
    side: str,
    geometry: _LegGeometryLike | None = None,
    point: str | None = None,
    return_rotation: bool = False,
) -> NDArray[np.float64] | tuple[NDArray[np.float64], NDArray[np.float64]]: ...
def default_leg_geometry() -> dict[str, float]:
    """The default leg: hip_offset_y 0.035, thigh 0.110, shank 0.110, ankle_height 0.0305 (metres)."""

def validate_leg_geometry(geometry: _LegGeometryLike) -> None:
    """Raises ValueError naming the first invalid length (finite; thigh, shank > 0; others >= 0)."""

def leg_joint_limits() -> NDArray[np.float64]:
    """The OP3 joint limits, (6, 2) rad: lower and upper bound per joint in LEG_JOINT_NAMES order."""

# --- analysis ---
def period(x: ArrayLike, dt: float) -> float:
    """Period (s) of the 1-D signal x sampled every dt s (> 0), from its upward mean-crossings.

    Raises:
        ValueError: non-finite samples, fewer than 3 samples or fewer than two whole periods.
    """

def phase_lag(a: ArrayLike, b: ArrayLike, dt: float) -> float:
    """Lag (rad, in (-pi, pi]) of b behind a, from the fundamental over a's whole periods.

    Raises:
        ValueError: as ``period`` for a; b of another length, non-finite or without a's period.
    """

def upward_crossings(x: ArrayLike, dt: float) -> NDArray[np.float64]:
    """Times (s) of the upward mean-crossings of x (5% hysteresis)."""

# --- qea ---
from collections.abc import Callable  # noqa: E402
from typing import Any, final  # noqa: E402

# np, ArrayLike and NDArray come from the imports above (ik section).

@final
class Qea:
    """Han & Kim's Quantum-inspired Evolutionary Algorithm with an ask/tell interface (minimisation).

    Parameters are binary-encoded within ``bounds``: ``x = lo + (hi - lo) * k / (2**bits - 1)``. Every random
    draw is a pure function of (seed, generation, individual). NaN fitness is scored +inf and counted.

    Args:
        bounds: (D, 2) array-like of ``(lo, hi)``, finite, ``lo < hi``.
        bits: Bits per parameter, 1..52.
        population: Number of individuals P, >= 1.
        seed: Seed, 0 <= seed < 2**64.
        delta: Rotation angle, rad, in (0, pi/2]; ``None`` is the default 0.01 pi.
        local_group: Local-migration group size, >= 1.
        local_period: Local migration period in generations (>= 1), ``None`` disables it.
        global_period: Global migration period in generations (>= 1), ``None`` disables it.
        h_epsilon: H-epsilon gate epsilon in (0, 0.5), ``None`` for the plain rotation gate.
        gray: Read the bits as a reflected Gray code.

    Raises:
        ValueError: An invalid argument, named in the message.
    """

    def __new__(
        cls,
        bounds: ArrayLike,
        *,
        bits: int = 16,
        population: int = 10,
        seed: int = 0,
        delta: float | None = None,
        local_group: int = 2,
        local_period: int | None = 1,
        global_period: int | None = 100,
        h_epsilon: float | None = None,
        gray: bool = False,
    ) -> Qea: ...
    def ask(self) -> NDArray[np.float64]:
        """The population P(t) to evaluate, shape (P, D); pure (the same until ``tell``)."""

    def tell(self, fitness: ArrayLike) -> None:
        """Scores the population ``ask()`` returned, shape (P,), and advances one generation.

        Raises:
            ValueError: ``fitness`` does not have shape (P,).
        """

    def best(self) -> tuple[NDArray[np.float64], float] | None:
        """``(x, f)`` of the best solution so far, ``None`` before the first ``tell``."""

    def history(self) -> dict[str, NDArray[Any]]:
        """Per-generation arrays: generation, best, mean, worst, evaluations, wall_time_s (s)."""

    def run(
        self,
        f: Callable[[NDArray[np.float64]], float],
        *,
        generations: int | None = None,
        max_evaluations: int | None = None,
        target: float | None = None,
    ) -> str:
        """Runs generations calling ``f`` on each (D,) row (GIL held) until a criterion holds.

        ``generations`` counts from the start of the optimization (generation 0 included). Exceptions from
        ``f`` propagate; ``TypeError`` if it returns a non-number.

        Returns:
            "target", "generations" or "evaluations".

        Raises:
            ValueError: Neither ``generations`` nor ``max_evaluations`` given, or an invalid value.
        """

    @property
    def generation(self) -> int:
        """Generations told so far."""

    @property
    def evaluations(self) -> int:
        """Objective evaluations told so far."""

    @property
    def nan_evaluations(self) -> int:
        """Evaluations that were NaN (scored +inf)."""

    @property
    def population(self) -> int:
        """Population size P."""

    @property
    def dimension(self) -> int:
        """Number of parameters D."""

    @property
    def resolution(self) -> NDArray[np.float64]:
        """Resolution floor per parameter, (hi - lo) / (2**bits - 1)."""

    @property
    def bounds(self) -> NDArray[np.float64]:
        """Bounds, shape (D, 2)."""

    @property
    def theta(self) -> NDArray[np.float64]:
        """Q-bit angles, rad, shape (P, D * bits); P(bit = 1) = sin(theta)**2."""

    def state_json(self) -> str:
        """The complete state as JSON: a checkpoint that resumes the run exactly."""

    @staticmethod
    def from_state_json(state: str) -> Qea:
        """Restores an optimizer from ``state_json()`` output.

        Raises:
            ValueError: The state is malformed or inconsistent (the message names the field).
        """

# --- sim ---
@final
class Model:
    """A validated robot model (URDF + servo config).

    Args:
        urdf: URDF path; ``None`` is the built-in HSR-IX-like robot.
        servo: Servo config path or JSON string; ``None``: ``servo.json`` next to the URDF, else built-in.

    Raises:
        FileNotFoundError: The file does not exist.
        ModelError: Missing joint or sensor, invalid numbers, or a parse error.
    """

    def __new__(cls, urdf: str | None = None, servo: str | None = None) -> Model: ...
    @staticmethod
    def from_string(text: str, servo: str | None = None) -> Model:
        """A model from URDF text."""
    @property
    def name(self) -> str:
        """URDF robot name."""
    @property
    def source(self) -> str:
        """Path, ``builtin:hsr9`` or ``<string>``."""
    @property
    def total_mass(self) -> float:
        """Total mass, kg."""
    @property
    def joint_names(self) -> list[str]:
        """The 12 leg joints."""
    @property
    def sensor_names(self) -> list[list[str]]:
        """Sole sensor names, ``[foot][corner]``."""
    @property
    def link_names(self) -> list[str]:
        """Every URDF link."""
    @property
    def legs(self) -> dict[str, float]:
        """hip_offset_y, thigh, shank, ankle_height, m."""
    @property
    def joint_limits(self) -> NDArray[np.float64]:
        """(12, 2) joint limits, rad."""

def builtin_model_urdf(name: str) -> str:
    """The URDF text of a built-in model (``"hsr9"``); unknown names raise ValueError."""

def walk_preset(name: str) -> dict[str, Any]:
    """A walking preset's fields (AX, AY, AZ, Zc in cm).

    Raises:
        ValueError: Unknown name.
    """

def walk_preset_names() -> list[str]:
    """The walking preset names."""

def check_walk_params(params: dict[str, Any]) -> dict[str, Any]:
    """Validates walking parameters (cm for AX, AY, AZ, Zc); returns them.

    Raises:
        ValueError: A field out of range (named). TypeError: unknown field or wrong type.
    """

def commanded_gait(params: dict[str, Any], dt: float = 0.008) -> tuple[float, float, float]:
    """Open-loop period (s), stride (m) and speed 2 stride / period (m/s) of the pattern."""

def walk(params: dict[str, Any], options: dict[str, Any], seed: int = 0, model: Model | None = None) -> dict[str, Any]:
    """One walking episode (GIL released); a dict of the Rollout's arrays and ``metrics``.

    Raises:
        ValueError: A parameter or option out of range. TypeError: unknown option. ModelError: bad model.
    """

def walk_many(
    params: list[dict[str, Any]],
    options: dict[str, Any],
    seeds: list[int],
    threads: int = 0,
    model: Model | None = None,
) -> list[dict[str, Any]]:
    """Episodes in parallel (one world each; ``threads`` 0 = all cores), as :func:`walk` returns them."""

@final
class Simulation:
    """The robot on flat ground, stepped one control period at a time.

    Keyword options: dt (s), control_period (s), solver_iterations, friction, gravity (m/s^2), sensor_noise
    (N), friction_jitter, stand_height (cm), fixed_base, fixed_base_lift (m).

    Raises:
        ValueError: An option out of range (e.g. dt <= 0). TypeError: unknown option.
    """

    def __new__(cls, model: Model | None = None, **options: Any) -> Simulation: ...
    def reset(self, seed: int = 0) -> None:
        """Back to the standing posture at t = 0."""
    def step(self, joint_targets: ArrayLike) -> dict[str, Any]:
        """(12,) servo targets (rad) for one control period; returns the observation.

        Raises:
            ValueError: Wrong shape or non-finite targets. RuntimeError: non-finite physics state.
        """
    def replay(self, joint_targets: ArrayLike, max_speed: float = 100.0) -> dict[str, Any]:
        """(T, 12) servo targets (rad), one control period per row, GIL released; returns the rows simulated:
        ``time`` (T,), ``sole_forces`` (T, 2, 4), ``torso_pose`` (T, 7), ``joint_angles`` (T, 12), ``end_reason``
        (``"completed"`` or ``"numerical_failure"``) and ``message``.

        Raises:
            ValueError: Wrong shape or a non-finite target (named by row), ``max_speed`` <= 0.
        """
    def observe(self) -> dict[str, Any]:
        """The observation now."""
    def sole_forces(self) -> NDArray[np.float64]:
        """(2, 4) sole forces of the last control period, N."""
    def joint_angles(self) -> NDArray[np.float64]:
        """(12,) joint angles, rad."""
    def link_poses(self) -> NDArray[np.float64]:
        """(L, 7) link poses, world frame."""
    def ankle_positions(self) -> NDArray[np.float64]:
        """(2, 3) ankle centres in the pelvis frame, m."""
    def stand_posture(self) -> NDArray[np.float64]:
        """(12,) starting posture, rad."""
    def servo_torques(self) -> NDArray[np.float64]:
        """(12,) servo torques now, N m."""
    def apply_force(self, force: ArrayLike) -> None:
        """Pushes the torso with a (3,) world-frame force, N."""
    def clear_forces(self) -> None:
        """Removes the external force."""
    @property
    def servo_params(self) -> dict[str, Any]:
        """Per leg joint (joint order): (12,) arrays ``kp``, ``kd``, ``armature``, ``damping``, ``friction``,
        ``effort``, ``velocity``, ``lower``, ``upper``, and the ``torque_model`` names."""
    @property
    def time(self) -> float:
        """Simulated time, s."""
    @property
    def total_mass(self) -> float:
        """Total mass, kg."""
    @property
    def dt(self) -> float:
        """Physics time step, s."""
    @property
    def control_period(self) -> float:
        """Control period, s."""
    @property
    def link_names(self) -> list[str]:
        """Every link."""
    @property
    def joint_names(self) -> list[str]:
        """The 12 leg joints."""

# --- optimize ---
# Callable, Any, np, ArrayLike and NDArray come from the imports above (qea and ik sections).

def optimize_defaults() -> dict[str, Any]:
    """``names`` (every optimizable name), ``default`` (the paper's eight) and ``bounds`` (name -> default
    ``(lo, hi)``, cm for ax, ay, az, zc)."""

def physics_profiles() -> dict[str, dict[str, Any]]:
    """The named physics profiles: name -> ``dt`` s, ``solver_iterations``, ``stabilization_iterations``,
    ``servo_solver`` ("motor" or "implicit"), ``collisions`` ("all" or "feet")."""

def optimize_walk(
    params: dict[str, Any],
    options: dict[str, Any],
    *,
    names: list[str] | None,
    bounds: list[tuple[str, tuple[float, float]]] | None,
    kx: float,
    ky: float,
    fall_penalty: float | None,
    episodes_per_candidate: int,
    generations: int,
    population: int,
    bits: int,
    seed: int,
    threads: int | None,
    qea_options: dict[str, Any] | None,
    checkpoint: str | None,
    resume: str | None,
    progress: Callable[[dict[str, Any]], object] | None,
    model: Model | None,
    rescore_top: int = 0,
    rescore_options: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """The walking optimization: the QEA on eq. (15) of simulated episodes (GIL released).

    Args:
        params: Base walking parameters (cm for ax, ay, az, zc); they supply the fields not optimized.
        options: Episode options as for :func:`walk` (``steps``, ``max_time`` s, ``dt`` s, ...).
        names: Optimized fields (case-insensitive), ``None`` for the paper's eight.
        bounds: ``(name, (lo, hi))`` overrides of the default bounds (cm for lengths).
        kx: Weight of T1/d, s/m. ky: weight of sum |Perr|, per m. fall_penalty: BP (``None``: 1e5).
        episodes_per_candidate: Episodes per candidate (seeds ``seed + 0 ..``), averaged.
        generations: Generations including generation 0. population: QEA population. bits: bits per name.
        seed: Run seed. threads: Worker threads (``None``: one per core).
        qea_options: delta, local_group, local_period, global_period, h_epsilon, gray, target, max_evaluations.
        checkpoint: Path written after every generation. resume: Checkpoint path to continue from.
        progress: Called after every generation with a dict (generation, best, mean, worst, evaluations,
            wall_time s); an exception it raises stops the run and propagates. Ctrl-C stops cleanly.
        model: The robot, ``None`` for the built-in one.
        rescore_top: Multi-fidelity: re-score this many of the search's best distinct candidates on
            ``rescore_options`` after the run and return the best of them by that score (0: no re-scoring).
        rescore_options: Episode options of the re-scoring (the same keys as ``options``).

    Returns:
        A dict: x (the best vector, cm for lengths), fitness, episodes (the best's search episodes: seed,
        fitness, end_reason, metrics, error), history (arrays), names, bounds, resolution, stopped, generations,
        evaluations, episode_seeds, rescored (one dict per re-scored candidate: x, search_fitness, fitness,
        episodes), search_stats (episodes, simulated_s, full_length_s, saved_share, ends: reason -> count).

    Raises:
        ValueError: An invalid argument, named. TypeError: an unknown option key. FileNotFoundError: resume.
    """

def walking_objective(
    x: ArrayLike,
    params: dict[str, Any],
    options: dict[str, Any],
    *,
    names: list[str] | None,
    bounds: list[tuple[str, tuple[float, float]]] | None,
    kx: float,
    ky: float,
    fall_penalty: float | None,
    episodes_per_candidate: int,
    seed: int,
    threads: int | None,
    model: Model | None,
) -> NDArray[np.float64]:
    """Eq. (15) of each row of ``x`` (n, D; cm for lengths) in parallel, as :func:`optimize_walk` scores them.

    Raises:
        ValueError: Wrong shape, a value outside the bounds or not finite (row and name named), bad arguments.
    """
