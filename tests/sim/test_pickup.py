import math

import numpy as np
import pytest

from afford.config import Catalogue, ObjectType
from afford.geometry.agent import held_object_pose
from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectSpec, SceneSpec
from afford.sim import World


def test_pickup_succeeds_from_in_front_within_range(make_world, specs):
    world = make_world([specs.obj("cube", "cube", 1.2, 0.3)], agent=AgentPose(0.0, 0.0, 0.2))
    assert world.pickup("cube").ok
    assert world.holding == "cube"
    expected = held_object_pose(world.agent, (0, 0, 0), world.config.hand_reach, world.config.default_hand_height)
    assert np.allclose(world.object_pose("cube").position, expected.position, atol=1e-6)
    assert world.perceive().holding == "cube"


def test_pickup_refused_when_object_is_behind_the_agent(make_world, specs):
    world = make_world([specs.obj("cube", "cube", -1.0, 0.0)])
    outcome = world.pickup("cube")
    assert not outcome.ok and "field of view" in outcome.reason
    assert world.holding is None


def test_pickup_refused_when_object_is_too_far(make_world, specs):
    world = make_world([specs.obj("cube", "cube", 1.8, 0.0)])
    outcome = world.pickup("cube")
    assert not outcome.ok and "out of range" in outcome.reason


def test_pickup_refused_when_a_sofa_occludes_the_object(make_world, specs):
    sofa = specs.furniture("sofa", "sofa", 0.8, 0.0, yaw=math.pi / 2)
    world = make_world([specs.obj("cube", "cube", 1.35, 0.0)], [sofa])
    outcome = world.pickup("cube")
    assert not outcome.ok and "occluded" in outcome.reason and "sofa" in outcome.reason


def test_pickup_refused_when_the_held_object_would_collide(make_world, specs):
    # The plank is held at one end, so at the hand it reaches into the shelf; the plank itself
    # lies to the left in plain view.
    shelf = specs.furniture("shelf", "shelf", 0.9, -0.3, yaw=math.pi / 2)
    world = make_world([specs.obj("plank", "plank", 0.77, 0.64)], [shelf])
    outcome = world.pickup("plank")
    assert not outcome.ok and "collide with shelf" in outcome.reason
    assert world.holding is None


def test_pickup_refused_when_the_hand_is_not_empty(make_world, specs):
    world = make_world([specs.obj("a", "cube", 1.0, 0.2), specs.obj("b", "cube", 1.0, -0.2)])
    assert world.pickup("a").ok
    outcome = world.pickup("b")
    assert not outcome.ok and "not empty" in outcome.reason


def test_pickup_refused_when_the_object_is_not_pickupable(catalogue):
    heavy = ObjectType(size=(0.2, 0.2, 0.2), mass=50.0, pickupable=False)
    cat = Catalogue(objects={**catalogue.objects, "anvil": heavy}, furniture=catalogue.furniture)
    scene = SceneSpec((), (ObjectSpec("anvil", "anvil", Pose.from_xyz_yaw(1.0, 0.0, 0.1)),), AgentPose(0, 0, 0))
    with World(scene, cat, rng=np.random.default_rng(0)) as world:
        outcome = world.pickup("anvil")
        assert not outcome.ok and "not pickupable" in outcome.reason
        assert not world.perceive().object("anvil").pickupable


def test_pickup_of_unknown_or_static_body_is_a_failure(make_world, specs):
    world = make_world([], [specs.furniture("table", "table", 1.0, 0.0)])
    assert "no movable object" in world.pickup("table").reason
    assert "no movable object" in world.pickup("ghost").reason


def test_failed_pickup_leaves_the_world_untouched(make_world, specs):
    world = make_world([specs.obj("cube", "cube", -1.0, 0.0)])
    before = world.object_pose("cube")
    assert not world.pickup("cube").ok
    assert world.object_pose("cube") == before


@pytest.mark.parametrize("yaw", [0.0, 2.0, -2.5])
def test_object_held_in_canonical_orientation_along_heading(make_world, specs, yaw):
    world = make_world([specs.obj("plank", "plank", 2.0, 2.0, yaw=1.0)])
    world.set_agent(AgentPose(0.0, 0.0, yaw))
    world.hold("plank")
    pose = world.object_pose("plank")
    assert math.isclose(pose.yaw, yaw, abs_tol=1e-6) or math.isclose(abs(pose.yaw), math.pi, abs_tol=1e-6)
    assert pose.upright_cosine() > 1 - 1e-9
    world.step(120)  # no sag while held
    assert np.allclose(world.object_pose("plank").position, pose.position, atol=1e-3)
