"""The open/close positions of the three methods: hand (a ring, blind to the swing), careful (from
the perceived boxes and the world's documented figures only) and learned (KDEs per cabinet type in
the handle's frame, learned through the open/close actions' learning parts)."""

import hashlib
import math

import numpy as np
import pytest

from afford.affordances.careful import CarefulSampler
from afford.affordances.careful_door import FOV_MARGIN, VIEW_MARGIN
from afford.affordances.evaluation import held_out_success
from afford.affordances.hand import HandSampler
from afford.affordances.learned import LearnedSampler
from afford.affordances.learning import learn_models
from afford.config import WorldConfig
from afford.geometry.collision import agent_collides
from afford.geometry.door import door_at, handle_at, segment_hits_box, to_handle_frame
from afford.geometry.poses import AgentPose, Pose, wrap_angle
from afford.scene import ObjectState, Observation

WORLD = WorldConfig()


def _cabinet_obs(yaw=0.7, openness=0.0, extra=(), holding=None):
    """A cabinet as perception reports it, built by hand: no World, no simulator record."""
    cab = ObjectState("cab", "glasscabinet", Pose.from_xyz_yaw(0.3, -0.2, 0.3, yaw), (0.225, 0.275, 0.3),
                      movable=False, pickupable=False, openable=True, openness=openness)
    door = ObjectState("cab_door", "door", Pose.from_xyz_yaw(0.0, 0.0, 0.3, yaw), (0.01, 0.275, 0.3),
                       movable=False, pickupable=False)
    door = door_at(cab, door, openness)
    return Observation((cab, door, *extra), AgentPose(-2.0, -2.0, 0.0), holding, 6.0), cab, door


def _draws(gen, n):
    return [q for _, q in zip(range(n), gen, strict=False)]


def _in_swing(q, cab, door, radius):
    return agent_collides(q, [door_at(cab, door, s) for s in np.linspace(0, 1, 37)], radius=radius)


@pytest.mark.parametrize("start", [0.0, 1.0])
def test_careful_positions_see_the_handle_in_reach_and_stay_out_of_the_swept_disc(start):
    obs, cab, door = _cabinet_obs(openness=start)
    sampler = CarefulSampler(WORLD)
    positions = sampler.open_positions if start == 0.0 else sampler.close_positions
    qs = _draws(positions(cab, obs, rng=np.random.default_rng(0)), 200)
    assert len(qs) == 200
    handle, _ = handle_at(cab, door, start)
    for q in qs:
        d = handle - np.array((q.x, q.y))
        assert np.hypot(*d) <= WORLD.visibility_range - VIEW_MARGIN + 1e-9
        bearing = abs(wrap_angle(math.atan2(d[1], d[0]) - q.yaw))
        assert bearing <= math.radians(WORLD.field_of_view_deg) / 2 - FOV_MARGIN + 1e-9
        assert not _in_swing(q, cab, door, WORLD.agent_radius)


def test_the_hand_ring_stands_in_the_swing_now_and_then_and_careful_never():
    obs, cab, door = _cabinet_obs()
    hand = _draws(HandSampler(WORLD).open_positions(cab, obs, rng=np.random.default_rng(1)), 300)
    careful = _draws(CarefulSampler(WORLD).open_positions(cab, obs, rng=np.random.default_rng(1)), 300)
    in_swing = sum(_in_swing(q, cab, door, WORLD.agent_radius) for q in hand)
    assert 10 <= in_swing <= 200
    assert not any(_in_swing(q, cab, door, WORLD.agent_radius) for q in careful)


def test_careful_is_a_function_of_the_observation_and_avoids_what_it_perceives():
    obs, cab, door = _cabinet_obs()
    a = _draws(CarefulSampler(WORLD).open_positions(cab, obs, rng=np.random.default_rng(4)), 50)
    b = _draws(CarefulSampler(WORLD).open_positions(cab, obs, rng=np.random.default_rng(4)), 50)
    assert a == b
    # a perceived tall box right in front of the handle: no ray from the eye may pass through it
    handle, normal = handle_at(cab, door, 0.0)
    at = handle + 0.45 * normal
    post = ObjectState("post", "shelf", Pose((float(at[0]), float(at[1]), 0.8)), (0.08, 0.08, 0.8),
                       movable=False, pickupable=False)
    seen, cab, door = _cabinet_obs(extra=(post,))
    qs = _draws(CarefulSampler(WORLD).open_positions(cab, seen, rng=np.random.default_rng(4)), 100)
    eye_to_handle = [(np.array((q.x, q.y, WORLD.eye_height)), np.array((*handle, door.pose.z))) for q in qs]
    assert not any(segment_hits_box(e, h, post) for e, h in eye_to_handle)
    blind = [q for q in a if segment_hits_box(np.array((q.x, q.y, WORLD.eye_height)),
                                              np.array((*handle, door.pose.z)), post)]
    assert blind, "without the post some of the same draws look through where it stands"


