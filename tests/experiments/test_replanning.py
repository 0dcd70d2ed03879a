"""The episode runner's execute-monitor-replan loop, on real episodes (pybullet + Fast Downward)."""

from __future__ import annotations

from dataclasses import dataclass

from afford.affordances.hand import HandSampler
from afford.domain.problem import initial_facts
from afford.experiments import episode
from afford.experiments.types import EpisodeSpec
from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectState, Observation

# Task 1, run 0 of the paper's 0-object cell: the hand-designed drop comes to rest 16 cm off.
MISSED_DROP = EpisodeSpec(task=1, distractors=0, method="hand", run=0, seed=2333092236187763913)


def test_without_replanning_a_missed_drop_ends_the_episode_as_recorded():
    result = episode.run_episode(MISSED_DROP)
    assert (result.success, result.failed_step, result.failed_action) == (False, 4, "drop")
    assert len(result.plan) == 4 and result.replans == 0


def test_a_missed_drop_is_replanned_from_where_the_object_came_to_rest():
    trace = episode.play_episode(EpisodeSpec(**{**MISSED_DROP.to_dict(), "replan": 1}))
    result = trace.result
    assert result.replans == 1 and result.method_replans == 0
    steps = [s.action for s in trace.execution.steps]
    assert steps[:4] == ["move", "pick", "move", "drop"] and trace.execution.steps[3].missed
    assert steps[4:] == ["move", "pick", "move", "drop"]  # picked up again where it lay
    assert len(result.plan) == len(steps) == 8
    if not result.success:  # failure is attributed to the last plan's steps
        assert result.failed_step > 4


@dataclass(frozen=True)
class _CarefulHand(HandSampler):
    replan_after: frozenset = frozenset({"pick"})


def test_a_method_can_ask_to_replan_after_a_successful_pickup(monkeypatch):
    monkeypatch.setattr(episode.resources, "sampler", lambda method, **kw: _CarefulHand(kw["world"]))
    careful = episode.run_episode(EpisodeSpec(task=1, distractors=0, method="hand", run=0, seed=0))
    assert careful.method_replans == 1 and careful.replans == 0
    assert [p.split()[0] for p in careful.plan] == ["move", "pick", "move", "drop"]
    assert careful.search_calls >= 2  # one search per plan at least


def _state(name, pose):
    return ObjectState(name, "cube", pose, (0.05, 0.05, 0.05), movable=True, pickupable=True)


def test_a_held_object_starts_the_new_plan_in_hand_and_at_no_pose():
    from afford.config import load_catalogue
    from afford.geometry.placement import Region
    from afford.scene import SceneSpec
    from afford.tasks.config import TaskInstance, load_task, task_config_path

    held, other = _state("a", Pose((0.4, 0.0, 0.6))), _state("b", Pose((1.0, 1.0, 0.05)))
    obs = Observation((held, other), AgentPose(0.0, 0.0, 0.0), holding="a")
    config = load_task(task_config_path(1), load_catalogue())
    instance = TaskInstance(config, 0, SceneSpec((), (), obs.agent), "a",
                            goal_region=Region("goal", (1.0, -1.0), (0.25, 0.25)))
    facts = initial_facts(instance, obs)
    assert ("Holding", "a") in facts and ("HandEmpty",) not in facts
    assert not [f for f in facts if f[0] in ("AtPose", "Pose") and f[1] == "a"]
    assert ("AtPose", "b", other.pose) in facts and ("Graspable", "a") in facts
