import numpy as np
import pytest

from afford.config import load_catalogue
from afford.geometry.placement import Region
from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectSpec, SceneSpec
from afford.sim import World
from afford.tasks import judge
from afford.tasks.config import TaskInstance, load_task, task_config_path

CATALOGUE = load_catalogue()


AGENT = AgentPose(-2.0, -2.0, 0.0)


def world_with(obj_type, pose):
    scene = SceneSpec((), (ObjectSpec("target_0", obj_type, pose),), AGENT)
    return scene, World(scene, CATALOGUE, rng=np.random.default_rng(0))


def task1(scene):
    config = load_task(task_config_path(1), CATALOGUE)
    return TaskInstance(config, 0, scene, "target_0", goal_region=Region("goal", (1.0, 1.0), (0.25, 0.25)))


@pytest.mark.parametrize("x,inside", [(1.0, True), (1.1, False), (1.3, False)])
def test_task1_needs_the_whole_footprint_in_the_region(x, inside):
    # a 0.40 m plank centred 0.1 m off the region's centre along its length pokes out by 0.05 m
    scene, world = world_with("plank", Pose.from_xyz_yaw(x, 1.0, 0.02, 0.0))
    with world:
        verdict = judge(world, task1(scene))
    assert verdict.success is inside, verdict.reason


@pytest.mark.parametrize("x,footprint,centre", [(1.0, True, True), (1.1, False, True), (1.3, False, False)])
def test_task1_records_the_centre_rule_beside_the_footprint_rule_that_decides(x, footprint, centre):
    scene, world = world_with("plank", Pose.from_xyz_yaw(x, 1.0, 0.02, 0.0))
    with world:
        verdict = judge(world, task1(scene))
    assert verdict.rules == {"footprint": footprint, "centre": centre}
    assert verdict.success is verdict.rules["footprint"]


def test_task2_succeeds_only_when_the_target_is_held():
    scene, world = world_with("cube", Pose.from_xyz_yaw(-1.5, -2.0, 0.05))
    config = load_task(task_config_path(2), CATALOGUE)
    instance = TaskInstance(config, 0, scene, "target_0", blocker="none")
    with world:
        assert not judge(world, instance).success
        assert world.pickup("target_0").ok
        assert judge(world, instance).success


@pytest.mark.parametrize("offset,ok", [(0.0, True), (0.04, True), (0.08, False)])
def test_task3_judges_the_rest_pose_against_the_tolerance(offset, ok):
    scene, world = world_with("cube", Pose.from_xyz_yaw(1.0 + offset, 0.0, 0.05))
    config = load_task(task_config_path(3), CATALOGUE)
    goal = Pose.from_xyz_yaw(1.0, 0.0, 0.05)
    instance = TaskInstance(config, 0, scene, "target_0", support="none", goal_pose=goal)
    with world:
        assert judge(world, instance).success is ok
