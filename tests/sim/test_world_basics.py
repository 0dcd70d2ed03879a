from afford.geometry.poses import AgentPose


def test_perceive_lists_objects_and_furniture_without_grip(make_world, specs):
    world = make_world([specs.obj("plank", "plank", 1.0, 0.0)], [specs.furniture("sofa", "sofa", 0, 2)])
    obs = world.perceive()
    assert [o.name for o in obs.objects] == ["sofa", "plank"]
    plank = obs.object("plank")
    assert plank.movable and plank.pickupable
    assert plank.half_extents == (0.2, 0.04, 0.02)
    assert not obs.object("sofa").movable
    assert not hasattr(plank, "grip")
    assert obs.agent == AgentPose(0.0, 0.0, 0.0)
    assert obs.holding is None


def test_pickup_then_drop_in_front(make_world, specs):
    world = make_world([specs.obj("cube", "cube", 1.0, 0.0)], release_noise=0.0)
    assert world.pickup("cube").ok
    assert world.holding == "cube"
    assert world.drop(0.75).ok
    assert world.holding is None
    pose = world.object_pose("cube")
    assert abs(pose.x - 0.45) < 0.01 and abs(pose.y) < 0.01
