"""DropHandObject: release the held object from a hand height; physics decides where it lands.

PDDL: ``(drop ?o ?p ?q ?h)``. Judged by its landing error (afford.geometry.landing): a drop that
comes to rest farther than LANDING_TOLERANCE (x-y) from its planned pose missed it. Learned
affordance "drop": the agent pose in the planar frame of the pose the object came to rest at, and
dz = hand height - the centre height it would rest at upright on the floor: the inverse question
the planner asks (its targets are upright poses on a support).

The learning rule is the executor's verdict (``DropRule.ON_TARGET``, the default). A held-out trial
succeeds iff the object comes to rest (settles, no longer held) within LANDING_TOLERANCE x-y of its
target, whatever its orientation: exactly what :meth:`Drop.judge` checks when a plan's drop is
executed, and what Tasks 1 and 4 accept (the footprint in the region). A collection attempt
succeeds iff the object comes to rest, and records where (any orientation; the frame's yaw is the
body's heading with its tilt taken out, :func:`rest_heading`): the affordance is then the density
of the event a plan's execution is judged by. Why: the first two passes required the
object to rest *upright* (``DropRule.UPRIGHT_ON_TARGET``), so learned refused the types that never
land upright from the hand's lowest release (can, mug, teddy, jenga, domino: no success, an
`impossible` model), while hand and careful place them in Task 1 a third to a half of the time and
the executor counts those drops as landed. This rule was changed after seeing those results; the
old one is kept to measure both (docs/learning.md, "Third pass"). Model files name their rule
(``success_rule``) and a file learned under another is refused.

Collection: the object is held by an agent at a random pose, with the hand at a height drawn
uniformly from [min_hand_height, min(max_hand_height, object height + DROP_SPAN)] (a span relative
to the object's perceivable size, never its grip; ``DropLearning(heights="lowest")``: up to
min_hand_height + DROP_SPAN; "chosen", what ``afford learn`` does: a band chosen by a counted
probe, see HEIGHT_SPANS) and dropped. A drop the world refuses (the held
object would hit the floor: hand too low for the grip) fails. Held-out trial: a target rest pose on
the floor; the object is held (at the default hand height) and perceived in the hand; the sampler
proposes one (agent pose, hand height) from that Observation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np

from afford.actions.base import ActionType, Judgement, LearningRoom
from afford.actions.room import WALL_MARGIN, central_half_width
from afford.actions.space import ActionSpace
from afford.config import WorldConfig
from afford.geometry.landing import landing_error
from afford.geometry.poses import AgentPose, Pose, planar_to_local
from afford.scene import Outcome

DROP_SPAN = 0.4  # m: the collection proposal's hand heights reach this far above the object's height


@dataclass(frozen=True)
class Drop:
    obj: str
    pose: Pose  # where it should come to rest
    conf: AgentPose
    hand_height: float

    @classmethod
    def bind(cls, action) -> Drop:
        obj, pose, conf, hand_height = action.args
        return cls(obj, pose, conf, float(hand_height))

    def execute(self, world) -> Outcome:
        return world.drop(self.hand_height)

    def judge(self, world) -> Judgement:
        landing = landing_error(world.object_pose(self.obj), self.pose)
        cm = landing.xy * 100
        return Judgement(landing.xy, landing.missed,
                         miss=f"drop came to rest {cm:.0f} cm from its planned pose",
                         detail=f"rests {cm:.1f} cm from the planned pose")

    def describe(self) -> str:
        return f"drop {self.obj} at {self.pose!r} from hand height {self.hand_height:.2f} m"

    def label(self) -> str:
        return f"drop {self.obj}"


def rest_heading(rest: Pose) -> float:
    """The heading of a resting body with its tilt taken out: R = S @ Rz(heading), S the smallest
    rotation taking the world's z axis to the body's. Upright, it is the yaw; for a body lying on
    its side it is the heading it fell with (the x axis's yaw is arbitrary once that axis points
    up: a cube tipped onto a face would put the collection's frame at a random turn). Upside down
    (no unique S) it is the yaw."""
    r = rest.rotation()
    b = r[:, 2]
    if b[2] < -0.999:
        return rest.yaw
    k = np.array((-b[1], b[0], 0.0))  # e_z x b, |k| = sin(tilt)
    kx = np.array(((0.0, -k[2], k[1]), (k[2], 0.0, -k[0]), (-k[1], k[0], 0.0)))
    swing = np.eye(3) + kx + kx @ kx / (1.0 + b[2])  # Rodrigues for the unit vectors e_z -> b
    twist = swing.T @ r
    return float(math.atan2(twist[1, 0], twist[0, 0]))


HEIGHT_SPANS = ("object", "lowest", "chosen")
"""Where the collection's hand heights end: "object", DROP_SPAN above the object's perceivable
height (the first passes'; in the default world, 0.75-1.35 m, every catalogue type's interval is
empty, so every drop is released at 0.75 m); "lowest", DROP_SPAN above the lowest release the hand
allows (so the learned density can find a height where the landings are more consistent);
"chosen" (the learning default), the "object" span or one of the higher of HEIGHT_BANDS equal
bands of the "lowest" span, chosen per type by a counted probe of its landings
(afford.affordances.collection.probe_heights; ``DropLearning.band``)."""
HEIGHT_BANDS = 4


def drop_height_range(height: float, world, span: str = "object") -> tuple[float, float]:
    if span not in HEIGHT_SPANS:
        raise ValueError(f"unknown height span {span!r} (choose from: {', '.join(HEIGHT_SPANS)})")
    lo = world.min_hand_height
    top = height + DROP_SPAN if span == "object" else lo + DROP_SPAN
    return lo, max(lo, min(world.max_hand_height, top))


def height_bands(world, bands: int = HEIGHT_BANDS) -> list[tuple[float, float]]:
    """The "lowest" span cut into `bands` equal (lo, hi) bands, lowest first."""
    lo, hi = drop_height_range(0.0, world, "lowest")
    edges = np.linspace(lo, hi, bands + 1)
    return [(float(a), float(b)) for a, b in zip(edges[:-1], edges[1:], strict=True)]


HAND_REACH = WorldConfig().hand_reach
"""m: the reach of the features' hand point (the default world's; any constant keeps the map
invertible with unit Jacobian, this one makes it the hand)."""


def hand_features(x: np.ndarray) -> np.ndarray:
    """(dx, dy, dyaw, dz) -> (hx, hy, dyaw, dz): the agent's position replaced by its hand's,
    both in the target's planar frame. The KDE then draws the hand where the landings put it: a
    yaw drawn a little off no longer swings the hand `HAND_REACH` away around the target (with the
    agent's position as a feature, 0.05 rad of yaw scatter moved the hand 2 cm)."""
    f = np.array(x, dtype=float, copy=True)
    f[..., 0] += HAND_REACH * np.cos(f[..., 2])
    f[..., 1] += HAND_REACH * np.sin(f[..., 2])
    return f


def hand_params(f: np.ndarray) -> np.ndarray:
    """The inverse of :func:`hand_features`."""
    x = np.array(f, dtype=float, copy=True)
    x[..., 0] -= HAND_REACH * np.cos(x[..., 2])
    x[..., 1] -= HAND_REACH * np.sin(x[..., 2])
    return x


def object_features(x: np.ndarray, offset) -> np.ndarray:
    """(dx, dy, dyaw, dz) -> (ox, oy, oyaw, oz): where the held object's box centre is at release,
    in the target's planar frame, its yaw relative to the target's, and its height above the
    target's centre (= its bottom's clearance above the target's bottom), given `offset`, where
    the object sits in the hand (afford.affordances.careful.HeldOffset: perceived, never the
    grip). Unit Jacobian: a rigid shift of the hand point by R(dyaw) @ offset."""
    f = hand_features(x)
    cx, cy, cz = offset.centre
    c, s = np.cos(f[..., 2]), np.sin(f[..., 2])
    f[..., 0] += c * cx - s * cy
    f[..., 1] += s * cx + c * cy
    f[..., 2] = f[..., 2] + offset.yaw
    f[..., 3] += cz
    return f


def object_params(f: np.ndarray, offset) -> np.ndarray:
    """The inverse of :func:`object_features`: an agent pose (in the target's frame) and dz that
    put the object held at `offset` where `f` says (careful's conversion, for a drawn pose)."""
    x = np.array(f, dtype=float, copy=True)
    cx, cy, cz = offset.centre
    x[..., 2] = x[..., 2] - offset.yaw
    c, s = np.cos(x[..., 2]), np.sin(x[..., 2])
    x[..., 0] -= c * cx - s * cy
    x[..., 1] -= s * cx + c * cy
    x[..., 3] -= cz
    return hand_params(x)


OBJECT_FEATURES = ("ox", "oy", "oyaw", "oz")
OBJECT_FEATURE_MAP = ("held object's box centre at release in the target's planar frame (ox, oy), its "
                      "yaw relative to the target (oyaw) and its height above the target's centre (oz), "
                      "through the perceived held offset (unit Jacobian)")


SPACE = ActionSpace(
    "drop",
    ("dx", "dy", "dyaw", "dz"),
    (False, False, True, False),
    "agent pose (m, m, rad) in the planar frame of the pose the object came to rest at; "
    "dz = hand height - resting centre z (m)",
    ("hx", "hy", "dyaw", "dz"),
    f"hand point in the target's planar frame: hx = dx + r cos dyaw, hy = dy + r sin dyaw, "
    f"r = {HAND_REACH:g} m (unit Jacobian)",
    hand_features,
    hand_params,
)


class DropRule(Enum):
    """What counts as a successful drop when learning (collection) and measuring (held out)."""

    ON_TARGET = "on-target"
    """Held out: it rests within LANDING_TOLERANCE x-y of the target, any orientation (the
    executor's verdict). Collection: it rests (where, in any orientation, is the datum)."""
    UPRIGHT_ON_TARGET = "upright-on-target"
    """The first two passes' rule. Held out: upright and on target. Collection: upright on the
    floor."""


LEGACY_RULE = DropRule.UPRIGHT_ON_TARGET
"""The rule of a model file that names none (learned before the field existed)."""


@dataclass(frozen=True)
class DropLearning:
    rule: DropRule = DropRule.ON_TARGET
    heights: str = "object"  # the collection's hand heights (HEIGHT_SPANS)
    band: tuple[float, float] | None = None
    """The hand heights' (lo, hi) when set (a chosen band, or one band of the height probe);
    it replaces `heights`'s span."""
    probe: tuple = ()
    """The height probe that chose `band` (its JSON items, recorded in the proposal)."""
    affordance: str = "drop"
    space: ActionSpace = SPACE
    legacy_rule: str = LEGACY_RULE.value

    @property
    def success_rule(self) -> str:
        return self.rule.value

    def proposal(self, room: LearningRoom) -> dict:
        b = central_half_width(room.world, WALL_MARGIN - 1.0)
        lo, hi = self.height_range(room)
        out = {"agent_xy": f"uniform in [-{b:g}, {b:g}]^2", "agent_yaw": "uniform",
               "hand_height": f"uniform in [{lo:g}, {hi:g}] m"}
        if self.probe:
            out["height_probe"] = dict(self.probe)
        return out

    def height_range(self, room: LearningRoom) -> tuple[float, float]:
        if self.band is not None:
            return self.band
        return drop_height_range(room.kind.size[2], room.world, self.heights)

    @staticmethod
    def _rested(room: LearningRoom) -> bool:
        """The drop's settle ended because everything was at rest, not at the step limit."""
        return room.w.last_settle_steps < room.world.max_settle_steps

    def attempt(self, room: LearningRoom, *, rng: np.random.Generator) -> tuple[tuple | None, bool]:
        b = central_half_width(room.world, WALL_MARGIN - 1.0)
        lo, hi = self.height_range(room)
        x, y = rng.uniform(-b, b, size=2)
        yaw = rng.uniform(-math.pi, math.pi)
        height = rng.uniform(lo, hi)
        home = Pose.from_xyz_yaw(0.0, 0.0, room.half_z)
        room.w.set_object_pose(room.name, home)
        agent = AgentPose(float(x), float(y), float(yaw))
        room.w.set_agent(agent)
        room.w.hold(room.name, height)
        if not room.w.drop(height).ok:
            room.w.set_object_pose(room.name, home)
            return None, False
        rest = room.w.object_pose(room.name)
        floor = Pose((rest.x, rest.y, room.half_z))  # where it would rest upright on the floor
        if self.rule is DropRule.UPRIGHT_ON_TARGET:
            rel = planar_to_local(agent, rest.xy, rest.yaw)
            return (rel.x, rel.y, rel.yaw, height - rest.z), landing_error(rest, floor).on_floor
        rel = planar_to_local(agent, rest.xy, rest_heading(rest))
        return (rel.x, rel.y, rel.yaw, height - floor.z), self._rested(room)

    def trial(self, room: LearningRoom, sampler, obj, pose, obs, *, rng: np.random.Generator) -> bool:
        # The object is put aside (it will be held); `pose` is where it should come to rest.
        # It is held first and perceived in the hand, as after a pickup in an episode, so a
        # sampler that reads the held pose (careful) sees it; the others ignore it.
        a = central_half_width(room.world, WALL_MARGIN)
        room.w.set_object_pose(room.name, Pose.from_xyz_yaw(-a, -a, room.half_z))
        room.w.set_agent(AgentPose(-a, -a - 1.0, math.pi / 2))
        room.w.hold(room.name, room.world.default_hand_height)
        held = room.w.perceive()
        obj = held.object(room.name)
        proposal = next(iter(sampler.drop_positions(obj, pose, held, rng=rng)), None)
        if proposal is None:  # the sampler cannot drop it there
            room.w.set_object_pose(room.name, pose)
            return False
        agent, height = proposal
        room.w.set_agent(agent)
        room.w.hold(room.name, height)
        if not room.w.drop(height).ok:
            room.w.set_object_pose(room.name, pose)
            return False
        landing = landing_error(room.w.object_pose(room.name), pose)
        if self.rule is DropRule.UPRIGHT_ON_TARGET:
            return landing.on_target and landing.upright
        return self._rested(room) and landing.on_target


ACTION = ActionType("drop", Drop.bind, DropLearning())
