"""OpenObject, CloseObject and pick-inside as plan steps: bound from the plan, executed through
the World, judged."""

import math

import numpy as np

from afford.actions import bind
from afford.actions.close import Close
from afford.actions.open import Open
from afford.actions.reach_in import PickInside
from afford.config import load_catalogue
from afford.domain.execution import execute_plan
from afford.geometry.poses import AgentPose, Pose
from afford.planner import Action
from afford.scene import FurnitureSpec, ObjectSpec, SceneSpec
from afford.sim import World

CATALOGUE = load_catalogue()
OPEN_FROM = AgentPose(1.0, 0.35, math.pi)
CLOSE_FROM = AgentPose(1.6, -0.3, math.pi)
PICK_FROM = AgentPose(0.9, 0.0, math.pi)
THING = Pose.from_xyz_yaw(0.0, 0.0, 0.07)


def _world():
    scene = SceneSpec((FurnitureSpec("cab", "cabinet", Pose.from_xyz_yaw(0.0, 0.0, 0.3)),),
                      (ObjectSpec("thing", "cube", THING),), OPEN_FROM)
    return World(scene, CATALOGUE, rng=np.random.default_rng(0))


def test_open_close_and_pick_inside_bind_their_arguments_by_name():
    assert bind(Action("open", ("cab", OPEN_FROM))) == Open("cab", OPEN_FROM)
    assert bind(Action("close", ("cab", CLOSE_FROM))) == Close("cab", CLOSE_FROM)
    step = bind(Action("pick-inside", ("thing", THING, "cab", PICK_FROM)))
    assert step == PickInside("thing", THING, "cab", PICK_FROM) and step.label() == "pick thing from cab"


def test_open_is_judged_by_the_openness_reached_and_close_by_the_openness_left():
    with _world() as w:
        step = bind(Action("open", ("cab", OPEN_FROM)))
        assert step.execute(w).ok
        judged = step.judge(w)
        assert not judged.missed and "open (1.00)" in judged.detail
        w.set_agent(CLOSE_FROM)
        close = bind(Action("close", ("cab", CLOSE_FROM)))
        assert close.execute(w).ok and not close.judge(w).missed


def test_a_plan_picking_from_a_closed_cabinet_stops_at_the_refused_pickup():
    with _world() as w:
        w.set_agent(PICK_FROM)
        run = execute_plan(w, [Action("pick-inside", ("thing", THING, "cab", PICK_FROM))])
        assert not run.failed.ok and "not visible" in run.failed.reason
