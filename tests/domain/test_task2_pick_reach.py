"""Pick positions and reachability from a boxed-in start (Task 2), read from the Observation only:
no pick position of an object out of the start's reach is tested for reachability, and the
blocker's rare reachable positions are looked for beyond the first 25 draws."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from afford.affordances.hand import HandSampler
from afford.config import WorldConfig, load_catalogue
from afford.domain.streams import StreamContext
from afford.geometry.collision import path_collides
from afford.geometry.poses import AgentPose
from afford.sim import World
from afford.tasks import generate
from afford.tasks.config import load_task, task_config_path

CATALOGUE = load_catalogue()
WORLD = WorldConfig()


def _scene(seed: int):
    config = load_task(task_config_path(2), CATALOGUE).model_copy(update={"distractors": 20})
    inst = generate(config, CATALOGUE, seed=seed)
    with World(inst.scene, CATALOGUE, config.world, rng=np.random.default_rng(0)) as world:
        obs = world.perceive()
    return inst, obs


def _ctx(obs, inst, **kw) -> StreamContext:
    return StreamContext(obs=obs, sampler=HandSampler(WORLD), world=WORLD,
                         regions={"interior": inst.interior}, rng=np.random.default_rng(1), **kw)  # fmt: skip


@pytest.mark.parametrize("seed", [3, 43, 97])
def test_the_target_is_out_of_the_starts_reach_and_the_blocker_is_not(seed):
    inst, obs = _scene(seed)
    ctx = _ctx(obs, inst)
    assert ctx._may_reach(obs.object(inst.blocker))
    assert not ctx._may_reach(obs.object(inst.target))


@pytest.mark.parametrize("seed", [3, 43, 97])
def test_no_pose_in_view_of_an_object_out_of_reach_is_reachable(seed):
    """The bound is sound: of 3000 free poses in view of every object it rules out (the target,
    distractors beyond the enclosure), none is reachable from the start."""
    inst, obs = _scene(seed)
    ctx = _ctx(obs, inst)
    rng = np.random.default_rng(seed)
    ruled_out = [o for o in obs.movable if not ctx._may_reach(o)]
    assert obs.object(inst.target) in ruled_out
    for obj in ruled_out:
        obstacles = ctx.others(obj.name) + [obj]
        r = rng.uniform(0.0, WORLD.visibility_range, 3000)
        a = rng.uniform(-np.pi, np.pi, 3000)
        poses = [AgentPose(obj.pose.x + r_ * np.cos(a_), obj.pose.y + r_ * np.sin(a_), a_ + np.pi) for r_, a_ in zip(r, a, strict=True)]
        free = [q for q in poses if ctx.conf_free(q, obstacles)]
        assert free
        assert not any(ctx.reachable(q) for q in free)


def _counted(values):
    drawn = [0]

    def gen():
        for v in values:
            drawn[0] += 1
            yield v
    return gen(), drawn


def _pick_case(role: str, n: int):
    """Seed 3's context, its blocker or target (`role`), their obstacles and n pick confs."""
    inst, obs = _scene(3)
    ctx = _ctx(obs, inst, reach_keep_draws=False)  # t2tail's version: no draw after the first free one
    obj = obs.object(getattr(inst, role))
    draws = ctx.sampler.pick_positions(obj, obs, rng=np.random.default_rng(5))
    confs = [(q,) for _, q in zip(range(n), draws, strict=False)]
    return inst, obs, ctx, obj, ctx.others(obj.name) + [obj], confs


def test_a_pick_of_an_object_out_of_reach_takes_the_first_free_candidate_without_drawing_on():
    inst, obs, ctx, target, obstacles, confs = _pick_case("target", 60)
    first_free = next(v for v in confs if ctx.in_view(v[0], target) and ctx.conf_free(v[0], obstacles))
    gen, drawn = _counted(confs)
    got = ctx._first_free(gen, obstacles, lambda v: ctx.in_view(v[0], target), near=target)
    assert got == first_free
    assert drawn[0] == confs.index(first_free) + 1
    old = _ctx(obs, inst, reach_draws=25, reach_bound=False)  # the behaviour before: 25 draws
    gen, drawn = _counted(confs)
    assert old._first_free(gen, obstacles, lambda v: old.in_view(v[0], target), near=target) == first_free
    assert drawn[0] == 25


def test_a_pick_out_of_reach_still_draws_its_25_candidates_so_later_draws_stay_as_before():
    inst, obs, _, target, obstacles, confs = _pick_case("target", 60)
    ctx = _ctx(obs, inst)  # the default: reach_bound with reach_keep_draws
    first_free = next(v for v in confs if ctx.in_view(v[0], target) and ctx.conf_free(v[0], obstacles))
    gen, drawn = _counted(confs)
    assert ctx._first_free(gen, obstacles, lambda v: ctx.in_view(v[0], target), near=target) == first_free
    assert drawn[0] == 25 and confs.index(first_free) < 24


