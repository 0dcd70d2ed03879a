import math

import numpy as np
import pytest

from afford.affordances.hand import HandSampler
from afford.config import WorldConfig, load_catalogue
from afford.domain.streams import StreamContext
from afford.geometry.agent import hand_point
from afford.geometry.collision import agent_collides
from afford.sim import World
from afford.tasks import generate
from afford.tasks.config import load_task, task_config_path

CATALOGUE = load_catalogue()
WORLD = WorldConfig()


@pytest.fixture(scope="module")
def task1():
    config = load_task(task_config_path(1), CATALOGUE).model_copy(update={"distractors": 20})
    inst = generate(config, CATALOGUE, seed=5)
    with World(inst.scene, CATALOGUE, config.world, rng=np.random.default_rng(0)) as world:
        obs = world.perceive()
    ctx = StreamContext(obs=obs, sampler=HandSampler(WORLD), world=WORLD,
                        regions={"goal": inst.goal_region}, rng=np.random.default_rng(1))
    return inst, obs, ctx


def test_region_placements_rest_inside_the_region(task1):
    inst, obs, ctx = task1
    gen = ctx.sample_pose_in_region(inst.target, "goal")
    poses = [out[0] for out in (next(gen) for _ in range(10)) if out is not None]
    assert len(poses) >= 5
    half = obs.object(inst.target).half_extents
    for p in poses:
        assert inst.goal_region.contains_footprint(p, half)
        assert p.z == pytest.approx(half[2])


def test_pick_positions_are_free_and_face_the_object_within_range(task1):
    inst, obs, ctx = task1
    target = obs.object(inst.target)
    gen = ctx.sample_pickable_position(inst.target, target.pose)
    confs = [out[0] for out in (next(gen) for _ in range(10)) if out is not None]
    assert confs
    for q in confs:
        assert not agent_collides(q, obs.objects, radius=WORLD.agent_radius, room_size=obs.room_size)
        dx, dy = target.pose.x - q.x, target.pose.y - q.y
        assert math.hypot(dx, dy) <= WORLD.visibility_range
        assert abs(math.remainder(math.atan2(dy, dx) - q.yaw, 2 * math.pi)) < 1e-6


def test_hand_drop_puts_the_hand_straight_above_the_target(task1):
    inst, obs, ctx = task1
    target = next(out[0] for out in ctx.sample_pose_in_region(inst.target, "goal") if out)
    q, h = next(out for out in ctx.sample_droppable_position(inst.target, target) if out)
    hand = hand_point(q, WORLD.hand_reach, h)
    assert hand[:2] == pytest.approx([target.x, target.y], abs=1e-9)
    assert h > target.z


def test_motion_is_free_of_furniture_and_ends_at_the_goal(task1):
    inst, obs, ctx = task1
    target = obs.object(inst.target)
    q2 = next(out[0] for out in ctx.sample_pickable_position(inst.target, target.pose) if out)
    (traj,) = next(ctx.plan_motion(obs.agent, q2))
    assert traj.waypoints[0] == obs.agent and traj.waypoints[-1] == q2
    for w in traj.waypoints:
        assert not agent_collides(w, obs.static, radius=WORLD.agent_radius, room_size=obs.room_size)


def test_collision_tests_see_overlaps_and_allow_touching(task1):
    inst, obs, ctx = task1
    target = obs.object(inst.target)
    assert not ctx.test_cfree_pose_pose(inst.target, target.pose, inst.target, target.pose)
    other = next(o for o in obs.movable if o.name != inst.target)
    assert ctx.test_cfree_pose_pose(inst.target, target.pose, other.name, other.pose)


def test_grids_of_the_same_boxes_are_one_grid(task1):
    """The state's grid with every movable where it was perceived is the perceived room's grid
    (its obstacles listed in another order), built once."""
    inst, obs, ctx = task1
    movables = frozenset(o.name for o in obs.movable)
    state = tuple(reversed(obs.movable))
    room = ctx.grid(frozenset())
    assert ctx.grid(movables, state) is room
    assert ctx.grid(movables) is not room


def test_path_clearance_answers_are_kept_and_are_the_computed_ones(task1, monkeypatch):
    """_cfree keeps each (path, object state) answer: asked again (the planner's tests repeat
    _clear_path's), the kept answer is the one computed, for every movable at every pose asked."""
    from afford.domain import streams

    inst, obs, ctx = task1
    target = obs.object(inst.target)
    q2 = next(out[0] for out in ctx.sample_pickable_position(inst.target, target.pose) if out)
    (traj,) = next(ctx.plan_motion(obs.agent, q2))
    moved = [ctx.state(o.name, streams.Pose((o.pose.x + 0.3, o.pose.y, o.pose.z), o.pose.orientation))
             for o in obs.movable]  # fmt: skip
    asked = list(obs.movable) + moved
    first = [ctx._cfree(traj, o) for o in asked]
    assert first == [ctx._path_keeps_clear(traj, o) for o in asked]
    assert not all(first) and any(first)  # some movables near the path
    computed = []
    monkeypatch.setattr(streams.StreamContext, "_path_keeps_clear", lambda self, t, o: computed.append(o))
    assert [ctx._cfree(traj, o) for o in asked] == first and not computed


def test_the_looser_start_space_is_the_union_of_the_start_cells_looser_components(task1):
    """_may_reach's looser free space, named by one cell per start component, is the one the
    labels of every start cell named (the computation before geo8, kept here)."""
    from afford.geometry.motion import free_components

    inst, obs, ctx = task1
    ctx._may_reach(obs.object(inst.target))
    grid = ctx.grid(frozenset())
    loose = free_components(grid.clearance >= grid.radius - grid.resolution)
    strict = np.flatnonzero(np.isin(grid.labels, list(ctx._start_components())))
    labels = np.unique(loose[strict])
    want = np.isin(loose, labels[labels >= 0]).reshape(grid.n, grid.n)
    assert ctx._start_components() and want.any()
    assert np.array_equal(ctx._loose_labels, want)
