"""The pybullet World: builds a SceneSpec and executes AI2-Thor-style actions with physics.

One DIRECT client per World, passed as physicsClientId on every call. The room spans
[-room_size/2, room_size/2]^2 around the origin with the floor's top at z = 0.

Actions (checked, return an Outcome): move_agent, pickup, drop, open_object, close_object (cabinets:
afford.sim.articulated). Setup helpers (unchecked, for
affordance learning and tests): set_agent, set_object_pose, hold, settle, snapshot/restore.
"""

from __future__ import annotations

import logging
import math
import weakref
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from afford.config import Catalogue, WorldConfig
from afford.geometry.agent import held_object_pose
from afford.geometry.poses import AgentPose, Pose, wrap_angle
from afford.scene import ObjectState, Observation, Outcome, SceneSpec
from afford.sim import articulated as A
from afford.sim import bodies as B
from afford.sim.collision import colliding_bodies
from afford.sim.perception import Visibility, sight
from afford.sim.quiet import pybullet as p
from afford.sim.quiet import silenced_fds

log = logging.getLogger(__name__)

DEFAULT_CONFIG = WorldConfig()

MOTION_STEP = 0.05  # metres between the points checked along a path
MOTION_TURN_STEP = math.radians(15)  # radians between checked headings (matters when holding)
REST_LINEAR = 0.005  # m/s
REST_ANGULAR = 0.05  # rad/s
REST_STEPS = 10  # consecutive steps below both thresholds that count as rest
HOLD_FORCE = 1e4  # newtons the hand's fixed constraint may exert
WAKE_MARGIN = 0.05


@dataclass(frozen=True, eq=False)
class Snapshot:
    """A saved physics state plus what restoreState does not restore (the hold, the agent).
    Its pybullet state is freed when the snapshot is garbage collected or the World closes."""

    state_id: int
    agent: AgentPose
    holding: str | None
    hand_height: float
    awake: frozenset[int]  # body ids possibly awake (pybullet's restoreState keeps the current ones)
    _finalizer: weakref.finalize | None = field(default=None, repr=False)


