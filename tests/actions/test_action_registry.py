import re

import numpy as np
import pytest

from afford.actions import ACTIONS, AFFORDANCES, bind, subjects
from afford.actions.drop import Drop
from afford.config import load_catalogue
from afford.domain.problem import DOMAIN_PDDL
from afford.geometry.poses import AgentPose, Pose
from afford.planner import Action
from afford.scene import ObjectSpec, SceneSpec
from afford.sim import World


def test_every_action_of_the_domain_has_a_module_and_no_other():
    names = re.findall(r"\(:action\s+(\S+)", DOMAIN_PDDL.read_text())
    assert sorted(names) == sorted(ACTIONS)


def test_learned_affordances_are_pickup_drop_open_close():
    assert list(AFFORDANCES) == ["pickup", "drop", "open", "close"]
    assert [AFFORDANCES[a].space.dimension for a in AFFORDANCES] == [3, 4, 3, 3]


def test_open_and_close_are_learned_for_cabinet_types_and_pickup_drop_for_objects():
    cat = load_catalogue()
    assert subjects(cat, "open") == subjects(cat, "close") == tuple(cat.cabinets) == ("cabinet", "glasscabinet")
    assert subjects(cat, "pickup") == subjects(cat, "drop") == tuple(cat.objects)


def test_a_drop_binds_its_arguments_by_name():
    pose, conf = Pose.from_xyz_yaw(1.0, 0.5, 0.05), AgentPose(0.5, 0.5, 0.0)
    step = bind(Action("drop", ("cube_0", pose, conf, np.float64(0.3))))
    assert step == Drop("cube_0", pose, conf, 0.3)
    assert step.describe().startswith("drop cube_0 at") and step.label() == "drop cube_0"


def test_an_unknown_action_is_refused_by_the_world():
    step = bind(Action("fly", ("cube_0",)))
    assert not step.execute(world=None).ok
    assert step.label() == "fly"


def test_a_drop_is_judged_by_where_it_came_to_rest():
    catalogue = load_catalogue()
    rest = Pose.from_xyz_yaw(1.0, 0.0, catalogue.objects["cube"].half_extents[2])
    scene = SceneSpec((), (ObjectSpec("cube_0", "cube", rest),), AgentPose(-2.0, -2.0, 0.0))
    with World(scene, catalogue, rng=np.random.default_rng(0)) as world:
        near = Drop("cube_0", Pose.from_xyz_yaw(1.03, 0.0, 0.05), AgentPose(0, 0, 0), 0.3).judge(world)
        far = Drop("cube_0", Pose.from_xyz_yaw(1.2, 0.0, 0.05), AgentPose(0, 0, 0), 0.3).judge(world)
    assert not near.missed and near.error_m == pytest.approx(0.03, abs=1e-6)
    assert far.missed and "20 cm" in far.miss
