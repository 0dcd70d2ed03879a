"""An afford-shaped toy: a 2-D room, disc objects, an agent that picks and drops.

Poses are numpy arrays (x, y, z) -- unhashable on purpose; confs are tuples; trajectories
are frozen dataclasses. ``check_plan`` replays a plan with the geometry itself (independent
of the planner's PDDL semantics).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afford.planner import PDDLProblem, from_gen_fn, from_test

DOMAIN = """
(define (domain afford)
  (:requirements :strips :equality :negative-preconditions :derived-predicates :disjunctive-preconditions)
  (:predicates (Obj ?o) (Pickable ?o) (Conf ?q) (Pose ?o ?p) (Traj ?t) (Height ?h) (Region ?r)
    (AtPose ?o ?p) (AtConf ?q) (HandEmpty) (Holding ?o)
    (Motion ?q1 ?t ?q2) (PickConf ?o ?p ?q) (DropConf ?o ?p ?q ?h) (Contained ?o ?p ?r) (Resting ?o ?p)
    (Supports ?s ?ps ?o ?p) (CFreeTrajPose ?t ?o ?p) (CFreePosePose ?o ?p ?o2 ?p2)
    (UnsafeTraj ?t) (UnsafePose ?o ?p) (Supported ?o ?p) (In ?o ?r))
  (:action move :parameters (?q1 ?t ?q2)
    :precondition (and (Motion ?q1 ?t ?q2) (AtConf ?q1) (not (UnsafeTraj ?t)))
    :effect (and (AtConf ?q2) (not (AtConf ?q1))))
  (:action pick :parameters (?o ?p ?q)
    :precondition (and (PickConf ?o ?p ?q) (AtPose ?o ?p) (AtConf ?q) (HandEmpty))
    :effect (and (Holding ?o) (not (AtPose ?o ?p)) (not (HandEmpty))))
  (:action drop :parameters (?o ?p ?q ?h)
    :precondition (and (DropConf ?o ?p ?q ?h) (AtConf ?q) (Holding ?o) (Supported ?o ?p)
                       (not (UnsafePose ?o ?p)))
    :effect (and (AtPose ?o ?p) (HandEmpty) (not (Holding ?o))))
  (:derived (UnsafeTraj ?t)
    (exists (?o2 ?p2) (and (Traj ?t) (AtPose ?o2 ?p2) (not (CFreeTrajPose ?t ?o2 ?p2)))))
  (:derived (UnsafePose ?o ?p)
    (exists (?o2 ?p2) (and (Pose ?o ?p) (AtPose ?o2 ?p2) (not (= ?o ?o2))
                           (not (CFreePosePose ?o ?p ?o2 ?p2)))))
  (:derived (Supported ?o ?p)
    (or (Resting ?o ?p) (exists (?s ?ps) (and (Supports ?s ?ps ?o ?p) (AtPose ?s ?ps)))))
  (:derived (In ?o ?r) (exists (?p) (and (Contained ?o ?p ?r) (AtPose ?o ?p)))))
"""

STREAMS = """
(define (stream afford)
  (:stream sample-pose-in-region
    :inputs (?o ?r) :domain (and (Pickable ?o) (Region ?r)) :outputs (?p)
    :certified (and (Pose ?o ?p) (Contained ?o ?p ?r) (Resting ?o ?p)))
  (:stream sample-support-pose
    :inputs (?s ?o ?p) :domain (and (Pickable ?s) (Pose ?o ?p)) :outputs (?ps)
    :certified (and (Pose ?s ?ps) (Supports ?s ?ps ?o ?p) (Resting ?s ?ps)))
  (:stream sample-pickable-position
    :inputs (?o ?p) :domain (and (Pickable ?o) (Pose ?o ?p)) :outputs (?q)
    :certified (and (PickConf ?o ?p ?q) (Conf ?q)))
  (:stream sample-droppable-position
    :inputs (?o ?p) :domain (and (Pickable ?o) (Pose ?o ?p)) :outputs (?q ?h)
    :certified (and (DropConf ?o ?p ?q ?h) (Conf ?q) (Height ?h)))
  (:stream plan-motion
    :inputs (?q1 ?q2) :domain (and (Conf ?q1) (Conf ?q2)) :outputs (?t)
    :certified (and (Motion ?q1 ?t ?q2) (Traj ?t)))
  (:stream test-cfree-traj-pose
    :inputs (?t ?o ?p) :domain (and (Traj ?t) (Pose ?o ?p))
    :certified (CFreeTrajPose ?t ?o ?p))
  (:stream test-cfree-pose-pose
    :inputs (?o ?p ?o2 ?p2) :domain (and (Pose ?o ?p) (Pose ?o2 ?p2))
    :certified (CFreePosePose ?o ?p ?o2 ?p2)))
