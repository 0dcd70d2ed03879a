import numpy as np

from afford.config import load_catalogue
from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectSpec, SceneSpec
from afford.sim import World


def test_markers_are_drawn_but_neither_perceived_nor_obstacles():
    cat = load_catalogue()
    scene = SceneSpec((), (ObjectSpec("cube_0", "cube", Pose.from_xyz_yaw(1.0, 0.0, 0.05)),),
                      AgentPose(0.0, 0.0, 0.0))
    with World(scene, cat, rng=np.random.default_rng(0)) as world:
        before = world.frame()
        world.add_marker(Pose.from_xyz_yaw(0.5, 0.0, 0.5), (0.3, 0.3, 0.3), (0.1, 0.9, 0.1, 1.0))
        assert [o.name for o in world.perceive().objects] == ["cube_0"]
        assert world.move_agent([AgentPose(0.5, 0.0, 0.0)]).ok  # walks through the marker
        assert world.pickup("cube_0").ok  # seen through the marker
        assert not np.array_equal(before, world.frame())
