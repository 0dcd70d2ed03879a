"""The Python side of stream.pddl: every stream reads only the Observation taken when planning
started (plus values made by other streams), never the simulator.

The affordance streams delegate their proposals to a sampler (hand or learned); every candidate
then passes the same geometric filter, so the methods differ in the proposals alone.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from afford.affordances.base import AffordanceSampler
from afford.config import WorldConfig
from afford.geometry.boxes import bounding_radius, boxes_overlap
from afford.geometry.collision import agent_collides, object_collides, path_collides
from afford.geometry.motion import OccupancyGrid, free_components, obstacle_key
from afford.geometry.placement import Region, sample_placement, support_bottom_gap, support_pose
from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectState, Observation

POSE_MARGIN = -0.005  # boxes may touch (a target resting on its support) but not interpenetrate
PATH_CLEARANCE = 0.03  # m the agent keeps from movables' planned poses: drops land a little off
GRID_MARGIN = 0.08  # the motion grid's inflation beyond the agent's radius (clearance ~ margin/2)


@dataclass(frozen=True)
class Trajectory:
    """A collision-free path of the agent (w.r.t. static furniture, and possibly the movables'
    perceived poses); collisions with movables where they are when it runs are derived."""

    waypoints: tuple[AgentPose, ...]

    @property
    def length(self) -> float:
        pts = np.array([(w.x, w.y) for w in self.waypoints])
        return float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()) if len(pts) > 1 else 0.0

    def __repr__(self) -> str:
        return f"Trajectory({len(self.waypoints)} waypoints, {self.length:.2f} m)"


def _components_at(grid: OccupancyGrid, q: AgentPose) -> frozenset[int]:
    """The free-space components of `grid` the agent at q connects to (OccupancyGrid._connections)."""
    return frozenset(int(grid.labels[c]) for c in grid._connections(np.array([q.x, q.y]), grid.radius))


@dataclass
class StreamContext:
    obs: Observation
    sampler: AffordanceSampler
    world: WorldConfig
    regions: dict[str, Region]
    rng: np.random.Generator
    max_draws: int = 25  # candidates drawn per stream call before the call reports nothing
    # pick positions: candidates drawn while looking for one reachable from the start, where the
    # perceived room allows one (`_may_reach`), with `reach_bound` (False: before 2026-12-20).
    # `reach_keep_draws`: for an object out of reach, the rest of the max_draws candidates are
    # still drawn (untested), so the episode's later draws are those of before. Without it
    # (t2tail's version) Task 2's reference table lost 5-9 points (careful, none: 95 -> 86%,
    # p = 0.022; 93% with it, the same 100 scenes): docs/planner_speed.md, "After the merges".
    reach_draws: int = 100
    reach_bound: bool = True
    reach_keep_draws: bool = True
    open_reach: bool = False  # ... and, for an object out of reach, prefer _reachable_opened ones (measured, not kept)
    blocker_opens: bool = True  # _faces_blocker counts only a movable whose removal opens the way
    _grids: dict = field(default_factory=dict)
    _grids_by_boxes: dict = field(default_factory=dict)  # obstacle_key -> its grid (see grid)
    _placed: list = field(default_factory=list)  # objects at poses the streams made so far
    _start_labels: frozenset | None = None  # components the agent's start reaches (reachable)
    _reach_cache: dict = field(default_factory=dict)  # (object, pose) -> _may_reach
    _states: dict = field(default_factory=dict)  # (object, pose) -> its ObjectState there (state)
    _loose_labels: np.ndarray | None = None  # _may_reach: the cells (n, n) of the start's looser components
    _opened: tuple | None = None  # _reachable_opened's grid and the start's components in it
    _cfree_cache: dict = field(default_factory=dict)  # (waypoints, object state) -> _cfree

    def state(self, name: str, pose: Pose | None = None) -> ObjectState:
        """The perceived object `name`, at `pose` if given. The moved copies are kept (frozen,
        equal by value): the planner's tests ask for the same few (object, pose) pairs about 270
        times a Task 3 solve, and `dataclasses.replace` was a visible part of its profile."""
        if pose is None:
            return self.obs.object(name)
        key = (name, pose)
        moved = self._states.get(key)
        if moved is None:
            moved = self._states[key] = dataclasses.replace(self.obs.object(name), pose=pose)
        return moved

    def others(self, name: str) -> list[ObjectState]:
        """Everything perceived except `name`: furniture and the other movables where they were."""
        return [o for o in self.obs.objects if o.name != name]

    def grid(self, excluded: frozenset[str], placed: tuple[ObjectState, ...] = ()) -> OccupancyGrid:
        """The occupancy grid of everything perceived except the `excluded` movables, plus
        `placed` bodies (objects at poses the streams made for them)."""
        key = (excluded, placed)
        if key not in self._grids:
            obstacles = [o for o in self.obs.objects if o.name not in excluded] + list(placed)
            # one grid per set of boxes: the state's grid with every movable where it was
            # perceived is the perceived room's (Task 3: one build a solve of 5.25); a grid's
            # answers do not depend on the order of its obstacles (OccupancyGrid.exact_clearance)
            boxes = obstacle_key(obstacles)
            if boxes not in self._grids_by_boxes:
                self._grids_by_boxes[boxes] = OccupancyGrid(
                    obstacles, room_size=self.obs.room_size, radius=self.world.agent_radius,
                    margin=GRID_MARGIN,
                )
            self._grids[key] = self._grids_by_boxes[boxes]
        return self._grids[key]

    def in_view(self, q: AgentPose, obj: ObjectState, margin: float = 0.03) -> bool:
        """The agent's published field of view: the object's centre within range and angle (line of
        sight is not checked: that would need the simulator)."""
        dx, dy = obj.pose.x - q.x, obj.pose.y - q.y
        bearing = abs(math.remainder(math.atan2(dy, dx) - q.yaw, 2 * math.pi))
        return (math.hypot(dx, dy) <= self.world.visibility_range - margin
                and bearing <= math.radians(self.world.field_of_view_deg) / 2 - margin)

    def as_perceived(self, state: tuple[ObjectState, ...]) -> bool:
        """True if every movable of `state` is where it was perceived, and none is held."""
        where = {o.name: o.pose for o in state}
        return all(where.get(o.name) == o.pose for o in self.obs.movable)

    def conf_free(self, q: AgentPose, obstacles: list[ObjectState]) -> bool:
        return not agent_collides(q, obstacles, radius=self.world.agent_radius, room_size=self.obs.room_size)

    # ---- streams -------------------------------------------------------------------------

    def sample_pose_in_region(self, o: str, r: str):
        obj, region = self.state(o), self.regions[r]
        obstacles = self.others(o)
        while True:
            pose = self._placement_keeping_the_way(obj, region, obstacles)
            if pose is not None:
                self._placed.append(dataclasses.replace(obj, pose=pose))
            yield None if pose is None else (pose,)

    def _placement_keeping_the_way(self, obj: ObjectState, region: Region, obstacles) -> Pose | None:
        """Of at most `max_draws` placements, the first that cuts no floor off from where the agent
        stands (in the perceived room with `obj` moved there, the agent's free space loses
        little but what the object covers: not a blocker put back across the way out); else
        the first placement, or None. A placement in a region near the agent (Task 2's interior)
        otherwise often boxes the agent in again, and each such plan costs the planner a search."""
        first = None
        for _ in range(self.max_draws):
            pose = sample_placement(region, obj.half_extents, obstacles, rng=self.rng)
            if pose is None:
                continue
            if self._keeps_the_way(obj, pose):
                return pose
            first = pose if first is None else first
        return first

    def _keeps_the_way(self, obj: ObjectState, pose: Pose, slack: float = 0.05) -> bool:
        """Whether, with `obj` moved to `pose`, the agent where it stands still reaches all but
        `slack` of the floor it reaches now (in the perceived room, `obj` taken away): small
        pockets behind the object may be lost, not the room beyond a blocker put back across the
        way out, nor the room around an agent walled into a corner."""
        without = self.grid(frozenset((obj.name,)))
        start = without.cells_near((self.obs.agent.x, self.obs.agent.y))
        if not start:
            return True  # the agent stands nowhere free in the grid: nothing to keep
        free = without.free_with(dataclasses.replace(obj, pose=pose))
        labels = free_components(free)
        before = np.isin(without.labels, [without.labels[c] for c in start]) & free.ravel()
        after = [labels[c] for c in start if labels[c] >= 0]
        lost = before & ~np.isin(labels, after) if after else before
        return int(lost.sum()) <= slack * int(before.sum())

    def sample_support_pose(self, s: str, o: str, p: Pose):
        support, target = self.state(s), self.state(o)
        if abs(support_bottom_gap(p, target.half_extents, support.half_extents)) > 0.005:
            return None  # this support would float under the goal, or not fit beneath it
        ps = support_pose(p, target.half_extents, support.half_extents)
        if object_collides(ps, support.half_extents, self.obs.static, margin=POSE_MARGIN):
            return None
        self._placed.append(dataclasses.replace(support, pose=ps))
        return (ps,)

    def sample_pickable_position(self, o: str, p: Pose):
        obj = self.state(o, p)
        if not self.sampler.can(obj, "pickup"):
            return
        obstacles = self.others(o) + [obj]
        candidates = ((q,) for q in self.sampler.pick_positions(obj, self.obs, rng=self.rng))
        while True:
            yield self._first_free(candidates, obstacles, lambda v: self.in_view(v[0], obj), near=obj)

    def sample_droppable_position(self, o: str, p: Pose):
        obj = self.state(o, p)
        if not self.sampler.can(obj, "drop"):
            return
        obstacles = self.others(o) + [obj]
        lo, hi = self.world.min_hand_height, self.world.max_hand_height
        candidates = self.sampler.drop_positions(obj, p, self.obs, rng=self.rng)
        while True:
            yield self._first_free(candidates, obstacles, lambda v: lo <= v[1] <= hi)

    def _first_free(self, candidates, obstacles, accept=None, near: ObjectState | None = None):
        """Of at most `max_draws` candidates whose configuration passes the shared geometric
        tests, the first the agent can walk to from where it stands in the perceived room (a
        reachability test: nothing has to move first), else the first; or None.

        With `near` (a pick position's object, which the agent must see from within the
        visibility range): if no pose that close to it is in the start's free space
        (`_may_reach`: Task 2's target, beyond a boxed-in start), the first that passes the
        tests, with no reachability test (the value returned before, when every candidate was
        unreachable), the rest of its `max_draws` candidates still drawn with
        `reach_keep_draws` (so the episode's later draws are those of before); if one may be
        reachable, up to `reach_draws`
        candidates are drawn while looking for it (once one passed the tests within
        `max_draws`). Learned, Task 2 seed 43: 8 of 500 draws of the blocker's pick positions
        are reachable from inside, so 25 draws mostly found none, and each position beyond the
        gap cost the planner two searches (38 searches; 8 with this).

        `open_reach` (off: measured, not kept): for an object out of reach, the first of
        `max_draws` that is reachable once the movables bounding the start's free space are gone
        (`_reachable_opened`: not a position in a pocket that moving the blocker leaves shut).
        Task 2 learned, 100 seeds: mean searches 4.92 -> 5.07 (seed 82 14 -> 4, seed 43 8 -> 29)."""
        draws, reach = self.max_draws, self.reachable
        if near is not None and self.reach_bound:
            if self._may_reach(near):
                draws = max(draws, self.reach_draws)
            elif self.open_reach:
                reach = self._reachable_opened
            else:
                reach = None
        first = None
        for i, value in zip(range(draws), candidates, strict=False):
            if i >= self.max_draws and first is None:
                break  # nothing passed the tests in max_draws: the call reports nothing, as before
            if (accept is None or accept(value)) and self.conf_free(value[0], obstacles):
                if reach is None or reach(value[0]):
                    if reach is None and near is not None and self.reach_keep_draws:
                        for _ in zip(range(self.max_draws - i - 1), candidates, strict=False):
                            pass  # drawn as before, untested: the episode's later draws stay as they were
                    return value
                first = value if first is None else first
        return first

    def _may_reach(self, obj: ObjectState) -> bool:
        """Whether a pick position of `obj` (within the visibility range of its centre) can be
        reachable from the start (`reachable`), from the perceived boxes alone: False if no cell
        of the start's component of the looser free space (every cell whose clearance is at least
        the agent's radius less one cell) lies that close. A reachable pose is conf-free and joins
        a start cell by a segment the agent's disc sweeps freely, so its cell and every cell that
        segment crosses have at least that clearance: they are all in that component."""
        key = (obj.name, obj.pose)
        if key not in self._reach_cache:
            grid = self.grid(frozenset())
            if self._loose_labels is None:  # from the grid's own clearance field (no new grid)
                loose = free_components(grid.clearance >= grid.radius - grid.resolution)
                # a start component's cells are free in the looser mask too and connected there,
                # so they all lie in one looser component: one cell of each names it (the
                # labels of all of them, np.unique'd, before: the same set)
                labels = [int(loose[int(np.argmax(grid.labels == c))]) for c in sorted(self._start_components())]
                self._loose_labels = np.isin(loose, labels).reshape(grid.n, grid.n)
            bound = self.world.visibility_range + grid.resolution
            # only the cells whose centres can lie within `bound` (a cell wider on each side):
            # the same cells pass as over the whole grid, at a fraction of the cost
            xy = np.array(obj.pose.xy)
            lo = np.clip(np.floor((xy - bound - grid.origin) / grid.resolution).astype(int) - 1, 0, grid.n)
            hi = np.clip(np.ceil((xy + bound - grid.origin) / grid.resolution).astype(int) + 2, 0, grid.n)
            ix, iy = np.nonzero(self._loose_labels[lo[0] : hi[0], lo[1] : hi[1]])
            centers = grid.cell_centers(ix + lo[0], iy + lo[1])
            self._reach_cache[key] = bool(len(ix)) and bool((np.hypot(*(centers - xy).T) <= bound).any())
        return self._reach_cache[key]

    def _start_components(self) -> frozenset:
        """The grid components the agent's start connects to, found once per context."""
        if self._start_labels is None:
            self._start_labels = _components_at(self.grid(frozenset()), self.obs.agent)
        return self._start_labels

    def _reachable_opened(self, q: AgentPose) -> bool:
        """Whether q is in the start's free space once every movable that bounds it (within the
        agent's clearance of one of its cells: Task 2's blocker) is taken away, in the perceived
        room."""
        if self._opened is None:
            grid, start = self.grid(frozenset()), self._start_components()
            cells = np.flatnonzero(np.isin(grid.labels, list(start))) if start else np.empty(0, int)
            centers = grid.cell_centers(cells // grid.n, cells % grid.n)
            reach = self.world.agent_radius + GRID_MARGIN + grid.resolution
            bounding = frozenset(
                o.name for o in self.obs.movable
                if len(cells) and np.hypot(*(centers - np.array(o.pose.xy)).T).min()
                <= bounding_radius(o.half_extents) + reach)  # fmt: skip
            opened = self.grid(bounding)
            self._opened = (opened, _components_at(opened, self.obs.agent))
        opened, labels = self._opened
        return bool(labels & _components_at(opened, q))

    def reachable(self, q: AgentPose) -> bool:
        """Whether q is in a free-space component of the agent's start, in the perceived room."""
        grid, start = self.grid(frozenset()), self._start_components()
        if not start:
            return False
        xy = np.array([q.x, q.y])
        # q's own cell first: the nearest free cell `_connections` would try, so when it is in
        # a start component and the straight step to its centre is free the answer is yes (the
        # same answer, without the window's other cells: 8 ms a call on Task 2 drops)
        ix, iy = grid.cell_of(xy)
        own = int(ix) * grid.n + int(iy)
        if int(grid.labels[own]) in start and grid.segment_free(xy, grid.cell_centers(ix, iy), grid.radius):
            return True
        return bool(start & _components_at(grid, q))

    def plan_motion(self, q1: AgentPose, q2: AgentPose, fluents=()):
        # Paths in order of preference, each avoiding the furniture:
        #  0. given a state (`fluents`: its AtPose facts; a held object has none), first the path
        #     around every movable where it is in that state, or nothing (a failed call: the
        #     planner learns the move is blocked in that state). Later calls, and calls without
        #     a state, go on with the paths that ignore the state:
        #  1. around every movable where it was perceived and where streams may put one;
        #  2. the same but through one of the movables that block the furniture-only path (the
        #     one a plan would move out of the way), then through all of them;
        #  3. around the places streams made only;  4. around the furniture only.
        # Whether a movable is in the way when the path is taken is derived by the planner
        # (UnsafeTraj), so a path through a blocker becomes usable once the blocker has moved.
        all_movables = frozenset(o.name for o in self.obs.movable)
        placed = tuple(self._placed)
        seen = set()

        at = [fact for fact in fluents if str(fact[0]).lower() == "atpose"]
        if at:
            state = tuple(self.state(o, p) for _, o, p in at)
            path = self._clear_path(q1, q2, all_movables, state)
            if path is not None:
                seen.add(tuple(path))
                yield (Trajectory(tuple(path)),)
            elif not self.as_perceived(state) or self._faces_blocker(q1, q2):
                yield None
            # blocked where everything was perceived, on the way to a place that does not look
            # at the blocker (so not a place to handle the blocker itself): go on at once with
            # a path through the blockers, so the planner sees which movable must go first

        def attempts():
            yield frozenset(), placed
            base = self.grid(all_movables).plan(q1, q2)
            if base is None:
                return  # not even the furniture leaves a way
            blockers = [o.name for o in self.obs.movable
                        if path_collides(base, o, radius=self.world.agent_radius)]
            for name in blockers:
                yield frozenset([name]), placed
            yield frozenset(blockers), placed
            yield all_movables, placed
            yield all_movables, ()

        for excluded, around in attempts():
            path = self._clear_path(q1, q2, excluded, around)
            if path is not None and tuple(path) not in seen:
                seen.add(tuple(path))
                yield (Trajectory(tuple(path)),)

    def _faces_blocker(self, q1: AgentPose, q2: AgentPose) -> bool:
        """Whether a movable on the furniture-only path from q1 to q2 is in view from q2 and, with
        `blocker_opens` (default), the way is clear in the perceived room without it: q2 is then
        a place to handle that movable from (the far side of a blocker). A movable merely beside
        the goal (a distractor near Task 2's target), whose removal leaves the way shut, does not
        count: the path through the blockers follows at once, and the planner learns in one
        search, not two, which movable must go first. `blocker_opens = False`: any movable in
        view counts (the behaviour before, 2026-12-20)."""
        base = self.grid(frozenset(o.name for o in self.obs.movable)).plan(q1, q2)
        if base is None:
            return True
        facing = [o for o in self.obs.movable
                  if path_collides(base, o, radius=self.world.agent_radius) and self.in_view(q2, o)]
        if not self.blocker_opens:
            return bool(facing)
        return any(self.grid(frozenset((o.name,))).plan(q1, q2) is not None for o in facing)

    def _clear_path(self, q1: AgentPose, q2: AgentPose, excluded: frozenset[str],
                    around: tuple[ObjectState, ...]) -> list[AgentPose] | None:
        """The grid's path around everything perceived but `excluded`, plus `around`; if it
        passes a movable closer than the clearance test_cfree_traj_pose asks for, planned again
        with those movables grown by the clearance."""
        path = self.grid(excluded, around).plan(q1, q2)
        if path is None:
            return None
        movables = [o for o in self.obs.movable if o.name not in excluded] + list(around)
        traj = Trajectory(tuple(path))
        close = {o.name for o in movables if not self._cfree(traj, o)}
        if not close:
            return path
        grown = tuple(_grown(o, PATH_CLEARANCE) if o.name in close else o for o in movables)
        return self.grid(frozenset(o.name for o in self.obs.movable), grown).plan(q1, q2) or path

    def test_cfree_traj_pose(self, t: Trajectory, o: str, p: Pose) -> bool:
        return self._cfree(t, self.state(o, p))

    def _cfree(self, t: Trajectory, obj: ObjectState) -> bool:
        """Whether the path keeps clear of the object (a pure function of the two, kept: about
        half the calls of a Task 3 solve repeat one, `_clear_path` and the planner's tests
        asking about the same movables where they were perceived)."""
        key = (t.waypoints, obj)
        free = self._cfree_cache.get(key)
        if free is None:
            free = self._cfree_cache[key] = self._path_keeps_clear(t, obj)
        return free

    def _path_keeps_clear(self, t: Trajectory, obj: ObjectState) -> bool:
        # the clearance keeps the way free of drops that land a little off: an object where it
        # was perceived has not been dropped and needs only the agent's radius (the world's own
        # test), and so does an object beside an end (a configuration the agent stands at,
        # checked with its radius when it was sampled, such as a pick conf beside its object)
        radius = self.world.agent_radius
        if obj.pose != self.obs.object(obj.name).pose and not self._near_ends(t.waypoints, obj):
            radius += PATH_CLEARANCE
        return not path_collides(t.waypoints, obj, radius=radius)

    def _near_ends(self, path, obj: ObjectState) -> bool:
        reach = self.world.agent_radius + 2 * PATH_CLEARANCE
        return bool(path) and any(agent_collides(q, (obj,), radius=reach) for q in (path[0], path[-1]))

    def test_cfree_pose_pose(self, o: str, p: Pose, o2: str, p2: Pose) -> bool:
        return not boxes_overlap(p, self.state(o).half_extents, p2, self.state(o2).half_extents,
                                 margin=POSE_MARGIN)


def _grown(obj: ObjectState, by: float) -> ObjectState:
    """The object with its box grown by `by` sideways (the motion grid then keeps that clearance)."""
    hx, hy, hz = obj.half_extents
    return dataclasses.replace(obj, half_extents=(hx + by, hy + by, hz))
