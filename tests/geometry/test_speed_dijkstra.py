"""A grid's shortest-path trees come from scipy's directed Dijkstra on its graph, which holds both
directions of every edge with one weight; they must be the trees of the undirected search the
planner used before, predecessor for predecessor (scipy's tie-breaking among equal-length paths
decides the waypoints, and so every planned move)."""

from __future__ import annotations

import math

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from afford.geometry.motion import OccupancyGrid
from afford.geometry.poses import Pose
from afford.scene import ObjectState


def _grid(rng: np.random.Generator, m: int, room: float, res: float) -> OccupancyGrid:
    boxes = []
    for i in range(m):
        xy = rng.uniform(-0.5 * room, 0.5 * room, 2)
        yaw = rng.uniform(-np.pi, np.pi)
        q = (0.0, 0.0, float(np.sin(yaw / 2)), float(np.cos(yaw / 2)))
        boxes.append(ObjectState(f"o{i}", "box", Pose((float(xy[0]), float(xy[1]), 0.3), q),
                                 tuple(float(v) for v in rng.uniform(0.05, 0.5, 3)), True, True))  # fmt: skip
    return OccupancyGrid(boxes, room, 0.2, res)


def _graph_from_edges(grid: OccupancyGrid, free: np.ndarray) -> csr_matrix:
    """The graph as OccupancyGrid built it before its row-by-row `_graph`: every edge listed once
    per direction, converted by scipy (the reference the new build must equal)."""
    n, res = grid.n, grid.resolution
    ids = np.arange(n * n).reshape(n, n)
    rows, cols, weights = [], [], []

    def add(a: np.ndarray, b: np.ndarray, mask: np.ndarray, weight: float) -> None:
        rows.append(a[mask])
        cols.append(b[mask])
        weights.append(np.full(int(mask.sum()), weight))

    add(ids[:-1, :], ids[1:, :], free[:-1, :] & free[1:, :], res)
    add(ids[:, :-1], ids[:, 1:], free[:, :-1] & free[:, 1:], res)
    side = free[:-1, :-1] & free[1:, 1:] & free[1:, :-1] & free[:-1, 1:]  # no corner cutting
    add(ids[:-1, :-1], ids[1:, 1:], side, res * math.sqrt(2.0))
    add(ids[1:, :-1], ids[:-1, 1:], side, res * math.sqrt(2.0))
    r, c, w = np.concatenate(rows), np.concatenate(cols), np.concatenate(weights)
    return csr_matrix(
        (np.concatenate([w, w]), (np.concatenate([r, c]), np.concatenate([c, r]))),
        shape=(n * n, n * n),
    )


def test_the_graph_holds_both_directions_of_each_edge_with_one_weight():
    grid = _grid(np.random.default_rng(1), 20, 5.0, 0.05)
    g = grid.graph
    assert g.nnz > 1000
    assert (g != g.T).nnz == 0


def test_trees_are_the_undirected_searchs_trees_predecessor_for_predecessor():
    rng = np.random.default_rng(0)
    compared = ties = 0
    for room, res, m in ((5.0, 0.05, 20), (6.0, 0.05, 30), (4.0, 0.025, 12)):
        grid = _grid(rng, m, room, res)
        free = np.flatnonzero(grid.labels >= 0)
        for source in rng.choice(free, 6, replace=False):
            got = grid._tree(int(source))
            dist, want = dijkstra(grid.graph, directed=False, indices=int(source), return_predecessors=True)
            assert np.array_equal(got, want)
            compared += 1
            # the grid has many equal-length paths: the trees must agree where ties were broken
            ties += int(np.isclose(dist[free][:, None], dist[free][None, :50]).sum() > 60)
    assert compared == 18 and ties > 0


def test_the_graph_built_row_by_row_has_the_arrays_of_the_one_built_from_its_edges():
    rng = np.random.default_rng(2)
    for room, res, m in ((5.0, 0.05, 20), (6.0, 0.05, 40), (4.0, 0.025, 12), (3.0, 0.05, 0)):
        grid = _grid(rng, m, room, res)
        for g in (grid, grid.finer()):
            got, want = g._graph(g.free), _graph_from_edges(g, g.free)
            assert got.shape == want.shape and got.nnz == want.nnz > 0
            for name in ("indptr", "indices", "data"):
                a, b = getattr(got, name), getattr(want, name)
                assert a.dtype == b.dtype and np.array_equal(a, b), name
    # a free mask with single free cells, pinches and diagonal-only contacts
    grid = _grid(rng, 0, 1.0, 0.05)
    free = rng.random((grid.n, grid.n)) < 0.6
    got, want = grid._graph(free), _graph_from_edges(grid, free)
    for name in ("indptr", "indices", "data"):
        assert np.array_equal(getattr(got, name), getattr(want, name)), name
