"""The drop's learning success rule is the executor's verdict, and model files name their rule."""

import json

import numpy as np
import pytest

from afford.actions import LearningRoom, learning
from afford.actions.drop import DropLearning, DropRule
from afford.actions.room import OBJECT, empty_room
from afford.affordances.collection import collect
from afford.affordances.files import read_model, save_model
from afford.affordances.model import ModelError, fit_model
from afford.config import WorldConfig, load_catalogue
from afford.geometry.landing import landing_error
from afford.geometry.poses import Pose
from afford.sim import World


@pytest.fixture(scope="module")
def catalogue():
    return load_catalogue()


def _model(catalogue, action="drop", rule=None):
    rng = np.random.default_rng(0)
    n, d = 30, 4 if action == "drop" else 3
    data = rng.normal(0.0, 0.05, size=(n, d))
    return fit_model("cube", action, data, n, seed=0, catalogue=catalogue, world=WorldConfig(), rule=rule)


def test_the_shipped_drop_rule_is_the_executors_on_target_verdict():
    assert learning("drop").success_rule == DropRule.ON_TARGET.value


def test_a_drop_model_names_its_rule_in_its_file(tmp_path, catalogue):
    _, meta = save_model(_model(catalogue), tmp_path)
    assert json.loads(meta.read_text())["success_rule"] == "on-target"
    assert read_model(tmp_path, "cube", "drop").success_rule == "on-target"


@pytest.mark.parametrize("stored", [None, DropRule.UPRIGHT_ON_TARGET.value])
def test_a_drop_model_learned_under_the_upright_rule_is_refused_with_a_relearn_hint(tmp_path, catalogue,
                                                                                  stored):
    _, meta = save_model(_model(catalogue), tmp_path)
    blob = json.loads(meta.read_text())
    if stored is None:  # a file written before the field existed
        del blob["success_rule"]
    else:
        blob["success_rule"] = stored
    meta.write_text(json.dumps(blob))
    with pytest.raises(ModelError, match="upright-on-target.*afford learn"):
        read_model(tmp_path, "cube", "drop")


def test_a_pickup_model_file_without_a_rule_still_loads(tmp_path, catalogue):
    _, meta = save_model(_model(catalogue, "pickup"), tmp_path)
    blob = json.loads(meta.read_text())
    del blob["success_rule"]
    meta.write_text(json.dumps(blob))
    assert read_model(tmp_path, "cube", "pickup").possible


def test_a_can_that_never_lands_upright_is_learnable_under_the_on_target_rule(catalogue):
    old = collect(catalogue, "can", "drop", 30, seed=0, part=DropLearning(DropRule.UPRIGHT_ON_TARGET))
    new = collect(catalogue, "can", "drop", 30, seed=0)
    assert old.success.sum() == 0
    assert new.success.sum() >= 25  # every drop the world allows comes to rest somewhere


def test_an_on_target_attempt_records_where_it_rests_with_dz_from_the_upright_height(catalogue):
    world = WorldConfig()
    kind = catalogue.objects["can"]
    with World(empty_room(catalogue, "can", world), catalogue, world, rng=np.random.default_rng(1)) as w:
        room = LearningRoom(w, kind, world, OBJECT)
        row, ok = DropLearning().attempt(room, rng=np.random.default_rng(2))
        rest = w.object_pose(OBJECT)
    assert ok
    assert not landing_error(rest, Pose((rest.x, rest.y, kind.half_extents[2]))).upright
    hand_height = row[3] + kind.half_extents[2]
    assert world.min_hand_height <= hand_height <= world.max_hand_height


class _Fixed:
    """A sampler that proposes one fixed agent pose and hand height."""

    def __init__(self, agent, height):
        self.agent, self.height = agent, height

    def drop_positions(self, obj, target, obs, *, rng):
        yield self.agent, self.height


def test_a_held_out_drop_that_lands_on_its_side_on_target_counts_only_under_the_new_rule(catalogue):
    from afford.geometry.agent import agent_for_hand

    world = WorldConfig()
    kind = catalogue.objects["can"]
    verdicts = {}
    for rule in DropRule:
        with World(empty_room(catalogue, "can", world), catalogue, world, rng=np.random.default_rng(3)) as w:
            room = LearningRoom(w, kind, world, OBJECT)
            target = Pose.from_xyz_yaw(0.5, 0.5, kind.half_extents[2])
            agent = agent_for_hand(np.array((0.5, 0.5)), 0.0, world.hand_reach)
            ok = DropLearning(rule).trial(room, _Fixed(agent, world.min_hand_height), None, target, None,
                                          rng=np.random.default_rng(4))
            landing = landing_error(w.object_pose(OBJECT), target)
        verdicts[rule] = ok
    assert not landing.upright  # a can falls over from the hand's lowest release
    assert verdicts[DropRule.ON_TARGET] == landing.on_target
    assert not verdicts[DropRule.UPRIGHT_ON_TARGET]


def test_the_rest_heading_is_the_yaw_upright_and_the_fall_heading_on_a_side():
    from scipy.spatial.transform import Rotation

    from afford.actions.drop import rest_heading

    for yaw in (-2.0, 0.3, 3.0):
        assert rest_heading(Pose.from_xyz_yaw(0, 0, 0.1, yaw)) == pytest.approx(yaw)
        for tip in ("x", "y"):  # lying on a side after turning to `yaw`: the heading survives
            q = Rotation.from_euler("z" + tip, (yaw, 1.5)).as_quat()
            assert rest_heading(Pose((0, 0, 0.1), tuple(q))) == pytest.approx(yaw, abs=1e-9)
