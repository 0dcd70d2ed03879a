import itertools
import math

import numpy as np
import pytest

from afford.config import ConfigError, load_catalogue
from afford.geometry.boxes import boxes_overlap
from afford.geometry.collision import agent_collides
from afford.geometry.motion import OccupancyGrid
from afford.geometry.poses import AgentPose
from afford.scene import ObjectState
from afford.tasks import generate
from afford.tasks.config import load_task, task_config_path

CATALOGUE = load_catalogue()


def task_config(task, distractors=0):
    config = load_task(task_config_path(task), CATALOGUE)
    return config.model_copy(update={"distractors": distractors})


def states(scene):
    """The scene's bodies as ObjectStates (what perception would report at the start)."""
    out = []
    for f in scene.furniture:
        size = CATALOGUE.furniture[f.type].size
        out.append(ObjectState(f.name, f.type, f.pose, tuple(s / 2 for s in size), False, False))
    for o in scene.objects:
        t = CATALOGUE.objects[o.type]
        out.append(ObjectState(o.name, o.type, o.pose, t.half_extents, True, True, t.shape))
    return out


@pytest.mark.parametrize("task", [1, 2, 3])
def test_same_seed_gives_the_same_scene_and_other_seeds_differ(task):
    config = task_config(task, 20)
    a, b = generate(config, CATALOGUE, seed=3), generate(config, CATALOGUE, seed=3)
    assert a == b
    assert generate(config, CATALOGUE, seed=4).scene != a.scene


@pytest.mark.parametrize("task,distractors", list(itertools.product([1, 2, 3], [0, 20])))
def test_scenes_start_without_overlaps_inside_the_room(task, distractors):
    config = task_config(task, distractors)
    for seed in range(8):
        inst = generate(config, CATALOGUE, seed=seed)
        bodies = states(inst.scene)
        movable = [b for b in bodies if b.movable]
        assert len(movable) == distractors + {1: 1, 2: 2, 3: 2}[task]
        for a, b in itertools.combinations(bodies, 2):
            if not (a.movable or b.movable):
                continue  # furniture of the task 2 enclosure touches by design
            assert not boxes_overlap(a.pose, a.half_extents, b.pose, b.half_extents), (seed, a.name, b.name)
        half = inst.scene.room_size / 2
        assert all(abs(b.pose.x) < half and abs(b.pose.y) < half for b in bodies)
        assert not agent_collides(inst.scene.agent, bodies, radius=0.2, room_size=inst.scene.room_size)


def test_task1_target_starts_outside_its_goal_region():
    config = task_config(1)
    for seed in range(10):
        inst = generate(config, CATALOGUE, seed=seed)
        target = inst.scene.object(inst.target)
        assert not inst.goal_region.contains_point((target.pose.x, target.pose.y))
        assert math.dist(target.pose.position[:2], inst.goal_region.center) >= 1.5


def test_task3_goal_pose_is_in_mid_air_at_the_height_of_a_support_top():
    config = task_config(3)
    for seed in range(5):
        inst = generate(config, CATALOGUE, seed=seed)
        support = CATALOGUE.objects[inst.scene.object(inst.support).type]
        target = CATALOGUE.objects[inst.scene.object(inst.target).type]
        assert inst.goal_pose.z == pytest.approx(support.size[2] + target.size[2] / 2)


def _reachable_pickup_spots(grid, start, target, radius=1.5, n=24):
    """Free agent poses within `radius` of the target that the agent can reach from `start`."""
    found = []
    for r, k in itertools.product(np.linspace(0.35, radius, 6), range(n)):
        ang = 2 * math.pi * k / n
        q = AgentPose(target.pose.x + r * math.cos(ang), target.pose.y + r * math.sin(ang), ang + math.pi)
        if grid.plan(start, q) is not None:
            found.append(q)
    return found


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_task2_is_blocked_until_the_blocker_moves(seed):
    inst = generate(task_config(2), CATALOGUE, seed=seed)
    bodies = states(inst.scene)
    target = next(b for b in bodies if b.name == inst.target)
    with_blocker = [b for b in bodies if b.name != inst.target]
    without_blocker = [b for b in with_blocker if b.name != inst.blocker]
    blocked = OccupancyGrid(with_blocker, room_size=inst.scene.room_size, radius=0.2)
    assert _reachable_pickup_spots(blocked, inst.scene.agent, target) == []
    free = OccupancyGrid(without_blocker, room_size=inst.scene.room_size, radius=0.2)
    assert _reachable_pickup_spots(free, inst.scene.agent, target)


def test_unknown_type_in_a_task_config_names_the_field(tmp_path):
    path = tmp_path / "task.yaml"
    path.write_text("task: 1\nname: x\ntargets: [cub]\ndistractor_types: [cube]\n")
    with pytest.raises(ConfigError, match=r"targets: unknown type 'cub'"):
        load_task(path, CATALOGUE)


def test_task_config_rejects_unknown_keys_and_negative_counts(tmp_path):
    path = tmp_path / "task.yaml"
    path.write_text("task: 1\nname: x\ntargets: [cube]\ndistractor_types: [cube]\ndistractors: -1\n")
    with pytest.raises(ConfigError, match="distractors"):
        load_task(path, CATALOGUE)
    path.write_text("task: 1\nname: x\ntargets: [cube]\ndistractor_types: [cube]\ncolour: red\n")
    with pytest.raises(ConfigError, match="colour: unknown key"):
        load_task(path, CATALOGUE)
