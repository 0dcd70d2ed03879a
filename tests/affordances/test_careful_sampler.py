"""The careful method: the drop computed from the held pose (perceived), never from the grip."""

from __future__ import annotations

import math

import numpy as np
import pytest

from afford.actions.room import OBJECT, empty_room
from afford.affordances.careful import CarefulSampler, held_offset, predicted_offset
from afford.affordances.hand import HandSampler
from afford.affordances.registry import METHODS, make_sampler
from afford.config import WorldConfig, load_catalogue
from afford.geometry.landing import landing_error
from afford.geometry.poses import Pose

QUIET = WorldConfig(release_noise=0.0, release_spin_noise=0.0)  # the default hand, no noise


def _drop_with(sampler, object_type: str, *, world: WorldConfig = QUIET, seed: int = 0):
    """Hold `object_type` (as a pickup does), drop it where `sampler` says to land it at a floor
    target, and return how far from the target it came to rest."""
    from afford.sim import World

    catalogue = load_catalogue()
    with World(empty_room(catalogue, object_type, world), catalogue, world,
               rng=np.random.default_rng(seed)) as w:
        half_z = catalogue.objects[object_type].half_extents[2]
        target = Pose.from_xyz_yaw(0.8, 0.3, half_z, 0.4)
        w.hold(OBJECT)
        obs = w.perceive()
        obj = obs.object(OBJECT)
        agent, height = next(sampler.drop_positions(obj, target, obs, rng=np.random.default_rng(seed)))
        w.set_agent(agent)
        assert w.drop(height).ok
        return landing_error(w.object_pose(OBJECT), target), height


def test_careful_lands_an_off_centre_gripped_plank_where_planned_and_hand_does_not():
    careful, careful_h = _drop_with(CarefulSampler(QUIET), "plank")
    hand, _ = _drop_with(HandSampler(QUIET), "plank")
    assert careful.on_target, careful
    assert not hand.on_target and hand.xy > 0.1, hand  # the plank is gripped 17 cm off its centre
    assert careful_h == pytest.approx(QUIET.min_hand_height)  # as low as the hand goes


def test_careful_and_hand_agree_on_a_centre_gripped_cube():
    careful, _ = _drop_with(CarefulSampler(QUIET), "cube")
    hand, _ = _drop_with(HandSampler(QUIET), "cube")
    assert careful.on_target and hand.on_target


def test_the_pivot_predicts_the_held_offset_before_the_pickup():
    from afford.sim import World

    catalogue = load_catalogue()
    for object_type in ("plank", "slab", "mug", "teddy"):
        with World(empty_room(catalogue, object_type, QUIET), catalogue, QUIET,
                   rng=np.random.default_rng(0)) as w:
            before = predicted_offset(w.perceive().object(OBJECT))
            w.hold(OBJECT)
            obs = w.perceive()
            after = held_offset(obs.object(OBJECT), obs, QUIET, QUIET.default_hand_height)
        assert np.allclose(before.centre, after.centre, atol=2e-3), object_type
        assert abs(math.remainder(before.yaw - after.yaw, 2 * math.pi)) < 1e-3


def test_careful_reads_the_held_pose_not_the_pivot_once_the_object_is_held():
    """A held object whose perceived pose is not where its pivot predicts: the held pose wins."""
    from dataclasses import replace

    from afford.geometry.poses import AgentPose
    from afford.scene import ObjectState, Observation

    agent = AgentPose(0.0, 0.0, 0.0)
    # held 0.1 m further forward than the hand point, with no pivot reported
    held = ObjectState("o", "cube", Pose((0.55, 0.0, 0.9)), (0.05, 0.05, 0.05), True, True)
    sampler = CarefulSampler(QUIET)
    target = Pose.from_xyz_yaw(2.0, 0.0, 0.05, 0.0)
    holding = Observation((held,), agent, holding="o")
    q, _ = next(sampler.drop_positions(replace(held, pose=target), target, holding,
                                       rng=np.random.default_rng(1)))
    hand_x = q.x + QUIET.hand_reach * math.cos(q.yaw)
    # the object's centre is 0.1 m beyond the hand along the heading, so the hand stops short
    assert hand_x + 0.1 * math.cos(q.yaw) == pytest.approx(2.0, abs=1e-9)
    resting = Observation((replace(held, pose=Pose((1.0, 1.0, 0.05))),), agent)
    q2, _ = next(sampler.drop_positions(held, target, resting, rng=np.random.default_rng(1)))
    assert q2.x + QUIET.hand_reach * math.cos(q2.yaw) == pytest.approx(2.0, abs=1e-9)  # no pivot: centre


def test_careful_is_a_method_that_predicts_the_held_pose_without_replanning():
    assert "careful" in METHODS
    sampler = make_sampler("careful", world=QUIET)
    # the pivot predicts the held pose, so no replan after pickup is needed (see careful.py)
    assert isinstance(sampler, CarefulSampler) and sampler.replan_after == frozenset()
