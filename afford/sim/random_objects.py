"""Catalogue entries for pybullet's `random_urdfs/NNN` objects: many unseen shapes on demand.

pybullet_data ships 1000 random compound meshes (random_urdfs/000 ... 999). Their URDFs give no
usable mass or inertia (every one says 0.1 kg and a unit inertia), so each entry here is built
from the mesh itself: scaled uniformly so that its largest extent is `extent` (a household size),
mass from its collision hulls' volume at `density`, centre of mass and inertia from the mesh (when
the World builds it). Its pivot is its box centre. Nothing is random at call time: the same ids
give the same entries.
"""

from __future__ import annotations

from collections.abc import Iterable

from afford.config import Catalogue, ObjectType
from afford.sim.meshes import data_path, mesh_geometry

RANDOM_URDF_COUNT = 1000
DEFAULT_EXTENT = 0.15  # m: the largest side of a household object one hand picks up
DEFAULT_DENSITY = 600.0  # kg/m^3: between wood (500-700) and solid plastic (900-1200), hollow-ish
COLORS = (
    (0.55, 0.7, 0.3, 1.0), (0.3, 0.5, 0.8, 1.0), (0.8, 0.45, 0.3, 1.0), (0.7, 0.6, 0.85, 1.0),
    (0.85, 0.75, 0.35, 1.0), (0.35, 0.7, 0.7, 1.0),
)


def random_urdf_name(index: int) -> str:
    return f"random_{index:03d}"


def random_urdf_mesh(index: int) -> str:
    """The OBJ of random_urdfs/NNN, relative to pybullet_data."""
    if not 0 <= int(index) < RANDOM_URDF_COUNT:
        raise ValueError(f"random_urdfs index {index} outside 0..{RANDOM_URDF_COUNT - 1}")
    return f"random_urdfs/{int(index):03d}/{int(index):03d}.obj"


def random_urdf_type(
    index: int,
    *,
    extent: float = DEFAULT_EXTENT,
    density: float = DEFAULT_DENSITY,
    friction: float = 0.5,
    restitution: float = 0.1,
) -> ObjectType:
    """The catalogue entry of random_urdfs/`index`, its largest side `extent` metres."""
    mesh = random_urdf_mesh(index)
    if not (data_path() / mesh).is_file():
        raise ValueError(f"pybullet_data has no {mesh}")
    unit = mesh_geometry(mesh, (1.0, 1.0, 1.0), (0.0, 0.0, 0.0))
    factor = extent / (2 * max(unit.half_extents))
    scale = (factor, factor, factor)
    geo = mesh_geometry(mesh, scale, (0.0, 0.0, 0.0))
    return ObjectType(
        shape="mesh",
        mesh=mesh,
        scale=scale,
        mass=max(geo.volume * density, 1e-3),
        friction=friction,
        restitution=restitution,
        color=COLORS[int(index) % len(COLORS)],
    )


def random_urdf_types(indices: Iterable[int], **kwargs) -> dict[str, ObjectType]:
    """Entries named random_NNN for each index (keyword arguments as random_urdf_type's)."""
    return {random_urdf_name(i): random_urdf_type(i, **kwargs) for i in indices}


def with_objects(catalogue: Catalogue, objects: dict[str, ObjectType]) -> Catalogue:
    """The catalogue with `objects` added (an existing name is an error, not an overwrite)."""
    clash = sorted(set(objects) & set(catalogue.objects))
    if clash:
        raise ValueError(f"object types already in the catalogue: {', '.join(clash)}")
    return Catalogue(objects={**catalogue.objects, **objects}, furniture=catalogue.furniture)
