"""Task 2 tests sampling: where the blocker comes to rest decides whether the way out is free."""

from __future__ import annotations

import math

import pytest

from afford.affordances.careful import CarefulSampler
from afford.config import load_catalogue
from afford.domain.execution import execute_step
from afford.domain.problem import build_problem
from afford.experiments.episode import episode_rngs
from afford.experiments.types import EpisodeSpec
from afford.geometry.poses import Pose
from afford.tasks import generate, judge
from afford.tasks.config import load_task, task_config_path

CATALOGUE = load_catalogue()
SPEC = EpisodeSpec(task=2, distractors=0, method="careful", run=0, seed=0)


@pytest.fixture(scope="module")
def planned():
    from afford.planner import solve
    from afford.sim import World

    config = load_task(task_config_path(2), CATALOGUE).model_copy(update={"blockers": ["crate"]})
    instance = generate(config, CATALOGUE, seed=SPEC.seed)
    world_rng, sampler_rng = episode_rngs(SPEC)
    with World(instance.scene, CATALOGUE, config.world, rng=world_rng) as world:
        problem = build_problem(instance, world.perceive(), CarefulSampler(config.world), config.world,
                                rng=sampler_rng)
        solution = solve(problem, algorithm="focused", max_time=120)
    assert solution.plan is not None
    plan = list(solution.plan)
    assert [a.name for a in plan] == ["move", "pick", "move", "drop", "move", "pick"]
    return config, instance, plan


def _play(planned, landing):
    """Execute the plan; right after the drop, put the blocker at `landing(plan, world)`."""
    from afford.sim import World

    config, instance, plan = planned
    world_rng, _ = episode_rngs(SPEC)
    with World(instance.scene, CATALOGUE, config.world, rng=world_rng) as world:
        records = []
        for i, action in enumerate(plan):
            records.append(execute_step(world, i + 1, action))
            if not records[-1].ok:
                break
            if action.name == "drop":
                world.set_object_pose(instance.blocker, landing(plan, world))
                world.settle()
        return records, judge(world, instance)


def _as_planned(plan, world):
    return plan[3].args[1]  # the drop's planned rest pose


def _in_the_way_out(plan, world):
    """On the path of the move that leaves the enclosure, clear of where the agent stands."""
    agent = world.agent
    path = plan[4].args[1].waypoints
    spot = next(w for w in path if math.hypot(w.x - agent.x, w.y - agent.y) > 0.45)
    half_z = CATALOGUE.objects["crate"].half_extents[2]
    return Pose.from_xyz_yaw(spot.x, spot.y, half_z, 0.0)


def test_a_blocker_landing_where_planned_leaves_the_way_out_free(planned):
    records, verdict = _play(planned, _as_planned)
    assert all(r.ok for r in records) and len(records) == 6
    assert verdict.success


def test_a_blocker_landing_in_the_way_out_blocks_it(planned):
    records, verdict = _play(planned, _in_the_way_out)
    assert records[-1].action == "move" and not records[-1].ok
    assert "blocker" in records[-1].reason
    assert not verdict.success


def test_task2_blockers_come_from_the_whole_catalogue():
    config = load_task(task_config_path(2), CATALOGUE)
    assert set(config.blockers) == set(CATALOGUE.objects)
    instances = [generate(config, CATALOGUE, seed=s) for s in range(12)]
    drawn = {i.scene.object(i.blocker).type for i in instances}
    assert len(drawn) >= 5  # not one type every time
