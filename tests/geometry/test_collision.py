import math

import numpy as np
import pytest

from afford.geometry.collision import (
    agent_collides,
    disc_hits_polygon,
    interpolate_path,
    object_collides,
    path_collides,
    path_collides_any,
)
from afford.geometry.poses import AgentPose, Pose

from .helpers import box

SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])


@pytest.mark.parametrize(
    ("center", "radius", "expected"),
    [
        ((0.5, 0.5), 0.01, True),  # centre inside
        ((1.1, 0.5), 0.2, True),  # near an edge
        ((1.3, 0.5), 0.2, False),  # beyond an edge
        ((1.5, 0.5), 0.5, False),  # exactly touching an edge
        ((1.1, 1.1), 0.15, True),  # near a corner: sqrt(0.02) = 0.141 < 0.15
        ((1.1, 1.1), 0.14, False),
        ((2.0, 0.5), 10.0, True),  # disc swallowing the polygon
    ],
)
def test_disc_hits_polygon_edge_cases(center, radius, expected):
    assert disc_hits_polygon(center, radius, SQUARE) is expected
    assert disc_hits_polygon(center, radius, SQUARE[::-1]) is expected  # orientation-free


def test_disc_hits_concave_polygon_only_where_it_is():
    ell = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], dtype=float)
    assert disc_hits_polygon((0.5, 1.5), 0.01, ell)
    assert not disc_hits_polygon((1.5, 1.5), 0.2, ell)  # in the notch
    assert disc_hits_polygon((1.5, 1.5), 0.6, ell)


def test_agent_collides_with_box_and_walls():
    table = box("table", 1.0, 0.0, 0.4, 0.3)
    assert agent_collides(AgentPose(1.0, 0.5), [table], radius=0.25)
    assert not agent_collides(AgentPose(1.0, 0.6), [table], radius=0.25)
    assert not agent_collides(AgentPose(2.7, 0.0), [table], radius=0.25, room_size=6.0)
    assert agent_collides(AgentPose(2.9, 0.0), [table], radius=0.25, room_size=6.0)
    assert not agent_collides(AgentPose(2.9, 0.0), [table], radius=0.25)  # no walls
    assert not agent_collides(AgentPose(0.0, 0.0), [], radius=0.2, room_size=6.0)


def test_agent_collides_with_toppled_tall_object_footprint():
    lying = box("tall", 0.0, 0.0, 0.05, 0.05, 0.3, z=0.05)
    s = math.sin(math.pi / 4)
    lying = lying.__class__(**{**lying.__dict__, "pose": Pose((0, 0, 0.05), (0, s, 0, s))})
    assert agent_collides(AgentPose(0.45, 0.0), [lying], radius=0.2)  # reaches x=0.3
    assert not agent_collides(AgentPose(0.0, 0.3), [lying], radius=0.2)


def test_interpolated_points_are_at_most_step_apart():
    path = [AgentPose(0, 0), AgentPose(1.0, 0), AgentPose(1.0, 0.33), AgentPose(1.0, 0.33)]
    pts = interpolate_path(path, 0.05)
    gaps = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    assert gaps.max() <= 0.05 + 1e-12
    np.testing.assert_allclose(pts[0], (0, 0))
    np.testing.assert_allclose(pts[-1], (1.0, 0.33))


def test_path_collides_sees_obstacle_between_waypoints():
    crate = box("crate", 1.0, 0.0, 0.1, 0.1)
    path = [AgentPose(0, 0), AgentPose(2.0, 0)]
    assert path_collides(path, crate, radius=0.2)
    assert not path_collides([AgentPose(0, 0.5), AgentPose(2.0, 0.5)], crate, radius=0.2)
    assert not path_collides([], crate, radius=0.2)
    assert path_collides([AgentPose(1.0, 0.25)], crate, radius=0.2)


def test_path_collides_agrees_with_dense_agent_collides_on_random_cases():
    rng = np.random.default_rng(7)
    radius, step = 0.2, 0.05
    disagreements = 0
    for _ in range(300):
        yaw = rng.uniform(-math.pi, math.pi)
        q = rng.normal(size=4) if rng.random() < 0.3 else None
        obstacle = box("o", *rng.uniform(-1, 1, 2), *rng.uniform(0.05, 0.5, 2), 0.3, yaw=yaw)
        if q is not None:
            pose = Pose(obstacle.pose.position, tuple(q / np.linalg.norm(q)))
            obstacle = obstacle.__class__(**{**obstacle.__dict__, "pose": pose})
        path = [AgentPose(*rng.uniform(-2, 2, 2)) for _ in range(int(rng.integers(1, 5)))]
        got = path_collides(path, obstacle, radius=radius, step=step)
        dense = interpolate_path(path, step)
        expected = any(agent_collides(AgentPose(x, y), [obstacle], radius=radius) for x, y in dense)
        disagreements += got != expected
        assert got == path_collides_any(path, [obstacle], radius=radius, step=step)
    assert disagreements == 0


def test_object_collides_in_3d_only():
    table = box("table", 0.0, 0.0, 0.5, 0.4, 0.35)
    on_top = Pose.from_xyz_yaw(0.1, 0.1, 0.7 + 0.05, 0.5)
    assert not object_collides(on_top, (0.05, 0.05, 0.05), [table])
    assert object_collides(Pose.from_xyz_yaw(0.1, 0.1, 0.74), (0.05, 0.05, 0.05), [table])
    assert object_collides(on_top, (0.05, 0.05, 0.05), [table], margin=0.01)
