"""Task 5 (beyond the paper: its future work, partial observability): the target is inside one
of 2-4 closed opaque cabinets, and the agent does not know which (perception does not report
what is inside a closed cabinet). It plans over its belief: while the target is unseen, the goal
is to open the nearest cabinet not yet opened (hand empty); after each OpenObject it looks again and replans
(`observe_after`); once the target is seen, the goal is to hold it. Judged by success and by the
number of cabinets opened (in the verdict's reason).
"""

from __future__ import annotations

import math

import numpy as np

from afford.config import Catalogue
from afford.scene import Observation
from afford.tasks.base import Task, Verdict
from afford.tasks.config import TaskConfig, TaskInstance
from afford.tasks.scenes import SceneBuilder
from afford.tasks.task4_cabinet import add_cabinet, put_inside


class SearchCabinets(Task):
    id = 5
    name = "search closed cabinets"
    steps = 4  # when the first cabinet opened holds the target: move, open, move, pick-inside
    observe_after = frozenset({"open"})
    beyond_paper = True

    def generate(self, config: TaskConfig, catalogue: Catalogue, *, seed: int,
                 rng: np.random.Generator) -> TaskInstance:
        b = SceneBuilder(config, catalogue, rng=rng)
        b.scatter_furniture(config.furniture_count)
        lo, hi = config.cabinet_count
        count = int(rng.integers(lo, hi + 1))
        names = tuple(add_cabinet(b, str(rng.choice(config.cabinets)), rng=rng) for _ in range(count))
        holder = names[int(rng.integers(count))]
        target = put_inside(b, holder, str(rng.choice(config.targets)), prefix="target", rng=rng)
        agent = b.place_agent()
        b.scatter_distractors()
        return TaskInstance(config, seed, b.scene(agent), target, cabinets=names)

    def goal(self, instance: TaskInstance) -> tuple:
        return ("Holding", instance.target)

    def goal_given(self, instance: TaskInstance, obs: Observation) -> tuple:
        names = {o.name for o in obs.objects}
        if instance.target in names or obs.holding == instance.target:
            return self.goal(instance)
        closed = [c for c in (obs.object(n) for n in instance.cabinets) if not c.is_open]
        if not closed:
            return self.goal(instance)  # nowhere left to look: the planner finds no plan
        nearest = min(closed, key=lambda c: math.hypot(c.pose.x - obs.agent.x, c.pose.y - obs.agent.y))
        # with the hand empty: task 5 has nowhere to put down what a plan might pick up on the way
        return ("and", ("IsOpen", nearest.name), ("HandEmpty",))

    def judge(self, world, instance: TaskInstance) -> Verdict:
        opened = len(dict.fromkeys(world.opened))
        looked = f"opened {opened} of {len(instance.cabinets)} cabinets"
        if world.holding == instance.target:
            return Verdict(True, f"holding the target; {looked}")
        return Verdict(False, f"holding {world.holding or 'nothing'}, not the target; {looked}")