class World:
    """A walled room with static furniture, movable objects and a cylinder agent."""

    def __init__(
        self,
        scene: SceneSpec,
        catalogue: Catalogue,
        config: WorldConfig = DEFAULT_CONFIG,
        *,
        rng: np.random.Generator,
        client: PhysicsClient | None = None,
    ) -> None:
        """With `client` (a worker's reused connection, see PhysicsClient) the World clears that
        client's bodies and builds on it, reusing its loaded shapes, which gives the same world as
        a new connection (body ids, engine parameters, physics bit for bit; tested) without the
        cost of connecting and loading meshes; closing the World leaves the connection open."""
        self.config = config
        self.catalogue = catalogue
        self.scene = scene
        self.room_size = float(scene.room_size)
        self._rng = rng
        if client is None:
            with silenced_fds():
                self._client = p.connect(p.DIRECT)
            B.forget_shapes(self._client)  # the id of a closed connection may come back
            self._disconnect = weakref.finalize(self, _disconnect, self._client)
        else:
            self._client = client.lease(self)
            self._disconnect = weakref.finalize(self, client.release, self._client)
        self._bodies: dict[str, B.Body] = {}
        self._by_id: dict[int, B.Body] = {}
        self._held: str | None = None
        self._hand_height = config.default_hand_height
        self._constraint: int | None = None
        # Bodies that may be awake. restoreState does not restore activation states, and a body
        # woken at rest replays differently, so snapshots record this and restore re-applies it.
        self._awake: set[int] = set()
        self._cabinets: dict[str, A.Cabinet] = {}  # furniture with a hinged door
        self.opened: list[str] = []  # cabinets opened by OpenObject, in order (task 5 counts them)
        self.last_settle_steps = 0  # physics steps the last drop took to come to rest
        try:
            self._build(scene)
        except Exception:
            self.close()
            raise

    # ---- construction -------------------------------------------------------------------
    def _build(self, scene: SceneSpec) -> None:
        c = self._client
        p.setGravity(0, 0, -9.81, physicsClientId=c)
        p.setTimeStep(self.config.time_step, physicsClientId=c)
        p.setPhysicsEngineParameter(deterministicOverlappingPairs=1, physicsClientId=c)
        for body in B.build_room(c, self.room_size, self.config.wall_height):
            self._register(body)
        for spec in scene.furniture:
            if spec.type in self.catalogue.cabinets:
                body, cab = A.build_cabinet(c, spec.name, spec.type, self.catalogue.cabinets[spec.type], spec.pose)
                self._register(body)
                self._cabinets[spec.name] = cab
                continue
            kind = _catalogue_entry(self.catalogue.furniture, spec, "furniture")
            self._register(B.build_furniture(c, spec.name, spec.type, kind, spec.pose))
        shapes: dict[str, tuple[int, int]] = {}
        for spec in scene.objects:
            kind = _catalogue_entry(self.catalogue.objects, spec, "object")
            if spec.type not in shapes:
                shapes[spec.type] = B.object_shapes(c, kind)
            col, vis = shapes[spec.type]
            self._register(B.build_object(c, spec.name, spec.type, kind, spec.pose, col, vis))
        # Objects start asleep at their spec poses (a SceneSpec places them at rest).
        self._sleep([b.body_id for b in self._bodies.values() if b.movable])
        self._agent_body = B.build_agent(c, self.config)
        self._register(self._agent_body)
        self._agent = scene.agent
        self._place_agent(scene.agent)

    def _register(self, body: B.Body) -> None:
        if body.name in self._bodies:
            raise ValueError(f"two bodies are named {body.name!r}; names must be unique")
        self._bodies[body.name] = body
        self._by_id[body.body_id] = body

    # ---- lifecycle ----------------------------------------------------------------------
    @property
    def client(self) -> int:
        return self._client

    @property
    def closed(self) -> bool:
        return not self._disconnect.alive

    def close(self) -> None:
        self._disconnect()

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ---- state --------------------------------------------------------------------------
    @property
    def agent(self) -> AgentPose:
        return self._agent

    @property
    def holding(self) -> str | None:
        return self._held

    @property
    def hand_height(self) -> float:
        return self._hand_height

    def names(self) -> tuple[str, ...]:
        """Every furniture piece and movable object, in build order."""
        return tuple(n for n, b in self._bodies.items() if b.kind in _PERCEIVED)

    def body(self, name: str) -> B.Body:
        try:
            return self._bodies[name]
        except KeyError:
            raise KeyError(f"no body named {name!r} in the world") from None

    def object_pose(self, name: str) -> Pose:
        """The true pose of a body's centre (for judging success; samplers use perceive())."""
        return self._pose(self.body(name).body_id)

    def _pose(self, body_id: int) -> Pose:
        """The pose of a body's frame (its box centre). pybullet reports the centre of mass's."""
        pos, orn = p.getBasePositionAndOrientation(body_id, physicsClientId=self._client)
        body = self._by_id.get(body_id)
        if body is not None and body.com != (0.0, 0.0, 0.0):
            pose = Pose(tuple(pos), tuple(orn))
            pos = tuple(float(v) for v in np.asarray(pos) - pose.rotation() @ np.asarray(body.com))
        return Pose(tuple(pos), tuple(orn))

    @staticmethod
    def _com_position(body: B.Body, pose: Pose) -> tuple[float, float, float]:
        """Where the centre of mass is when the body's frame is at `pose` (what pybullet takes)."""
        if body.com == (0.0, 0.0, 0.0):
            return tuple(pose.position)
        return tuple(float(v) for v in np.asarray(pose.position) + pose.rotation() @ np.asarray(body.com))

    def _reset_pose(self, body: B.Body, pose: Pose) -> None:
        p.resetBasePositionAndOrientation(
            body.body_id, self._com_position(body, pose), pose.orientation, physicsClientId=self._client
        )

    def perceive(self) -> Observation:
        """Every furniture piece and movable object as AI2-Thor's metadata has it: name, type,
        oriented bounding box (pose = its centre) and, for movable objects, the pivot's world
        position (AI2-Thor's `position`); the agent; the hold. No mesh, mass or centre of mass."""
        states = []
        openness = {name: A.openness(self._client, cab) for name, cab in self._cabinets.items()}
        for name in self.names():
            body = self._bodies[name]
            pose = self._pose(body.body_id)
            if body.movable and name != self._held and self._hidden(pose):
                continue  # inside a closed opaque cabinet: not perceived
            pivot = None
            if body.movable:
                pivot = tuple(float(v) for v in np.asarray(pose.position) + pose.rotation() @ np.asarray(body.grip))
            states.append(
                ObjectState(
                    name=name,
                    type=body.type,
                    pose=pose,
                    half_extents=body.half_extents,
                    movable=body.movable,
                    pickupable=body.pickupable,
                    shape=body.shape,
                    pivot=pivot,
                    openable=name in self._cabinets,
                    openness=openness.get(name, 0.0),
                )
            )
            if name in self._cabinets:
                states.append(A.door_state(self._cabinets[name], openness[name]))
        return Observation(tuple(states), self._agent, self._held, self.room_size)

    def _hidden(self, pose: Pose) -> bool:
        return any(not cab.kind.transparent and A.openness(self._client, cab) == 0.0
                   and cab.contains(pose.position) for cab in self._cabinets.values())

    def cabinet(self, name: str) -> A.Cabinet | None:
        """The simulator's record of an openable piece of furniture (None if `name` is not one)."""
        return self._cabinets.get(name)

    def openness(self, name: str) -> float:
        """A cabinet's true openness (0 closed .. 1 open)."""
        return A.openness(self._client, self._cabinets[name])

    def swing_obstacles(self) -> dict[int, str]:
        """What a door must not hit as it swings: the agent and every movable object."""
        out = {self._agent_body.body_id: "the agent"}
        out.update({b.body_id: b.name for b in self._bodies.values() if b.movable})
        return out

    # ---- actions ------------------------------------------------------------------------
    def open_object(self, name: str, openness: float = 1.0) -> Outcome:
        """OpenObject: turn a cabinet's door to `openness` (AI2-Thor semantics: afford.sim.articulated)."""
        if not 0.0 < openness <= 1.0:
            return Outcome.failure(f"openness {openness} outside (0, 1]")
        outcome = A.operate(self, name, openness)
        if outcome.ok:
            self.opened.append(name)
            self._wake_around(self._cabinets[name].body_id)
        return outcome

    def close_object(self, name: str) -> Outcome:
        """CloseObject: turn a cabinet's door shut (fails if the door would hit the agent)."""
        outcome = A.operate(self, name, 0.0)
        if outcome.ok:
            self._wake_around(self._cabinets[name].body_id)
        return outcome

    def move_agent(self, path: Sequence[AgentPose]) -> Outcome:
        """Follow the waypoints from the current pose. Each waypoint and points at most
        MOTION_STEP apart between them are checked against the world as it is now; on a collision
        the agent stops at the last free point. The held object travels with the hand; its own
        collisions are not checked during motion."""
        current = self._agent
        ignore = {self._agent_body.body_id, self._bodies["floor"].body_id}
        if self._held is not None:
            ignore.add(self._bodies[self._held].body_id)
        for waypoint in path:
            for point in _interpolate(current, waypoint):
                hits = self._agent_collisions(point, ignore)
                if hits:
                    self.set_agent(current)
                    other = self._by_id[hits[0]].name
                    return Outcome.failure(
                        f"collision with {other} at ({point.x:.2f}, {point.y:.2f})"
                    )
                current = point
        self.set_agent(current)
        return Outcome.success()

    def agent_collisions(self, pose: AgentPose) -> list[str]:
        """Names of the bodies the agent would hit at `pose` (floor and held object excluded)."""
        ignore = {self._agent_body.body_id, self._bodies["floor"].body_id}
        if self._held is not None:
            ignore.add(self._bodies[self._held].body_id)
        return [self._by_id[i].name for i in self._agent_collisions(pose, ignore)]

    def _agent_collisions(self, pose: AgentPose, ignore: set[int]) -> list[int]:
        agent = self._agent_body
        at = Pose((pose.x, pose.y, agent.half_extents[2]))
        return colliding_bodies(self._client, agent.shape_id, agent.half_extents, at, ignore=ignore)

    def pickup(self, name: str) -> Outcome:
        """PickupObject: the hand is empty, the object pickupable and visible, and at the hand (at
        default_hand_height) it would collide with nothing, the agent included. Then it jumps there."""
        if name not in self._bodies or not self._bodies[name].movable:
            return Outcome.failure(f"no movable object named {name!r}")
        if self._held is not None:
            return Outcome.failure(f"hand is not empty: holding {self._held}")
        body = self._bodies[name]
        if not body.pickupable:
            return Outcome.failure(f"{name} is not pickupable")
        seen = sight(self._client, self.config, self._agent, body, self._pose(body.body_id))
        if seen.status is not Visibility.VISIBLE:
            detail = seen.detail
            if seen.blocker is not None:
                detail += f" (blocked by {self._by_id[seen.blocker].name})"
            return Outcome.failure(f"{name} is not visible: {seen.status.value}: {detail}")
        height = self.config.default_hand_height
        hits = self._held_collisions(body, height)
        if hits:
            return Outcome.failure(
                f"{name} would collide with {self._by_id[hits[0]].name} when held at the hand"
            )
        self.hold(name, height)
        return Outcome.success()

    def drop(self, hand_height: float | None = None) -> Outcome:
        """DropHandObject: move the hand to `hand_height`, release with a seeded velocity, settle.
        Fails if nothing is held, the height is outside [min, max]_hand_height, or the held object
        at that height would collide with anything, the agent included (AI2-Thor)."""
        if self._held is None:
            return Outcome.failure("hand is empty: nothing to drop")
        cfg = self.config
        height = cfg.default_hand_height if hand_height is None else float(hand_height)
        if not cfg.min_hand_height <= height <= cfg.max_hand_height:
            return Outcome.failure(
                f"hand height {height:.3f} m outside [{cfg.min_hand_height}, {cfg.max_hand_height}] m"
            )
        body = self._bodies[self._held]
        hits = self._held_collisions(body, height)
        if hits:
            return Outcome.failure(
                f"{body.name} would collide with {self._by_id[hits[0]].name} "
                f"at hand height {height:.2f} m"
            )
        self._hand_height = height
        self._move_held()
        c, bid = self._client, body.body_id
        self._wake(bid)
        p.stepSimulation(physicsClientId=c)  # still held: this step zeroes the woken velocity
        self._release()
        linear = self._rng.normal(0.0, cfg.release_noise, size=2)
        angular = self._rng.normal(0.0, cfg.release_spin_noise, size=3)
        p.resetBaseVelocity(
            bid, (float(linear[0]), float(linear[1]), 0.0), angular.tolist(), physicsClientId=c
        )
        steps = self.settle()
        self.last_settle_steps = steps
        log.debug("dropped %s from %.2f m: settled in %d steps", body.name, height, steps)
        return Outcome.success()

    def _held_collisions(self, body: B.Body, height: float) -> list[int]:
        pose = held_object_pose(self._agent, body.grip, self.config.hand_reach, height)
        # AI2-Thor: the held object must be clear of everything, "most importantly" the agent.
        return colliding_bodies(self._client, body.shape_id, body.half_extents, pose, ignore={body.body_id})

    # ---- setup helpers (no checks) ------------------------------------------------------
    def set_agent(self, pose: AgentPose) -> None:
        """Put the agent at `pose` (and the held object at its hand), waking what it leaves."""
        pose = AgentPose(float(pose.x), float(pose.y), float(pose.yaw))
        self._wake_around(self._agent_body.body_id)
        self._place_agent(pose)
        if self._held is not None:
            self._move_held()

    def _place_agent(self, pose: AgentPose) -> None:
        self._agent = pose
        agent = self._agent_body
        at = Pose.from_xyz_yaw(pose.x, pose.y, agent.half_extents[2], pose.yaw)
        p.resetBasePositionAndOrientation(
            agent.body_id, at.position, at.orientation, physicsClientId=self._client
        )

    def set_object_pose(self, name: str, pose: Pose) -> None:
        """Teleport a movable object (at rest), waking the bodies around where it was and is.
        If it was held, the hand lets go of it first."""
        body = self.body(name)
        if not body.movable:
            raise ValueError(f"{name} is {body.kind.value}, not a movable object")
        if self._held == name:
            self._release()
        self._teleport(body, pose)

    def _teleport(self, body: B.Body, pose: Pose) -> None:
        c = self._client
        self._wake_around(body.body_id)
        self._reset_pose(body, pose)
        p.resetBaseVelocity(body.body_id, (0, 0, 0), (0, 0, 0), physicsClientId=c)
        self._wake_around(body.body_id)

    def hold(self, name: str, hand_height: float | None = None) -> None:
        """Put the object in the hand at `hand_height` (default_hand_height), held by a fixed
        constraint at its grip in the canonical orientation. A previously held object is let go."""
        body = self.body(name)
        if not body.movable:
            raise ValueError(f"{name} is {body.kind.value}, not a movable object")
        if self._held is not None:
            self._release()
        self._held = name
        self._hand_height = self.config.default_hand_height if hand_height is None else float(hand_height)
        pose = self._held_pose()
        self._teleport(body, pose)
        self._constraint = p.createConstraint(
            body.body_id, -1, -1, -1, p.JOINT_FIXED, (0, 0, 0), (0, 0, 0),
            self._com_position(body, pose), (0, 0, 0, 1), pose.orientation, physicsClientId=self._client,
        )
        p.changeConstraint(self._constraint, maxForce=HOLD_FORCE, physicsClientId=self._client)

    def _held_pose(self) -> Pose:
        body = self._bodies[self._held]
        return held_object_pose(self._agent, body.grip, self.config.hand_reach, self._hand_height)

    def _move_held(self) -> None:
        body = self._bodies[self._held]
        pose = self._held_pose()
        c = self._client
        self._reset_pose(body, pose)
        p.resetBaseVelocity(body.body_id, (0, 0, 0), (0, 0, 0), physicsClientId=c)
        p.changeConstraint(
            self._constraint, jointChildPivot=self._com_position(body, pose), jointChildFrameOrientation=pose.orientation,
            maxForce=HOLD_FORCE, physicsClientId=c,
        )

    def _release(self) -> None:
        """Let go of the held object where it is (no step, no velocity)."""
        if self._constraint is not None:
            p.removeConstraint(self._constraint, physicsClientId=self._client)
        self._constraint = None
        self._held = None

    def settle(self, max_steps: int | None = None) -> int:
        """Step until every movable body moves slower than 5 mm/s and 0.05 rad/s for 10
        consecutive steps (or max_steps, default max_settle_steps). Returns the steps taken."""
        limit = self.config.max_settle_steps if max_steps is None else int(max_steps)
        c = self._client
        ids = [b.body_id for b in self._bodies.values() if b.movable and b.name != self._held]
        # The loop runs ~150-550 times a drop and a learning room's step is ~10 us of physics, so
        # its Python (attribute look-ups, a call per norm) was ~20% of a drop: bound locally and
        # inlined, the same comparisons on the same floats (each norm summed in x, y, z order).
        step_simulation, velocity, sqrt = p.stepSimulation, p.getBaseVelocity, math.sqrt
        calm = 0
        for step in range(1, limit + 1):
            step_simulation(physicsClientId=c)
            moving = False
            for bid in ids:
                (lx, ly, lz), (ax, ay, az) = velocity(bid, physicsClientId=c)
                if (sqrt(lx * lx + ly * ly + lz * lz) >= REST_LINEAR
                        or sqrt(ax * ax + ay * ay + az * az) >= REST_ANGULAR):
                    moving = True
                    break
            calm = 0 if moving else calm + 1
            if calm >= REST_STEPS:
                self._sleep(ids)
                return step
        log.debug("settle: still moving after %d steps", limit)
        self._awake = {b.body_id for b in self._bodies.values() if b.movable}
        return limit

    def _sleep(self, ids: list[int]) -> None:
        """Put bodies at rest to sleep now rather than after Bullet's 2 s timeout: resting bodies
        then cost nothing per step and do not creep. Any contact with a moving body wakes them."""
        for bid in ids:
            p.changeDynamics(bid, -1, activationState=p.ACTIVATION_STATE_SLEEP, physicsClientId=self._client)
            self._awake.discard(bid)

    def _wake(self, bid: int) -> None:
        p.changeDynamics(bid, -1, activationState=p.ACTIVATION_STATE_WAKE_UP, physicsClientId=self._client)
        self._awake.add(bid)

    def step(self, steps: int = 1) -> None:
        """Raw physics steps (tests, diagnostics). Contacts made here may wake bodies unseen by
        the snapshot bookkeeping, so a snapshot taken right after may replay inexactly."""
        for _ in range(steps):
            p.stepSimulation(physicsClientId=self._client)

    def _wake_around(self, body_id: int) -> None:
        """Wake every movable body whose AABB touches this body's (pybullet does not wake a body
        resting on one that is teleported away)."""
        c = self._client
        lo, hi = p.getAABB(body_id, physicsClientId=c)
        lo = [v - WAKE_MARGIN for v in lo]
        hi = [v + WAKE_MARGIN for v in hi]
        for other, _ in p.getOverlappingObjects(lo, hi, physicsClientId=c) or ():
            body = self._by_id.get(other)
            if body is not None and body.movable:
                self._wake(other)

    # ---- snapshots ----------------------------------------------------------------------
    def snapshot(self) -> Snapshot:
        """Save the physics state (saveState, a few ms) and the hold/agent kept in Python."""
        state = p.saveState(physicsClientId=self._client)
        snap = Snapshot(state, self._agent, self._held, self._hand_height, frozenset(self._awake))
        fin = weakref.finalize(snap, _remove_state, weakref.ref(self), state)
        object.__setattr__(snap, "_finalizer", fin)
        return snap

    def restore(self, snap: Snapshot) -> None:
        """Return to a snapshot: poses, velocities, agent, and the hold (the constraint is
        re-created, since restoreState does not restore constraints)."""
        if self._constraint is not None:
            p.removeConstraint(self._constraint, physicsClientId=self._client)
            self._constraint = None
        self._held = None
        p.restoreState(snap.state_id, physicsClientId=self._client)
        for cab in self._cabinets.values():  # restoreState leaves links' collision transforms stale
            A.set_openness(self._client, cab, A.openness(self._client, cab))
        self._refresh_broadphase()
        for body in self._bodies.values():
            if body.movable:
                if body.body_id in snap.awake:
                    self._wake(body.body_id)
                else:
                    self._sleep([body.body_id])
        self._place_agent(snap.agent)
        if snap.holding is not None:
            self._held = snap.holding
            self._hand_height = snap.hand_height
            pose = self._held_pose()
            body = self._bodies[snap.holding]
            self._constraint = p.createConstraint(
                body.body_id, -1, -1, -1, p.JOINT_FIXED, (0, 0, 0), (0, 0, 0),
                self._com_position(body, pose), (0, 0, 0, 1), pose.orientation, physicsClientId=self._client,
            )
            p.changeConstraint(self._constraint, maxForce=HOLD_FORCE, physicsClientId=self._client)
        else:
            self._hand_height = snap.hand_height

    def _refresh_broadphase(self) -> None:
        """restoreState puts bodies back without updating their broadphase AABBs, and a collision
        pass updates only the AABBs of active colliders: until a restored body moved again, overlap
        queries and rays (hence collision checks and visibility) found it where it was before the
        restore. Re-setting each movable body's velocity to its own restored value activates its
        collider (changeDynamics' wake-up does not); one collision pass (no integration: poses and
        velocities untouched) then updates every AABB. The caller re-applies the sleep states."""
        c = self._client
        for body in self._bodies.values():
            if body.movable:
                lin, ang = p.getBaseVelocity(body.body_id, physicsClientId=c)
                p.resetBaseVelocity(body.body_id, lin, ang, physicsClientId=c)
        p.performCollisionDetection(physicsClientId=c)

    # ---- rendering ----------------------------------------------------------------------
    def add_marker(self, pose: Pose, half_extents, rgba=(0.2, 0.8, 0.3, 0.5)) -> int:
        """A visual-only box (no collision shape) for renders: a goal region or a goal pose.
        Rays and contacts ignore it, and perceive() does not report it."""
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=list(half_extents), rgbaColor=list(rgba),
                                  physicsClientId=self._client)
        return p.createMultiBody(baseMass=0, baseCollisionShapeIndex=-1, baseVisualShapeIndex=vis,
                                 basePosition=pose.position, baseOrientation=pose.orientation,
                                 physicsClientId=self._client)

    def frame(self, *, width: int = 320, height: int = 240, camera=None) -> np.ndarray:
        """An RGB image (height x width x 3, uint8) from the TinyRenderer."""
        from afford.sim.render import render_frame

        return render_frame(self, width=width, height=height, camera=camera)

    def render(self, path, *, width: int = 640, height: int = 480, camera=None) -> Path:
        """Render to a PNG file; the default camera shows the whole room from above at an angle."""
        from afford.sim.render import save_png

        return save_png(self.frame(width=width, height=height, camera=camera), path)


