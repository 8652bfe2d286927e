"""Rerun component columns built straight from numpy arrays, for ``send_columns``.

``Archetype.columns(...)`` validates and converts every field through attrs converters, about 0.3-0.5 ms a
call; a rollout sends some thirty entities, so that overhead alone would rival the simulation time. Wrapping the
arrays in the component batch types with the archetype's own descriptors yields the same columns (same
descriptors, same Arrow types) at a third of the cost. The shapes are checked by the caller (``_check_shapes``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray


def pose_columns(rr: Any, pose: NDArray[np.float64]) -> list[Any]:
    """``Transform3D`` translation and quaternion columns, one row per pose of a (T, 7) array."""
    return [
        rr.ComponentColumn(
            rr.Transform3D.descriptor_translation(), rr.components.Translation3DBatch(np.ascontiguousarray(pose[:, :3]))
        ),
        rr.ComponentColumn(
            rr.Transform3D.descriptor_quaternion(), rr.components.RotationQuatBatch(np.ascontiguousarray(pose[:, 3:]))
        ),
    ]


def scalar_columns(rr: Any, values: NDArray[np.float64]) -> list[Any]:
    """A ``Scalars`` column from a (T,) or (T, N) array: row k holds the N series' values at tick k."""
    v = np.asarray(values, dtype=np.float64)
    v = v.reshape(len(v), -1)
    offsets = np.arange(0, v.size + 1, v.shape[1], dtype=np.int32)
    return [
        rr.ComponentColumn(rr.Scalars.descriptor_scalars(), rr.components.ScalarBatch(v.reshape(-1)), offsets=offsets)
    ]


def arrow_columns(rr: Any, origins: NDArray[np.float64], vectors: NDArray[np.float64]) -> list[Any]:
    """``Arrows3D`` origins and vectors columns from (T, N, 3) arrays: N arrows per row."""
    t, n = origins.shape[:2]
    offsets = np.arange(0, t * n + 1, n, dtype=np.int32)
    return [
        rr.ComponentColumn(
            rr.Arrows3D.descriptor_origins(),
            rr.components.Position3DBatch(np.ascontiguousarray(origins.reshape(-1, 3))),
            offsets=offsets,
        ),
        rr.ComponentColumn(
            rr.Arrows3D.descriptor_vectors(),
            rr.components.Vector3DBatch(np.ascontiguousarray(vectors.reshape(-1, 3))),
            offsets=offsets,
        ),
    ]


def translation_columns(rr: Any, positions: NDArray[np.float64]) -> list[Any]:
    """A ``Transform3D`` translation column, one row per position of a (T, 3) array (no rotation)."""
    return [
        rr.ComponentColumn(
            rr.Transform3D.descriptor_translation(),
            rr.components.Translation3DBatch(np.ascontiguousarray(positions, dtype=np.float64)),
        )
    ]