def test_a_reachable_pick_position_is_looked_for_beyond_the_first_25_draws():
    inst, obs, ctx, blocker, obstacles, confs = _pick_case("blocker", 400)
    unreachable = [v for v in confs if ctx.conf_free(v[0], obstacles) and not ctx.reachable(v[0])]
    reachable = [v for v in confs if ctx.conf_free(v[0], obstacles) and ctx.reachable(v[0])]
    assert len(unreachable) >= 40 and reachable
    candidates = unreachable[:40] + reachable[:1]  # the reachable one is the 41st draw
    assert ctx._first_free(iter(candidates), obstacles, near=blocker) == reachable[0]
    old = _ctx(obs, inst, reach_draws=25, reach_bound=False)
    assert old._first_free(iter(candidates), obstacles, near=blocker) == unreachable[0]
    # nothing passes the tests within 25 draws: the call reports nothing, as before
    blocked = [(dataclasses.replace(obs.agent, x=blocker.pose.x, y=blocker.pose.y),)] * 25 + reachable[:1]
    assert ctx._first_free(iter(blocked), obstacles, near=blocker) is None


def _perceived(obs):
    return [("AtPose", o.name, o.pose) for o in obs.movable]


def test_a_movable_beside_the_goal_that_leaves_the_way_shut_does_not_stop_the_path_through_the_blocker():
    """Seed 4: the furniture-only way to a pick position of the target passes a distractor in
    view of it; removing that one leaves the blocker in the gap, so the first fluent call in the
    perceived state gives the way through the blocker (one search), not nothing (two)."""
    inst, obs = _scene(4)
    goal = AgentPose(-1.757, 1.636, -0.26)
    ctx = _ctx(obs, inst)
    assert ctx.conf_free(goal, obs.objects) and not ctx.reachable(goal)
    assert not ctx._faces_blocker(obs.agent, goal)
    (traj,) = next(ctx.plan_motion(obs.agent, goal, _perceived(obs)))
    assert path_collides(traj.waypoints, obs.object(inst.blocker), radius=WORLD.agent_radius)
    old = _ctx(obs, inst, blocker_opens=False)  # the behaviour before: any movable in view counts
    assert old._faces_blocker(obs.agent, goal)
    assert next(old.plan_motion(obs.agent, goal, _perceived(obs))) is None


def test_the_far_side_of_the_blocker_still_gives_nothing_first():
    """Seed 43: a pick position of the blocker beyond the gap looks at the blocker, and removing
    the blocker opens the way: the first fluent call in the perceived state gives nothing."""
    inst, obs = _scene(43)
    blocker = obs.object(inst.blocker)
    goal = AgentPose(0.324, -0.936, 2.46)
    ctx = _ctx(obs, inst)
    assert ctx.in_view(goal, blocker) and not ctx.reachable(goal)
    assert ctx._faces_blocker(obs.agent, goal)
    assert next(ctx.plan_motion(obs.agent, goal, _perceived(obs))) is None


@pytest.mark.parametrize("seed", [3, 43])
def test_reachable_answers_as_the_grid_connections_do(seed):
    """The own-cell shortcut gives the answer of the full connection search on 1500 poses."""
    inst, obs = _scene(seed)
    ctx = _ctx(obs, inst)
    grid, start = ctx.grid(frozenset()), ctx._start_components()
    rng = np.random.default_rng(seed)
    half = obs.room_size / 2
    answers = []
    for x, y in rng.uniform(-half, half, (1500, 2)):
        q = AgentPose(float(x), float(y), 0.0)
        full = bool(start & {int(grid.labels[c]) for c in grid._connections(np.array([x, y]), grid.radius)})
        assert ctx.reachable(q) == full
        answers.append(full)
    assert any(answers) and not all(answers)


def _may_reach_whole_grid(ctx: StreamContext, obj) -> bool:
    """`_may_reach` over every cell of the start's looser components (its answer before it
    looked only at the cells near the object)."""
    grid = ctx.grid(frozenset())
    ctx._may_reach(obj)  # builds the components
    cells = np.flatnonzero(ctx._loose_labels.ravel())
    centers = grid.cell_centers(cells // grid.n, cells % grid.n)
    bound = WORLD.visibility_range + grid.resolution
    return bool(len(cells)) and bool((np.hypot(*(centers - np.array(obj.pose.xy)).T) <= bound).any())


@pytest.mark.parametrize("seed", [3, 43])
def test_may_reach_looks_near_the_object_and_answers_as_over_the_whole_grid(seed):
    """At 400 object positions over the room (and beyond its walls) and 50 at the bound from a cell, the
    windowed test gives the whole grid's answer, both answers occurring."""
    inst, obs = _scene(seed)
    ctx = _ctx(obs, inst)
    obj = obs.object(inst.target)
    rng = np.random.default_rng(seed)
    half = 0.5 * obs.room_size
    answers = []
    grid = ctx.grid(frozenset())
    ctx._may_reach(obj)
    cells = rng.choice(np.flatnonzero(ctx._loose_labels.ravel()), 50)
    bound = WORLD.visibility_range + grid.resolution
    edge = grid.cell_centers(cells // grid.n, cells % grid.n) + [bound, 0.0]  # a cell at the bound
    for x, y in [*rng.uniform(-half - 0.5, half + 0.5, (400, 2)), *edge]:
        moved = dataclasses.replace(obj, pose=dataclasses.replace(obj.pose, position=(x, y, obj.pose.position[2])))
        answers.append(ctx._may_reach(moved))
        assert answers[-1] == _may_reach_whole_grid(ctx, moved)
    assert any(answers) and not all(answers)
