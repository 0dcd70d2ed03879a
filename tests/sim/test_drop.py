import math

import numpy as np

from afford.geometry.agent import hand_point
from afford.geometry.poses import AgentPose


def test_drop_without_noise_lands_centre_gripped_cube_under_the_hand(make_world, specs):
    world = make_world([specs.obj("cube", "cube", 2.0, 2.0)], release_noise=0.0, release_spin_noise=0.0)
    world.set_agent(AgentPose(0.3, -0.4, 0.7))
    world.hold("cube")
    hand = hand_point(world.agent, world.config.hand_reach, 0.75)
    assert world.drop(0.75).ok
    pose = world.object_pose("cube")
    assert np.hypot(*(pose.xy - hand[:2])) < 0.01
    assert pose.upright_cosine() > 0.999
    assert math.isclose(pose.z, 0.05, abs_tol=2e-3)


def test_end_gripped_plank_does_not_land_centred_under_the_hand(make_world, specs):
    world = make_world([specs.obj("plank", "plank", 2.0, 2.0)], release_noise=0.0, release_spin_noise=0.0)
    agent = AgentPose(-0.5, 0.2, -0.4)
    world.set_agent(agent)
    world.hold("plank")
    hand = hand_point(agent, world.config.hand_reach, 0.75)
    assert world.drop(0.75).ok
    pose = world.object_pose("plank")
    offset = pose.xy - hand[:2]
    grip = abs(world.body("plank").grip[0])
    assert np.hypot(*offset) > 0.1
    assert np.allclose(offset, grip * agent.heading, atol=0.02)


def test_tall_box_dropped_from_high_with_noise_topples_sometimes(make_world, specs):
    world = make_world([specs.obj("tall", "tallbox", 2.0, 2.0)], seed=7, release_noise=0.1, release_spin_noise=0.2)
    world.hold("tall", 1.35)
    snap = world.snapshot()
    upright = []
    for _ in range(24):
        world.restore(snap)
        assert world.drop(1.35).ok
        upright.append(world.object_pose("tall").upright_cosine() > 0.9)
    assert 0 < sum(upright) < len(upright)


def test_drop_refused_when_nothing_is_held(make_world):
    outcome = make_world().drop()
    assert not outcome.ok and "nothing" in outcome.reason


def test_drop_refused_outside_the_hand_height_range(make_world, specs):
    world = make_world([specs.obj("cube", "cube", 2.0, 2.0)])
    world.hold("cube")
    for height in (0.05, 0.7, 1.4):
        outcome = world.drop(height)
        assert not outcome.ok and "outside" in outcome.reason
    assert world.holding == "cube"


def test_drop_refused_when_the_held_object_would_collide(make_world, specs):
    table = specs.furniture("table", "table", 1.0, 0.0)  # top at 0.45 m, spans x 0.4..1.6
    world = make_world([specs.obj("crate", "crate", 2.5, 2.5)], [table], min_hand_height=0.3)
    world.hold("crate")
    before = world.object_pose("crate")
    outcome = world.drop(0.5)  # the crate hangs 0.205 m below the hand: into the table
    assert not outcome.ok and "collide with table" in outcome.reason
    assert world.holding == "crate" and world.object_pose("crate") == before
    assert world.drop(0.8).ok
    assert math.isclose(world.object_pose("crate").z, 0.45 + 0.125, abs_tol=5e-3)


def test_drop_onto_a_support_box_stays_on_it(make_world, specs):
    world = make_world(
        [specs.obj("crate", "crate", 0.45, 0.0), specs.obj("cube", "cube", 2, 2)],
        release_noise=0.0, release_spin_noise=0.0,
    )
    world.hold("cube", 0.75)
    assert world.drop(0.75).ok
    assert math.isclose(world.object_pose("cube").z, 0.25 + 0.05, abs_tol=3e-3)
