"""Catalogue entries for pybullet's `random_urdfs/NNN` objects: many unseen shapes on demand.

pybullet_data ships 1000 random compound meshes (random_urdfs/000 ... 999). Their URDFs give no
usable mass or inertia (every one says 0.1 kg and a unit inertia), so each entry here is built
from the mesh itself: scaled uniformly so that its largest extent is `extent` (a household size),
mass from its collision hulls' volume at `density`, centre of mass and inertia from the mesh (when
the World builds it). Its pivot is its box centre. Nothing is random at call time: the same ids
give the same entries.

The **unseen set** (:data:`UNSEEN_INDICES`, :func:`unseen_types`) is the held-out test of the
generic model: `UNSEEN_COUNT` indices drawn once by a Generator seeded with `UNSEEN_SEED` from the
indices the shipped catalogue does not use, at the URDFs' own scale (every random_urdfs file says
0.015, which makes them 3-15 cm: household sizes, like the catalogue's random_000), mass from the
hulls' volume at `DEFAULT_DENSITY` (the catalogue's random_000 rule). No model is trained on them.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

import numpy as np

from afford.config import Catalogue, ObjectType
from afford.sim.meshes import data_path, mesh_geometry

RANDOM_URDF_COUNT = 1000
DEFAULT_EXTENT = 0.15  # m: the largest side of a household object one hand picks up
DEFAULT_DENSITY = 600.0  # kg/m^3: between wood (500-700) and solid plastic (900-1200), hollow-ish
COLORS = (
    (0.55, 0.7, 0.3, 1.0), (0.3, 0.5, 0.8, 1.0), (0.8, 0.45, 0.3, 1.0), (0.7, 0.6, 0.85, 1.0),
    (0.85, 0.75, 0.35, 1.0), (0.35, 0.7, 0.7, 1.0),
)


UNSEEN_SEED = 20210509  # the seed the unseen list was drawn with (any fixed value; never changed)
UNSEEN_COUNT = 50
CATALOGUE_INDICES = (0,)  # random_urdfs used by the shipped catalogue (random_000): never unseen


MIN_SIDE = 0.01  # m: a thinner object (a 1 mm sheet) neither settles reliably nor is picked up


def draw_unseen(count: int = UNSEEN_COUNT, *, seed: int = UNSEEN_SEED,
                exclude: Iterable[int] = CATALOGUE_INDICES) -> tuple[int, ...]:
    """`count` distinct random_urdfs indices outside `exclude`: a Generator seeded with `seed`
    permutes the free indices, and the first `count` whose box (at the URDF's scale) has no side
    under MIN_SIDE (and whose hulls are solids) are kept, in increasing order. Reads the meshes: slow (about a second)."""
    free = np.setdiff1d(np.arange(RANDOM_URDF_COUNT), np.fromiter(exclude, dtype=int, count=-1))
    if not 0 < count <= free.size:
        raise ValueError(f"cannot draw {count} unseen objects from {free.size} free indices")
    kept: list[int] = []
    for i in np.random.default_rng(seed).permutation(free):
        try:
            geo = mesh_geometry(random_urdf_mesh(int(i)), urdf_scale(int(i)), (0.0, 0.0, 0.0))
        except ValueError:  # a degenerate hull (flat or NaN vertices): no solid to drop
            continue
        if 2 * min(geo.half_extents) >= MIN_SIDE:
            kept.append(int(i))
            if len(kept) == count:
                return tuple(sorted(kept))
    raise ValueError(f"only {len(kept)} random_urdfs objects pass the size rule")


def urdf_scale(index: int) -> tuple[float, float, float]:
    """The mesh scale written in random_urdfs/NNN/NNN.urdf (its collision geometry's)."""
    urdf = data_path() / random_urdf_mesh(index).replace(".obj", ".urdf")
    text = urdf.read_text()
    collision = text[text.index("<collision"):]
    m = re.search(r'scale="([^"]+)"', collision)
    if m is None:
        return (1.0, 1.0, 1.0)
    x, y, z = (float(v) for v in m.group(1).split())
    return (x, y, z)


UNSEEN_INDICES: tuple[int, ...] = (
    66, 67, 83, 85, 86, 109, 119, 137, 156, 183, 199, 205, 222, 282, 289, 337, 353, 369, 390, 449,
    452, 465, 474, 477, 481, 517, 520, 535, 561, 565, 568, 597, 618, 638, 639, 655, 672, 680, 687,
    746, 757, 772, 803, 805, 847, 870, 890, 898, 922, 959,
)
"""The unseen set's indices: ``draw_unseen()``, written out (a test checks it is)."""


def unseen_type(index: int, *, density: float = DEFAULT_DENSITY) -> ObjectType:
    """The unseen set's entry of random_urdfs/`index`: the URDF's scale, mass = hull volume x
    `density`, friction 0.5, restitution 0.1, pivot at the box centre (as random_000's)."""
    mesh = random_urdf_mesh(index)
    scale = urdf_scale(index)
    geo = mesh_geometry(mesh, scale, (0.0, 0.0, 0.0))
    return ObjectType(shape="mesh", mesh=mesh, scale=scale, mass=max(geo.volume * density, 1e-3),
                      friction=0.5, restitution=0.1, color=COLORS[int(index) % len(COLORS)])


def unseen_types(indices: Iterable[int] = UNSEEN_INDICES) -> dict[str, ObjectType]:
    """The unseen set as catalogue entries named random_NNN."""
    return {random_urdf_name(i): unseen_type(i) for i in indices}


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
