"""Data collection: each object type alone in an empty room, trying each action at random.

Per attempt the object is put at a random pose with a random yaw, away from the walls, the
action's parameters are drawn from a broad proposal, the action is executed in physics, and the
parameters (in the object's own planar frame) and the outcome are recorded.

- pickup: the agent is drawn uniformly over a disc of radius ``PICK_RADIUS`` around the object with
  a uniform heading; params = that agent pose in the object's planar frame; success = World.pickup
  ok. (Visibility range 1.5 m and a 90 deg field of view make about 14% of these succeed.)
- drop: the object is held by an agent at a random pose, with the hand at a height drawn uniformly
  from [min_hand_height, min(max_hand_height, object height + DROP_SPAN)] -- a span relative to the
  object's perceivable size, never its grip -- and dropped. params = the agent pose in the planar
  frame of the pose it came to rest at, plus dz = hand height - resting centre z: the inverse
  question the planner asks. Success = it rests upright (cosine > cos 15 deg) on the floor. A drop
  the world refuses (the held object would hit the floor: hand too low for the grip) fails.

Seeding: each (seed, type, action, purpose) gets its own generator from
``SeedSequence([seed, key(type), key(action), key(purpose)])``, with stable keys hashed from the
names, so a type's data does not depend on which other types are learned alongside it. That
generator spawns the World's (release noise) and the proposal's children.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from afford.affordances.models import SPACES
from afford.config import Catalogue, WorldConfig
from afford.geometry.poses import AgentPose, Pose, planar_to_local, planar_to_world
from afford.scene import ObjectSpec, SceneSpec

OBJECT = "object"
PICK_RADIUS = 2.0  # m: the pickup proposal's disc around the object
DROP_SPAN = 0.4  # m: the drop proposal's hand heights reach this far above the object's height
WALL_MARGIN = 2.5  # m from a wall the object (pickup) or agent (drop) keeps in collection
UPRIGHT_COS = math.cos(math.radians(15.0))
FLOOR_TOLERANCE = 0.01  # m above its half height a resting object still counts as on the floor


def _key(name: str) -> int:
    return int.from_bytes(hashlib.sha256(name.encode()).digest()[:8], "little")


def generator_for(seed: int, object_type: str, action: str, purpose: str) -> np.random.Generator:
    ss = np.random.SeedSequence([int(seed), _key(object_type), _key(action), _key(purpose)])
    return np.random.Generator(np.random.PCG64(ss))


def empty_room(catalogue: Catalogue, object_type: str, world: WorldConfig) -> SceneSpec:
    """The object alone on the floor of an empty room, the agent in a corner."""
    if object_type not in catalogue.objects:
        raise KeyError(object_type)
    half_z = catalogue.objects[object_type].half_extents[2]
    corner = world.room_size / 2 - 0.5
    return SceneSpec(
        furniture=(),
        objects=(ObjectSpec(OBJECT, object_type, Pose.from_xyz_yaw(0.0, 0.0, half_z)),),
        agent=AgentPose(-corner, -corner, 0.0),
        room_size=world.room_size,
    )


def central_half_width(world: WorldConfig, margin: float) -> float:
    """Half width of the square, centred in the room, that stays `margin` from every wall (at
    least a quarter of the room's half width)."""
    half = world.room_size / 2
    return max(half - margin, half / 4)


def drop_height_range(height: float, world: WorldConfig) -> tuple[float, float]:
    lo = world.min_hand_height
    return lo, max(lo, min(world.max_hand_height, height + DROP_SPAN))


def rests_upright_on_floor(pose: Pose, half_z: float) -> bool:
    return pose.upright_cosine() > UPRIGHT_COS and pose.z < half_z + FLOOR_TOLERANCE


@dataclass(frozen=True, eq=False)
class Collection:
    """Every attempt of one (type, action): params (n, d) in the action's frame (NaN where the
    attempt defined none, e.g. a refused drop) and whether it succeeded."""

    object_type: str
    action: str
    params: np.ndarray
    success: np.ndarray
    proposal: Mapping[str, object] = field(default_factory=dict)

    @property
    def attempts(self) -> int:
        return int(self.success.size)

    def successes(self, first: int | None = None) -> np.ndarray:
        """The parameters of the successes among the first `first` attempts (default: all)."""
        n = self.attempts if first is None else min(int(first), self.attempts)
        return self.params[:n][self.success[:n]]

    def prefix(self, first: int) -> Collection:
        return Collection(self.object_type, self.action, self.params[:first], self.success[:first],
                          self.proposal)


def collect(
    catalogue: Catalogue,
    object_type: str,
    action: str,
    attempts: int,
    *,
    seed: int,
    world: WorldConfig | None = None,
    on_attempt: Callable[[], None] | None = None,
) -> Collection:
    """Try `action` on `object_type` `attempts` times in an empty room."""
    from afford.sim import World  # pybullet only here

    world = world or WorldConfig()
    if action not in SPACES:
        raise ValueError(f"unknown action {action!r} (known: {', '.join(SPACES)})")
    if attempts <= 0:
        raise ValueError(f"attempts must be positive, got {attempts}")
    kind = catalogue.objects[object_type]
    rng = generator_for(seed, object_type, action, "collect")
    world_rng, rng = rng.spawn(2)
    d = SPACES[action].dimension
    params = np.full((attempts, d), np.nan)
    success = np.zeros(attempts, dtype=bool)
    half_z = kind.half_extents[2]
    with World(empty_room(catalogue, object_type, world), catalogue, world, rng=world_rng) as w:
        if action == "pickup":
            a = central_half_width(world, WALL_MARGIN)
            proposal = {"object_xy": f"uniform in [-{a:g}, {a:g}]^2", "object_yaw": "uniform",
                        "agent": f"uniform over a disc of radius {PICK_RADIUS:g} m around the object",
                        "agent_yaw": "uniform"}
            for i in range(attempts):
                x, y = rng.uniform(-a, a, size=2)
                obj_yaw = rng.uniform(-math.pi, math.pi)
                r = PICK_RADIUS * math.sqrt(rng.uniform())
                theta, yaw = rng.uniform(-math.pi, math.pi, size=2)
                w.set_object_pose(OBJECT, Pose.from_xyz_yaw(x, y, half_z, obj_yaw))
                local = AgentPose(r * math.cos(theta), r * math.sin(theta), float(yaw))
                agent = planar_to_world(local, (x, y), obj_yaw)
                w.set_agent(agent)
                ok = w.pickup(OBJECT).ok
                rel = planar_to_local(agent, (x, y), obj_yaw)
                params[i] = (rel.x, rel.y, rel.yaw)
                success[i] = ok
                if on_attempt is not None:
                    on_attempt()
        else:
            b = central_half_width(world, WALL_MARGIN - 1.0)
            lo, hi = drop_height_range(kind.size[2], world)
            proposal = {"agent_xy": f"uniform in [-{b:g}, {b:g}]^2", "agent_yaw": "uniform",
                        "hand_height": f"uniform in [{lo:g}, {hi:g}] m"}
            for i in range(attempts):
                x, y = rng.uniform(-b, b, size=2)
                yaw = rng.uniform(-math.pi, math.pi)
                height = rng.uniform(lo, hi)
                w.set_object_pose(OBJECT, Pose.from_xyz_yaw(0.0, 0.0, half_z))
                agent = AgentPose(float(x), float(y), float(yaw))
                w.set_agent(agent)
                w.hold(OBJECT, height)
                if w.drop(height).ok:
                    rest = w.object_pose(OBJECT)
                    rel = planar_to_local(agent, rest.xy, rest.yaw)
                    params[i] = (rel.x, rel.y, rel.yaw, height - rest.z)
                    success[i] = rests_upright_on_floor(rest, half_z)
                else:
                    w.set_object_pose(OBJECT, Pose.from_xyz_yaw(0.0, 0.0, half_z))
                if on_attempt is not None:
                    on_attempt()
    return Collection(object_type, action, params, success, proposal)
