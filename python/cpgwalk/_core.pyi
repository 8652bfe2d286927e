"""The compiled extension `cpgwalk._core` (built from `crates/py_cpg`): cpgwalk's Rust core for Python.

Units: SI (m, s, rad, N) unless a docstring says otherwise. Bad input raises `ValueError` naming the
argument; wrong types raise `TypeError`.
"""

__version__: str

# --- oscillator ---
import typing

WEIGHT_VARIANTS: tuple[str, ...]
"""The weight readings of section 2.2, default first: ``"printed"``, ``"w15"``."""

def paper_weights(variant: str | None = None) -> NDArray[np.float64]:
    """The paper's 6x6 weight matrix (section 2.2), `W[i, j]` = weight of neuron j's output on neuron i
    (0-based; the paper is 1-based).

    Args:
        variant: `"printed"` (section 2.2 as printed) [default] or `"w15"` (w1,5 in place of w1,4).

    Raises:
        InvalidParameterError: unknown variant. ParameterTypeError: variant is not a str.
    """

def default_initial_state(n: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The deterministic default initial state `(u, v)` of an `n`-neuron network: u = 0.1 on the even
    (0-based) neurons, 0 elsewhere; v = 0.

    Raises:
        InvalidParameterError: n < 1.
    """

@typing.final
class MatsuokaNetwork:
    """A network of N Matsuoka neurons (eqs. 1-3) with explicit state (u, v), integrated in Rust.

    Args:
        variant: the paper's 6x6 weights in this reading, `"printed"` or `"w15"` (default: printed).
        weights: an explicit (N, N) array instead (`W[i, j]` = weight of neuron j on neuron i).
        tau: time constant of u, s (> 0) [0.1575 = 0.105 * 1.5]. tau_prime: time constant of v, s (> 0)
            [0.198 = 0.132 * 1.5].
        beta: self-inhibition weight (>= 0) [2.5]. u0: tonic input (finite) [1.0].
        u: initial inner state (N,) [0.1 on the even (0-based) neurons, 0 elsewhere]. v: initial
            self-inhibition state (N,) [zeros].
        integrator: `"rk4"` [default] or `"euler"`.

    Raises:
        InvalidParameterError: a non-positive or non-finite time constant, negative beta, non-finite values,
            wrong shapes, an unknown name, or both `variant` and `weights` (the message names the argument).
        ParameterTypeError: wrong argument types.
    """

    def __new__(
        cls,
        *,
        variant: str | None = None,
        weights: ArrayLike | None = None,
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
        *,
        variant: str | None = None,
        weights: ArrayLike | None = None,
        beta: float = ...,
        u0: float = ...,
        u: ArrayLike | None = None,
        v: ArrayLike | None = None,
        integrator: str | None = None,
    ) -> MatsuokaNetwork:
        """The paper's time constants `tau = 0.105 a_tau` s, `tau' = 0.132 a_tau` s (a_tau > 0); the other
        arguments as for the constructor.
        """

    def step(self, dt: float, feed: ArrayLike | None = None) -> NDArray[np.float64]:
        """Advances one step of `dt` s (> 0) with the external input `feed` (N,) held over the step (`None`:
        zero); returns the outputs (N,) after the step.
        """

    def run(self, n_steps: int, dt: float, feed: ArrayLike | None = None) -> NDArray[np.float64]:
        """Advances `n_steps` (>= 0) steps of `dt` s with the GIL released; `feed` is `None`, (N,) constant or
        (n_steps, N) with row k applied during step k. Returns the (n_steps, N) outputs after each step.
        """

    def set_state(self, u: ArrayLike, v: ArrayLike) -> None:
        """Replaces the state: `u` and `v` are (N,) each, finite."""

    def reset(self) -> None:
        """Back to the default initial state."""

    def copy(self) -> MatsuokaNetwork:
        """An independent copy with the same parameters and state."""

    @property
    def u(self) -> NDArray[np.float64]:
        """Inner states (N,) (a copy)."""

    @property
    def v(self) -> NDArray[np.float64]:
        """Self-inhibition states (N,) (a copy)."""

    @property
    def outputs(self) -> NDArray[np.float64]:
        """Outputs max(0, u) (N,) of the current state."""

    @property
    def weights(self) -> NDArray[np.float64]:
        """(N, N) weights (a copy)."""

    @property
    def variant(self) -> str | None:
        """The weight reading, `"printed"` or `"w15"`; `None` for explicit `weights`."""

    @property
    def n(self) -> int:
        """Number of neurons N."""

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
        """`"rk4"` or `"euler"`."""

    def __len__(self) -> int: ...

# --- generator ---
COMMANDED_COLUMNS: tuple[str, ...]
"""``("PLX", "PRX", "PLZ", "PRZ", "PCOHY")``: the columns of ``GaitTrajectory.commanded`` and ``Rollout.commanded``."""

GAIT_PRESETS: dict[str, GaitPreset]
"""The paper's parameter sets of the pattern generator by name: ``"sec3.1"``, ``"sec3.2"``, ``"sec3.4"``."""

@typing.final
class GaitPreset:
    """A parameter set of the paper (sections 3.1, 3.2, 3.4); lengths in cm.

    Attributes:
        name: e.g. `"sec3.1"`. description: where the numbers come from and what was assumed.
        ax, ay, az: AX, AY, AZ, cm. zc: Zc, cm. a_tau: A_tau (tau = 0.105 A_tau s). lateral: eq. (8) on.
    """

    @property
    def name(self) -> str:
        """e.g. `"sec3.1"`."""
    @property
    def description(self) -> str:
        """Where the numbers come from and what was assumed."""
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
    def a_tau(self) -> float:
        """A_tau."""
    @property
    def lateral(self) -> bool:
        """Whether eq. (8) is on."""
    def __eq__(self, value: object, /) -> bool: ...

@typing.final
class GaitTrajectory:
    """Output of `PatternGenerator.run`: T rows, the state after each step, as read-only arrays.

    Attributes:
        time: (T,) s.
        dt: the step, s.
        oscillator: (T, 6) oscillator outputs o1..o6.
        plx: (T,) eq. (4), sagittal distance hip centre to left ankle, m.
        prx: (T,) eq. (5), sagittal distance hip centre to right ankle, m.
        plz: (T,) eq. (6), vertical distance hip centre down to left ankle, m.
        prz: (T,) eq. (7), vertical distance hip centre down to right ankle, m.
        pcohy: (T,) eq. (8), lateral distance hip centre to the centre between the ankles, m.
        commanded: (T, 5) the five as columns (`COMMANDED_COLUMNS`), as in `Rollout.commanded`.
    """

    @property
    def time(self) -> NDArray[np.float64]:
        """(T,) time after each step, s."""
    @property
    def dt(self) -> float:
        """The step, s."""
    @property
    def oscillator(self) -> NDArray[np.float64]:
        """(T, 6) oscillator outputs o1..o6."""
    @property
    def plx(self) -> NDArray[np.float64]:
        """(T,) PLX, m."""
    @property
    def prx(self) -> NDArray[np.float64]:
        """(T,) PRX, m."""
    @property
    def plz(self) -> NDArray[np.float64]:
        """(T,) PLZ, m."""
    @property
    def prz(self) -> NDArray[np.float64]:
        """(T,) PRZ, m."""
    @property
    def pcohy(self) -> NDArray[np.float64]:
        """(T,) PCOHY, m."""
    @property
    def commanded(self) -> NDArray[np.float64]:
        """(T, 5) PLX, PRX, PLZ, PRZ, PCOHY, m (`COMMANDED_COLUMNS`)."""
    def __len__(self) -> int: ...

@typing.final
class PatternGenerator:
    """The paper's 6-neuron Matsuoka network driving eqs. (4)-(8). Defaults: the section-3.1 preset (AX 2,
    AY 3, AZ 1, Zc 20 cm, A_tau 1.5, lateral on).

    Args:
        ax: AX, cm per unit of o1 - o2. ay: AY, cm per unit of o5 - o6. az: AZ, cm per unit of o3 - o4
            (finite, |.| <= 50). zc: Zc, nominal hip-to-ankle height, cm (> 0).
        a_tau: A_tau (> 0): tau = 0.105 a_tau s, tau' = 0.132 a_tau s.
        lateral: eq. (8) on; False gives PCOHY = 0.
        variant: weight reading, `"printed"` [default] or `"w15"`. weights: an explicit (6, 6) array instead.
        beta: self-inhibition weight [2.5]. u0: tonic input [1.0].
        u, v: initial oscillator state (6,) each [the network's default state].
        integrator: `"rk4"` [default] or `"euler"`.

    Raises:
        InvalidParameterError: invalid values or shapes (the message names the argument).
        ParameterTypeError: wrong types.
    """

    def __new__(
        cls,
        ax: float = ...,
        ay: float = ...,
        az: float = ...,
        zc: float = ...,
        a_tau: float = ...,
        *,
        lateral: bool = ...,
        variant: str | None = None,
        weights: ArrayLike | None = None,
        beta: float = ...,
        u0: float = ...,
        u: ArrayLike | None = None,
        v: ArrayLike | None = None,
        integrator: str | None = None,
    ) -> PatternGenerator: ...
    @staticmethod
    def preset(
        name: str,
        *,
        ax: float | None = None,
        ay: float | None = None,
        az: float | None = None,
        zc: float | None = None,
        a_tau: float | None = None,
        lateral: bool | None = None,
        variant: str | None = None,
        weights: ArrayLike | None = None,
        beta: float = ...,
        u0: float = ...,
        u: ArrayLike | None = None,
        v: ArrayLike | None = None,
        integrator: str | None = None,
    ) -> PatternGenerator:
        """A generator with the values of `GAIT_PRESETS[name]`; any keyword argument replaces the preset's
        value or the constructor's default.

        Raises:
            InvalidParameterError: unknown preset name (or as the constructor).
        """

    def run(self, duration: float, dt: float | None = None) -> GaitTrajectory:
        """Runs without feedback for `floor(duration / dt)` steps (GIL released); time continues from the
        generator's current time.

        Args:
            duration: s (> 0, at least one step). dt: step, s (> 0) [0.001].

        Returns:
            A `GaitTrajectory`.
        """

    def step(self, dt: float, feed: ArrayLike | None = None) -> NDArray[np.float64]:
        """One step of `dt` s with an optional feed (6,) (eqs. 9-14); returns (5,) PLX, PRX, PLZ, PRZ, PCOHY, m."""

    def set_state(self, u: ArrayLike, v: ArrayLike) -> None:
        """Replaces the oscillator state, (6,) each."""

    @property
    def command(self) -> NDArray[np.float64]:
        """(5,) PLX, PRX, PLZ, PRZ, PCOHY of the current state, m."""

    @property
    def oscillator(self) -> NDArray[np.float64]:
        """(6,) oscillator outputs of the current state."""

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
    def variant(self) -> str | None:
        """The weight reading, `"printed"` or `"w15"`; `None` for explicit `weights`."""

    @property
    def time(self) -> float:
        """Simulated time since construction, s."""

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
        """`"rk4"` or `"euler"`."""

# --- feedback ---
def feedback(fsr_left: ArrayLike, fsr_right: ArrayLike, k1: float, k2: float, k3: float) -> NDArray[np.float64]:
    """Feed1..Feed6 of eqs. (9)-(14), one per Matsuoka neuron, (6,).

    Args:
        fsr_left: (4,) left-sole readings, corner order front_left, front_right, back_left, back_right.
        fsr_right: (4,) right-sole readings, same order.
        k1: gain of the sagittal pathway (eq. 9). k2: left-right load (eq. 11). k3: lateral (eq. 13).

    Raises:
        InvalidParameterError: wrong shapes or non-finite values (named). ParameterTypeError: not numeric.
    """

def derived_forces(fsr_left: ArrayLike, fsr_right: ArrayLike) -> dict[str, float]:
    """The forces the paper names, as a dict: FL, FR (totals), FLf, FLb, FRf, FRb (front, back), FLl, FLr,
    FRl, FRr (left, right edge), in the unit of the (4,) readings.
    """

# --- ik ---
from typing import Literal, overload  # noqa: E402  (section imports; see the markers)

import numpy as np  # noqa: E402
from numpy.typing import ArrayLike, NDArray  # noqa: E402

LEG_JOINT_NAMES: tuple[str, ...]
"""hip_yaw, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll: the column order of every joint array."""

@typing.final
class LegGeometry:
    """Link lengths of one leg, metres (both legs are the same). Defaults: the HSR-IX-like (OP3) leg
    (hip_offset_y 0.035, thigh 0.110, shank 0.110, ankle_height 0.0305).

    Validated on construction: lengths must be finite, `thigh` and `shank` > 0, the others >= 0.

    Attributes:
        hip_offset_y: lateral distance of each hip joint centre from the pelvis origin, m.
        thigh: hip joint centre to knee axis, m.
        shank: knee axis to ankle joint centre, m.
        ankle_height: ankle joint centre to sole, m.
    """

    def __new__(
        cls, hip_offset_y: float = ..., thigh: float = ..., shank: float = ..., ankle_height: float = ...
    ) -> LegGeometry: ...
    @property
    def hip_offset_y(self) -> float:
        """Lateral distance of each hip joint centre from the pelvis origin, m."""
    @property
    def thigh(self) -> float:
        """Hip joint centre to knee axis, m."""
    @property
    def shank(self) -> float:
        """Knee axis to ankle joint centre, m."""
    @property
    def ankle_height(self) -> float:
        """Ankle joint centre to sole, m."""
    def __eq__(self, value: object, /) -> bool: ...

def leg_ik(
    ankle_pos: ArrayLike,
    side: str,
    *,
    foot_rotation: ArrayLike | None = None,
    geometry: LegGeometry | None = None,
) -> NDArray[np.float64]:
    """Joint angles that place the ankle joint centre at `ankle_pos` with the foot at `foot_rotation`: the
    knee-forward solution, whatever the servo limits (compare with `leg_joint_limits()`); batches release
    the GIL.

    Args:
        ankle_pos: (3,) or (n, 3) ankle joint centre in the pelvis frame, m.
        side: "left" or "right" ("l"/"r", any case).
        foot_rotation: foot (sole) orientation in the pelvis frame, (3, 3) for every target or (n, 3, 3) one
            per target; None = level, toes forward. Must be a rotation matrix within 1e-6; it is projected
            onto the nearest rotation.
        geometry: a `LegGeometry`; None = `LegGeometry()`.

    Returns:
        (6,) or (n, 6) joint angles, rad, in `LEG_JOINT_NAMES` order.

    Raises:
        UnreachableError: a target farther from the hip joint centre than thigh + shank or closer than
            |thigh - shank|; the message names the side and, for (n, 3) input, the row.
        InvalidParameterError: wrong shapes, NaN/inf, a non-rotation `foot_rotation`, an unknown `side`.
        ParameterTypeError: arguments that are not numeric arrays, strings or a `LegGeometry`.
    """

@overload
def leg_fk(
    joints: ArrayLike,
    side: str,
    *,
    geometry: LegGeometry | None = None,
    point: Literal["ankle", "sole"] | None = None,
    return_rotation: Literal[False] = False,
) -> NDArray[np.float64]: ...
@overload
def leg_fk(
    joints: ArrayLike,
    side: str,
    *,
    geometry: LegGeometry | None = None,
    point: Literal["ankle", "sole"] | None = None,
    return_rotation: Literal[True],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Forward kinematics: where the ankle joint centre (or the sole point) is for the given joint angles.

    Args:
        joints: (6,) or (n, 6) joint angles, rad, in `LEG_JOINT_NAMES` order.
        side: "left" or "right" ("l"/"r", any case).
        geometry: a `LegGeometry`; None = `LegGeometry()`.
        point: "ankle" [default] for the ankle joint centre (what `leg_ik` places), "sole" for the point
            `ankle_height` below it along the foot's -z axis.
        return_rotation: also return the foot orientation.

    Returns:
        (3,) or (n, 3) positions in the pelvis frame, m; with `return_rotation` a tuple (positions,
        rotations) with rotations (3, 3) or (n, 3, 3), the foot frame's axes as columns.

    Raises:
        InvalidParameterError: wrong shapes, NaN/inf, an unknown `side` or `point`.
        ParameterTypeError: arguments that are not numeric arrays, strings or a `LegGeometry`.
    """

@overload
def leg_fk(
    joints: ArrayLike,
    side: str,
    *,
    geometry: LegGeometry | None = None,
    point: Literal["ankle", "sole"] | None = None,
    return_rotation: bool = False,
) -> NDArray[np.float64] | tuple[NDArray[np.float64], NDArray[np.float64]]: ...
def leg_joint_limits() -> NDArray[np.float64]:
    """The ROBOTIS OP3 joint limits used for the HSR-IX-like model, the same for both legs: hip yaw ±81°,
    hip roll ±54°, hip pitch ±72°, knee 0..126°, ankle pitch ±81°, ankle roll ±81°.

    Returns:
        (6, 2) lower and upper bound per joint, rad, in `LEG_JOINT_NAMES` order.
    """

# --- analysis ---
def period(x: ArrayLike, dt: float) -> float:
    """Period of `x` (1-D, sampled every `dt` s), s: the mean spacing of its upward mean-crossings.

    Raises:
        InvalidParameterError: dt <= 0, non-finite samples, fewer than 3 samples, or fewer than two whole
            periods.
    """

def phase_lag(a: ArrayLike, b: ArrayLike, dt: float) -> float:
    """Lag of `b` behind `a` (same length, sampled every `dt` s), rad in (-pi, pi]: the phase of the
    fundamental over the whole periods of `a`.

    Raises:
        InvalidParameterError: as `period` for `a`; `b` of another length, non-finite, or without a
            component at `a`'s period.
    """

def upward_crossings(x: ArrayLike, dt: float) -> NDArray[np.float64]:
    """Times (s from the first sample) of the upward mean-crossings of `x` sampled every `dt` s; a crossing
    counts only after the signal dipped 5% of its peak-to-peak range below the mean.
    """

# --- qea ---
import os  # noqa: E402
from collections.abc import Callable  # noqa: E402
from typing import Any, final  # noqa: E402

# np, ArrayLike and NDArray come from the imports above (ik section).

@final
class History:
    """Every generation, as read-only column arrays with the names of `GenerationRecord`."""

    generation: NDArray[np.uint64]
    """Generation index t."""
    best: NDArray[np.float64]
    """Best fitness so far."""
    mean: NDArray[np.float64]
    """Mean fitness of each generation."""
    worst: NDArray[np.float64]
    """Worst fitness of each generation."""
    nfev: NDArray[np.uint64]
    """Evaluations so far."""
    wall_time_s: NDArray[np.float64]
    """Wall time since the start, s."""
    columns: tuple[str, str, str, str, str, str]
    """The column names, in order."""
    def __len__(self) -> int: ...
    def to_dict(self) -> dict[str, NDArray[Any]]:
        """`{column: array}`."""

@final
class GenerationRecord:
    """One generation: what the progress callback receives, and one row of a `History`."""

    generation: int
    """Generation index (0 = the initial population)."""
    best: float
    """Best fitness so far."""
    mean: float
    """Mean fitness of this generation's population (+inf if any was NaN or +inf)."""
    worst: float
    """Worst fitness of this generation's population."""
    nfev: int
    """Objective evaluations so far, this generation included."""
    wall_time_s: float
    """Wall time since the optimization started, s (summed over resumed runs; not reproducible)."""

@final
class QeaResult:
    """The outcome of `qea_minimize` or `QEA.result()` (scipy's names)."""

    x: NDArray[np.float64]
    """Best parameters, shape (D,)."""
    fun: float
    """Best fitness."""
    nit: int
    """Generations evaluated (generation 0 included)."""
    nfev: int
    """Objective evaluations."""
    nan_evaluations: int
    """Evaluations that returned NaN (scored +inf)."""
    stop_reason: str
    """Why the run ended: "target", "generations", "evaluations" or "stopped"."""
    history: History
    """Per-generation history."""
    resolution: NDArray[np.float64]
    """Resolution floor per parameter, (hi - lo) / (2**bits - 1)."""

HISTORY_COLUMNS: list[str]

@final
class QEA:
    """The QEA with an ask/tell interface: minimises a function of real parameters within box bounds.

    Each parameter is encoded with `bits` observed bits, decoded as `x = lo + (hi - lo) k / (2**bits - 1)`,
    so no result is finer than `resolution`. Every random draw is a pure function of (seed, generation,
    individual): runs are reproducible, and `state_json()` resumes a run exactly. Lower fitness is better;
    NaN is scored +inf and counted in `nan_evaluations`. Defaults follow Han & Kim (IEEE TEC 2002; the
    H-epsilon gate from TEC 2004): population 10, rotation angle 0.01 pi, local migration in groups of 2
    every generation, global migration every 100 generations, plain rotation gate and binary code, 16 bits.

    Args:
        bounds: (D, 2) array-like of `(lo, hi)`, finite, `lo < hi`.
        bits: bits per parameter, 1..=52.
        population: number of individuals P, 1..=100000.
        seed: 0 <= seed < 2**64.
        delta: rotation angle, rad, in (0, pi/2].
        local_group: local-migration group size, >= 1.
        local_period: local migration period in generations (>= 1); `None` disables it.
        global_period: global migration period in generations (>= 1); `None` disables it.
        h_epsilon: epsilon of the H-epsilon gate, in (0, 0.5); `None` for the plain rotation gate.
        gray: read the bits as a reflected Gray code.

    Raises:
        InvalidParameterError: an invalid argument, named in the message.
    """

    def __new__(
        cls,
        bounds: ArrayLike,
        *,
        bits: int = 16,
        population: int = 10,
        seed: int = 0,
        delta: float = 0.031415926535897934,
        local_group: int = 2,
        local_period: int | None = 1,
        global_period: int | None = 100,
        h_epsilon: float | None = None,
        gray: bool = False,
    ) -> QEA: ...
    def ask(self) -> NDArray[np.float64]:
        """The population P(t) to evaluate, shape (P, D); pure (the same until `tell`)."""

    def tell(self, fitness: ArrayLike) -> None:
        """Scores the population `ask()` returned (shape (P,)) and advances one generation."""

    @property
    def best(self) -> tuple[NDArray[np.float64], float] | None:
        """`(x, fun)` of the best solution so far, or `None` before the first `tell`."""

    @property
    def history(self) -> History:
        """The per-generation history."""

    def result(self, stop_reason: str = "stopped") -> QeaResult:
        """The best solution and history so far; `stop_reason` names why the run ended.

        Raises `InvalidParameterError` before the first `tell` (there is no result yet).
        """

    def run(
        self,
        f: Callable[[NDArray[np.float64]], float],
        *,
        generations: int | None = None,
        max_evaluations: int | None = None,
        target: float | None = None,
    ) -> str:
        """Runs generations, calling `f` on each (D,) row (GIL held), until a criterion holds; returns the stop
        reason ("target", "generations" or "evaluations").
        """

    @property
    def generation(self) -> int:
        """Generations told so far (the index of the population `ask()` returns)."""

    @property
    def nfev(self) -> int:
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
        """Q-bit angles theta, rad, shape (P, D * bits); P(bit = 1) = sin(theta)**2."""

    def state_json(self) -> str:
        """The complete state as JSON: a checkpoint that resumes the run exactly."""

    @staticmethod
    def from_state_json(state: str) -> QEA:
        """Restores an optimizer from `state_json()` output."""

def qea_minimize(
    f: Callable[[NDArray[np.float64]], float],
    bounds: ArrayLike,
    *,
    generations: int | None = 100,
    max_evaluations: int | None = None,
    target: float | None = None,
    bits: int = 16,
    population: int = 10,
    seed: int = 0,
    delta: float = 0.031415926535897934,
    local_group: int = 2,
    local_period: int | None = 1,
    global_period: int | None = 100,
    h_epsilon: float | None = None,
    gray: bool = False,
) -> QeaResult:
    """Minimises `f` over `bounds` with the QEA.

    `f` is called from Python, sequentially, with one (D,) float array per candidate and must return a
    float (NaN is scored +inf and counted). The run stops at the first of `generations` (counting the
    initial one; `generations * population` evaluations), `max_evaluations` (a generation runs only if it
    fits) and `target` (best fitness <= target). The options are those of `QEA`. Whatever `f` raises
    propagates unchanged (`ParameterTypeError` if it returns a non-number).
    """

# --- sim ---
@final
class Model:
    """A robot model: a URDF with the 12 leg joints and 8 sole sensors of the built-in HSR-IX-like robot,
    and its servo config, validated when loaded.

    Args:
        urdf: a URDF path; `None` is the built-in model (`assets/hsr9/hsr9.urdf`).
        servo: a servo config, a path or a JSON string; `None` uses `servo.json` next to the URDF if there
            is one, else the built-in config.

    Raises:
        MissingFileError: a file that does not exist (a `FileNotFoundError`).
        ModelError: a model that cannot be simulated (missing joint or sensor, invalid numbers, parse error).
    """

    def __new__(
        cls, urdf: str | os.PathLike[str] | None = None, servo: str | os.PathLike[str] | None = None
    ) -> Model: ...
    @staticmethod
    def from_string(text: str, servo: str | None = None) -> Model:
        """A model from URDF text (`servo`: a JSON string or a path)."""
    @property
    def name(self) -> str:
        """URDF robot name."""
    @property
    def source(self) -> str:
        """The URDF path, `builtin:hsr9` or `<string>`."""
    @property
    def fingerprint(self) -> str:
        """SHA-256 of what the model was loaded from, 64 lowercase hex digits: the same for the same URDF text and
        servo settings on every machine, build and toolchain (the optimizer's workers check it against the driver's).

        Recipe: SHA-256 of the UTF-8 bytes of the compact JSON ``{"urdf":URDF,"servo":SERVO}`` as serde_json writes
        it, with URDF the URDF text as loaded (the file's text or the built-in URDF) and SERVO the servo config's
        parsed values, keys in the order ``kp``, ``kd``, ``armature``, ``damping``, ``friction``, ``torque_model``
        (``{"type":"constant"}`` or ``{"type":"dc_motor","min_fraction":x}``), ``joints`` (by joint name, each with
        the same six keys, ``null`` where not overridden); every number is written as the shortest decimal that
        reads back to the same f64, with a fraction or an exponent (``10`` is ``10.0``). The config's ``_doc`` text
        and the model's ``source`` are left out, so a copy of the file elsewhere, or a servo JSON spaced or ordered
        differently, gives the same fingerprint.
        """
    @property
    def total_mass(self) -> float:
        """Total mass, kg."""
    @property
    def joint_names(self) -> list[str]:
        """The 12 leg joints, in the column order of every joint array."""
    @property
    def sensor_names(self) -> list[list[str]]:
        """Sole sensor names, `[foot][corner]` (feet left, right; corners FL, FR, BL, BR)."""
    @property
    def link_names(self) -> list[str]:
        """Every URDF link, in the order of the link-pose arrays."""
    @property
    def legs(self) -> dict[str, float]:
        """Leg dimensions read from the model, m: `hip_offset_y`, `thigh`, `shank`, `ankle_height`."""
    @property
    def joint_limits(self) -> NDArray[np.float64]:
        """(12, 2) lower and upper joint limits, rad."""
    @property
    def visuals(self) -> list[Visual]:
        """Every link's visual elements, links in URDF order."""
    @property
    def sole_sensors(self) -> list[SoleSensor]:
        """The eight sole sensors, left FL, FR, BL, BR then right."""

@final
class Visual:
    """One `<visual>` element of a link, as the model loader read it (SI units, link frame)."""

    @property
    def link(self) -> str: ...
    @property
    def leg(self) -> int | None:
        """0 left, 1 right for a leg's links, `None` for the torso's."""
    @property
    def kind(self) -> Literal["box", "cylinder", "sphere", "capsule", "mesh"]: ...
    @property
    def size(self) -> tuple[float, ...]:
        """Box: full edge lengths; cylinder, capsule: (radius, length); sphere: (radius,); mesh: its scale."""
    @property
    def xyz(self) -> tuple[float, float, float]: ...
    @property
    def quat(self) -> tuple[float, float, float, float]:
        """`(qx, qy, qz, qw)`."""
    @property
    def rgba(self) -> tuple[float, float, float, float] | None:
        """Material colour in [0, 1] as written, `None` if the visual names none."""
    @property
    def mesh_filename(self) -> str | None:
        """The mesh `filename` as written."""
    @property
    def mesh_path(self) -> str | None:
        """The mesh file, absolute, if found (relative paths in the URDF's folder; not `package://`)."""

@final
class SoleSensor:
    """One sole sensor sphere, in its foot link's frame (m)."""

    @property
    def name(self) -> str: ...
    @property
    def foot(self) -> int:
        """0 left, 1 right."""
    @property
    def corner(self) -> int:
        """0 FL, 1 FR, 2 BL, 3 BR."""
    @property
    def link(self) -> str: ...
    @property
    def position(self) -> tuple[float, float, float]:
        """The sphere's centre."""
    @property
    def radius(self) -> float: ...
    @property
    def contact_point(self) -> tuple[float, float, float]:
        """The lowest point with the sole level: the centre minus the radius along the link's z."""

def builtin_model_urdf(name: str) -> str:
    """The URDF text of a built-in model (`"hsr9"`), so a wheel install can draw the robot without the source
    tree.

    Raises:
        InvalidParameterError: an unknown name.
    """

WALK_PARAM_NAMES: tuple[str, ...]

@final
class WalkParams:
    """The CPG controller's parameters: the paper's eight (AX, AY, AZ, Zc, A_tau, k1, k2, k3) and switches.

    AX, AY, AZ, Zc are the paper's centimetres (the Rust core's pattern generator is the one place they are converted);
    everything else is dimensionless. Every field is checked when the parameters are made
    (`InvalidParameterError` naming it). Keyword-only fields default to the core's values.

    Fields: `ax` (AX, cm per unit of o1 - o2; positive walks forward), `ay` (AY, cm per unit of o5 - o6;
    lateral hip sway), `az` (AZ, cm per unit of o3 - o4; foot lift), `zc` (Zc, hip-centre-to-ankle height,
    cm), `a_tau` (tau = 0.105 A_tau s, tau' = 0.132 A_tau s), `k1`, `k2`, `k3` (feedback gains of eqs. 9,
    11, 13, per unit body weight), `lateral` (eq. 8 on), `feedback` (eqs. 9-14 on), `variant` (reading of
    the paper's weights: "printed" or "w15"), `beta` and `u0` (Matsuoka self-inhibition and tonic input;
    not in the paper).
    """

    def __new__(
        cls,
        ax: float,
        ay: float,
        az: float,
        zc: float,
        a_tau: float,
        k1: float,
        k2: float,
        k3: float,
        *,
        lateral: bool | None = None,
        feedback: bool | None = None,
        variant: str | None = None,
        beta: float | None = None,
        u0: float | None = None,
    ) -> WalkParams: ...
    @staticmethod
    def preset(name: str) -> WalkParams:
        """A named parameter set: "walk" (a gait that walks this robot 15 steps), "sec3.1", "sec3.2",
        "sec3.4" (the paper's sections; see docs/model/robot.md, "Presets", for what was assumed).
        """
    @staticmethod
    def preset_names() -> list[str]:
        """The preset names."""
    @staticmethod
    def from_dict(d: dict[str, Any]) -> WalkParams:
        """Parameters from a dict of fields (e.g. the `params` of `best.json`); missing keyword fields take
        the core's defaults.
        """
    def replace(self, **changes: Any) -> WalkParams:
        """A copy with some fields changed (checked again)."""
    def to_dict(self) -> dict[str, Any]:
        """The fields as a dict, in order."""
    def validate(self) -> WalkParams:
        """Returns `self` (the fields were checked when the parameters were made)."""
    def commanded_gait(self, control_period: float = ...) -> dict[str, float]:
        """The open-loop gait the pattern commands: `period` (s), `stride` (peak-to-peak sagittal ankle
        excursion, m) and `speed` = 2 stride / period (m/s), from the network alone at step
        `control_period` (s, default 8 ms, `CONTROL_PERIOD`).
        """
    def __hash__(self) -> int: ...
    def __reduce__(self) -> tuple[Any, tuple[dict[str, Any]]]: ...
    @property
    def zc_m(self) -> float:
        """Zc in metres: the standing height an episode starts at."""
    @property
    def ax(self) -> float: ...
    @property
    def ay(self) -> float: ...
    @property
    def az(self) -> float: ...
    @property
    def zc(self) -> float: ...
    @property
    def a_tau(self) -> float: ...
    @property
    def k1(self) -> float: ...
    @property
    def k2(self) -> float: ...
    @property
    def k3(self) -> float: ...
    @property
    def lateral(self) -> bool: ...
    @property
    def feedback(self) -> bool: ...
    @property
    def variant(self) -> str: ...
    @property
    def beta(self) -> float: ...
    @property
    def u0(self) -> float: ...

@final
class Metrics:
    """An episode's scalar metrics: `m.steps` or `m["steps"]`; a candidate scored on several episodes holds
    their means. Counts are whole floats.
    """

    steps: float
    """Steps counted, min(n, target)."""
    T1: float
    """T1: walking time after the standing phase, s."""
    distance: float
    """d: forward distance of the hip centre along the initial heading, m."""
    T1_over_d: float
    """T1 / d, s/m (d floored at 1 cm/s times T1)."""
    mean_speed: float
    """d / T1, m/s."""
    perr_sum: float
    """Sum over the walking ticks of |Perr|, m."""
    perr_max: float
    """Largest |Perr|, m."""
    heading_drift: float
    """Change of the torso's heading from start to end, rad."""
    commanded_speed: float
    """2 stride / period of the open-loop pattern, m/s."""
    speed_ratio: float
    """mean_speed / commanded_speed."""
    duration: float
    """Simulated time at the end, s."""
    ik_reach_clamps: float
    """Ankle targets moved onto the reachable shell by the IK."""
    ik_limit_clamps: float
    """Joint targets clamped into the joint limits."""
    torque_limited_steps: float
    """Joint-steps in which a servo's torque limit may have bound."""
    foot_clearance_min: float
    """Smallest signed foot-to-foot distance after the standing phase, m (negative: overlapping)."""
    contact_steps: float
    """Steps counted from the true contact forces (the rule of `steps` without the sensor model): what the
    robot did; not capped."""
    walking_distance: float
    """The hip centre's forward displacement over the walking part (after the stand and the ramp), m."""
    positive_work: float
    """The servos' positive mechanical work over the walking part, J (NaN if the engine gave none)."""
    absolute_work: float
    """The servos' absolute mechanical work over the walking part, J (NaN if the engine gave none)."""
    def keys(self) -> list[str]:
        """The metric names, in order."""
    def to_dict(self) -> dict[str, float]:
        """`{name: value}`."""
    def __getitem__(self, key: str, /) -> float: ...
    def __contains__(self, key: str, /) -> bool: ...
    def __len__(self) -> int: ...
    def __iter__(self) -> Any: ...

METRIC_NAMES: list[str]
SENSOR_CORNERS: tuple[str, ...]
FEET: tuple[str, ...]
END_REASONS: tuple[str, ...]

@final
class Rollout:
    """One walking episode, T control ticks.

    Arrays: `time` (T,) s; `oscillator` (T, 6) Matsuoka outputs o1..o6; `commanded` (T, 5) PLX, PRX, PLZ,
    PRZ, PCOHY of eqs. 4-8, m (`COMMANDED_COLUMNS`); `joint_targets`, `joint_angles` (T, 12) rad in the
    order of `joint_names`; `sole_forces` (T, 2, 4) N (`FEET` x `SENSOR_CORNERS`); `ankle_positions`
    (T, 2, 3) measured ankle positions in the pelvis frame, m; `torso_pose` (T, 7); `imu_gyro` (T, 3) rad/s and
    `imu_accel` (T, 3) m/s^2 the torso IMU's last sample at each tick, torso frame; `link_poses` (T, L, 7)
    in the order of `link_names` (empty unless recorded); `perr` (T,) lateral error of the hip centre
    from the walking line, m, + left; `step_times` (S,) s, `step_feet` (S,) 0 left / 1 right,
    `step_positions` (S, 3) m of the detected touchdowns. `end_reason`: "steps", "fall", "time_limit",
    "numerical_failure", or with early ends "stalled" / "falling". `pushes` (P, 5) every push planned on
    the torso, `[time s, duration s, fx, fy, fz N]` (ground frame; those after the end did not act).
    `conditions`: what the episode's perturbations set or drew (`friction`, `slope` [pitch, roll] rad,
    `payload` kg, `kp_scale` and `strength_scale` per servo, `initial_u`, `roughness` m); `terrain`: `None`
    on flat ground, else `origin` (x, y) m of vertex (0, 0), `cell` m and `heights` (ny, nx) m.
    """

    time: NDArray[np.float64]
    oscillator: NDArray[np.float64]
    commanded: NDArray[np.float64]
    joint_names: list[str]
    joint_targets: NDArray[np.float64]
    joint_angles: NDArray[np.float64]
    sole_forces: NDArray[np.float64]
    ankle_positions: NDArray[np.float64]
    torso_pose: NDArray[np.float64]
    imu_gyro: NDArray[np.float64]
    imu_accel: NDArray[np.float64]
    link_names: list[str]
    link_poses: NDArray[np.float64]
    step_times: NDArray[np.float64]
    step_feet: NDArray[np.int64]
    step_positions: NDArray[np.float64]
    perr: NDArray[np.float64]
    pushes: NDArray[np.float64]
    conditions: dict[str, Any]
    terrain: dict[str, Any] | None
    end_reason: str
    """Why the episode ended."""
    metrics: Metrics
    """Scalar metrics."""
    model_path: str
    """The URDF the episode used (`builtin:hsr9` for the built-in robot)."""
    params: WalkParams
    """The walking parameters of the episode."""
    @property
    def n_ticks(self) -> int:
        """Number of control ticks T."""
    def replace(self, **changes: Any) -> Rollout:
        """A copy with some fields replaced by the given objects, unchecked (for tests of code that reads
        rollouts, e.g. the viewer's checks of inconsistent input).
        """

def walk(params: WalkParams, options: dict[str, Any], seed: int = 0, model: Model | None = None) -> Rollout:
    """One episode; the GIL is released while it runs."""

def walk_many(
    params: list[WalkParams],
    options: dict[str, Any],
    seeds: list[int],
    threads: int | None = None,
    model: Model | None = None,
) -> list[Rollout]:
    """Many episodes in parallel (one world per episode, `threads` None or 0: all cores); the GIL is released."""

@final
class Observation:
    """What the robot senses after a control period: `time` s, `joint_angles` (12,) rad, `joint_velocities`
    (12,) rad/s, `sole_forces` (2, 4) mean normal force of each sole sensor over the period, N (feet x
    corners), `torso_pose` (7,) `[x, y, z, qx, qy, qz, qw]` in the world frame, `torso_velocity` (3,) m/s,
    `imu_gyro` (3,) rad/s and `imu_accel` (3,) m/s^2 the torso IMU's last sample, torso frame.
    """

    time: float
    joint_angles: NDArray[np.float64]
    joint_velocities: NDArray[np.float64]
    sole_forces: NDArray[np.float64]
    torso_pose: NDArray[np.float64]
    torso_velocity: NDArray[np.float64]
    imu_gyro: NDArray[np.float64]
    imu_accel: NDArray[np.float64]

@final
class Replay:
    """What `Simulation.replay` simulated, one row per control tick: `time` (T,) s, `sole_forces` (T, 2, 4) N,
    `torso_pose` (T, 7), `joint_angles` (T, 12) rad; `end_reason` "completed" or "numerical_failure" (a
    non-finite state, whose row is left out, or a generalized speed above `max_speed`, whose row is kept),
    and `message` (why it stopped early, else "").
    """

    time: NDArray[np.float64]
    sole_forces: NDArray[np.float64]
    torso_pose: NDArray[np.float64]
    joint_angles: NDArray[np.float64]
    end_reason: str
    message: str

CPG_ACTION_NAMES: tuple[str, ...]
OBSERVATION_NAMES: tuple[str, ...]

def env_defaults() -> dict[str, Any]:
    """The environments' defaults (`hsr_sim::env`): `action_mode`, `action_scale`, `joint_scale` rad, the
    reward weights `forward_weight`, `lateral_weight`, `fall_penalty`, `alive_bonus`, and `max_time` s.
    """

@final
class _EnvCore:
    """One environment (the core of `cpgwalk.envs.CPGWalkEnv` and `JointWalkEnv`)."""

    def __new__(
        cls,
        kind: str,
        params: WalkParams | str | None,
        options: dict[str, Any],
        seed: int = 0,
        model: Model | None = None,
        *,
        action_mode: str | None = None,
        action_scale: float = ...,
        joint_scale: float = ...,
        forward_weight: float = ...,
        lateral_weight: float = ...,
        fall_penalty: float = ...,
        alive_bonus: float = ...,
    ) -> _EnvCore: ...
    def reset(self, seed: int | None = None) -> NDArray[np.float64]:
        """A new episode, of `seed` or of the next seed of the sequence; returns the observation."""
    def step(self, action: ArrayLike) -> tuple[NDArray[np.float64], float, bool, bool, str | None]:
        """One control period; returns `(observation, reward, terminated, truncated, end_reason or None)`."""
    def rollout(self) -> Rollout:
        """The episode so far as a `Rollout` (its `params` are the base gait's)."""
    def observation_bounds(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """`(low, high)`: the bounds of each observation component."""
    @property
    def observation_len(self) -> int:
        """Length of an observation."""
    @property
    def action_len(self) -> int:
        """Length of an action."""
    @property
    def seed(self) -> int:
        """The seed of the current episode."""
    @property
    def steps(self) -> int:
        """Steps counted in the current episode."""
    @property
    def progress(self) -> tuple[float, float]:
        """`(d, Perr)`: the hip centre's progress along the initial heading and its lateral offset, m."""
    @property
    def time(self) -> float:
        """Simulated time of the current episode, s."""
    @property
    def current_params(self) -> WalkParams:
        """The walking parameters the controller used in the last tick."""

@final
class _VecEnvCore:
    """Many environments stepped together in Rust threads, with next-step autoreset (the core of
    `cpgwalk.envs.CPGWalkVectorEnv`).
    """

    def __new__(
        cls,
        kind: str,
        params: WalkParams | str | None,
        options: dict[str, Any],
        num_envs: int,
        seed: int = 0,
        threads: int = 0,
        model: Model | None = None,
        *,
        action_mode: str | None = None,
        action_scale: float = ...,
        joint_scale: float = ...,
        forward_weight: float = ...,
        lateral_weight: float = ...,
        fall_penalty: float = ...,
        alive_bonus: float = ...,
    ) -> _VecEnvCore: ...
    def reset(self, seeds: list[int | None]) -> NDArray[np.float64]:
        """Resets every environment (i to `seeds[i]`, or its next seed where None); returns the (N, O)
        observations.
        """
    def step(
        self, actions: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_], NDArray[np.bool_], list[str | None]]:
        """One control period of every environment with the (N, A) actions; returns `(observations (N, O),
        rewards (N,), terminated (N,), truncated (N,), end reasons (list of str or None))`.
        """
    def observations(self) -> NDArray[np.float64]:
        """The (N, O) observations now."""
    def rollout(self, index: int) -> Rollout:
        """Environment `index`'s episode so far as a `Rollout`."""
    def episode_state(self) -> tuple[NDArray[np.uint32], NDArray[np.float64], NDArray[np.uint64]]:
        """`(steps (N,), progress d (N,) m, seeds (N,))` of the current episodes."""
    def observation_bounds(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """`(low, high)`: the bounds of each observation component."""
    @property
    def num_envs(self) -> int:
        """Number of environments."""
    @property
    def observation_len(self) -> int:
        """Length of an observation."""
    @property
    def action_len(self) -> int:
        """Length of an action."""

@final
class EpisodeJudge:
    """The rules of one episode (start-up, touchdowns and steps, fall height and tilt from the true vertical,
    early ends, the time limit, every metric, and the sole sensors' FSR model), for an engine that reports
    once per control tick: the same code as `cpgwalk.walk`'s episode.

    Arguments: `params` (a `WalkParams` or a preset name), `options` (an `EpisodeOptions`, the `dict` of its
    fields, or `None` for the defaults), `model` (default the built-in robot), `seed` (the sensors' noise and dropout,
    as in `cpgwalk.walk`), `start_pose` (7,) the torso's starting pose, default the standing pose of
    `cpgwalk.walk` at the gait's Zc; `start_body_poses` (B, 7) the model's bodies at the start (needed for
    `foot_clearance_min`). Each tick, `observe` takes the time s, the torso pose (7,) and the raw contact
    force of each sole sensor at each physics step of the tick (n, 2, 4) N, and optionally `speed` (the
    largest generalized speed: else no numerical failure is judged from speed), `sensor_points` (2, 4, 3) m
    (else step positions are NaN), `body_poses` (B, 7) (else `foot_clearance_min` is NaN) and the counters
    `ik_reach_clamps`, `ik_limit_clamps`, `torque_limited_steps` and the servos' cumulative work `servo_work`
    `[positive, absolute]` J (each NaN in `metrics` if never given). It returns the sole forces the controller
    reads next (2, 4) N.
    """

    def __new__(
        cls,
        params: WalkParams | str,
        options: Any = None,
        model: Model | None = None,
        seed: int = 0,
        *,
        start_pose: ArrayLike | None = None,
        start_body_poses: ArrayLike | None = None,
    ) -> EpisodeJudge: ...
    def observe(
        self,
        time: float,
        torso_pose: ArrayLike,
        contact_forces: ArrayLike,
        *,
        speed: float | None = None,
        sensor_points: ArrayLike | None = None,
        body_poses: ArrayLike | None = None,
        ik_reach_clamps: int | None = None,
        ik_limit_clamps: int | None = None,
        torque_limited_steps: int | None = None,
        servo_work: ArrayLike | None = None,
    ) -> NDArray[np.float64]:
        """Judges one control tick and returns the sole forces the controller reads next, (2, 4) N; after the
        end it judges nothing and returns the last reading."""
    def fail(
        self,
        *,
        ik_reach_clamps: int | None = None,
        ik_limit_clamps: int | None = None,
        torque_limited_steps: int | None = None,
    ) -> None:
        """Ends the episode as a numerical failure the engine found (a non-finite state, a controller that
        failed), with the counters so far; an ended episode keeps its reason."""
    @property
    def end_reason(self) -> str | None:
        """Why the episode ended ("steps", "fall", "time_limit", "numerical_failure", "stalled", "falling");
        `None` while it runs."""
    @property
    def steps(self) -> int:
        """Steps counted so far."""
    @property
    def ticks(self) -> int:
        """Control ticks judged."""
    @property
    def step_times(self) -> NDArray[np.float64]:
        """(S,) the detected steps' touchdown times, s."""
    @property
    def step_feet(self) -> NDArray[np.int64]:
        """(S,) the detected steps' feet, 0 left / 1 right."""
    @property
    def step_positions(self) -> NDArray[np.float64]:
        """(S, 3) the detected steps' sole centres at touchdown, world frame, m (NaN without `sensor_points`)."""
    @property
    def sole_forces(self) -> NDArray[np.float64]:
        """(2, 4) the sole forces the controller reads next, N (0 before the first tick)."""
    @property
    def tilt(self) -> float:
        """The torso's tilt from the true vertical after the last tick, rad."""
    @property
    def weight(self) -> float:
        """m g of the robot and its payload, N: the unit of the touchdown thresholds."""
    @property
    def progress(self) -> tuple[float, float]:
        """(d, Perr): the hip centre's displacement along the initial heading since the start and its signed
        lateral offset from the walking line (+ left) after the last tick, m."""
    @property
    def metrics(self) -> Metrics:
        """The metrics so far, as `Rollout.metrics` (NaN for a metric whose input was never given)."""

@final
class Controller:
    """The CPG controller of the paper: sole forces -> feedback (eqs. 9-14) -> Matsuoka network (eqs. 1-3) ->
    pattern generator (eqs. 4-8) -> leg IK -> servo targets, one control period per `step`. cpgwalk's own
    episode runs this same Rust controller, so driving a `Simulation` with it reproduces `cpgwalk.walk`
    bit for bit.

    Args:
        params: a `WalkParams` or a preset name; `None` = the `walk` preset.
        model: the robot whose legs and joint limits the IK uses; `None` = the built-in robot.
        control_period: s (default 8 ms, the paper's: `CONTROL_PERIOD`).
        stand_time, ramp_time: s, the start-up: standing, then amplitudes ramped from 0 to 1.
        init_perturbation: a, each oscillator inner state u_i starts moved by U(-a, a) drawn from the
            `reset` seed, as in an episode.
        gyro_balance: the gyro balance pathway's gains times ROBOTIS OP3's (hip roll 0.35, knee 0.3, ankle
            pitch 0.9, ankle roll 0.7; each joint target moves by 0.05 x gain x the torso's rate about its
            axis, against the rotation); 0 (the default) is the paper's controller. `step`'s `gyro` feeds it.

    Raises:
        InvalidParameterError: a parameter out of range or an unknown preset name.
        ParameterTypeError: `params` of the wrong type.
    """

    def __new__(
        cls,
        params: WalkParams | str | None = None,
        model: Model | None = None,
        *,
        control_period: float = ...,
        stand_time: float = 0.5,
        ramp_time: float = 1.0,
        init_perturbation: float = 0.01,
        gyro_balance: float = 0.0,
    ) -> Controller: ...
    def reset(self, seed: int = 0) -> None:
        """Back to the start (time 0, standing); `seed` draws the oscillator's initial state as an episode of
        that seed does.
        """
    def step(
        self, sole_forces: ArrayLike, time: float | None = None, gyro: ArrayLike | None = None
    ) -> NDArray[np.float64]:
        """One control period: reads the (2, 4) sole forces, N (feet left, right x the four corners, as
        `Simulation.sole_forces`), and returns the (12,) servo targets, rad, to hold until the next step.
        `time` (s since `reset`), if given, is when the forces were read: it must be the controller's own
        clock (`time`) within half a control period, a check that the caller steps once per period.

        `gyro` (3,) rad/s, the torso's rate in its own frame (`Observation.imu_gyro`), feeds the gyro balance
        when it is on.

        Raises:
            InvalidParameterError: wrong shape, non-finite forces or rate, or `time` off the controller's clock.
        """
    def set_params(self, params: WalkParams | str) -> None:
        """Replaces the walking parameters from the next step on, keeping the oscillator's state."""
    @property
    def params(self) -> WalkParams:
        """The walking parameters in use."""
    @property
    def time(self) -> float:
        """The controller's clock, s since `reset` (one control period per step)."""
    @property
    def control_period(self) -> float:
        """Control period, s."""
    @property
    def weight(self) -> float:
        """Body weight m g of the model, N: the feedback divides the sole forces by it."""
    @property
    def u(self) -> NDArray[np.float64]:
        """(6,) oscillator inner states u_i now."""
    @property
    def v(self) -> NDArray[np.float64]:
        """(6,) oscillator adaptation states v_i now."""
    @property
    def outputs(self) -> NDArray[np.float64]:
        """(6,) oscillator outputs o_i = max(u_i, 0) now."""
    @property
    def command(self) -> NDArray[np.float64] | None:
        """(5,) the last step's commanded trajectories `[PLX, PRX, PLZ, PRZ, PCOHY]`, m (ramped); `None`
        before the first step.
        """
    @property
    def feed(self) -> NDArray[np.float64] | None:
        """(6,) the last step's feedback terms fed to the neurons (eqs. 9-14, ramped; zero without feedback);
        `None` before the first step.
        """
    @property
    def targets(self) -> NDArray[np.float64] | None:
        """(12,) the last step's servo targets, rad; `None` before the first step."""
    def stand_targets(self) -> NDArray[np.float64]:
        """(12,) servo targets of the gait's standing posture (ankles below the hips at Zc), rad."""
    @property
    def reach_clamps(self) -> int:
        """Ankle targets moved onto the leg's reachable shell since `reset`."""
    @property
    def limit_clamps(self) -> int:
        """Joint targets clamped into the joint limits since `reset`."""

@final
class Simulation:
    """The robot on flat ground, stepped one control period at a time (the low-level interface).

    Starts standing on the nominal posture (ankles below the hips at `stand_height`). Keyword options, each
    defaulting to the core's value: `physics` (a profile name, default "accurate"), `dt` s,
    `control_period` s (a multiple of `dt`), `solver_iterations`, `stabilization_iterations`,
    `servo_solver`, `collisions`, `friction`, `gravity` m/s^2, `sensor_noise` N, `friction_jitter`,
    `stand_height` m (hip-centre-to-ankle height of the starting posture, 0.20), `fixed_base` (hold the
    torso in the air: a test mode), `fixed_base_lift` m. Unknown options raise `ParameterTypeError`,
    values out of range `InvalidParameterError`.
    """

    def __new__(cls, model: Model | None = None, **options: Any) -> Simulation: ...
    def reset(self, seed: int = 0) -> None:
        """Back to the standing posture at t = 0; `seed` drives the sensor noise and friction jitter."""
    def step(self, joint_targets: ArrayLike) -> Observation:
        """Holds the (12,) servo targets (rad, clamped into the joint limits) for one control period; returns
        the `Observation`.

        Raises:
            InvalidParameterError: wrong shape or non-finite targets.
            SimulationError: the physics state stopped being finite.
        """
    def replay(self, joint_targets: ArrayLike, max_speed: float = 100.0) -> Replay:
        """Steps once per row of the `(T, 12)` servo targets (rad) with the GIL released, the same as `step`
        in a loop (bit-identical); returns the rows simulated as a `Replay`.

        Raises:
            InvalidParameterError: wrong shape or a non-finite target (named by row), `max_speed` <= 0.
        """
    def observe(self) -> Observation:
        """The observation now, without stepping."""
    def sole_forces(self) -> NDArray[np.float64]:
        """(2, 4) sole sensor forces of the last control period, N."""
    def joint_angles(self) -> NDArray[np.float64]:
        """(12,) measured joint angles, rad."""
    def link_poses(self) -> NDArray[np.float64]:
        """(L, 7) every link's pose `[x, y, z, qx, qy, qz, qw]` in the world frame (order: `link_names`)."""
    def ankle_positions(self) -> NDArray[np.float64]:
        """(2, 3) measured ankle centres in the pelvis frame, m (left, right)."""
    def stand_posture(self) -> NDArray[np.float64]:
        """(12,) joint angles of the starting posture, rad."""
    def servo_torques(self) -> NDArray[np.float64]:
        """(12,) torques the servo loops ask for now, clamp(kp (q* - q) - kd qdot, +-limit), N m."""
    def apply_force(self, force: ArrayLike) -> None:
        """Pushes the torso with a (3,) world-frame force, N, until `clear_forces`."""
    def clear_forces(self) -> None:
        """Removes the external force."""
    @property
    def servo_params(self) -> dict[str, Any]:
        """The servo and joint constants the world uses, per leg joint (joint order): arrays (12,) of `kp`,
        `kd`, `armature`, `damping`, `friction`, `effort` (torque limit), `velocity`, `lower`, `upper`, and
        `torque_model`, a list of names ("constant" or "dc_motor").
        """
    @property
    def time(self) -> float:
        """Simulated time, s."""
    @property
    def total_mass(self) -> float:
        """Total mass of the robot, kg."""
    @property
    def dt(self) -> float:
        """Physics time step, s."""
    @property
    def control_period(self) -> float:
        """Control period, s."""
    @property
    def link_names(self) -> list[str]:
        """Every link (row order of `link_poses`)."""
    @property
    def joint_names(self) -> list[str]:
        """The 12 leg joints (column order of the joint arrays)."""

# --- optimize ---
# Callable, Any, np, ArrayLike and NDArray come from the imports above (qea and ik sections).

def optimize_defaults() -> dict[str, Any]:
    """`names` (every optimizable name), `default` (the paper's eight) and `bounds` (name -> default
    `(lo, hi)`, cm for ax, ay, az, zc).
    """

def perturbation_sets() -> dict[str, dict[str, Any]]:
    """The named perturbation sets: name -> the value of each perturbation option (SI units)."""

def check_episode_options(options: dict[str, Any]) -> None:
    """Converts and checks a dict of episode options as every episode does (`EpisodeOptions.__post_init__` calls
    it, so a bad value is refused where it is written): a `ParameterTypeError` naming the field for a wrong
    type, an `InvalidParameterError` naming field and value for one out of range.
    """

CONTROL_PERIOD: float

def physics_profile(name: str) -> dict[str, Any]:
    """The settings of the physics profile `name`, as in `physics_profiles`.

    Raises:
        InvalidParameterError: an unknown name (the error, naming `physics`, lists the profiles).
    """

def episode_defaults() -> dict[str, Any]:
    """Every episode option's default, under the names of the Python `EpisodeOptions` (`dt`, `friction`,
    `steps`, ...): `hsr_sim::options::EpisodeOptions::default()` resolved (the `accurate` profile, the
    `nominal` perturbations).
    """

def physics_profiles() -> dict[str, dict[str, Any]]:
    """The named physics profiles: name -> their settings (`dt` s, `solver_iterations`,
    `stabilization_iterations`, `servo_solver` "motor"|"implicit", `collisions` "all"|"feet").
    """

@final
class EpisodeScore:
    """One episode of a scored candidate: its seed, eq. (15) `fitness`, end reason, metrics and, for an
    episode that could not be simulated, the error.
    """

    seed: int
    """The episode seed."""
    fitness: float
    """Eq. (15) of this episode."""
    end_reason: str
    """Why it ended."""
    metrics: Metrics
    """Its metrics."""
    error: str | None
    """The error of an episode that could not be simulated (scored as a numerical failure)."""

@final
class RescoredCandidate:
    """A candidate of the search re-scored on the re-scoring profile with full episodes."""

    x: NDArray[np.float64]
    """The candidate vector."""
    search_fun: float
    """Its fitness in the search."""
    fun: float
    """Its fitness re-scored."""
    metrics: Metrics
    """Its mean metrics re-scored."""
    episodes: list[EpisodeScore]
    """Its re-scored episodes."""
    validation_fun: float | None
    """Its fitness in the validating engine (`None` without validation)."""
    validation_metrics: Metrics | None
    """Its mean metrics in the validating engine (`None` without validation)."""
    validation_episodes: list[EpisodeScore]
    """Its episodes in the validating engine (empty without validation)."""

@final
class OptimizeResult:
    """The outcome of `cpgwalk.optimize`: the optimizer's result fields plus the walking set-up. `save(path)` writes
    `best.json` (`cpgwalk walk --params best.json` replays it).
    """

    x: NDArray[np.float64]
    """The best candidate vector over `names` (cm for ax, ay, az, zc)."""
    fun: float
    """Its fitness in the search (eq. 15, mean over its episodes; lower is better)."""
    nit: int
    """Generations evaluated (generation 0 included)."""
    nfev: int
    """Candidates evaluated (each `episodes_per_candidate` episodes)."""
    stop_reason: str
    """Why the run ended: "generations", "evaluations", "target" or "stopped" (Ctrl-C)."""
    history: History
    """Per-generation history."""
    resolution: NDArray[np.float64]
    """The optimizer's smallest step per name: the QEA's (hi - lo) / (2**bits - 1), 0 for a continuous optimizer."""
    params: WalkParams
    """The best candidate's walking parameters."""
    names: tuple[str, ...]
    """The optimized names, in the order of `x`."""
    bounds: dict[str, tuple[float, float]]
    """`name -> (lo, hi)` as optimized."""
    metrics: Metrics
    """The best candidate's search metrics (the mean over its episodes)."""
    episodes: list[EpisodeScore]
    """The best candidate's search episodes."""
    rescored: list[RescoredCandidate]
    """With re-scoring: the re-scored candidates, best search fitness first. The result is the one with
    the best re-scored fitness.
    """
    rescore_fun: float | None
    """The result's fitness re-scored (`None` without re-scoring)."""
    rescore_metrics: Metrics | None
    """The result's mean metrics re-scored (`None` without re-scoring)."""
    reevaluation_fun: float | None
    """The result's fitness on fresh episodes (`None` without re-evaluation)."""
    reevaluation_fall_rate: float | None
    """The share of the re-evaluation episodes that fell (`None` without re-evaluation)."""
    reevaluation_metrics: Metrics | None
    """The result's mean metrics on fresh episodes (`None` without re-evaluation)."""
    reevaluation_episodes: list[EpisodeScore]
    """The re-evaluation episodes (empty without re-evaluation)."""
    search_stats: dict[str, Any]
    """What the search simulated: `episodes`, `simulated_s`, `full_length_s`, `saved_share`, `ends`."""
    seed: int
    """The run seed."""
    settings: dict[str, Any]
    """The set-up (weights, names, bounds, base, model, episode seeds and options, QEA, re-scoring)."""
    def to_dict(self) -> dict[str, Any]:
        """The `best.json` record as a dict (non-finite numbers are `None`)."""
    def to_json(self, indent: int | None = 2) -> str:
        """The `best.json` text."""
    def save(self, path: str | os.PathLike[str]) -> str | os.PathLike[str]:
        """Writes `to_json()` to `path` (`cpgwalk walk --params PATH` replays the best gait);
        returns the path.
        """

def optimize_walk(
    params: WalkParams | None,
    options: dict[str, Any],
    *,
    names: list[str] | None = None,
    bounds: list[tuple[str, tuple[float, float]]] | None = None,
    kx: float | None = None,
    ky: float | None = None,
    fall_penalty: float | None = None,
    episodes_per_candidate: int | None = None,
    generations: int | None = None,
    population: int | None = None,
    bits: int | None = None,
    seed: int = 0,
    threads: int | None = None,
    qea_options: dict[str, Any] | None = None,
    checkpoint: str | None = None,
    resume: str | None = None,
    progress: Callable[[GenerationRecord], object] | None = None,
    model: Model | None = None,
    rescore_top: int = 0,
    rescore_options: dict[str, Any] | None = None,
    reevaluate: int = 0,
    reevaluate_options: dict[str, Any] | None = None,
    seed_schedule: str | None = None,
    evaluator: Callable[[str, NDArray[np.float64], list[int]], dict[str, Any]] | None = None,
    optimizer: Any = None,
    target: float | None = None,
    max_evaluations: int | None = None,
    validator: Callable[[str, NDArray[np.float64], list[int]], dict[str, Any]] | None = None,
    validator_name: str | None = None,
    rescore_episodes: int | None = None,
) -> OptimizeResult:
    """The walking optimization: the QEA (or the ask/tell object `optimizer`) on eq. (15) of simulated episodes;
    the GIL is released except in the per-generation callback and the optimizer's calls. An argument left
    `None` takes the core's default.
    """

def walking_objective(
    x: ArrayLike,
    params: WalkParams | None,
    options: dict[str, Any],
    *,
    names: list[str] | None = None,
    bounds: list[tuple[str, tuple[float, float]]] | None = None,
    kx: float | None = None,
    ky: float | None = None,
    fall_penalty: float | None = None,
    episodes_per_candidate: int | None = None,
    seed: int = 0,
    threads: int | None = None,
    model: Model | None = None,
    evaluator: Callable[[str, NDArray[np.float64], list[int]], dict[str, Any]] | None = None,
) -> NDArray[np.float64]:
    """Eq. (15) of each row of `x` (n, D; cm for lengths) in parallel, with the same code path as the
    optimization.
    """

def setup_model_source(setup: str) -> str:
    """The model source of a driver's set-up (what a worker loads, `cpgwalk.parallel.worker_model`).

    Raises:
        InvalidParameterError: `setup` is not a set-up of this cpgwalk.
    """

def setup_candidate(setup: str, x: list[float], model: Model) -> tuple[WalkParams, dict[str, Any]]:
    """What another physics engine needs to score candidate `x` (one row, vector units: cm for ax, ay, az, zc) of
    the driver's `setup` as the driver would: its walking parameters and the episode options (a dict of
    `EpisodeOptions` fields), on the worker's `model` (checked against the setup's fingerprint).

    Raises:
        InvalidParameterError: `x` outside the setup's bounds, or not a setup of this cpgwalk.
        ModelError: the worker's model differs from the driver's.
    """

def setup_fitness(setup: str, end_reason: str, metrics: Metrics, model: Model) -> float:
    """Eq. (15) of one episode under the driver's `setup` weights, from its end reason and metrics (an episode
    simulated elsewhere, e.g. in MuJoCo, judged by `EpisodeJudge`): the same `cpg_core::fitness` as the
    driver's own episodes (`model`: the worker's, checked against the setup's fingerprint).

    Raises:
        InvalidParameterError: an unknown end reason, or not a setup of this cpgwalk.
    """

def score_episodes(
    setup: str,
    x: ArrayLike,
    seeds: list[int],
    model: Model,
    threads: int | None = None,
) -> dict[str, Any]:
    """Worker side of `cpgwalk.parallel`: scores row `i` of `x` (n, D) on `seeds[i]` with the objective of
    the driver's `setup` on the worker's `model` (checked against the setup's fingerprint), with the GIL
    released and `threads` threads (`None` = 1: a worker is one core). Returns a dict of `seed`,
    `fitness` (n,), `end_reason` (n strings), `ticks` (n,), `metrics` (n, M) in `Metrics.keys()` order
    and `error` (n, None or the message of an episode that could not be simulated).
    """

def _metrics_from_values(values: list[float]) -> Metrics:
    """The `Metrics` of `values` in `Metrics.keys()` order (the unpickler of `Metrics`)."""

def _rollout_from_fields(d: dict[str, Any]) -> Rollout:
    """The unpickler of `Rollout`: the fields of `Rollout.__reduce__`, arrays read-only again."""
