"""A 1-D pick-and-place: blocks on a line, a narrow goal region occupied by a blocker.

The plan is 8 steps: move, pick blocker, move, place it elsewhere, move, pick target, move,
place target in the region. ``check_plan`` replays a plan with the geometry itself.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from afford.planner import PDDLProblem, from_fn, from_gen_fn, from_test

DOMAIN = """
(define (domain one-d)
  (:requirements :strips :equality :negative-preconditions :derived-predicates)
  (:predicates (Block ?b) (Region ?r) (Pose ?b ?p) (Conf ?q) (Kin ?b ?p ?q) (Contained ?b ?p ?r)
    (AtPose ?b ?p) (AtConf ?q) (HandEmpty) (Holding ?b) (CFree ?b ?p ?b2 ?p2)
    (Unsafe ?b ?p) (In ?b ?r))
  (:action move :parameters (?q1 ?q2)
    :precondition (and (Conf ?q1) (Conf ?q2) (AtConf ?q1))
    :effect (and (AtConf ?q2) (not (AtConf ?q1))))
  (:action pick :parameters (?b ?p ?q)
    :precondition (and (Kin ?b ?p ?q) (AtPose ?b ?p) (AtConf ?q) (HandEmpty))
    :effect (and (Holding ?b) (not (AtPose ?b ?p)) (not (HandEmpty))))
  (:action place :parameters (?b ?p ?q)
    :precondition (and (Kin ?b ?p ?q) (AtConf ?q) (Holding ?b) (not (Unsafe ?b ?p)))
    :effect (and (AtPose ?b ?p) (HandEmpty) (not (Holding ?b))))
  (:derived (Unsafe ?b ?p)
    (exists (?b2 ?p2) (and (Pose ?b ?p) (AtPose ?b2 ?p2) (not (= ?b ?b2)) (not (CFree ?b ?p ?b2 ?p2)))))
  (:derived (In ?b ?r) (exists (?p) (and (Contained ?b ?p ?r) (AtPose ?b ?p)))))
"""

STREAMS = """
(define (stream one-d)
  (:stream sample-pose :inputs (?b ?r) :domain (and (Block ?b) (Region ?r)) :outputs (?p)
    :certified (and (Pose ?b ?p) (Contained ?b ?p ?r)))
  (:stream inverse-kinematics :inputs (?b ?p) :domain (Pose ?b ?p) :outputs (?q)
    :certified (and (Kin ?b ?p ?q) (Conf ?q)))
  (:stream test-cfree :inputs (?b ?p ?b2 ?p2) :domain (and (Pose ?b ?p) (Pose ?b2 ?p2))
    :certified (CFree ?b ?p ?b2 ?p2)))
"""

WIDTH = 0.5  # every block's width


@dataclass
class World:
    blocks: dict[str, float]
    regions: dict[str, tuple[float, float]] = field(default_factory=dict)


def make_world(irrelevant: int = 0, *, seed: int = 0) -> World:
    rng = np.random.default_rng(seed)
    blocks = {"target": 0.0, "blocker": 5.0}
    for i in range(irrelevant):
        blocks[f"junk{i}"] = float(20 + 2 * i + rng.uniform(0, 0.5))
    regions = {"table": (-2.0, 10.0), "goal": (4.7, 5.3)}
    return World(blocks, regions)


def make_problem(world: World, *, seed: int = 0, sampler_fails: bool = False) -> PDDLProblem:
    rng = np.random.default_rng(seed)

    def sample_pose(b, r):
        lo, hi = world.regions[r]
        while True:
            if sampler_fails:
                yield None
                continue
            yield (np.array([rng.uniform(lo + WIDTH / 2, hi - WIDTH / 2)]),)

    def ik(b, p):
        return (float(np.round(p[0] if isinstance(p, np.ndarray) else p, 9)) + 0.0,)

    def cfree(b, p, b2, p2):
        return abs(_x(p) - _x(p2)) >= WIDTH

    stream_map = {
        "sample-pose": from_gen_fn(sample_pose),
        "inverse-kinematics": from_fn(ik),
        "test-cfree": from_test(cfree),
    }
    init: list[tuple] = [("HandEmpty",), ("Conf", -3.0), ("AtConf", -3.0)]
    for b, x in world.blocks.items():
        init += [("Block", b), ("Pose", b, x), ("AtPose", b, x)]
    for r in world.regions:
        init.append(("Region", r))
    return PDDLProblem(DOMAIN, {}, STREAMS, stream_map, init, ("In", "target", "goal"))


def _x(p) -> float:
    return float(p[0]) if isinstance(p, np.ndarray) else float(p)


def check_plan(world: World, plan) -> None:
    poses = dict(world.blocks)
    conf, held = -3.0, None
    for i, step in enumerate(plan):
        where = f"step {i} {step}"
        if step.name == "move":
            assert step.args[0] == conf, where
            conf = step.args[1]
        elif step.name == "pick":
            b, p, q = step.args
            assert held is None and b in poses and poses[b] == _x(p), where
            assert q == conf and abs(q - _x(p)) < 1e-6, where
            del poses[b]
            held = b
        elif step.name == "place":
            b, p, q = step.args
            assert held == b and q == conf and abs(q - _x(p)) < 1e-6, where
            assert all(abs(_x(p) - x) >= WIDTH for x in poses.values()), f"{where}: collision"
            poses[b] = _x(p)
            held = None
        else:
            raise AssertionError(step.name)
    lo, hi = world.regions["goal"]
    assert "target" in poses and lo <= poses["target"] <= hi, "target not in goal region"
