import math
import subprocess
import sys

import numpy as np
import pytest

from afford.affordances.learned import LearnedSampler
from afford.affordances.models import fit_model
from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectState, Observation


def _state(pose, type_="plank", pickupable=True):
    return ObjectState("p", type_, pose, (0.2, 0.04, 0.02), True, pickupable)


def _drop_model(catalogue, world, offset=(-0.62, 0.0)):
    rng = np.random.default_rng(0)
    n = 50
    data = np.c_[rng.normal(offset[0], 0.005, n), rng.normal(offset[1], 0.005, n),
                 rng.normal(0, 0.01, n), rng.uniform(0.05, 0.1, n)]
    return fit_model("plank", "drop", data, n, seed=0, catalogue=catalogue, world=world)


def test_drop_draws_follow_the_target_pose(catalogue, world):
    sampler = LearnedSampler({("plank", "drop"): _drop_model(catalogue, world)}, world)
    for yaw in (0.0, math.pi / 2, 2.5):
        target = Pose.from_xyz_yaw(1.0, -0.5, 0.02, yaw)
        obs = Observation((), AgentPose(0, 0, 0))
        draws = sampler.drop_positions(_state(target), target, obs, rng=np.random.default_rng(1))
        for _ in range(20):
            agent, height = next(draws)
            # 0.62 m behind the target along its yaw, facing along it; hand height = z + dz
            assert agent.x == pytest.approx(1.0 - 0.62 * math.cos(yaw), abs=0.03)
            assert agent.y == pytest.approx(-0.5 - 0.62 * math.sin(yaw), abs=0.03)
            assert abs((agent.yaw - yaw + math.pi) % (2 * math.pi) - math.pi) < 0.1
            assert world.min_hand_height <= height <= 0.02 + 0.16  # dz 0.05-0.1, smoothed


def test_the_sampler_needs_no_simulator(tmp_path):
    code = """
import sys
import numpy as np
from afford.config import WorldConfig, load_catalogue
from afford.affordances.learned import LearnedSampler
from afford.affordances.models import fit_model
from afford.geometry.poses import AgentPose, Pose
from afford.scene import Observation, ObjectState
cat, w = load_catalogue(), WorldConfig()
rng = np.random.default_rng(0)
data = np.c_[rng.uniform(-1, 1, 40), rng.uniform(-1, 1, 40), rng.uniform(-3, 3, 40)]
m = fit_model("cube", "pickup", data, 100, seed=0, catalogue=cat, world=w)
obj = ObjectState("c", "cube", Pose.from_xyz_yaw(0, 0, 0.05), (0.05,) * 3, True, True)
obs = Observation((obj,), AgentPose(1, 1, 0))
s = LearnedSampler({("cube", "pickup"): m}, w)
poses = s.pick_positions(obj, obs, rng=np.random.default_rng(1))
assert all(isinstance(next(poses), AgentPose) for _ in range(10))
assert "pybullet" not in sys.modules and "afford.sim" not in sys.modules
"""
    subprocess.run([sys.executable, "-c", code], check=True)


def test_can_is_false_for_an_impossible_or_unknown_action(catalogue, world):
    impossible = fit_model("plank", "pickup", np.zeros((2, 3)), 500, seed=0, catalogue=catalogue, world=world)
    sampler = LearnedSampler({("plank", "pickup"): impossible, ("plank", "drop"): _drop_model(catalogue, world)}, world)
    obj = _state(Pose.from_xyz_yaw(0, 0, 0.02))
    assert not sampler.can(obj, "pickup")
    assert sampler.can(obj, "drop")
    assert not sampler.can(_state(obj.pose, type_="crate"), "drop")  # no model for that type
    assert not sampler.can(_state(obj.pose, pickupable=False), "drop")


def test_same_rng_gives_the_same_draws(catalogue, world):
    sampler = LearnedSampler({("plank", "drop"): _drop_model(catalogue, world)}, world)
    target = Pose.from_xyz_yaw(0, 0, 0.02, 0.3)
    obs = Observation((), AgentPose(0, 0, 0))

    def draws(seed):
        it = sampler.drop_positions(_state(target), target, obs, rng=np.random.default_rng(seed))
        return [next(it) for _ in range(5)]

    assert draws(4) == draws(4) and draws(4) != draws(5)


def test_drop_draws_end_when_the_hand_cannot_reach_any_height(catalogue):
    from afford.config import WorldConfig

    # learned where the hand reached down to the floor: dz 0.05-0.1 m above a floor target
    low = WorldConfig(min_hand_height=0.05, max_hand_height=1.4)
    model = _drop_model(catalogue, low)
    sampler = LearnedSampler({("plank", "drop"): model}, WorldConfig())  # hand: 0.75-1.35 m
    target = Pose.from_xyz_yaw(0, 0, 0.02, 0.0)
    obs = Observation((), AgentPose(0, 0, 0))
    draws = list(sampler.drop_positions(_state(target), target, obs, rng=np.random.default_rng(0)))
    assert draws == []


def test_drop_heights_just_below_the_hands_lowest_are_released_from_it(catalogue):
    from afford.affordances.learned import HEIGHT_SLACK
    from afford.config import WorldConfig

    world = WorldConfig()  # hand: 0.75-1.35 m
    rng = np.random.default_rng(0)
    # every release at the lowest height, seen from a target 1 cm below where the object rested
    rows = np.column_stack([rng.normal(0.6, 0.01, 40), rng.normal(0, 0.01, 40),
                            rng.normal(0, 0.05, 40), 0.75 - 0.03 + rng.normal(0, 0.005, 40)])
    model = fit_model("plank", "drop", rows, 40, seed=0, catalogue=catalogue, world=world)
    sampler = LearnedSampler({("plank", "drop"): model}, world)
    target = Pose.from_xyz_yaw(0, 0, 0.02, 0.0)
    obs = Observation((), AgentPose(0, 0, 0))
    it = sampler.drop_positions(_state(target), target, obs, rng=np.random.default_rng(1))
    heights = [next(it)[1] for _ in range(50)]
    assert min(heights) == world.min_hand_height and max(heights) < 0.75 + HEIGHT_SLACK
