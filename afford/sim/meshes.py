"""Mesh objects from the data inside the pybullet wheel: their geometry and mass properties.

Pure numpy/scipy (no pybullet): reads a Wavefront OBJ, applies the catalogue's scale and upright
rotation, and computes what the simulator needs and perception may not see.

- The **object frame** of a mesh is the centre of its axis-aligned bounding box after scaling and
  rotation, with the rotated mesh's axes: so a mesh object, like a box, has pose = box centre,
  and `half_extents` = the box's. This is what perception reports (AI2-Thor's bounding box).
- The **mass properties** are those of the collision shape pybullet builds from the file: each
  part of the OBJ (`o`/`g` groups) becomes a convex hull, so mass is spread with uniform density
  over the union of those hulls. The centre of mass and the inertia tensor (about it, in the
  object frame) come from the hulls' tetrahedra. Products of inertia are dropped when the body
  is built (pybullet takes a diagonal); `MeshGeometry.inertia` keeps the full tensor.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial import ConvexHull, QhullError
from scipy.spatial.transform import Rotation

MIN_PART_POINTS = 4


def data_path() -> Path:
    """The directory of `pybullet_data` (imported lazily: it is a plain data package)."""
    import pybullet_data

    return Path(pybullet_data.getDataPath())


@dataclass(frozen=True)
class MeshGeometry:
    """A mesh in its object frame (box centre), with the mass properties per unit mass."""

    path: Path
    scale: tuple[float, float, float]
    upright: tuple[float, float, float]  # roll, pitch, yaw applied to the scaled file mesh
    offset: tuple[float, float, float]  # object frame origin in the rotated, scaled file frame
    half_extents: tuple[float, float, float]
    volume: float  # m^3 of the union of the parts' convex hulls (overlaps counted twice)
    com: tuple[float, float, float]  # centre of mass in the object frame
    inertia: np.ndarray  # 3x3 inertia tensor per kg about the centre of mass, object axes

    @property
    def orientation(self) -> tuple[float, float, float, float]:
        """The upright rotation as a quaternion (x, y, z, w)."""
        return tuple(float(v) for v in Rotation.from_euler("xyz", self.upright).as_quat())


def read_obj_parts(path: Path) -> list[np.ndarray]:
    """Vertex arrays of each part (`o` or `g` group) of an OBJ file, as pybullet splits them."""
    vertices: list[list[float]] = []
    parts: list[set[int]] = [set()]
    for line in path.read_text(errors="ignore").splitlines():
        if line.startswith("v "):
            vertices.append([float(x) for x in line.split()[1:4]])
        elif line.startswith(("o ", "g ")):
            if parts[-1]:
                parts.append(set())
        elif line.startswith("f "):
            for token in line.split()[1:]:
                index = int(token.split("/")[0])
                parts[-1].add(index - 1 if index > 0 else len(vertices) + index)
    v = np.asarray(vertices, dtype=float)
    if not len(v):
        raise ValueError(f"{path}: no vertices")
    out = [v[sorted(p)] for p in parts if len(p) >= MIN_PART_POINTS]
    return out or [v]


def _hull_properties(points: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Volume, centroid and second moment (sum of r r^T dV about the origin) of a convex hull.

    The hull is cut into tetrahedra (apex = the mean of its vertices). The terms of every
    tetrahedron are computed at once, then added in order with cumulative sums, which add left
    to right exactly as a loop does: the result is the same, bit for bit, as summing them one by
    one (tested), at a fraction of the cost (this ran once per mesh type in every worker)."""
    try:
        hull = ConvexHull(points)
    except QhullError:  # flat or degenerate part: no volume
        return 0.0, points.mean(axis=0), np.zeros((3, 3))
    apex = points[hull.vertices].mean(axis=0)
    abc = points[hull.simplices]  # (n, 3, 3): each face's three corners
    v = np.abs(np.linalg.det(abc - apex)) / 6.0
    keep = v > 0
    if not keep.any():
        return 0.0, points.mean(axis=0), np.zeros((3, 3))
    v, abc = v[keep], abc[keep]
    tet = np.concatenate([np.broadcast_to(apex, (len(abc), 1, 3)), abc], axis=1)  # (n, 4, 3)
    centroid = tet.mean(axis=1)
    # exact second moment of a tetrahedron: V/20 * (sum_i x_i x_i^T + s s^T), s = sum_i x_i
    s = tet.sum(axis=1)
    moments = (v / 20.0)[:, None, None] * (np.transpose(tet, (0, 2, 1)) @ tet + s[:, :, None] * s[:, None, :])
    vol = float(np.cumsum(v)[-1])
    first = np.cumsum(v[:, None] * centroid, axis=0)[-1]
    second = np.cumsum(moments, axis=0)[-1]
    return vol, first / vol, second


@functools.lru_cache(maxsize=256)
def mesh_geometry(
    relative_path: str, scale: tuple[float, float, float], upright: tuple[float, float, float]
) -> MeshGeometry:
    """Geometry of `relative_path` (under pybullet_data) scaled per axis, then rotated upright."""
    path = data_path() / relative_path
    if not path.is_file():
        raise ValueError(f"no mesh file {relative_path!r} in pybullet_data ({path})")
    rot = Rotation.from_euler("xyz", upright).as_matrix()
    parts = [(p * np.asarray(scale)) @ rot.T for p in read_obj_parts(path)]
    allv = np.vstack(parts)
    lo, hi = allv.min(axis=0), allv.max(axis=0)
    centre = (lo + hi) / 2
    vol = 0.0
    first = np.zeros(3)
    second = np.zeros((3, 3))
    for part in parts:
        v, c, s = _hull_properties(part - centre)
        vol += v
        first += v * c
        second += s
    if vol <= 0:
        raise ValueError(f"mesh {relative_path!r} has no volume")
    com = first / vol
    # inertia per unit mass about the centre of mass: (tr(S) I - S) / V, S taken about the com
    s_com = second / vol - np.outer(com, com)
    inertia = np.trace(s_com) * np.eye(3) - s_com
    return MeshGeometry(
        path=path,
        scale=tuple(float(x) for x in scale),
        upright=tuple(float(x) for x in upright),
        offset=tuple(float(x) for x in centre),
        half_extents=tuple(float(x) for x in (hi - lo) / 2),
        volume=float(vol),
        com=tuple(float(x) for x in com),
        inertia=inertia,
    )