_PERCEIVED = (B.BodyKind.FURNITURE, B.BodyKind.OBJECT)


def _catalogue_entry(entries: dict, spec, what: str):
    kind = entries.get(spec.type)
    if kind is None:
        raise ValueError(
            f"{what} {spec.name!r}: unknown type {spec.type!r} (catalogue has: {', '.join(sorted(entries))})"
        )
    return kind


class PhysicsClient:
    """One pybullet DIRECT connection reused by the Worlds built one after another in a process
    (an evaluation worker). Connecting costs ~50-70 ms and a mesh type's shapes 1-125 ms to load;
    a reused connection keeps its shapes (afford.sim.bodies shares them by what they are made of)
    and only its bodies and constraints are removed between Worlds, the bodies in reverse order so
    that the next World's bodies get the ids a new connection gives them (0, 1, ...). The World
    sets its engine parameters on every build. One World at a time holds it."""

    def __init__(self) -> None:
        self._id: int | None = None
        self._holder: weakref.ref | None = None

    @property
    def in_use(self) -> bool:
        """Whether an open World holds this connection (a second one must not lease it)."""
        holder = self._holder() if self._holder is not None else None
        return holder is not None and not holder.closed

    def lease(self, world: World) -> int:
        if self.in_use:
            raise RuntimeError("this physics client is in use by another open World")
        if self._id is None or not p.isConnected(physicsClientId=self._id):
            with silenced_fds():
                self._id = p.connect(p.DIRECT)
            B.forget_shapes(self._id)
        else:
            self._clear()
        self._holder = weakref.ref(world)
        return self._id

    def _clear(self) -> None:
        c = self._id
        constraints = [p.getConstraintUniqueId(i, physicsClientId=c) for i in range(p.getNumConstraints(physicsClientId=c))]
        for constraint in constraints:
            p.removeConstraint(constraint, physicsClientId=c)
        bodies = [p.getBodyUniqueId(i, physicsClientId=c) for i in range(p.getNumBodies(physicsClientId=c))]
        for body in sorted(bodies, reverse=True):
            p.removeBody(body, physicsClientId=c)

    def release(self, client: int) -> None:
        self._holder = None

    def close(self) -> None:
        if self._id is not None:
            _disconnect(self._id)
            B.forget_shapes(self._id)
        self._id = None


def _disconnect(client: int) -> None:
    try:
        p.disconnect(physicsClientId=client)
    except p.error:  # already gone
        pass


def _remove_state(world_ref: weakref.ref, state: int) -> None:
    world = world_ref()
    if world is not None and not world.closed:
        p.removeState(state, physicsClientId=world.client)


def _interpolate(start: AgentPose, end: AgentPose) -> list[AgentPose]:
    """Points from start (excluded) to end (included), at most MOTION_STEP apart in xy and
    MOTION_TURN_STEP apart in heading, the heading turning the short way."""
    dx, dy = end.x - start.x, end.y - start.y
    turn = wrap_angle(end.yaw - start.yaw)
    n = max(1, math.ceil(math.hypot(dx, dy) / MOTION_STEP - 1e-9), math.ceil(abs(turn) / MOTION_TURN_STEP - 1e-9))
    points = [
        AgentPose(start.x + dx * i / n, start.y + dy * i / n, wrap_angle(start.yaw + turn * i / n))
        for i in range(1, n)
    ]
    points.append(AgentPose(float(end.x), float(end.y), float(end.yaw)))
    return points