"""

RADIUS = 0.1  # every object is a disc of this radius ...
HEIGHT = 0.3  # ... and this height
AGENT = 0.15  # the agent's radius
REACH = 0.45  # distance from the agent's centre to an object it handles


@dataclass(frozen=True)
class Traj:
    start: tuple[float, float]
    end: tuple[float, float]


@dataclass(frozen=True)
class Region:
    name: str
    lo: tuple[float, float]
    hi: tuple[float, float]

    def contains(self, p) -> bool:
        return bool(self.lo[0] + RADIUS <= p[0] <= self.hi[0] - RADIUS and self.lo[1] + RADIUS <= p[1] <= self.hi[1] - RADIUS)


def _seg_dist(a, b, c) -> float:
    a, b, c = (np.asarray(v, dtype=float)[:2] for v in (a, b, c))
    ab = b - a
    t = 0.0 if not ab.any() else float(np.clip(np.dot(c - a, ab) / np.dot(ab, ab), 0, 1))
    return float(np.linalg.norm(a + t * ab - c))


def traj_free(t: Traj, p) -> bool:
    return _seg_dist(t.start, t.end, p) > RADIUS + AGENT


def poses_free(p, p2) -> bool:
    if abs(p[2] - p2[2]) >= HEIGHT - 1e-9:
        return True
    return float(np.linalg.norm(np.asarray(p[:2]) - np.asarray(p2[:2]))) >= 2 * RADIUS


@dataclass
class Scene:
    objects: dict[str, np.ndarray]
    regions: dict[str, Region]
    q0: tuple[float, float] = (0.0, 0.0)


def make_streams(scene: Scene, rng: np.random.Generator, *, fail_rate: float = 0.0):
    def region_poses(o, r):
        reg = scene.regions[r]
        while True:
            if rng.random() < fail_rate:
                yield None
                continue
            x = rng.uniform(reg.lo[0] + RADIUS, reg.hi[0] - RADIUS)
            y = rng.uniform(reg.lo[1] + RADIUS, reg.hi[1] - RADIUS)
            yield (np.array([x, y, 0.0]),)

    def support_poses(s, o, p):
        if s == o or p[2] < HEIGHT - 1e-9:
            return
        yield (np.array([p[0], p[1], p[2] - HEIGHT]),)

    def confs_near(o, p):
        while True:
            a = rng.uniform(-np.pi, np.pi)
            yield ((round(float(p[0] + REACH * np.cos(a)), 6), round(float(p[1] + REACH * np.sin(a)), 6)),)

    def drop_confs(o, p):
        for (q,) in confs_near(o, p):
            yield (q, float(p[2]))

    def motion(q1, q2):
        yield (Traj(q1, q2),)

    return {
        "sample-pose-in-region": from_gen_fn(region_poses),
        "sample-support-pose": from_gen_fn(support_poses),
        "sample-pickable-position": from_gen_fn(confs_near),
        "sample-droppable-position": from_gen_fn(drop_confs),
        "plan-motion": from_gen_fn(motion),
        "test-cfree-traj-pose": from_test(lambda t, o, p: traj_free(t, p)),
        "test-cfree-pose-pose": from_test(lambda o, p, o2, p2: poses_free(p, p2)),
    }


def make_scene(distractors: int = 0, *, blocker: bool = False, seed: int = 0) -> Scene:
    rng = np.random.default_rng(seed)
    objects = {"target": np.array([1.0, 0.0, 0.0]), "support": np.array([0.0, 1.2, 0.0])}
    regions = {"goal-region": Region("goal-region", (2.0, -0.13), (2.26, 0.13)),
               "storage": Region("storage", (-1.5, -1.5), (-0.8, -0.8))}
    if blocker:
        objects["blocker"] = np.array([2.13, 0.0, 0.0])
    for i in range(distractors):
        objects[f"clutter{i}"] = np.array([rng.uniform(4, 12), rng.uniform(4, 12), 0.0])
    return Scene(objects, regions)


def make_problem(scene: Scene, goal_kind: str, *, seed: int = 0, fail_rate: float = 0.0) -> PDDLProblem:
    rng = np.random.default_rng(seed)
    init: list[tuple] = [("Conf", scene.q0), ("AtConf", scene.q0), ("HandEmpty",)]
    for name, pose in scene.objects.items():
        init += [("Obj", name), ("Pickable", name), ("Pose", name, pose), ("AtPose", name, pose)]
    for r in scene.regions:
        init.append(("Region", r))
    if goal_kind == "in":
        goal = ("In", "target", "goal-region")
    elif goal_kind == "holding":
        goal = ("Holding", "target")
    elif goal_kind == "midair":
        goalpose = np.array([-1.0, 1.0, HEIGHT])
        init.append(("Pose", "target", goalpose))
        goal = ("and", ("AtPose", "target", goalpose))
    else:
        raise ValueError(goal_kind)
    return PDDLProblem(DOMAIN, {}, STREAMS, make_streams(scene, rng, fail_rate=fail_rate), init, goal)


def check_plan(scene: Scene, problem: PDDLProblem, plan) -> None:
    """Replay ``plan`` with the geometry; raise AssertionError on the first illegal step."""
    poses = {k: v.copy() for k, v in scene.objects.items()}
    conf = scene.q0
    held = None
    for i, step in enumerate(plan):
        where = f"step {i} {step.name}"
        if step.name == "move":
            q1, t, q2 = step.args
            assert q1 == conf and isinstance(t, Traj) and (t.start, t.end) == (q1, q2), where
            for name, p in poses.items():
                assert traj_free(t, p), f"{where}: trajectory hits {name}"
            conf = q2
        elif step.name == "pick":
            o, p, q = step.args
            assert held is None and o in poses and np.allclose(poses[o], p), where
            assert q == conf and abs(np.hypot(q[0] - p[0], q[1] - p[1]) - REACH) < 1e-5, where
            held = o
            del poses[o]
        elif step.name == "drop":
            o, p, q, h = step.args
            assert held == o and q == conf and h == p[2], where
            assert abs(np.hypot(q[0] - p[0], q[1] - p[1]) - REACH) < 1e-5, where
            for name, p2 in poses.items():
                assert poses_free(p, p2), f"{where}: {o} would collide with {name}"
            on_floor = abs(p[2]) < 1e-9
            on_top = any(np.allclose(p2, p - np.array([0, 0, HEIGHT])) for p2 in poses.values())
            assert on_floor or on_top, f"{where}: {o} unsupported"
            poses[o] = np.asarray(p)
            held = None
        else:
            raise AssertionError(f"unknown action {step.name}")
    goal = problem.goal if problem.goal[0] != "and" else problem.goal[1]
    if goal[0] == "In":
        assert "target" in poses and scene.regions[goal[2]].contains(poses["target"]), "goal In"
    elif goal[0] == "Holding":
        assert held == "target", "goal Holding"
    else:
        assert "target" in poses and np.allclose(poses["target"], goal[2]), "goal AtPose"
