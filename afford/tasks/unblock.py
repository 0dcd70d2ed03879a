"""Task 2: the agent starts boxed in by furniture, with one movable blocker in the only gap; it
must move the blocker out of the way to reach, and pick up, a target beyond it (6 steps)."""

from __future__ import annotations

import math

import numpy as np

from afford.config import Catalogue
from afford.geometry.placement import Region
from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectSpec
from afford.tasks.base import Task, Verdict
from afford.tasks.config import TaskConfig, TaskInstance
from afford.tasks.scenes import WALL_MARGIN, SceneBuilder, SceneError, disc_radius

# The enclosure, in its own frame: the gap faces +x. Pieces: (furniture type, x, y, yaw).
# It is tight: the free floor inside is 1.4 x 1.2 m, so the agent (0.4 m across) has little room
# beside a dropped blocker; a blocker that bounces, rolls or topples away from where it was planned
# can land in the agent's way out or back in the gap.
_ENCLOSURE = (
    ("sofa", -0.1, -1.0, 0.0),  # x in [-1.0, 0.8], y in [-1.4, -0.6]
    ("sofa", -0.1, 1.0, 0.0),
    ("sofa", -1.0, 0.0, math.pi / 2),  # x in [-1.4, -0.6]
    ("bench", 1.0, -0.8, math.pi / 2),  # x in [0.8, 1.2], y in [-1.3, -0.3]
    ("bench", 1.0, 0.8, math.pi / 2),
)
_ENCLOSURE_RADIUS = 2.0  # bounding disc of the whole enclosure
_INTERIOR = ((0.1, 0.0), (0.68, 0.58))  # the free floor inside: centre and half sizes, in the frame
_INTERIOR_REACH = 0.8  # farthest the inside reaches from the frame's origin along either axis
_GAP_X = 1.0  # the gap (0.6 m wide, between the benches) is centred at (1.0, 0) in the frame
_EXIT_OFFSET, _EXIT_RADIUS = 0.5, 0.45  # the disc kept clear beyond the gap (from its centre)
_AGENT_START = ((-0.35, 0.3), (-0.35, 0.35))  # where the agent may start inside (x, y ranges)


class ReachPastBlocker(Task):
    id = 2
    name = "reach past a blocker"
    steps = 6

    def generate(self, config: TaskConfig, catalogue: Catalogue, *, seed: int,
                 rng: np.random.Generator) -> TaskInstance:
        b = SceneBuilder(config, catalogue, rng=rng)
        ex, ey, yaw = _place_enclosure(config, rng)
        c, s = math.cos(yaw), math.sin(yaw)
        gx, gy = ex + _GAP_X * c, ey + _GAP_X * s
        for ftype, fx, fy, fyaw in _ENCLOSURE:
            b.add_furniture(ftype, ex + c * fx - s * fy, ey + s * fx + c * fy, yaw + fyaw)
        (ix, iy), (hx, hy) = _INTERIOR
        centre = (ex + c * ix - s * iy, ey + s * ix + c * iy)
        b.layout.add(*centre, math.hypot(hx, hy))  # nothing else may start inside
        half = (hx, hy) if abs(s) < 0.5 else (hy, hx)  # the frame turns by quarter turns only
        interior = Region("interior", centre, half, 0.0)
        # the blocker fills the gap; the agent stands inside, facing anywhere
        blocker_type = str(rng.choice(config.blockers))
        blocker = f"blocker_{len(b.objects)}"
        size = catalogue.objects[blocker_type].size
        b.objects.append(ObjectSpec(blocker, blocker_type, Pose.from_xyz_yaw(gx, gy, size[2] / 2, yaw)))
        (x0, x1), (y0, y1) = _AGENT_START
        ax, ay = float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1))
        agent = AgentPose(ex + c * ax - s * ay, ey + s * ax + c * ay, float(rng.uniform(-math.pi, math.pi)))
        target = _place_target(b, config, catalogue, (ex, ey, yaw), rng=rng)
        # the floor just beyond the gap stays clear: an extra object there leaves the agent a
        # passage barely wider than itself even once the blocker has moved (seeds 4 and 23 of 20
        # extra objects), so the only way out would be to move a second object too
        b.layout.add(gx + _EXIT_OFFSET * c, gy + _EXIT_OFFSET * s, _EXIT_RADIUS)
        b.scatter_distractors()
        return TaskInstance(config, seed, b.scene(agent), target, interior=interior, blocker=blocker)

    def regions(self, instance: TaskInstance) -> dict[str, Region]:
        return {instance.interior.name: instance.interior}

    def facts(self, instance: TaskInstance) -> list[tuple]:
        return [("Region", instance.interior.name), ("Placeable", instance.blocker, instance.interior.name)]

    def goal(self, instance: TaskInstance) -> tuple:
        return ("Holding", instance.target)

    def judge(self, world, instance: TaskInstance) -> Verdict:
        if world.holding == instance.target:
            return Verdict(True, "holding the target")
        return Verdict(False, f"holding {world.holding or 'nothing'}, not the target")


def _place_enclosure(config: TaskConfig, rng: np.random.Generator) -> tuple[float, float, float]:
    """(x, y, yaw) of an enclosure whose gap opens onto at least 2.2 m of free floor."""
    half = config.world.room_size / 2
    for _ in range(500):
        turn = int(rng.integers(4))
        yaw = turn * math.pi / 2
        lim = half - _ENCLOSURE_RADIUS - WALL_MARGIN
        ex, ey = (float(v) for v in rng.uniform(-lim, lim, size=2))
        gx, gy = ex + _GAP_X * math.cos(yaw), ey + _GAP_X * math.sin(yaw)
        ox, oy = gx + 2.2 * math.cos(yaw), gy + 2.2 * math.sin(yaw)
        if abs(ox) < half - 0.3 and abs(oy) < half - 0.3:
            return ex, ey, yaw
    raise SceneError("could not place the enclosure")


def _place_target(b: SceneBuilder, config: TaskConfig, catalogue: Catalogue,
                  enclosure: tuple[float, float, float], *, rng: np.random.Generator) -> str:
    """The target lies outside, beyond the reach of every pose inside the enclosure."""
    ex, ey, yaw = enclosure
    c, s = math.cos(yaw), math.sin(yaw)
    gx, gy = ex + _GAP_X * c, ey + _GAP_X * s
    reach = config.world.visibility_range + 0.15
    target_type = str(rng.choice(config.targets))
    radius = disc_radius(catalogue.objects[target_type].size)
    for _ in range(200):
        tx, ty = b.layout.sample(radius, rng=rng, margin=0.3, near=(gx, gy, 1.4, 2.2))
        lx, ly = c * (tx - ex) + s * (ty - ey), -s * (tx - ex) + c * (ty - ey)
        inner = _INTERIOR_REACH - config.world.agent_radius
        if math.hypot(max(0.0, abs(lx) - inner), max(0.0, abs(ly) - inner)) > reach:
            return b.add_object(target_type, tx, ty, rng.uniform(-math.pi, math.pi), prefix="target")
    raise SceneError("could not place the target out of reach of the enclosure")
