import numpy as np
import pytest

from afford.config import WorldConfig, load_catalogue
from afford.sim.random_objects import (
    UNSEEN_COUNT,
    UNSEEN_INDICES,
    draw_unseen,
    random_urdf_name,
    unseen_types,
    urdf_scale,
    with_objects,
)


def test_unseen_list_is_the_seeded_draw_written_out():
    assert UNSEEN_INDICES == draw_unseen()
    assert len(UNSEEN_INDICES) == UNSEEN_COUNT >= 50
    assert len(set(UNSEEN_INDICES)) == len(UNSEEN_INDICES)
    assert draw_unseen(5, seed=1) == draw_unseen(5, seed=1) != draw_unseen(5, seed=2)


def test_unseen_objects_are_none_the_catalogue_holds():
    cat = load_catalogue()
    used = {o.mesh for o in cat.objects.values() if o.mesh}
    for i in UNSEEN_INDICES:
        assert random_urdf_name(i) not in cat.objects
        assert not any(f"random_urdfs/{i:03d}/" in m for m in used)
    with pytest.raises(ValueError):
        draw_unseen(10, exclude=range(995))


def test_unseen_entries_keep_the_urdf_scale_and_are_household_sized():
    types = unseen_types()
    for i, (name, t) in zip(UNSEEN_INDICES, types.items(), strict=True):
        assert name == random_urdf_name(i) and t.scale == urdf_scale(i) == (0.015,) * 3
        assert 0.01 <= min(t.size) and max(t.size) <= 0.25, name
        assert t.grip == (0.0, 0.0, 0.0) and t.mass > 0


def test_an_unseen_object_can_be_held_and_dropped_in_the_world():
    from afford.actions.room import OBJECT, empty_room
    from afford.geometry.poses import AgentPose
    from afford.sim import World

    name = random_urdf_name(UNSEEN_INDICES[0])
    cat = with_objects(load_catalogue(), unseen_types(UNSEEN_INDICES[:1]))
    world = WorldConfig()
    with World(empty_room(cat, name, world), cat, world, rng=np.random.default_rng(0)) as w:
        w.set_agent(AgentPose(0.0, 0.0, 0.0))
        w.hold(OBJECT, 0.9)
        assert w.drop(0.9).ok
        rest = w.object_pose(OBJECT)
        assert rest.z < 0.25  # it fell to the floor
        assert w.perceive().object(OBJECT).type == name
