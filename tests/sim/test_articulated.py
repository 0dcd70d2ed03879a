"""Cabinets with a hinged door: OpenObject / CloseObject with AI2-Thor's semantics, and what
perception reports of them and of their contents."""

import math

import pytest

from afford.geometry.poses import AgentPose, Pose
from afford.scene import FurnitureSpec

# A cabinet at the origin, its front facing +x; the door's hinge is at its front's -y edge, so the
# door swings out over the floor at x > 0.235, y ~ -0.275, to 0.55 m from the hinge.
CAB = FurnitureSpec("cab", "cabinet", Pose.from_xyz_yaw(0.0, 0.0, 0.3, 0.0))
GLASS = FurnitureSpec("cab", "glasscabinet", Pose.from_xyz_yaw(0.0, 0.0, 0.3, 0.0))
IN_FRONT = AgentPose(1.0, 0.35, math.pi)  # sees the handle, clear of the swing
IN_THE_SWING = AgentPose(0.6, -0.2, math.atan2(0.425, -0.355))  # faces the handle, inside the arc
BEHIND = AgentPose(-1.0, 0.0, 0.0)  # the carcass hides the handle
FAR = AgentPose(2.5, 0.2, math.pi)


def _inside(specs):
    return specs.obj("thing", "cube", 0.0, 0.0, z=0.02 + 0.05)


def test_open_turns_the_door_and_perception_reports_openness(make_world):
    w = make_world(furniture=[CAB], agent=IN_FRONT)
    before = w.perceive()
    assert before.object("cab").openable and before.object("cab").openness == 0.0
    assert w.open_object("cab").ok
    after = w.perceive()
    assert after.object("cab").openness == pytest.approx(1.0) and after.object("cab").is_open
    door = after.object("cab_door")
    assert door.pose.yaw == pytest.approx(-math.pi / 2, abs=1e-6)  # turned a right angle, outwards
    assert door.pose.x > 0.235 + 0.2  # out over the floor in front
    # the handle swung away with the door: from where it opened, the agent no longer sees it
    outcome = w.close_object("cab")
    assert not outcome.ok and "field of view" in outcome.reason and w.openness("cab") == pytest.approx(1.0)


def test_open_fails_when_the_door_would_hit_the_agent_and_stays_closed(make_world):
    w = make_world(furniture=[CAB], agent=IN_THE_SWING)
    outcome = w.open_object("cab")
    assert not outcome.ok and "would hit the agent" in outcome.reason
    assert w.openness("cab") == 0.0


def test_open_fails_when_the_door_would_hit_a_movable_object(make_world, specs):
    w = make_world(furniture=[CAB], objects=[specs.obj("crate", "crate", 0.6, -0.1)], agent=IN_FRONT)
    outcome = w.open_object("cab")
    assert not outcome.ok and "would hit crate" in outcome.reason
    assert w.openness("cab") == 0.0


@pytest.mark.parametrize("agent,why", [(BEHIND, "occluded"), (FAR, "visibility range"),
                                       (AgentPose(1.0, 0.35, 0.0), "field of view")])
def test_open_fails_unless_the_handle_is_visible(make_world, agent, why):
    w = make_world(furniture=[CAB], agent=agent)
    outcome = w.open_object("cab")
    assert not outcome.ok and why in outcome.reason
    assert w.openness("cab") == 0.0


def test_opening_an_open_door_and_closing_a_closed_one_fail(make_world):
    w = make_world(furniture=[CAB], agent=IN_FRONT)
    assert "already closed" in w.close_object("cab").reason
    assert w.open_object("cab").ok
    assert "already open" in w.open_object("cab").reason


def test_close_shuts_the_door_from_where_the_open_handle_is_visible(make_world):
    w = make_world(furniture=[CAB], agent=IN_FRONT)
    assert w.open_object("cab").ok
    # the open door's handle is at about (0.75, -0.265): face it from beyond the swing
    w.set_agent(AgentPose(1.6, -0.3, math.pi))
    assert w.close_object("cab").ok
    assert w.openness("cab") == 0.0 and w.perceive().object("cab").openness == 0.0


def test_objects_inside_a_closed_opaque_cabinet_are_not_perceived(make_world, specs):
    w = make_world(furniture=[CAB], objects=[_inside(specs), specs.obj("out", "cube", 1.5, 1.5)],
                   agent=IN_FRONT)
    names = {o.name for o in w.perceive().objects}
    assert "thing" not in names and "out" in names
    assert w.open_object("cab").ok
    assert "thing" in {o.name for o in w.perceive().objects}


def test_a_glass_cabinet_shows_its_contents_but_they_cannot_be_picked_through_the_door(make_world, specs):
    w = make_world(furniture=[GLASS], objects=[_inside(specs)], agent=AgentPose(0.9, 0.0, math.pi))
    assert "thing" in {o.name for o in w.perceive().objects}
    outcome = w.pickup("thing")
    assert not outcome.ok and "occluded" in outcome.reason
    w.set_agent(IN_FRONT)
    assert w.open_object("cab").ok
    w.set_agent(AgentPose(0.9, 0.0, math.pi))
    assert w.pickup("thing").ok


def test_the_cabinet_blocks_the_agent_like_furniture(make_world):
    w = make_world(furniture=[CAB], agent=IN_FRONT)
    assert "cab" in w.agent_collisions(AgentPose(0.3, 0.0, 0.0))
    assert w.open_object("cab").ok
    assert "cab" in w.agent_collisions(AgentPose(0.5, -0.25, 0.0))  # the open door
