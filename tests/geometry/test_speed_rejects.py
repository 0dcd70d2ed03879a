"""The plain-float bounding-circle rejects give the same answers as the numpy tests they skip."""

import math

import numpy as np

from afford.geometry import collision
from afford.geometry.boxes import bounding_radius
from afford.geometry.collision import agent_collides, discs_hit_obstacles, path_collides
from afford.geometry.poses import AgentPose
from tests.geometry.helpers import box

RADIUS = 0.2


def _obstacles(rng: np.random.Generator, k: int = 6):
    """Flat boxes (almost no height), so that their bounding circle passes through the
    footprint's corners: there the reject and the exact test meet."""
    return [box(f"b{i}", *rng.uniform(-1.0, 1.0, 2), *rng.uniform(0.02, 0.3, 2), hz=1e-9,
                yaw=float(rng.uniform(0, math.pi))) for i in range(k)]  # fmt: skip


def _on_the_circle(obstacle, rng: np.random.Generator, offset: float) -> AgentPose:
    """A point at the bounding circle's reach (+ offset) from the obstacle's centre, in the
    direction of one of the footprint's corners (where the disc touches the corner at offset 0)."""
    reach = bounding_radius(obstacle.half_extents) + RADIUS + offset
    hx, hy, _ = obstacle.half_extents
    angle = obstacle.pose.yaw + math.atan2(float(rng.choice([-hy, hy])), float(rng.choice([-hx, hx])))
    return AgentPose(obstacle.pose.x + reach * math.cos(angle), obstacle.pose.y + reach * math.sin(angle), 0.0)


def test_one_disc_agrees_with_the_vectorised_test_at_and_near_the_bounding_circle():
    rng = np.random.default_rng(0)
    hits = 0
    for _ in range(200):
        obstacles = _obstacles(rng)
        for offset in (-1e-3, -1e-12, 0.0, 1e-12, 1e-3, float(rng.uniform(-0.05, 0.05))):
            q = _on_the_circle(obstacles[int(rng.integers(len(obstacles)))], rng, offset)
            xy = np.array([[q.x, q.y]])
            both = discs_hit_obstacles(np.vstack([xy, xy]), obstacles, radius=RADIUS, room_size=4.0)
            assert agent_collides(q, obstacles, radius=RADIUS, room_size=4.0) == bool(both[0])
            hits += bool(both[0])
    assert 0 < hits < 1200  # both answers occur


def test_path_test_agrees_with_its_numpy_test_near_the_bounding_circle(monkeypatch):
    rng = np.random.default_rng(1)
    hits = 0
    for _ in range(300):
        (obstacle,) = _obstacles(rng, 1)
        offset = float(rng.choice([-1e-3, 0.0, 1e-12, 1e-3, rng.uniform(-0.05, 0.05)]))
        touch = _on_the_circle(obstacle, rng, offset)
        # a segment tangent to the circle at `touch`, and a random waypoint after it
        dx, dy = touch.y - obstacle.pose.y, obstacle.pose.x - touch.x
        a = AgentPose(touch.x - dx, touch.y - dy, 0.0)
        b = AgentPose(touch.x + dx, touch.y + dy, 0.0)
        c = AgentPose(*rng.uniform(-1.5, 1.5, 2), 0.0)
        for path in ([a, b], [a, b, c], [c, a]):
            got = path_collides(path, obstacle, radius=RADIUS)
            with monkeypatch.context() as m:  # the numpy test alone (the code before the reject)
                m.setattr(collision, "_path_misses_circle", lambda *args: False)
                assert got == path_collides(path, obstacle, radius=RADIUS)
            hits += got
    assert 0 < hits < 900
