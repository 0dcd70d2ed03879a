import math

import numpy as np

from afford.geometry.agent import held_object_pose
from afford.geometry.poses import AgentPose


def test_move_agent_follows_a_free_path(make_world, specs):
    world = make_world([specs.obj("cube", "cube", 2.0, 2.0)], [specs.furniture("table", "table", 0.0, 1.5)])
    path = [AgentPose(1.0, 0.0, 0.0), AgentPose(1.0, -1.0, -math.pi / 2), AgentPose(-1.0, -1.0, math.pi)]
    assert world.move_agent(path).ok
    assert world.agent == path[-1]
    assert world.perceive().agent == path[-1]


def test_move_agent_stops_before_a_wall(make_world):
    world = make_world()
    outcome = world.move_agent([AgentPose(2.5, 0.0, 0.0), AgentPose(4.0, 0.0, 0.0)])
    assert not outcome.ok and "collision with wall_east" in outcome.reason
    assert 2.5 <= world.agent.x <= 3.0 - world.config.agent_radius
    assert world.agent_collisions(world.agent) == []


def test_move_agent_stops_before_furniture(make_world, specs):
    world = make_world([], [specs.furniture("sofa", "sofa", 1.5, 0.0, yaw=math.pi / 2)])
    outcome = world.move_agent([AgentPose(3.0, 0.0, 0.0)])
    assert not outcome.ok and "collision with sofa" in outcome.reason
    # the sofa's near face is at x = 1.1; the agent stops within one 5 cm step of touching it
    assert 1.1 - 0.2 - 0.05 - 1e-9 <= world.agent.x <= 1.1 - 0.2 + 1e-3


def test_move_agent_stops_before_a_movable_object(make_world, specs):
    world = make_world([specs.obj("crate", "crate", 0.0, 1.0)])
    outcome = world.move_agent([AgentPose(0.0, 2.0, math.pi / 2)])
    assert not outcome.ok and "collision with crate" in outcome.reason
    assert world.agent.y < 1.0 - 0.15 - 0.2 + 1e-3


def test_move_agent_checks_between_waypoints(make_world, specs):
    world = make_world([], [specs.furniture("armchair", "armchair", 1.0, 0.0)])
    outcome = world.move_agent([AgentPose(2.0, 0.0, 0.0)])  # one waypoint past the armchair
    assert not outcome.ok and "armchair" in outcome.reason
    assert world.agent.x < 0.6 - 0.2 + 1e-3


def test_held_object_travels_with_the_hand(make_world, specs):
    world = make_world([specs.obj("slab", "slab", 1.0, 0.0)])
    assert world.pickup("slab").ok
    target = AgentPose(-1.0, 1.0, 2.0)
    assert world.move_agent([target]).ok
    cfg = world.config
    expected = held_object_pose(target, world.body("slab").grip, cfg.hand_reach, cfg.default_hand_height)
    assert np.allclose(world.object_pose("slab").position, expected.position, atol=1e-6)
