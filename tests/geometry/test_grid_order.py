"""A grid's answers do not depend on the order its obstacles come in, so the streams can share
one grid between obstacle lists of the same boxes (the perceived room, and a state with every
movable where it was perceived)."""

from __future__ import annotations

import numpy as np

from afford.geometry.motion import OccupancyGrid, obstacle_key
from afford.geometry.poses import AgentPose
from tests.geometry.test_speed_dijkstra import _grid


def test_a_grid_of_the_same_boxes_in_another_order_answers_the_same():
    rng = np.random.default_rng(3)
    compared = 0
    for room, m in ((5.0, 24), (6.0, 30)):
        base = _grid(rng, m, room, 0.05)
        shuffled = list(base.obstacles)
        rng.shuffle(shuffled)
        other = OccupancyGrid(shuffled, room, base.radius, base.resolution)
        assert obstacle_key(shuffled) == obstacle_key(base.obstacles) and shuffled != list(base.obstacles)
        assert np.array_equal(base.clearance, other.clearance) and np.array_equal(base.labels, other.labels)
        pts = rng.uniform(-0.5 * room, 0.5 * room, (300, 2))
        for p in pts:
            assert base.exact_clearance(p) == other.exact_clearance(p)
            assert base.exact_clearance(p, cap=0.3) == other.exact_clearance(p, cap=0.3)
        assert np.array_equal(base.hits(pts, 0.2), other.hits(pts, 0.2))
        for _ in range(40):
            (x1, y1), (x2, y2) = rng.uniform(-0.5 * room + 0.3, 0.5 * room - 0.3, (2, 2))
            start, goal = AgentPose(float(x1), float(y1), 0.0), AgentPose(float(x2), float(y2), 1.0)
            assert base.plan(start, goal) == other.plan(start, goal)
            compared += base.plan(start, goal) is not None
    assert compared >= 10
