import numpy as np
import pytest

import afford.geometry  # noqa: F401  (import order: geometry before scene)
from afford.config import WorldConfig, load_catalogue
from afford.geometry.poses import AgentPose, Pose
from afford.scene import FurnitureSpec, ObjectSpec, SceneSpec
from afford.sim import World

ORIGIN = AgentPose(0.0, 0.0, 0.0)


class Specs:
    """Scene pieces resting on the floor, by catalogue type."""

    def __init__(self, catalogue):
        self.catalogue = catalogue

    def obj(self, name, type_, x, y, yaw=0.0, z=None):
        z = self.catalogue.objects[type_].size[2] / 2 if z is None else z
        return ObjectSpec(name, type_, Pose.from_xyz_yaw(x, y, z, yaw))

    def furniture(self, name, type_, x, y, yaw=0.0):
        z = self.catalogue.furniture[type_].size[2] / 2
        return FurnitureSpec(name, type_, Pose.from_xyz_yaw(x, y, z, yaw))


@pytest.fixture(scope="session")
def catalogue():
    return load_catalogue()


@pytest.fixture(scope="session")
def specs(catalogue):
    return Specs(catalogue)


@pytest.fixture
def make_world(catalogue):
    worlds = []

    def make(objects=(), furniture=(), agent=ORIGIN, seed=0, **config):
        scene = SceneSpec(tuple(furniture), tuple(objects), agent)
        world = World(scene, catalogue, WorldConfig(**config), rng=np.random.default_rng(seed))
        worlds.append(world)
        return world

    yield make
    for world in worlds:
        world.close()
