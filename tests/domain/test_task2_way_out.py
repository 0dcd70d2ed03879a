"""Task 2's scenes leave a way out once the blocker has moved: no extra object narrows the floor
beyond the gap to a passage the motion planner cannot take (which made the task need a second
object moved, and spent the whole planning budget: seeds 4 and 23 with 20 extra objects)."""

from __future__ import annotations

import numpy as np
import pytest

from afford.config import WorldConfig, load_catalogue
from afford.domain.streams import GRID_MARGIN
from afford.geometry.motion import OccupancyGrid
from afford.sim import World
from afford.tasks import generate
from afford.tasks.config import load_task, task_config_path

CATALOGUE = load_catalogue()
WORLD = WorldConfig()


@pytest.mark.parametrize("seed", [4, 23, 0, 1, 2])
def test_with_the_blocker_gone_the_agent_reaches_the_target_past_every_extra_object(seed):
    config = load_task(task_config_path(2), CATALOGUE).model_copy(update={"distractors": 20})
    inst = generate(config, CATALOGUE, seed=seed)
    with World(inst.scene, CATALOGUE, config.world, rng=np.random.default_rng(0)) as world:
        obs = world.perceive()
    rest = [o for o in obs.objects if o.name not in (inst.blocker, inst.target)]
    # the streams' motion grid; its paths are retried on the finer grid (radius + 2 cm)
    grid = OccupancyGrid(rest, obs.room_size, WORLD.agent_radius, margin=GRID_MARGIN).finer()
    target = obs.object(inst.target).pose
    assert grid.components_near((obs.agent.x, obs.agent.y)) & grid.components_near(target.position[:2])
