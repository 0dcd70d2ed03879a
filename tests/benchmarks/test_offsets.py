"""The offset bound: careful's release moved in the agent's frame, and the counterfactual grid."""

import math

import numpy as np

from afford.affordances.careful import CarefulSampler
from afford.benchmarks.offsets import OffsetSampler, counterfactual
from afford.config import WorldConfig
from afford.geometry.landing import LANDING_TOLERANCE


def test_an_offset_succeeds_on_a_landing_iff_it_brings_it_within_the_tolerance():
    errors = np.array([[0.06, 0.0], [0.0, 0.0], [0.0, 0.049]])
    rates = counterfactual(errors, np.array([[0.0, 0.0], [-0.015, -0.02], [0.0, 0.01]]))
    assert np.allclose(rates, [2 / 3, 1.0, 1 / 3])
    assert counterfactual(np.array([[LANDING_TOLERANCE, 0.0]]), np.zeros((1, 2))).tolist() == [1.0]


def test_the_sampler_moves_carefuls_agent_forward_and_left_in_its_own_frame_and_raises_the_hand():
    from afford.geometry.poses import AgentPose, Pose
    from afford.scene import ObjectState, Observation

    world = WorldConfig()
    obj = ObjectState("o", "cube", Pose.from_xyz_yaw(1.0, 2.0, 0.05, 0.3), (0.05, 0.05, 0.05),
                      movable=True, pickupable=True)
    obs = Observation((obj,), AgentPose(0.0, 0.0, 0.0))
    target = Pose.from_xyz_yaw(1.0, 2.0, 0.05, 0.3)
    base = next(CarefulSampler(world).drop_positions(obj, target, obs, rng=np.random.default_rng(0)))
    moved = next(OffsetSampler(world, 0.02, 0.01, 0.1).drop_positions(
        obj, target, obs, rng=np.random.default_rng(0)))
    (a, h), (b, g) = base, moved
    c, s = math.cos(a.yaw), math.sin(a.yaw)
    assert b.yaw == a.yaw and g == h + 0.1
    assert np.allclose((b.x - a.x, b.y - a.y), (0.02 * c - 0.01 * s, 0.02 * s + 0.01 * c))
