"""Grids of one room share their obstacles' distance blocks, with the same result as built alone."""

from __future__ import annotations

import numpy as np

from afford.geometry import motion
from afford.geometry.motion import OccupancyGrid
from afford.geometry.poses import AgentPose
from tests.geometry.helpers import box


def _room():
    return [box("sofa", 0.0, 0.0, 0.9, 0.4), box("table", 1.5, -1.0, 0.4, 0.4, yaw=0.5),
            box("crate", -1.2, 1.1, 0.2, 0.3)]  # fmt: skip


def test_a_grid_built_from_cached_distance_blocks_equals_one_built_from_scratch():
    room = _room()
    motion._DISTANCES.clear()
    cold = OccupancyGrid(room, 6.0, 0.2, margin=0.08)
    warm = OccupancyGrid(room[:2], 6.0, 0.2, margin=0.08)  # shares two blocks with `cold`
    again = OccupancyGrid(room, 6.0, 0.2, margin=0.08)
    motion._DISTANCES.clear()
    fresh = OccupancyGrid(room[:2], 6.0, 0.2, margin=0.08)
    assert np.array_equal(again.clearance, cold.clearance)
    assert np.array_equal(warm.clearance, fresh.clearance)
    start, goal = AgentPose(-2.0, -2.0, 0.0), AgentPose(2.2, 1.8, 1.0)
    assert warm.plan(start, goal) == fresh.plan(start, goal)


def test_an_obstacle_moved_elsewhere_is_not_served_from_the_cache():
    room = _room()
    here = OccupancyGrid(room, 6.0, 0.2, margin=0.08)
    moved = [*room[:2], box("crate", 1.0, 2.0, 0.2, 0.3)]
    there = OccupancyGrid(moved, 6.0, 0.2, margin=0.08)
    cell = here.cell_of(np.array([-1.2, 1.1]))
    assert here.clearance[cell[0], cell[1]] == 0.0
    assert there.clearance[cell[0], cell[1]] > 0.2
