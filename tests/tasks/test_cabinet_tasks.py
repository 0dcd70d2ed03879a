"""Tasks 4 and 5: seeded scenes with the target inside a cabinet, and task 5's belief goal."""

import numpy as np
import pytest

from afford.config import load_catalogue
from afford.sim import World
from afford.tasks import generate, task_of
from afford.tasks.config import load_task, task_config_path

CATALOGUE = load_catalogue()


def _instance(task, seed, distractors=0):
    config = load_task(task_config_path(task), CATALOGUE).model_copy(update={"distractors": distractors})
    return generate(config, CATALOGUE, seed=seed)


@pytest.mark.parametrize("task", [4, 5])
def test_cabinet_scenes_are_seeded_and_deterministic(task):
    a, b, c = _instance(task, 7, 20), _instance(task, 7, 20), _instance(task, 8, 20)
    assert a == b and a.scene != c.scene
    assert len([o for o in a.scene.objects if o.name.startswith("distractor")]) == 20


@pytest.mark.parametrize("seed", range(5))
def test_task4_puts_the_target_inside_its_closed_cabinet(seed):
    inst = _instance(4, seed, 20)
    assert len(inst.cabinets) == 1
    with World(inst.scene, CATALOGUE, inst.config.world, rng=np.random.default_rng(0)) as w:
        cab = w.cabinet(inst.cabinets[0])
        assert cab.contains(w.object_pose(inst.target).position) and w.openness(cab.name) == 0.0
        assert w.settle(200) < 200  # the scene starts at rest
        assert cab.contains(w.object_pose(inst.target).position)
        assert inst.target in {o.name for o in w.perceive().objects}  # a glass door


@pytest.mark.parametrize("seed", range(5))
def test_task5_hides_the_target_in_one_of_two_to_four_closed_cabinets(seed):
    inst = _instance(5, seed, 20)
    assert 2 <= len(inst.cabinets) <= 4
    with World(inst.scene, CATALOGUE, inst.config.world, rng=np.random.default_rng(0)) as w:
        holders = [c for c in inst.cabinets if w.cabinet(c).contains(w.object_pose(inst.target).position)]
        assert len(holders) == 1
        obs = w.perceive()
    assert inst.target not in {o.name for o in obs.objects}
    task = task_of(inst)
    goal = task.goal_given(inst, obs)
    nearest = min(inst.cabinets, key=lambda c: np.hypot(obs.object(c).pose.x - obs.agent.x,
                                                        obs.object(c).pose.y - obs.agent.y))
    assert goal == ("and", ("IsOpen", nearest), ("HandEmpty",))


def test_task5_plans_for_the_target_once_it_is_seen():
    inst = _instance(5, 1)
    with World(inst.scene, CATALOGUE, inst.config.world, rng=np.random.default_rng(0)) as w:
        holder = next(c for c in inst.cabinets if w.cabinet(c).contains(w.object_pose(inst.target).position))
        w.set_agent(_facing_handle(w, holder))
        assert w.open_object(holder).ok
        obs = w.perceive()
    assert inst.target in {o.name for o in obs.objects}
    assert task_of(inst).goal_given(inst, obs) == ("Holding", inst.target)


def _facing_handle(w, name):
    """An agent pose 0.9 m out from the cabinet's front, on its handle side, facing the handle."""
    from afford.geometry.poses import AgentPose

    cab = w.cabinet(name)
    handle = cab.handle_point(0.0)
    stand = cab.world((cab.half_extents[0] + 0.9, cab.half_extents[1], 0.0))
    yaw = float(np.arctan2(handle[1] - stand[1], handle[0] - stand[0]))
    return AgentPose(float(stand[0]), float(stand[1]), yaw)
