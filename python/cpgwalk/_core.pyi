"""Type stubs of the compiled extension ``cpgwalk._core`` (built from ``crates/py_cpg``).

Units: SI (m, s, rad, N) unless a docstring says otherwise. Bad input raises ``ValueError`` naming the
argument; wrong types raise ``TypeError``.
"""

__version__: str

# --- oscillator ---
import typing

WEIGHT_VARIANTS: tuple[str, ...]
"""The weight readings of section 2.2, default first: ``"printed"``, ``"w15"``."""

def paper_weights(variant: str | None = None) -> NDArray[np.float64]:
    """The paper's 6x6 weight matrix (section 2.2), ``W[i, j]`` = weight of neuron j's output on neuron i.

    Args:
        variant: ``"printed"`` (default: as printed) or ``"w15"`` (w1,5 in place of w1,4).

    Raises:
        InvalidParameterError: unknown variant. ParameterTypeError: not a str.
    """

def default_initial_state(n: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The deterministic initial state (u, v) of an n-neuron network: u = 0.1 on even (0-based) neurons.

    Raises:
        InvalidParameterError: n < 1.
    """

@typing.final
class MatsuokaNetwork:
    """A network of N Matsuoka neurons (eqs. 1-3) with state (u, v).

    Args:
        variant: the paper's 6x6 weights in this reading, ``"printed"`` (default) or ``"w15"``.
        weights: an explicit (N, N) array instead (``W[i, j]`` = weight of neuron j on neuron i).
        tau: time constant of u, s (> 0) [0.1575]. tau_prime: time constant of v, s (> 0) [0.198].
        beta: self-inhibition weight (>= 0) [2.5]. u0: tonic input (finite) [1.0].
        u, v: initial state (N,) each; default: u = 0.1 on even (0-based) neurons, v = 0.
        integrator: ``"rk4"`` (default) or ``"euler"``.

    Raises:
        InvalidParameterError: invalid values or shapes, or both variant and weights, naming the argument.
        ParameterTypeError: wrong types.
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
    def variant(self) -> str | None:
        """``"printed"`` or ``"w15"``; None for explicit weights."""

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
COMMANDED_COLUMNS: tuple[str, ...]
"""``("PLX", "PRX", "PLZ", "PRZ", "PCOHY")``: the columns of ``GaitTrajectory.commanded`` and ``Rollout.commanded``."""

GAIT_PRESETS: dict[str, GaitPreset]
"""The paper's parameter sets of the pattern generator by name: ``"sec3.1"``, ``"sec3.2"``, ``"sec3.4"``."""

@typing.final
class GaitPreset:
    """A parameter set of the paper (lengths in cm)."""

    @property
    def name(self) -> str: ...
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
    def a_tau(self) -> float: ...
    @property
    def lateral(self) -> bool: ...
    def __eq__(self, value: object, /) -> bool: ...

@typing.final
class GaitTrajectory:
    """Output of ``PatternGenerator.run``: T rows, the state after each step, as read-only arrays."""

    @property
    def time(self) -> NDArray[np.float64]:
        """(T,) s."""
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
        """(T, 5) PLX, PRX, PLZ, PRZ, PCOHY, m (``COMMANDED_COLUMNS``)."""
    def __len__(self) -> int: ...

@typing.final
class PatternGenerator:
    """The 6-neuron network driving eqs. (4)-(8). Defaults: the section-3.1 preset.

    Args:
        ax, ay, az: amplitudes AX, AY, AZ, cm (finite) [2, 3, 1]. zc: Zc, cm (> 0) [20]. a_tau: A_tau (> 0)
            [1.5].
        lateral: eq. (8) on (False: PCOHY = 0). variant: ``"printed"`` (default) or ``"w15"``. weights: an
            explicit (6, 6) array instead.
        beta, u0, u, v, integrator: as for ``MatsuokaNetwork``.

    Raises:
        InvalidParameterError: invalid values or shapes, naming the argument. ParameterTypeError: wrong types.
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
        """A generator with ``GAIT_PRESETS[name]``'s values; any keyword replaces the preset's value.

        Raises:
            InvalidParameterError: unknown name (or as the constructor).
        """

    def run(self, duration: float, dt: float | None = None) -> GaitTrajectory:
        """floor(duration / dt) steps without feed (GIL released); dt defaults to 1 ms."""

    def step(self, dt: float, feed: ArrayLike | None = None) -> NDArray[np.float64]:
        """One step of dt s with feed (6,); returns (5,) PLX, PRX, PLZ, PRZ, PCOHY, m."""

    def set_state(self, u: ArrayLike, v: ArrayLike) -> None:
        """Replace the oscillator state, (6,) each."""

    @property
    def command(self) -> NDArray[np.float64]:
        """(5,) PLX, PRX, PLZ, PRZ, PCOHY of the current state, m."""

    @property
    def oscillator(self) -> NDArray[np.float64]:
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
    def variant(self) -> str | None:
        """``"printed"`` or ``"w15"``; None for explicit weights."""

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
        InvalidParameterError: wrong shapes or non-finite values, naming the argument.
    """

def derived_forces(fsr_left: ArrayLike, fsr_right: ArrayLike) -> dict[str, float]:
    """FL, FR, FLf, FLb, FRf, FRb, FLl, FLr, FRl, FRr from two (4,) sole readings."""

# --- ik ---
from typing import Literal, overload  # noqa: E402  (section imports; see the markers)

import numpy as np  # noqa: E402
from numpy.typing import ArrayLike, NDArray  # noqa: E402

LEG_JOINT_NAMES: tuple[str, ...]
"""hip_yaw, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll: the column order of every joint array."""

@typing.final
class LegGeometry:
    """Link lengths of one leg, m (validated: finite; thigh, shank > 0; the others >= 0). Defaults: the
    HSR-IX-like (OP3) leg, hip_offset_y 0.035, thigh 0.110, shank 0.110, ankle_height 0.0305."""

    def __new__(
        cls, hip_offset_y: float = ..., thigh: float = ..., shank: float = ..., ankle_height: float = ...
    ) -> LegGeometry: ...
    @property
    def hip_offset_y(self) -> float: ...
    @property
    def thigh(self) -> float: ...
    @property
    def shank(self) -> float: ...
    @property
    def ankle_height(self) -> float: ...
    def __eq__(self, value: object, /) -> bool: ...

def leg_ik(
    ankle_pos: ArrayLike,
    side: str,
    *,
    foot_rotation: ArrayLike | None = None,
    geometry: LegGeometry | None = None,
) -> NDArray[np.float64]:
    """Closed-form leg IK (knee-forward branch), one target or a batch (GIL released for batches).

    Args:
        ankle_pos: (3,) or (n, 3) ankle joint centre in the pelvis frame, m.
        side: "left"/"right"/"l"/"r" (any case).
        foot_rotation: (3, 3) or (n, 3, 3) foot orientation in the pelvis frame; None = level.
        geometry: leg lengths; None = the default (HSR-IX-like) leg.

    Returns:
        (6,) or (n, 6) joint angles, rad.

    Raises:
        UnreachableError: target out of reach (message names the side and the row).
        InvalidParameterError: wrong shape, NaN/inf, non-rotation matrix, unknown side.
        ParameterTypeError: non-numeric input, geometry not a LegGeometry.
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
    """Leg FK: ankle centre (or sole, ``point="sole"``) positions, m, and optionally foot rotations.

    Args:
        joints: (6,) or (n, 6) joint angles, rad.
        side: "left"/"right"/"l"/"r" (any case).
        geometry: leg lengths; None = the default leg.
        point: "ankle" (None) or "sole".
        return_rotation: also return (3, 3) or (n, 3, 3) foot orientations.

    Returns:
        (3,) or (n, 3) positions, m (and the rotations).

    Raises:
        InvalidParameterError: wrong shape, NaN/inf, unknown side or point.
        ParameterTypeError: non-numeric input, geometry not a LegGeometry.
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
    """The OP3 joint limits, (6, 2) rad: lower and upper bound per joint in LEG_JOINT_NAMES order."""

# --- analysis ---
def period(x: ArrayLike, dt: float) -> float:
    """Period (s) of the 1-D signal x sampled every dt s (> 0), from its upward mean-crossings.

    Raises:
        InvalidParameterError: non-finite samples, fewer than 3 samples or fewer than two whole periods.
    """

def phase_lag(a: ArrayLike, b: ArrayLike, dt: float) -> float:
    """Lag (rad, in (-pi, pi]) of b behind a, from the fundamental over a's whole periods.

    Raises:
        InvalidParameterError: as ``period`` for a; b of another length, non-finite or without a's period.
    """

def upward_crossings(x: ArrayLike, dt: float) -> NDArray[np.float64]:
    """Times (s) of the upward mean-crossings of x (5% hysteresis)."""

# --- qea ---
import os  # noqa: E402
from collections.abc import Callable  # noqa: E402
from typing import Any, final  # noqa: E402

# np, ArrayLike and NDArray come from the imports above (ik section).

@final
class History:
    """Every generation, as read-only column arrays."""

    generation: NDArray[np.uint64]
    best: NDArray[np.float64]
    mean: NDArray[np.float64]
    worst: NDArray[np.float64]
    nfev: NDArray[np.uint64]
    wall_time_s: NDArray[np.float64]
    columns: tuple[str, str, str, str, str, str]
    def __len__(self) -> int: ...
    def to_dict(self) -> dict[str, NDArray[Any]]: ...

@final
class GenerationRecord:
    """One generation (the progress callback's argument, a row of :class:`History`)."""

    generation: int
    best: float
    mean: float
    worst: float
    nfev: int
    wall_time_s: float

@final
class QeaResult:
    """The outcome of :func:`qea_minimize` or ``QEA.result()`` (scipy's names)."""

    x: NDArray[np.float64]
    fun: float
    nit: int
    nfev: int
    nan_evaluations: int
    stop_reason: str
    history: History
    resolution: NDArray[np.float64]

HISTORY_COLUMNS: list[str]

@final
class QEA:
    """Han & Kim's Quantum-inspired Evolutionary Algorithm with an ask/tell interface (minimisation).

    Parameters are binary-encoded within ``bounds``: ``x = lo + (hi - lo) * k / (2**bits - 1)``. Every random
    draw is a pure function of (seed, generation, individual). NaN fitness is scored +inf and counted.

    Args:
        bounds: (D, 2) array-like of ``(lo, hi)``, finite, ``lo < hi``.
        bits: Bits per parameter, 1..52.
        population: Number of individuals P, 1..=100000.
        seed: Seed, 0 <= seed < 2**64.
        delta: Rotation angle, rad, in (0, pi/2].
        local_group: Local-migration group size, >= 1.
        local_period: Local migration period in generations (>= 1), ``None`` disables it.
        global_period: Global migration period in generations (>= 1), ``None`` disables it.
        h_epsilon: H-epsilon gate epsilon in (0, 0.5), ``None`` for the plain rotation gate.
        gray: Read the bits as a reflected Gray code.

    Raises:
        InvalidParameterError: An invalid argument, named in the message.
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
        """The population P(t) to evaluate, shape (P, D); pure (the same until ``tell``)."""

    def tell(self, fitness: ArrayLike) -> None:
        """Scores the population ``ask()`` returned, shape (P,), and advances one generation."""

    @property
    def best(self) -> tuple[NDArray[np.float64], float] | None:
        """``(x, fun)`` of the best solution so far, ``None`` before the first ``tell``."""

    @property
    def history(self) -> History:
        """The per-generation history."""

    def result(self, stop_reason: str = "stopped") -> QeaResult:
        """The best solution and history so far."""

    def run(
        self,
        f: Callable[[NDArray[np.float64]], float],
        *,
        generations: int | None = None,
        max_evaluations: int | None = None,
        target: float | None = None,
    ) -> str:
        """Runs generations calling ``f`` on each (D,) row (GIL held) until a criterion holds; returns the stop
        reason ("target", "generations" or "evaluations")."""

    @property
    def generation(self) -> int:
        """Generations told so far."""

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
        """Q-bit angles, rad, shape (P, D * bits); P(bit = 1) = sin(theta)**2."""

    def state_json(self) -> str:
        """The complete state as JSON: a checkpoint that resumes the run exactly."""

    @staticmethod
    def from_state_json(state: str) -> QEA:
        """Restores an optimizer from ``state_json()`` output."""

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
    """Minimises ``f`` over ``bounds`` with the QEA."""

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

    def __new__(
        cls, urdf: str | os.PathLike[str] | None = None, servo: str | os.PathLike[str] | None = None
    ) -> Model: ...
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
    @property
    def visuals(self) -> list[Visual]:
        """Every link's visual elements, links in URDF order."""
    @property
    def sole_sensors(self) -> list[SoleSensor]:
        """The eight sole sensors, left FL, FR, BL, BR then right."""

@final
class Visual:
    """One ``<visual>`` element of a link, as the model loader read it (SI units, link frame)."""

    @property
    def link(self) -> str: ...
    @property
    def leg(self) -> int | None:
        """0 left, 1 right for a leg's links, None for the torso's."""
    @property
    def kind(self) -> Literal["box", "cylinder", "sphere", "capsule", "mesh"]: ...
    @property
    def size(self) -> tuple[float, ...]:
        """Box: full edge lengths; cylinder, capsule: (radius, length); sphere: (radius,); mesh: its scale."""
    @property
    def xyz(self) -> tuple[float, float, float]: ...
    @property
    def quat(self) -> tuple[float, float, float, float]:
        """(qx, qy, qz, qw)."""
    @property
    def rgba(self) -> tuple[float, float, float, float] | None:
        """Material colour in [0, 1] as written, None if the visual names none."""
    @property
    def mesh_filename(self) -> str | None:
        """The mesh ``filename`` as written."""
    @property
    def mesh_path(self) -> str | None:
        """The mesh file, absolute, if found (relative paths in the URDF's folder; not ``package://``)."""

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
    """The URDF text of a built-in model (``"hsr9"``); unknown names raise ValueError."""

@final
class WalkParams:
    """The CPG controller's parameters (AX, AY, AZ, Zc in cm), checked when made."""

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
    def preset(name: str) -> WalkParams: ...
    @staticmethod
    def preset_names() -> list[str]: ...
    @staticmethod
    def from_dict(d: dict[str, Any]) -> WalkParams: ...
    def replace(self, **changes: Any) -> WalkParams: ...
    def to_dict(self) -> dict[str, Any]: ...
    def validate(self) -> WalkParams: ...
    def commanded_gait(self, control_period: float = 0.008) -> dict[str, float]: ...
    def __hash__(self) -> int: ...
    def __reduce__(self) -> tuple[Any, tuple[dict[str, Any]]]: ...
    @property
    def zc_m(self) -> float: ...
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
    """An episode's scalar metrics, by attribute or key (counts as whole floats)."""

    steps: float
    T1: float
    distance: float
    T1_over_d: float
    mean_speed: float
    perr_sum: float
    perr_max: float
    heading_drift: float
    commanded_speed: float
    speed_ratio: float
    duration: float
    ik_reach_clamps: float
    ik_limit_clamps: float
    torque_limited_steps: float
    foot_clearance_min: float
    """Smallest signed distance between the feet after the standing phase, m (negative: overlapping)."""
    def keys(self) -> list[str]: ...
    def to_dict(self) -> dict[str, float]: ...
    def __getitem__(self, key: str, /) -> float: ...
    def __contains__(self, key: str, /) -> bool: ...
    def __len__(self) -> int: ...
    def __iter__(self) -> Any: ...

METRIC_NAMES: list[str]
SENSOR_CORNERS: tuple[str, ...]
FEET: tuple[str, ...]

@final
class Rollout:
    """One walking episode: read-only arrays over T control ticks."""

    time: NDArray[np.float64]
    oscillator: NDArray[np.float64]
    commanded: NDArray[np.float64]
    joint_names: list[str]
    joint_targets: NDArray[np.float64]
    joint_angles: NDArray[np.float64]
    sole_forces: NDArray[np.float64]
    ankle_positions: NDArray[np.float64]
    torso_pose: NDArray[np.float64]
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
    metrics: Metrics
    model_path: str
    params: WalkParams
    @property
    def n_ticks(self) -> int: ...
    def replace(self, **changes: Any) -> Rollout: ...

def walk(params: WalkParams, options: dict[str, Any], seed: int = 0, model: Model | None = None) -> Rollout:
    """One walking episode (GIL released)."""

def walk_many(
    params: list[WalkParams],
    options: dict[str, Any],
    seeds: list[int],
    threads: int | None = None,
    model: Model | None = None,
) -> list[Rollout]:
    """Episodes in parallel (one world each; ``threads`` None or 0 = all cores)."""

@final
class Observation:
    """What the robot senses after a control period."""

    time: float
    joint_angles: NDArray[np.float64]
    joint_velocities: NDArray[np.float64]
    sole_forces: NDArray[np.float64]
    torso_pose: NDArray[np.float64]
    torso_velocity: NDArray[np.float64]

@final
class Replay:
    """What ``Simulation.replay`` simulated, one row per control tick."""

    time: NDArray[np.float64]
    sole_forces: NDArray[np.float64]
    torso_pose: NDArray[np.float64]
    joint_angles: NDArray[np.float64]
    end_reason: str
    message: str

@final
class _EnvCore:
    """One environment's core (``cpgwalk.envs``): ``kind`` "cpg" or "joints"."""

    def __new__(
        cls,
        kind: str,
        params: WalkParams | str | None,
        options: dict[str, Any],
        seed: int = 0,
        model: Model | None = None,
        *,
        action_mode: str | None = None,
        action_scale: float = 0.25,
        joint_scale: float = 0.5,
        forward_weight: float = 100.0,
        lateral_weight: float = 100.0,
        fall_penalty: float = 10.0,
        alive_bonus: float = 0.0,
    ) -> _EnvCore: ...
    def reset(self, seed: int | None = None) -> NDArray[np.float64]: ...
    def step(self, action: ArrayLike) -> tuple[NDArray[np.float64], float, bool, bool, str | None]: ...
    def rollout(self) -> Rollout: ...
    def observation_bounds(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
    @property
    def observation_len(self) -> int: ...
    @property
    def action_len(self) -> int: ...
    @property
    def seed(self) -> int: ...
    @property
    def steps(self) -> int: ...
    @property
    def progress(self) -> tuple[float, float]: ...
    @property
    def time(self) -> float: ...
    @property
    def current_params(self) -> WalkParams: ...

@final
class _VecEnvCore:
    """Many environments' core, stepped in Rust threads with next-step autoreset."""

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
        action_scale: float = 0.25,
        joint_scale: float = 0.5,
        forward_weight: float = 100.0,
        lateral_weight: float = 100.0,
        fall_penalty: float = 10.0,
        alive_bonus: float = 0.0,
    ) -> _VecEnvCore: ...
    def reset(self, seeds: list[int | None]) -> NDArray[np.float64]: ...
    def step(
        self, actions: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_], NDArray[np.bool_], list[str | None]]: ...
    def observations(self) -> NDArray[np.float64]: ...
    def rollout(self, index: int) -> Rollout: ...
    def episode_state(self) -> tuple[NDArray[np.uint32], NDArray[np.float64], NDArray[np.uint64]]: ...
    def observation_bounds(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
    @property
    def num_envs(self) -> int: ...
    @property
    def observation_len(self) -> int: ...
    @property
    def action_len(self) -> int: ...

@final
class Controller:
    """The paper's closed loop (eqs. 9-14, 1-3, 4-8, leg IK), one control period per ``step``.

    Args: ``params`` (a WalkParams or a preset name, default "walk"), ``model`` (default the built-in
    robot), ``control_period`` s, ``stand_time`` s, ``ramp_time`` s, ``init_perturbation`` (u_i moved by
    U(-a, a) from the ``reset`` seed).

    Raises:
        ValueError: A parameter out of range. TypeError: ``params`` of the wrong type.
    """

    def __new__(
        cls,
        params: WalkParams | str | None = None,
        model: Model | None = None,
        *,
        control_period: float = 0.008,
        stand_time: float = 0.5,
        ramp_time: float = 1.0,
        init_perturbation: float = 0.01,
    ) -> Controller: ...
    def reset(self, seed: int = 0) -> None:
        """Back to time 0, standing; ``seed`` draws the oscillator's initial state as an episode's does."""
    def step(self, sole_forces: ArrayLike, time: float | None = None) -> NDArray[np.float64]:
        """(2, 4) sole forces, N -> (12,) servo targets, rad; ``time`` (s) if given must be the clock.

        Raises:
            ValueError: Wrong shape, non-finite forces, or ``time`` off the controller's clock.
        """
    def set_params(self, params: WalkParams | str) -> None:
        """New walking parameters from the next step on; the oscillator's state is kept."""
    @property
    def params(self) -> WalkParams: ...
    @property
    def time(self) -> float:
        """The controller's clock, s."""
    @property
    def control_period(self) -> float: ...
    @property
    def weight(self) -> float:
        """m g of the model, N."""
    @property
    def u(self) -> NDArray[np.float64]: ...
    @property
    def v(self) -> NDArray[np.float64]: ...
    @property
    def outputs(self) -> NDArray[np.float64]: ...
    @property
    def command(self) -> NDArray[np.float64] | None:
        """(5,) [PLX, PRX, PLZ, PRZ, PCOHY] of the last step, m."""
    @property
    def feed(self) -> NDArray[np.float64] | None:
        """(6,) feedback terms of the last step."""
    @property
    def targets(self) -> NDArray[np.float64] | None:
        """(12,) servo targets of the last step, rad."""
    def stand_targets(self) -> NDArray[np.float64]:
        """(12,) servo targets of the standing posture, rad."""
    @property
    def reach_clamps(self) -> int: ...
    @property
    def limit_clamps(self) -> int: ...

@final
class Simulation:
    """The robot on flat ground, stepped one control period at a time.

    Keyword options: dt (s), control_period (s), solver_iterations, friction, gravity (m/s^2), sensor_noise
    (N), friction_jitter, stand_height (m), fixed_base, fixed_base_lift (m).

    Raises:
        ValueError: An option out of range (e.g. dt <= 0). TypeError: unknown option.
    """

    def __new__(cls, model: Model | None = None, **options: Any) -> Simulation: ...
    def reset(self, seed: int = 0) -> None:
        """Back to the standing posture at t = 0."""
    def step(self, joint_targets: ArrayLike) -> Observation:
        """(12,) servo targets (rad) for one control period; returns the observation.

        Raises:
            ValueError: Wrong shape or non-finite targets. RuntimeError: non-finite physics state.
        """
    def replay(self, joint_targets: ArrayLike, max_speed: float = 100.0) -> Replay:
        """(T, 12) servo targets (rad), one control period per row, GIL released; returns the rows simulated:
        ``time`` (T,), ``sole_forces`` (T, 2, 4), ``torso_pose`` (T, 7), ``joint_angles`` (T, 12), ``end_reason``
        (``"completed"`` or ``"numerical_failure"``) and ``message``.

        Raises:
            ValueError: Wrong shape or a non-finite target (named by row), ``max_speed`` <= 0.
        """
    def observe(self) -> Observation:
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

def perturbation_sets() -> dict[str, dict[str, Any]]:
    """The named perturbation sets: name -> the value of each perturbation option (SI units)."""

def check_episode_options(options: dict[str, Any]) -> None:
    """Converts and checks a dict of episode options as every episode does (``EpisodeOptions.__post_init__`` calls
    it, so a bad value is refused where it is written): a ``ParameterTypeError`` naming the field for a wrong
    type, an ``InvalidParameterError`` naming field and value for one out of range."""

def physics_profiles() -> dict[str, dict[str, Any]]:
    """The named physics profiles: name -> ``dt`` s, ``solver_iterations``, ``stabilization_iterations``,
    ``servo_solver`` ("motor" or "implicit"), ``collisions`` ("all" or "feet")."""

@final
class EpisodeScore:
    """One episode of a scored candidate."""

    seed: int
    fitness: float
    end_reason: str
    metrics: Metrics
    error: str | None

@final
class RescoredCandidate:
    """A search candidate re-scored with full episodes on the re-scoring profile."""

    x: NDArray[np.float64]
    search_fun: float
    fun: float
    metrics: Metrics
    episodes: list[EpisodeScore]

@final
class OptimizeResult:
    """The outcome of the walking optimization (scipy's names); ``save`` writes ``best.json``."""

    x: NDArray[np.float64]
    fun: float
    nit: int
    nfev: int
    stop_reason: str
    history: History
    resolution: NDArray[np.float64]
    params: WalkParams
    names: tuple[str, ...]
    bounds: dict[str, tuple[float, float]]
    metrics: Metrics
    episodes: list[EpisodeScore]
    rescored: list[RescoredCandidate]
    rescore_fun: float | None
    rescore_metrics: Metrics | None
    reevaluation_fun: float | None
    reevaluation_fall_rate: float | None
    reevaluation_metrics: Metrics | None
    reevaluation_episodes: list[EpisodeScore]
    search_stats: dict[str, Any]
    seed: int
    settings: dict[str, Any]
    def to_dict(self) -> dict[str, Any]: ...
    def to_json(self, indent: int | None = 2) -> str: ...
    def save(self, path: str | os.PathLike[str]) -> str | os.PathLike[str]: ...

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
    evaluator: Callable[[dict[str, Any], NDArray[np.float64], list[int]], dict[str, Any]] | None = None,
) -> OptimizeResult:
    """The walking optimization: the QEA on eq. (15) of simulated episodes (GIL released); ``None`` takes the
    core's default."""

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
    evaluator: Callable[[dict[str, Any], NDArray[np.float64], list[int]], dict[str, Any]] | None = None,
) -> NDArray[np.float64]:
    """Eq. (15) of each row of ``x`` (n, D; cm for lengths) in parallel, as :func:`optimize_walk` scores them."""

def score_episodes(
    setup: dict[str, Any],
    x: ArrayLike,
    seeds: list[int],
    model: Model,
    threads: int | None = None,
) -> dict[str, Any]:
    """Worker side of :mod:`cpgwalk.parallel`: row i of ``x`` (n, D) on ``seeds[i]`` with the objective of the
    driver's ``setup``, on the worker's ``model`` (checked against the setup's ``Model.fingerprint``). Returns ``seed``,
    ``fitness`` (n,), ``end_reason``, ``ticks``, ``metrics`` (n, 14) and ``error``."""

def _metrics_from_values(values: list[float]) -> Metrics:
    """The unpickler of :class:`Metrics` (its 14 values in ``Metrics`` order)."""

def _rollout_from_fields(d: dict[str, Any]) -> Rollout:
    """The unpickler of :class:`Rollout` (the fields of ``Rollout.__reduce__``, arrays made read-only)."""
