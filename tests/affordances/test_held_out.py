"""Held-out success in real pybullet (models from conftest: 200 attempts each)."""

import math
from dataclasses import dataclass

import pytest

from afford.affordances.collection import collect
from afford.affordances.evaluation import held_out_success
from afford.affordances.hand import HandSampler
from afford.affordances.learned import LearnedSampler

TRIALS = 120


@dataclass(frozen=True)
class ReachableHandSampler(HandSampler):
    """The hand design with its hand height raised to the body's minimum: isolates the grip
    assumption from HandSampler's flat-object heights, which fall below min_hand_height."""

    def drop_positions(self, obj, target, obs, *, rng):
        for agent, height in super().drop_positions(obj, target, obs, rng=rng):
            yield agent, max(height, self.world.min_hand_height)


def _rate(sampler, catalogue, world, t, action, yaw=None, trials=TRIALS):
    return held_out_success(sampler, catalogue, t, action, trials=trials, seed=1, world=world, yaw=yaw).rate


@pytest.mark.parametrize("object_type", ["plank", "slab"])
def test_learned_drop_clearly_beats_the_hand_design_on_off_centre_grips(
    learned_models, catalogue, world, object_type
):
    learned = _rate(LearnedSampler(learned_models, world), catalogue, world, object_type, "drop")
    hand = _rate(HandSampler(world), catalogue, world, object_type, "drop")
    reachable = _rate(ReachableHandSampler(world), catalogue, world, object_type, "drop")
    assert learned >= 0.85
    assert learned >= max(hand, reachable) + 0.5


def test_learned_drop_is_not_much_worse_on_the_centre_gripped_cube(learned_models, catalogue, world):
    learned = _rate(LearnedSampler(learned_models, world), catalogue, world, "cube", "drop")
    hand = _rate(HandSampler(world), catalogue, world, "cube", "drop")
    assert learned >= hand - 0.1


@pytest.mark.parametrize("action,object_type", [("drop", "plank"), ("pickup", "cube")])
def test_success_does_not_depend_on_the_objects_orientation(
    learned_models, catalogue, world, action, object_type
):
    sampler = LearnedSampler(learned_models, world)
    rates = [_rate(sampler, catalogue, world, object_type, action, yaw=math.radians(d), trials=80)
             for d in (0, 45, 90, 180)]
    # 80 trials: a binomial standard error below 0.06 at these rates
    assert max(rates) - min(rates) <= 0.15, rates


def test_the_learned_drop_model_recovers_the_grip_offset(learned_models, world):
    # held at the grip: the agent stands hand_reach behind the grip, so dx = grip_x - reach
    mean = learned_models[("plank", "drop")].successes.mean(axis=0)
    assert mean[0] == pytest.approx(-0.17 - world.hand_reach, abs=0.02)
    mean = learned_models[("slab", "drop")].successes.mean(axis=0)
    assert mean[:2] == pytest.approx([-0.12 - world.hand_reach, -0.12], abs=0.02)


def test_collection_is_deterministic_and_nested(catalogue, world):
    a = collect(catalogue, "cube", "drop", 30, seed=3, world=world)
    b = collect(catalogue, "cube", "drop", 60, seed=3, world=world)
    assert (a.params == b.prefix(30).params).all() and (a.success == b.prefix(30).success).all()
    c = collect(catalogue, "cube", "drop", 30, seed=4, world=world)
    assert not (a.params == c.params).all()
