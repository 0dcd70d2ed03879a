"""Turn a perceived scene and a task into a PDDLStream-style problem for afford.planner."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from afford.affordances.base import AffordanceSampler
from afford.config import WorldConfig
from afford.domain import cabinets
from afford.domain.streams import StreamContext
from afford.planner import PDDLProblem, from_fn, from_gen_fn, from_test
from afford.scene import Observation
from afford.tasks import task_of
from afford.tasks.config import TaskInstance

DOMAIN_DIR = Path(__file__).resolve().parent
DOMAIN_PDDL = DOMAIN_DIR / "domain.pddl"
STREAM_PDDL = DOMAIN_DIR / "stream.pddl"


def initial_facts(task: TaskInstance, obs: Observation) -> list[tuple]:
    """The facts of the state perceived in `obs` (what is held included), then the task's own."""
    q0, held = obs.agent, obs.holding
    hand = ("HandEmpty",) if held is None else ("Holding", held)
    init: list[tuple] = [hand, ("CanMove",), ("Conf", q0), ("AtConf", q0)]
    for obj in obs.movable:
        # No (Resting o p0): an object is dropped only at poses a stream made for the task, never
        # back where it was (which would let a plan spend a pick and a drop as a no-op).
        init.append(("Obj", obj.name))
        if obj.name != held:  # a held object is at no pose until it is dropped
            init += [("Pose", obj.name, obj.pose), ("AtPose", obj.name, obj.pose)]
        if obj.pickupable:
            init.append(("Graspable", obj.name))
    return init + cabinets.facts(obs) + task_of(task).facts(task)


def goal_formula(task: TaskInstance, obs: Observation | None = None) -> tuple:
    """The task's goal; given what is perceived when the task's goal depends on it (task 5)."""
    return task_of(task).goal(task) if obs is None else task_of(task).goal_given(task, obs)


def build_problem(task: TaskInstance, obs: Observation, sampler: AffordanceSampler,
                  world: WorldConfig, *, rng: np.random.Generator) -> PDDLProblem:
    regions = task_of(task).regions(task)
    ctx = StreamContext(obs=obs, sampler=sampler, world=world, regions=regions, rng=rng)
    stream_map = {
        "sample-pose-in-region": from_gen_fn(ctx.sample_pose_in_region),
        "sample-support-pose": from_fn(ctx.sample_support_pose),
        "sample-pickable-position": from_gen_fn(ctx.sample_pickable_position),
        "sample-droppable-position": from_gen_fn(ctx.sample_droppable_position),
        "plan-motion": from_gen_fn(ctx.plan_motion),
        "test-cfree-traj-pose": from_test(ctx.test_cfree_traj_pose),
        "test-cfree-pose-pose": from_test(ctx.test_cfree_pose_pose),
        **cabinets.stream_map(ctx),
    }
    return PDDLProblem(DOMAIN_PDDL, {}, STREAM_PDDL, stream_map, initial_facts(task, obs),
                       goal_formula(task, obs))