def test_careful_keeps_the_held_object_out_of_the_ray_to_the_handle():
    held = ObjectState("box", "tallbox", Pose.from_xyz_yaw(-2.0, -2.0, 0.9), (0.06, 0.06, 0.15),
                       movable=True, pickupable=True)
    obs, cab, door = _cabinet_obs(openness=1.0, extra=(held,), holding="box")
    handle, _ = handle_at(cab, door, 1.0)
    for q in _draws(CarefulSampler(WORLD).close_positions(cab, obs, rng=np.random.default_rng(2)), 100):
        hand = np.array((q.x + WORLD.hand_reach * math.cos(q.yaw), q.y + WORLD.hand_reach * math.sin(q.yaw),
                         WORLD.default_hand_height))
        box = ObjectState("h", "h", Pose(tuple(hand)), (0.085, 0.085, 0.15), movable=True, pickupable=True)
        assert not segment_hits_box(np.array((q.x, q.y, WORLD.eye_height)), np.array((*handle, door.pose.z)), box)


@pytest.fixture(scope="module")
def door_models(tmp_path_factory, catalogue):
    out = tmp_path_factory.mktemp("door_models")
    models = learn_models(catalogue, out, types=["glasscabinet"], attempts=200, seed=5, select_trials=20)
    return out, {(m.object_type, m.action): m for m in models}


def test_afford_learn_fits_open_and_close_per_cabinet_type_and_counts_their_trials(door_models):
    out, models = door_models
    assert set(models) == {("glasscabinet", "open"), ("glasscabinet", "close")}
    for m in models.values():
        assert m.possible and m.budget["collection"] == 200
        assert m.interactions == 200 + m.budget["selection"] + m.budget.get("sharpen", 0) > 200
        assert "mode" not in m.budget and m.mode is None  # the mean-shift stage is the drop's
    assert sorted(p.name for p in out.iterdir()) == [
        "glasscabinet.close.json", "glasscabinet.close.npz", "glasscabinet.open.json", "glasscabinet.open.npz"]


def test_door_models_are_byte_identical_for_the_same_seed(door_models, catalogue, tmp_path):
    out, _ = door_models
    learn_models(catalogue, tmp_path, types=["glasscabinet"], actions=["open"], attempts=200, seed=5,
                 select_trials=20)
    for name in ("glasscabinet.open.json", "glasscabinet.open.npz"):
        assert (tmp_path / name).read_bytes() == (out / name).read_bytes()
    learn_models(catalogue, tmp_path / "other", types=["glasscabinet"], actions=["open"], attempts=200,
                 seed=6, select_trials=20)
    digest = [hashlib.sha256((d / "glasscabinet.open.npz").read_bytes()).hexdigest() for d in (out, tmp_path / "other")]
    assert digest[0] != digest[1]


def test_learned_door_draws_are_deterministic_and_mapped_through_the_handle_frame(door_models):
    _, models = door_models
    drawn = []
    sampler = LearnedSampler(models, WORLD, on_draw=lambda row: drawn.append(np.array(row)))
    for start, positions in ((0.0, sampler.open_positions), (1.0, sampler.close_positions)):
        obs, cab, door = _cabinet_obs(yaw=2.1, openness=start)
        drawn.clear()
        qs = _draws(positions(cab, obs, rng=np.random.default_rng(7)), 20)
        again = _draws(positions(cab, obs, rng=np.random.default_rng(7)), 20)
        assert qs == again
        local = [to_handle_frame(q, cab, door, start) for q in qs]
        np.testing.assert_allclose([(p.x, p.y, p.yaw) for p in local], np.array(drawn[:20]), atol=1e-9)


def test_held_out_open_close_success_runs_through_the_registry(door_models, catalogue):
    _, models = door_models
    for action in ("open", "close"):
        hand = held_out_success(HandSampler(WORLD), catalogue, "glasscabinet", action, trials=40, seed=0)
        learned = held_out_success(LearnedSampler(models, WORLD), catalogue, "glasscabinet", action,
                                   trials=40, seed=0)
        careful = held_out_success(CarefulSampler(WORLD), catalogue, "glasscabinet", action, trials=40, seed=0)
        assert hand.simulated == learned.simulated == careful.simulated == 40
        assert careful.rate >= 0.9 and learned.rate >= 0.7


def test_a_learned_sampler_without_a_door_model_cannot_open_that_cabinet_type(catalogue):
    obs, cab, _ = _cabinet_obs()
    sampler = LearnedSampler({}, WORLD)
    assert not sampler.can(cab, "open") and not sampler.can(cab, "close")
    result = held_out_success(sampler, catalogue, "glasscabinet", "open", trials=5, seed=0)
    assert result.simulated == 0 and result.rate == 0.0
