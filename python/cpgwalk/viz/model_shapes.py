"""The robot's drawable geometry as the simulation's model loader read it: visual shapes per link and the sole sensors.

The URDF is read once, by the Rust loader behind :class:`cpgwalk.Model`, so the viewer draws the model that was
simulated. No Rerun here: the logging code turns these into Rerun archetypes. Box, cylinder and sphere visuals are
drawn as primitives; a mesh visual is kept as the path of its file so the logger can hand it to Rerun's own mesh
loader. Capsules and meshes whose file the loader did not find are not drawn.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from .. import _core
from ..exceptions import MissingFileError
from ..rollout import FEET, SENSOR_CORNERS
from ..sim import Model

ShapeKind = Literal["box", "cylinder", "sphere", "mesh"]
_DRAWN: dict[str, ShapeKind] = {"box": "box", "cylinder": "cylinder", "sphere": "sphere", "mesh": "mesh"}

#: Colour of visuals that name no material (RGBA, 0-255): grey for the body, tinted blue for the left leg's
#: links and red for the right leg's (the foot colours of the plots), so the legs can be told apart.
DEFAULT_RGBA = (175, 180, 188, 255)
SIDE_RGBA = ((140, 170, 225, 255), (225, 150, 140, 255))


@dataclass(frozen=True)
class VisualShape:
    """One ``<visual>`` element of a link, in the link frame.

    Attributes:
        kind: "box", "cylinder", "sphere" or "mesh".
        size: box: full edge lengths (x, y, z), m; cylinder: (radius, length), m, axis along its local z;
            sphere: (radius,), m; mesh: the ``scale`` attribute (sx, sy, sz).
        xyz: origin offset in the link frame, m.
        quat: origin rotation in the link frame, [qx, qy, qz, qw].
        rgba: colour, 0-255.
        mesh_path: the resolved mesh file for ``kind == "mesh"``, else None.
    """

    kind: ShapeKind
    size: tuple[float, ...]
    xyz: tuple[float, float, float]
    quat: tuple[float, float, float, float]
    rgba: tuple[int, int, int, int]
    mesh_path: str | None = None


@dataclass(frozen=True)
class SoleSensors:
    """The four force sensors of one sole.

    Attributes:
        link: the foot link carrying them.
        positions: (4, 3) contact points in that link's frame, m, in ``SENSOR_CORNERS`` order: each sensor
            sphere's lowest point (its centre minus the radius along the link's z), where it meets level ground.
    """

    link: str
    positions: NDArray[np.float64]


@dataclass(frozen=True)
class ModelShapes:
    """What a viewer needs from the model.

    Attributes:
        robot_name: the URDF ``<robot name>``.
        visuals: link name -> its drawn visual shapes (links without any are absent).
        soles: ``FEET`` order (left, right) -> the sole sensors.
    """

    robot_name: str
    visuals: dict[str, list[VisualShape]]
    soles: tuple[SoleSensors, SoleSensors]


#: How the simulation names its built-in model in ``Rollout.model_path`` (``builtin:hsr9``).
BUILTIN_PREFIX = "builtin:"


def load_model_shapes(urdf: str | Path) -> ModelShapes:
    """The visual geometry and sole sensors of a model file.

    Args:
        urdf: path of the URDF file, or a rollout's ``model_path`` (``builtin:hsr9`` is the built-in model).

    Returns:
        The link visuals and sole sensors.

    Raises:
        MissingFileError: no such file (the message says to pass the URDF explicitly).
        ModelError: the file is not a model the simulation can load (names the file and what is wrong).
        InvalidParameterError: an unknown built-in model.
    """
    text = str(urdf)
    if text.startswith(BUILTIN_PREFIX):
        return _load_builtin(text[len(BUILTIN_PREFIX) :])
    path = Path(text)
    if not path.is_file():
        raise MissingFileError(f"model {text!r}: no such URDF file (pass model=<URDF> to draw the robot)")
    path = path.resolve()
    stat = path.stat()
    return _load_cached(str(path), stat.st_mtime_ns, stat.st_size)


@functools.lru_cache(maxsize=4)
def _load_builtin(name: str) -> ModelShapes:
    """The built-in model's shapes, from the URDF text embedded in the extension (works from a wheel)."""
    return model_shapes(Model.from_string(_core.builtin_model_urdf(name)))


@functools.lru_cache(maxsize=16)
def _load_cached(path: str, mtime_ns: int, size: int) -> ModelShapes:
    """Loaded once per file version: logging many rollouts of one model re-reads nothing."""
    del mtime_ns, size  # cache keys only
    return model_shapes(Model(path))


def parse_model_shapes(text: str) -> ModelShapes:
    """Like :func:`load_model_shapes`, from URDF text; relative mesh paths are not found (no folder to look in).

    Raises:
        ModelError: the text is not a model the simulation can load.
    """
    return model_shapes(Model.from_string(text))


def model_shapes(model: Model) -> ModelShapes:
    """The drawable shapes of a loaded model."""
    visuals: dict[str, list[VisualShape]] = {}
    for v in model.visuals:
        kind = _DRAWN.get(v.kind)
        if kind is None or (kind == "mesh" and v.mesh_path is None):
            continue
        rgba = DEFAULT_RGBA if v.leg is None else SIDE_RGBA[v.leg]
        if v.rgba is not None:
            r, g, b, a = (round(min(max(c, 0.0), 1.0) * 255) for c in v.rgba)
            rgba = (r, g, b, a)
        shape = VisualShape(kind=kind, size=v.size, xyz=v.xyz, quat=v.quat, rgba=rgba, mesh_path=v.mesh_path)
        visuals.setdefault(v.link, []).append(shape)
    points = np.zeros((len(FEET), len(SENSOR_CORNERS), 3))
    links = ["", ""]
    for s in model.sole_sensors:
        points[s.foot, s.corner] = s.contact_point
        links[s.foot] = s.link
    points.setflags(write=False)  # shapes may be shared through the load cache
    left, right = (SoleSensors(link=links[f], positions=points[f]) for f in range(len(FEET)))
    return ModelShapes(robot_name=model.name, visuals=visuals, soles=(left, right))
