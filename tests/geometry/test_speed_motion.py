"""The grid's speed shortcuts keep its answers: components from the free mask, graph built lazily."""

import numpy as np
from scipy.sparse.csgraph import connected_components

from afford.geometry.motion import OccupancyGrid
from afford.geometry.poses import AgentPose

from .helpers import box

ROOM, RADIUS = 6.0, 0.2


def _cluttered(rng, count=25):
    return [box(f"o{i}", *rng.uniform(-2.5, 2.5, 2), *rng.uniform(0.05, 0.6, 2), yaw=rng.uniform(-3, 3))
            for i in range(count)]  # fmt: skip


def test_grid_components_partition_cells_as_its_graph_does():
    rng = np.random.default_rng(5)
    for _ in range(6):
        grid = OccupancyGrid(_cluttered(rng), ROOM, RADIUS)
        _, by_graph = connected_components(grid.graph, directed=False)
        free = grid.free.ravel()
        assert np.array_equal(grid.labels < 0, ~free)
        cells = np.flatnonzero(free)
        # the same partition: a label of one numbering maps to exactly one of the other
        pairs = set(zip(grid.labels[cells].tolist(), by_graph[cells].tolist(), strict=True))
        assert len(pairs) == len({a for a, _ in pairs}) == len({b for _, b in pairs})
        assert len({a for a, _ in pairs}) > 1  # the clutter cuts the floor into several parts


def test_grid_builds_its_graph_only_for_a_path_query():
    rng = np.random.default_rng(6)
    grid = OccupancyGrid(_cluttered(rng, 10), ROOM, RADIUS)
    grid.cells_near((0.0, 0.0))
    assert not grid._graph_built
    grid.plan(AgentPose(-2.7, -2.7, 0.0), AgentPose(2.7, 2.7, 0.0))
    assert grid._graph_built
