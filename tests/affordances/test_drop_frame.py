"""The drop KDE in the held object's frame: the map, the perceived offset, files and draws."""

import math

import numpy as np

from afford.actions.drop import OBJECT_FEATURE_MAP, hand_features, object_features, object_params
from afford.affordances.careful import HeldOffset, predicted_offset
from afford.affordances.collection import collect
from afford.affordances.files import read_model, save_model
from afford.affordances.learned import LearnedSampler
from afford.affordances.model import fit_model
from afford.config import WorldConfig
from afford.geometry.agent import hand_point
from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectState, Observation

OFFSET = HeldOffset((-0.2, 0.03, -0.04), 0.0)


def test_object_features_invert_and_shift_the_hand_point_by_the_turned_offset():
    rng = np.random.default_rng(0)
    x = np.c_[rng.normal(0, 0.5, (50, 2)), rng.uniform(-math.pi, math.pi, 50), rng.uniform(0.5, 1.2, 50)]
    off = HeldOffset((0.1, -0.05, -0.02), 0.3)
    f = object_features(x, off)
    assert np.allclose(object_params(f, off), x)
    h = hand_features(x)
    c, s = np.cos(x[:, 2]), np.sin(x[:, 2])
    assert np.allclose(f[:, 0], h[:, 0] + c * 0.1 + s * 0.05)
    assert np.allclose(f[:, 2], x[:, 2] + 0.3) and np.allclose(f[:, 3], x[:, 3] - 0.02)


def test_the_collection_perceives_the_plank_where_its_pivot_predicts(catalogue):
    data = collect(catalogue, "plank", "drop", 2, seed=0)
    kind = catalogue.objects["plank"]
    rest = Pose.from_xyz_yaw(0.0, 0.0, kind.half_extents[2])
    pivot = tuple(np.asarray(rest.position) + np.asarray(kind.grip))
    seen = ObjectState("p", "plank", rest, kind.half_extents, movable=True, pickupable=True, pivot=pivot)
    assert np.allclose(data.held_offset.centre, predicted_offset(seen).centre, atol=2e-3)
    assert abs(data.held_offset.centre[0]) > 0.1  # gripped off-centre: the offset matters
    assert collect(catalogue, "plank", "pickup", 2, seed=0).held_offset is None


def _object_model(catalogue, offset=OFFSET):
    rng = np.random.default_rng(1)
    # every success released the object's centre 1 cm around the target, aligned with it
    f = np.c_[rng.normal(0, 0.01, (40, 2)), rng.normal(0, 0.05, 40), rng.uniform(0.6, 0.7, 40)]
    return fit_model("plank", "drop", object_params(f, offset), 40, seed=0, catalogue=catalogue,
                     world=WorldConfig(), held_offset=offset)


def test_an_object_frame_model_round_trips_through_its_files(tmp_path, catalogue):
    model = _object_model(catalogue)
    _, meta = save_model(model, tmp_path)
    assert OBJECT_FEATURE_MAP in meta.read_text()
    back = read_model(tmp_path, "plank", "drop")
    assert back.held_offset == model.held_offset
    assert np.allclose(back.features(back.successes), model.features(model.successes))


def test_draws_put_the_object_over_the_target_through_the_offset_perceived_now(catalogue):
    world = WorldConfig()
    model = _object_model(catalogue)
    target = Pose.from_xyz_yaw(1.0, -0.5, 0.2, 0.7)  # on a support: no height is clamped
    # perceived in the hand with another offset than the collection's: the draws must follow it
    now = HeldOffset((0.15, 0.0, -0.01), 0.0)
    agent = AgentPose(0.0, 0.0, 0.0)
    hand = hand_point(agent, world.hand_reach, world.default_hand_height)
    held = Pose.from_xyz_yaw(*(hand + np.asarray(now.centre)), 0.0)
    kind = catalogue.objects["plank"]
    obj = ObjectState("plank", "plank", held, kind.half_extents, movable=True, pickupable=True)
    obs = Observation(agent=agent, objects=(obj,), holding="plank")
    sampler = LearnedSampler({("plank", "drop"): model}, world)
    for (a, height), _ in zip(sampler.drop_positions(obj, target, obs, rng=np.random.default_rng(2)),
                              range(20), strict=False):
        c, s = math.cos(a.yaw), math.sin(a.yaw)
        h = hand_point(a, world.hand_reach, height)
        centre = h[:2] + np.array((c * now.centre[0] - s * now.centre[1], s * now.centre[0] + c * now.centre[1]))
        assert np.hypot(*(centre - target.xy)) < 0.05
        assert 0.55 < height + now.centre[2] - target.z < 0.8  # the object's height, as learned
