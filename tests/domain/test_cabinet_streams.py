"""The cabinet streams, tried in the world they were sampled for: each proposal must do what it
certifies when executed (the streams read only the Observation)."""

import numpy as np
import pytest

from afford.affordances.careful import CarefulSampler
from afford.affordances.hand import HandSampler
from afford.config import WorldConfig, load_catalogue
from afford.domain import cabinets
from afford.domain.streams import StreamContext, Trajectory
from afford.sim import World
from afford.tasks import generate
from afford.tasks.config import load_task, task_config_path

CATALOGUE = load_catalogue()
WORLD = WorldConfig()


def _task4(seed, distractors=20):
    config = load_task(task_config_path(4), CATALOGUE).model_copy(update={"distractors": distractors})
    return generate(config, CATALOGUE, seed=seed)


def _streams(obs, seed=1, sampler=None):
    ctx = StreamContext(obs=obs, sampler=sampler or CarefulSampler(WORLD), world=WORLD, regions={},
                        rng=np.random.default_rng(seed))
    return cabinets.CabinetStreams(ctx)


def _draws(gen, n):
    return [out[0] for out in (next(gen) for _ in range(n)) if out is not None]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_careful_open_reach_in_and_close_positions_work_when_executed(seed):
    # Bodies are put back by teleporting (World.restore after a pickup leaves the broadphase stale).
    inst = _task4(seed)
    cab = inst.cabinets[0]
    with World(inst.scene, CATALOGUE, WORLD, rng=np.random.default_rng(0)) as w:
        s = _streams(w.perceive())
        opens = _draws(s.sample_openable_position(cab), 8)
        assert len(opens) >= 6
        for q in opens:
            w.set_agent(q)
            outcome = w.open_object(cab)
            assert outcome.ok, (q, outcome.reason)
            w.set_agent(_closer(w, s, cab))
            assert w.close_object(cab).ok
        w.set_agent(opens[0])
        assert w.open_object(cab).ok
        target = w.perceive().object(inst.target)
        reach = _draws(s.sample_reach_in_position(inst.target, target.pose, cab), 8)
        assert len(reach) >= 6
        for q in reach:
            w.set_agent(q)
            outcome = w.pickup(inst.target)
            assert outcome.ok, (q, outcome.reason)
            w.set_object_pose(inst.target, target.pose)
        w.hold(inst.target)  # closing with the target in hand: it must not hide the handle
        closes = _draws(s.sample_closable_position(cab), 8)
        assert len(closes) >= 6
        failures = []
        for q in closes:
            w.set_agent(q)
            outcome = w.close_object(cab)
            if not outcome.ok:
                failures.append(outcome.reason)
                continue
            w.set_agent(opens[0])
            assert w.open_object(cab).ok
        assert failures == []


def _closer(w, s, cab):
    """A closing position that works with the hand empty (the first of a few)."""
    for q in _draws(s.sample_closable_position(cab), 8):
        w.set_agent(q)
        if not w.agent_collisions(q):
            return q
    raise AssertionError("no closing position")


def test_init_facts_say_what_is_inside_which_cabinet_and_whether_it_is_open():
    inst = _task4(0, distractors=0)
    with World(inst.scene, CATALOGUE, WORLD, rng=np.random.default_rng(0)) as w:
        facts = cabinets.facts(w.perceive())
    cab = inst.cabinets[0]
    assert ("Openable", cab) in facts and ("IsClosed", cab) in facts
    inside = [f for f in facts if f[0] == "InsideAt"]
    assert [(f[1], f[3]) for f in inside] == [(inst.target, cab)]


def test_a_path_through_the_open_door_fails_the_door_test():
    inst = _task4(0, distractors=0)
    cab = inst.cabinets[0]
    with World(inst.scene, CATALOGUE, WORLD, rng=np.random.default_rng(0)) as w:
        obs = w.perceive()
    s = _streams(obs)
    door = cabinets.door_at(obs.object(cab), obs.object(cabinets.door_name(cab)), 1.0)
    from afford.geometry.poses import AgentPose

    through = Trajectory((AgentPose(door.pose.x - 0.5, door.pose.y, 0.0), AgentPose(door.pose.x + 0.5, door.pose.y, 0.0)))
    assert not s.test_cfree_traj_door(through, cab)
    away = Trajectory((AgentPose(door.pose.x - 0.5, door.pose.y + 2.0, 0.0),
                       AgentPose(door.pose.x + 0.5, door.pose.y + 2.0, 0.0)))
    assert s.test_cfree_traj_door(away, cab)


class _Recording:
    """A sampler that proposes the poses it is given and records what the streams asked."""

    name = "recording"

    def __init__(self, poses, able=True):
        self.poses, self.able, self.asked = list(poses), able, []

    def can(self, obj, action):
        self.asked.append(("can", obj.name, action))
        return self.able

    def open_positions(self, cab, obs, *, rng):
        self.asked.append(("open", cab.name))
        return iter(self.poses)

    def close_positions(self, cab, obs, *, rng):
        self.asked.append(("close", cab.name))
        return iter(self.poses)


def test_the_open_and_close_streams_propose_the_methods_positions_that_pass_the_shared_test():
    from afford.geometry.poses import AgentPose

    inst = _task4(0, distractors=0)
    cab = inst.cabinets[0]
    with World(inst.scene, CATALOGUE, WORLD, rng=np.random.default_rng(0)) as w:
        obs = w.perceive()
    good = _draws(_streams(obs, sampler=HandSampler(WORLD)).sample_openable_position(cab), 3)
    inside = AgentPose(obs.object(cab).pose.x, obs.object(cab).pose.y, 0.0)  # in the carcass: refused
    for stream, kind in (("sample_openable_position", "open"), ("sample_closable_position", "close")):
        fake = _Recording([inside, *good])
        out = getattr(_streams(obs, sampler=fake), stream)(cab)
        assert next(out) == (good[0],) and next(out) == (good[1],)
        assert fake.asked[:2] == [("can", cab, kind), (kind, cab)]
        unable = _Recording(good, able=False)
        assert list(getattr(_streams(obs, sampler=unable), stream)(cab)) == []  # proposes nothing
