"""Task 2's motion streams: reachability preference, fluent motion through the blocker, and the
clearance kept only around objects that have been moved (all read from the Observation)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from afford.affordances.hand import HandSampler
from afford.config import WorldConfig, load_catalogue
from afford.domain.streams import PATH_CLEARANCE, StreamContext, Trajectory
from afford.geometry.collision import path_collides
from afford.geometry.poses import AgentPose, Pose
from afford.sim import World
from afford.tasks import generate
from afford.tasks.config import load_task, task_config_path

CATALOGUE = load_catalogue()
WORLD = WorldConfig()


@pytest.fixture(scope="module")
def task2():
    config = load_task(task_config_path(2), CATALOGUE)
    inst = generate(config, CATALOGUE, seed=3)
    with World(inst.scene, CATALOGUE, config.world, rng=np.random.default_rng(0)) as world:
        obs = world.perceive()
    return inst, obs


def _ctx(obs, inst, seed=1):
    return StreamContext(obs=obs, sampler=HandSampler(WORLD), world=WORLD,
                         regions={"interior": inst.interior}, rng=np.random.default_rng(seed))  # fmt: skip


def _conf(ctx, name, pose):
    return next(out for out in ctx.sample_pickable_position(name, pose) if out)[0]


def test_the_blockers_pick_conf_is_reachable_from_the_start_and_the_targets_is_not(task2):
    inst, obs = task2
    ctx = _ctx(obs, inst)
    assert ctx.reachable(obs.agent)
    assert ctx.reachable(_conf(ctx, inst.blocker, obs.object(inst.blocker).pose))
    beyond = _conf(ctx, inst.target, obs.object(inst.target).pose)  # still offered, though unreachable
    assert not ctx.reachable(beyond)


def test_pick_confs_reachable_from_the_start_are_preferred(task2):
    inst, obs = task2
    blocker = obs.object(inst.blocker)
    picked = [_conf(_ctx(obs, inst, seed), inst.blocker, blocker.pose) for seed in range(5)]
    assert all(_ctx(obs, inst).reachable(q) for q in picked)


def test_fluent_motion_blocked_where_everything_was_perceived_yields_the_way_through_the_blocker(task2):
    inst, obs = task2
    ctx = _ctx(obs, inst)
    goal = _conf(ctx, inst.target, obs.object(inst.target).pose)
    state = [("AtPose", o.name, o.pose) for o in obs.movable]
    first = next(ctx.plan_motion(obs.agent, goal, state))
    assert first is not None  # not a failed call: the planner sees at once which movable blocks
    (traj,) = first
    assert traj.waypoints[0] == obs.agent and traj.waypoints[-1] == goal
    assert path_collides(traj.waypoints, obs.object(inst.blocker), radius=WORLD.agent_radius)


def test_fluent_motion_in_a_changed_state_never_goes_through_an_object_there_first(task2):
    inst, obs = task2
    ctx = _ctx(obs, inst)
    goal = _conf(ctx, inst.target, obs.object(inst.target).pose)
    start = _conf(ctx, inst.blocker, obs.object(inst.blocker).pose)
    for out in ctx.sample_pose_in_region(inst.blocker, "interior"):
        if out is not None:
            break
    where = {o.name: o.pose for o in obs.movable} | {inst.blocker: out[0]}
    first = next(ctx.plan_motion(start, goal, [("AtPose", n, p) for n, p in where.items()]))
    if first is not None:  # a path in that state avoids every movable where it is in that state
        for name, pose in where.items():
            obj = dataclasses.replace(obs.object(name), pose=pose)
            assert not path_collides(first[0].waypoints, obj, radius=WORLD.agent_radius)


def _passing(obj, gap: float) -> Trajectory:
    """A straight 2 m walk along the object's long side, `gap` beyond the agent's radius."""
    hx, hy, _ = obj.half_extents
    c, s = math.cos(obj.pose.yaw), math.sin(obj.pose.yaw)
    off = hy + WORLD.agent_radius + gap
    pts = [(-hx - 1.0, off), (hx + 1.0, off)]
    return Trajectory(tuple(AgentPose(obj.pose.x + c * x - s * y, obj.pose.y + s * x + c * y, obj.pose.yaw)
                            for x, y in pts))  # fmt: skip


def test_clearance_is_asked_only_around_objects_away_from_where_they_were_perceived(task2):
    inst, obs = task2
    ctx = _ctx(obs, inst)
    blocker = obs.object(inst.blocker)
    near = _passing(blocker, PATH_CLEARANCE / 2)
    assert ctx.test_cfree_traj_pose(near, inst.blocker, blocker.pose)  # where it was: radius only
    p = blocker.pose
    moved = Pose((p.position[0] + 1e-4, p.position[1], p.position[2]), p.orientation)
    assert not ctx.test_cfree_traj_pose(near, inst.blocker, moved)  # dropped there: keep clearance
    far = _passing(blocker, 2 * PATH_CLEARANCE)
    assert ctx.test_cfree_traj_pose(far, inst.blocker, moved)


@pytest.mark.parametrize("seed", [0, 3])
def test_blocker_placements_in_the_interior_mostly_leave_the_agent_its_floor(seed):
    from afford.geometry.motion import OccupancyGrid

    config = load_task(task_config_path(2), CATALOGUE)
    inst = generate(config, CATALOGUE, seed=seed)
    with World(inst.scene, CATALOGUE, config.world, rng=np.random.default_rng(0)) as world:
        obs = world.perceive()
    ctx = _ctx(obs, inst)
    rest = [o for o in obs.objects if o.name != inst.blocker]
    without = OccupancyGrid(rest, obs.room_size, WORLD.agent_radius, margin=0.08)
    reach = np.isin(without.labels, list(without.components_near((obs.agent.x, obs.agent.y))))
    gen = ctx.sample_pose_in_region(inst.blocker, "interior")
    poses = [out[0] for out in (next(gen) for _ in range(10)) if out is not None]
    assert len(poses) >= 8
    kept = 0
    for pose in poses:  # checked independently: a fresh grid with the blocker put there
        grid = OccupancyGrid([*rest, dataclasses.replace(obs.object(inst.blocker), pose=pose)],
                             obs.room_size, WORLD.agent_radius, margin=0.08)  # fmt: skip
        here = np.isin(grid.labels, list(grid.components_near((obs.agent.x, obs.agent.y))))
        floor = reach & grid.free.ravel()
        kept += (floor & ~here).sum() <= 0.05 * floor.sum()
    assert kept >= len(poses) - 1  # only when no draw of a call keeps it is one offered anyway


def test_a_grid_with_one_obstacle_added_in_place_matches_a_grid_built_with_it():
    from afford.geometry.motion import OccupancyGrid, free_components
    from tests.geometry.helpers import box

    room = [box("sofa", 0.0, 0.0, 0.9, 0.4), box("wall", 0.0, 1.2, 2.5, 0.1)]
    extra = box("crate", 1.6, 0.6, 0.3, 0.3, yaw=0.3)
    base = OccupancyGrid(room, 6.0, 0.2, margin=0.08)
    full = OccupancyGrid([*room, extra], 6.0, 0.2, margin=0.08)
    free = base.free_with(extra)
    assert np.array_equal(free, full.free)
    labels = free_components(free)
    # the same partition of the free cells into components as the grid's own graph
    pairs = {(int(a), int(b)) for a, b in zip(labels[free.ravel()], full.labels[free.ravel()], strict=True)}
    assert len({a for a, _ in pairs}) == len(pairs) == len({b for _, b in pairs})
