"""Motion of the agent's disc: an occupancy grid with exact clearances, shortest paths on it, and
shortcut smoothing, with the final path validated exactly against the obstacles.

The grid stores, for every cell centre, the exact distance to the nearest obstacle footprint or
wall (capped a little above the inflated radius). Since that distance is 1-Lipschitz, a point
anywhere in a cell is certainly free when the centre's clearance minus half the cell diagonal
exceeds the radius, and certainly in collision when the clearance plus half the diagonal is below
it; only points in between are tested exactly. The graph search is scipy's Dijkstra on the free
cells with 8-connectivity (no corner cutting).
"""

from __future__ import annotations

import functools
import logging
import math
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from afford.geometry.boxes import bounding_radius, footprint
from afford.geometry.collision import (
    _points_in_polygon,
    _segment_distances_sq,
    discs_hit_walls,
    interpolate_path,
)
from afford.geometry.poses import AgentPose
from afford.lru import LRUCache
from afford.scene import ObjectState

log = logging.getLogger(__name__)

_TREE_CACHE = 16  # shortest-path trees kept per grid
_BOUND_SLACK = 1e-9  # m: exact_clearance skips a footprint only if its lower bound is this far above
_CONNECT_CELLS = 8  # at most this many nearby free cells are tried to connect start or goal
_CONNECT_WINDOW = 0.6  # metres searched around start or goal for a free cell
_DISTANCE_CACHE = 1024
_DISTANCES: LRUCache = LRUCache(_DISTANCE_CACHE)  # footprint distance blocks shared by grids (see below)
# a cell's 8 neighbours (dx, dy), in increasing order of their flat ids (ix * n + iy)
_NEIGHBOURS = ((-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1))


@dataclass(frozen=True, eq=False)
class OccupancyGrid:
    """The room's floor as square cells, free where the agent's disc (radius + margin) fits.

    Built once per obstacle set; `plan` may then be called many times.
    """

    obstacles: Sequence[ObjectState]
    room_size: float
    radius: float
    resolution: float = 0.05
    margin: float = 0.02
    refine: bool = True  # retry a failed query once on a finer, tighter grid
    n: int = field(init=False, repr=False)
    clearance: np.ndarray = field(init=False, repr=False)  # (n, n) indexed [ix, iy]
    free: np.ndarray = field(init=False, repr=False)
    _graph_built: list = field(init=False, repr=False)  # [graph] once a path query needed it
    labels: np.ndarray = field(init=False, repr=False)  # connected component per cell
    _trees: OrderedDict = field(init=False, repr=False)
    _finer: list = field(init=False, repr=False)  # the refined grid, built on first need
    _polys: tuple = field(init=False, repr=False)  # obstacle footprints
    _centers: np.ndarray = field(init=False, repr=False)  # their boxes' centres (m, 2)
    _reach: np.ndarray = field(init=False, repr=False)  # radii of circles bounding the footprints
    _groups: list = field(init=False, repr=False)  # [footprints by vertex count] once needed

    def __post_init__(self) -> None:
        object.__setattr__(self, "obstacles", tuple(self.obstacles))
        polys = tuple(footprint(o.pose, o.half_extents) for o in self.obstacles)
        object.__setattr__(self, "_polys", polys)
        centers = np.array([o.pose.position[:2] for o in self.obstacles], dtype=float)
        object.__setattr__(self, "_centers", centers.reshape(-1, 2))
        object.__setattr__(
            self, "_reach", np.array([bounding_radius(o.half_extents) for o in self.obstacles])
        )
        n = int(math.ceil(self.room_size / self.resolution - 1e-9))
        object.__setattr__(self, "n", n)
        clearance = self._clearance_field(n)
        free = clearance >= self.radius + self.margin
        object.__setattr__(self, "clearance", clearance)
        object.__setattr__(self, "free", free)
        # the components from the free mask (the same partition as the graph's: see
        # free_components); the graph itself is built on the first path query, since many grids
        # only answer which component a point is in (measured: a third of a grid's cost)
        object.__setattr__(self, "labels", free_components(free))
        object.__setattr__(self, "_graph_built", [])
        object.__setattr__(self, "_trees", OrderedDict())
        object.__setattr__(self, "_finer", [])
        object.__setattr__(self, "_groups", [])

    # -- construction ---------------------------------------------------------------------------

    @property
    def origin(self) -> float:
        return -0.5 * self.room_size

    @property
    def half_diagonal(self) -> float:
        return self.resolution * math.sqrt(0.5)

    def cell_centers(self, ix: np.ndarray, iy: np.ndarray) -> np.ndarray:
        res = self.resolution
        return np.stack([self.origin + (ix + 0.5) * res, self.origin + (iy + 0.5) * res], axis=-1)

    def _clearance_field(self, n: int) -> np.ndarray:
        res, half = self.resolution, 0.5 * self.room_size
        cap = self.radius + self.margin + 2.0 * self.resolution
        coords = self.origin + (np.arange(n) + 0.5) * res
        wall_x = half - np.abs(coords)
        clearance = np.minimum(wall_x[:, None], wall_x[None, :])
        np.minimum(clearance, cap, out=clearance)
        self._prefetch_distances(n, cap)
        for poly in self._polys:
            found = self._footprint_distances(poly, n, cap)
            if found is None:
                continue
            lo, hi, dist = found
            block = clearance[lo[0] : hi[0], lo[1] : hi[1]]
            np.minimum(block, dist, out=block)
        return clearance

    def _distance_key(self, poly: np.ndarray, n: int, cap: float) -> tuple:
        return (poly.tobytes(), n, self.resolution, self.origin, cap)

    def _prefetch_distances(self, n: int, cap: float) -> None:
        """The distance blocks of the footprints not in the cache, computed together (one
        batch per vertex count) and cached: the same blocks `_footprint_distances` computes
        one at a time, element for element (tests/geometry/test_distance_blocks.py). A room's
        first grid (Task 3: 24 footprints) took 6.3 ms, 4.0 ms with this (measured, median of
        30); the rest is the arithmetic on its windows' cells."""
        missing: dict[bytes, np.ndarray] = {}
        for poly in self._polys:
            key = self._distance_key(poly, n, cap)
            if key not in _DISTANCES and key[0] not in missing:
                missing[key[0]] = poly
        by_k: dict[int, list[np.ndarray]] = {}
        for poly in missing.values():
            by_k.setdefault(len(poly), []).append(poly)
        for polys in by_k.values():
            for poly, block in zip(polys, _distance_blocks(np.stack(polys), n, self.resolution,
                                                           self.origin, cap), strict=True):  # fmt: skip
                _DISTANCES.get(self._distance_key(poly, n, cap), lambda b=block: b)

    def _footprint_distances(self, poly: np.ndarray, n: int, cap: float):
        """(lo, hi, distances): the exact distance from each cell centre in the window [lo, hi)
        around a footprint to it (0 inside). Grids of one room share most obstacles (the streams
        build one per set of moved objects), so these blocks are kept in a small LRU cache keyed
        by the footprint and the grid's geometry; the cached block is the one computed here."""
        res = self.resolution
        key = self._distance_key(poly, n, cap)

        def compute():
            lo = np.floor((poly.min(axis=0) - cap - self.origin) / res).astype(int)
            hi = np.ceil((poly.max(axis=0) + cap - self.origin) / res).astype(int)
            lo, hi = np.clip(lo, 0, n), np.clip(hi, 0, n)
            if np.any(hi <= lo):
                return None  # the footprint's window misses the grid (kept too: it is an answer)
            ix, iy = np.meshgrid(np.arange(lo[0], hi[0]), np.arange(lo[1], hi[1]), indexing="ij")
            pts = self.cell_centers(ix.ravel(), iy.ravel())
            dist = np.sqrt(_segment_distances_sq(pts, poly).min(axis=1))
            dist[_points_in_polygon(pts, poly)] = 0.0
            dist = dist.reshape(hi[0] - lo[0], hi[1] - lo[1])
            dist.flags.writeable = False
            return (lo, hi, dist)

        return _DISTANCES.get(key, compute)

    @property
    def graph(self) -> csr_matrix:
        """The free cells' 8-connected graph (no corner cutting), edge weights their distances;
        symmetric (each edge in both directions, one weight), which `_tree` relies on."""
        if not self._graph_built:
            self._graph_built.append(self._graph(self.free))
        return self._graph_built[0]

    def _graph(self, free: np.ndarray) -> csr_matrix:
        """The graph in canonical CSR form, built row by row: each cell's 8 neighbours in
        increasing id order (the order scipy's COO-to-CSR conversion sorts them into), an edge
        where both cells are free, a diagonal one where the 2x2 square it crosses is free.
        The same arrays as the edge-list build it replaced (tests/geometry/test_speed_dijkstra.py).
        The 8 neighbour masks are contiguous planes, read cell by cell through one transposed
        copy (writing them interleaved, and summing the rows of the interleaved array, were
        most of the cost: measured 1.8 -> 0.4 ms a graph, 120 x 120 cells, 24 boxes)."""
        n, res = self.n, self.resolution
        pad = np.zeros((n + 2, n + 2), dtype=bool)
        pad[1:-1, 1:-1] = free

        def at(dx: int, dy: int) -> np.ndarray:
            return pad[1 + dx : n + 1 + dx, 1 + dy : n + 1 + dy]

        planes = np.empty((len(_NEIGHBOURS), n, n), dtype=bool)
        for plane, (dx, dy) in zip(planes, _NEIGHBOURS, strict=True):
            np.logical_and(free, at(dx, dy), out=plane)
            if dx and dy:  # no corner cutting
                plane &= at(dx, 0)
                plane &= at(0, dy)
        # flat positions cell * 8 + neighbour, in row-major (cell, then neighbour) order
        edges = np.flatnonzero(np.ascontiguousarray(planes.reshape(len(_NEIGHBOURS), n * n).T))
        cells, which = edges >> 3, edges & 7
        offsets = np.array([dx * n + dy for dx, dy in _NEIGHBOURS], dtype=np.int32)
        indices = cells.astype(np.int32) + offsets[which]
        diagonal = res * math.sqrt(2.0)
        weights = np.array([diagonal if dx and dy else res for dx, dy in _NEIGHBOURS])
        indptr = np.zeros(n * n + 1, dtype=np.int32)
        np.cumsum(planes.view(np.uint8).sum(axis=0, dtype=np.int32).ravel(), out=indptr[1:])
        return csr_matrix((weights[which], indices, indptr), shape=(n * n, n * n))

    # -- queries --------------------------------------------------------------------------------

    def cell_of(self, xy: np.ndarray) -> np.ndarray:
        """Integer cell indices (.., 2) of points (.., 2), clipped to the grid."""
        idx = np.floor((np.asarray(xy, dtype=float) - self.origin) / self.resolution).astype(int)
        return np.minimum(np.maximum(idx, 0, out=idx), self.n - 1, out=idx)  # np.clip, cheaper

    def exact_clearance(self, xy: np.ndarray, cap: float = math.inf) -> float:
        """Distance from a point to the nearest obstacle footprint or wall (0 inside one), or
        `cap` if that is smaller."""
        p = np.asarray(xy, dtype=float).reshape(1, 2)
        best = min(cap, 0.5 * self.room_size - float(np.abs(p).max()))
        if best <= 0.0:
            return 0.0
        lower = np.hypot(*(self._centers - p).T) - self._reach  # bounds each footprint's distance
        # every footprint whose bound is not clearly above the best so far is measured (the
        # slack is far above rounding), so the result is the minimum over all footprints,
        # whatever order the obstacles come in (StreamContext shares grids of the same boxes)
        candidates = np.flatnonzero(lower < best + _BOUND_SLACK)
        if not len(candidates):
            return best
        # all candidates at once: 0 if p is inside one, else the least of their distances (the
        # order-free answer of measuring them one by one, element for element the same numbers)
        dist_sq, inside = self._polygon_tests(np.broadcast_to(p, (len(candidates), 2)), candidates)
        if inside.any():
            return 0.0
        return min(best, math.sqrt(float(dist_sq.min())))

    def _polygon_groups(self) -> dict:
        """The footprints by vertex count: k -> (ids, polygons (m, k, 2)), and each footprint's
        group and place in it (built on first need)."""
        if not self._groups:
            by_k: dict[int, list[int]] = {}
            for i, poly in enumerate(self._polys):
                by_k.setdefault(len(poly), []).append(i)
            groups = {k: np.stack([self._polys[i] for i in ids]) for k, ids in by_k.items()}
            kind = np.array([len(p) for p in self._polys], dtype=int)
            place = np.zeros(len(self._polys), dtype=int)
            for ids in by_k.values():
                place[ids] = np.arange(len(ids))
            single = kind == 1
            self._groups.append((groups, kind, place, single if single.any() else None))
        return self._groups[0]

    def _polygon_tests(self, pts: np.ndarray, polys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """For pairs of a point (P, 2) and a footprint id (P,): the squared distance from the
        point to the footprint's boundary and whether it lies inside (False for footprints of
        fewer than 3 vertices), as `_segment_distances_sq(...).min()` and `_points_in_polygon`
        give them one footprint at a time (tests/geometry/test_speed_geo8.py)."""
        groups, kind, place, _ = self._polygon_groups()
        if len(groups) == 1:  # one vertex count (upright boxes): no selection
            ((k, stacked),) = groups.items()
            dist_sq, inside = _pair_tests(pts, stacked[place[polys]])
            return dist_sq, inside if k >= 3 else np.zeros(len(pts), dtype=bool)
        dist_sq = np.empty(len(pts))
        inside = np.zeros(len(pts), dtype=bool)
        for k, stacked in groups.items():
            sel = np.flatnonzero(kind[polys] == k)
            if not len(sel):
                continue
            d, ins = _pair_tests(pts[sel], stacked[place[polys[sel]]])
            dist_sq[sel] = d
            if k >= 3:
                inside[sel] = ins
        return dist_sq, inside

    def hits(self, pts: np.ndarray, radius: float) -> np.ndarray:
        """For each point (n, 2), whether a disc of `radius` there hits an obstacle or a wall."""
        hit = discs_hit_walls(pts, radius, self.room_size)
        if len(self._polys) == 0:
            return hit
        d_sq = ((pts[:, None, :] - self._centers[None, :, :]) ** 2).sum(axis=2)  # (n, m)
        near = (d_sq < (self._reach + radius) ** 2) & ~hit[:, None]
        at, polys = np.nonzero(near)
        if len(at):
            # every (point, nearby footprint) pair at once: `discs_hit_polygon`'s test per pair
            dist_sq, inside = self._polygon_tests(pts[at], polys)
            single = self._polygon_groups()[3]
            if single is not None and single[polys].any():  # discs_hit_polygon's point distance
                single = single[polys]
                diff = pts[at[single]] - np.stack([self._polys[i][0] for i in polys[single]])
                dist_sq[single] = np.einsum("ij,ij->i", diff, diff)
            hit[at[(dist_sq < radius * radius) | inside]] = True
        return hit

    def any_hit(self, pts: np.ndarray, radius: float) -> bool:
        """`hits(pts, radius).any()`, exactly, with the exact tests only where the clearance field
        leaves the answer open: a point whose cell centre's clearance less half the cell diagonal
        is at least `radius` (plus a slack far above rounding) is certainly free (clearance is
        1-Lipschitz, and a point beyond the walls falls in an edge cell, whose clearance is below
        that). Unlike `points_free`, no point is taken as certainly in collision."""
        cells = self.cell_of(pts)
        unsure = self.clearance[cells[:, 0], cells[:, 1]] - self.half_diagonal < radius + _BOUND_SLACK
        return bool(unsure.any()) and bool(self.hits(pts[unsure], radius).any())

    def points_free(self, pts: np.ndarray, radius: float) -> bool:
        """Whether discs of `radius` at all points (n, 2) are collision-free (exact)."""
        if not len(pts):
            return True
        cells = self.cell_of(pts)
        clear = self.clearance[cells[:, 0], cells[:, 1]]
        hd, least = self.half_diagonal, float(clear.min())
        # rounding is monotone, so the least clearance decides both "any" tests exactly
        if least + hd < radius:
            return False  # certainly in collision (clearance is 1-Lipschitz)
        if not least - hd < radius:
            return True  # no point in doubt
        unsure = clear - hd < radius
        return not self.hits(pts[unsure], radius).any()

    def segment_free(self, a: np.ndarray, b: np.ndarray, radius: float) -> bool:
        """Whether the disc moving straight from a to b is free at points <= resolution/2 apart."""
        return self.points_free(self._segment_points(a, b), radius)

    def _segment_points(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """The points segment_free tests from a to b: both ends, <= resolution/2 apart."""
        step = b - a
        length = float(np.hypot(step[0], step[1]))  # np.hypot (math.hypot rounds differently)
        count = max(int(math.ceil(length / (0.5 * self.resolution))), 1)
        return a + _fractions(count) * step

    def _tree(self, source: int) -> np.ndarray:
        tree = self._trees.get(source)
        if tree is None:
            # directed=True on the symmetric graph (both directions of every edge, one weight):
            # scipy's undirected Dijkstra scans a node's row of the graph, then the same row of
            # its transpose, where every relaxation is then a no-op (an equal distance is not
            # an improvement), so the heap operations, distances and predecessors are the same,
            # without building the transpose or scanning each edge twice (measured: 5.3 ->
            # 3.2 ms a tree; tests/geometry/test_speed_dijkstra.py)
            _, tree = dijkstra(self.graph, directed=True, indices=source, return_predecessors=True)
            self._trees[source] = tree
            if len(self._trees) > _TREE_CACHE:
                self._trees.popitem(last=False)
        else:
            self._trees.move_to_end(source)
        return tree

    def cell_path(self, source: int, target: int) -> list[int] | None:
        """Cell ids of a shortest path on the free cells, or None if they are not connected."""
        if self.labels[source] < 0 or self.labels[source] != self.labels[target]:
            return None
        reverse = target in self._trees and source not in self._trees
        root, leaf = (target, source) if reverse else (source, target)
        tree = self._tree(root)
        path = [leaf]
        while path[-1] != root:
            prev = int(tree[path[-1]])
            if prev < 0:
                return None
            path.append(prev)
        if not reverse:
            path.reverse()
        return path

    def _window(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """The free cells within _CONNECT_WINDOW of xy's cell, nearest first: their centres,
        flat ids and component labels (None if there is none)."""
        window = int(math.ceil(_CONNECT_WINDOW / self.resolution))
        c = self.cell_of(xy)
        lo, hi = np.maximum(c - window, 0), np.minimum(c + window + 1, self.n)
        ix, iy = np.nonzero(self.free[lo[0] : hi[0], lo[1] : hi[1]])
        if len(ix) == 0:
            return None
        ix, iy = ix + lo[0], iy + lo[1]
        centers = self.cell_centers(ix, iy)
        order = np.argsort(np.einsum("ij,ij->i", centers - xy, centers - xy), kind="stable")
        cells = ix[order] * self.n + iy[order]
        return centers[order], cells, self.labels[cells]

    def _connections(self, xy: np.ndarray, radius: float) -> list[int]:
        """Free cells near xy reachable from it in a straight line, nearest first."""
        window = self._window(xy)
        if window is None:
            return []
        centers, cells, labels = window
        components, first = np.unique(labels, return_index=True)
        if len(components) > _CONNECT_CELLS:
            return _connections_in_order(self, xy, radius, centers, cells, labels)
        # one (the nearest) connection per component: each component's cells in order until
        # one is reached in a straight line, the components' connections then in order of
        # distance; `segment_free` is pure, so these are the calls and the answer of
        # `_connections_in_order` (the cell-by-cell loop, kept for more components than
        # _CONNECT_CELLS), without a Python step per cell of the window
        found: list[tuple[int, int]] = []
        for component, at in zip(components.tolist(), first.tolist(), strict=True):
            same = np.flatnonzero(labels[at:] == component) + at
            for k in same.tolist():
                if self.segment_free(xy, centers[k], radius):
                    found.append((k, int(cells[k])))
                    break
        return [cell for _, cell in sorted(found)]

    def components_near(self, xy) -> set[int]:
        """The free-space components (labels) the disc at xy reaches in a straight line."""
        return {int(self.labels[c]) for c in self.cells_near(xy)}

    def cells_near(self, xy) -> list[int]:
        """Free cells (flat ids) the disc at xy reaches in a straight line, one per component."""
        return self._connections(np.asarray(xy, dtype=float), self.radius)

    def free_with(self, obstacle: ObjectState) -> np.ndarray:
        """The free cells (n, n) once `obstacle` is added too, without building a new grid."""
        free = self.free.copy()
        poly = footprint(obstacle.pose, obstacle.half_extents)
        found = self._footprint_distances(
            poly, self.n, self.radius + self.margin + 2.0 * self.resolution
        )
        if found is not None:
            lo, hi, dist = found
            free[lo[0] : hi[0], lo[1] : hi[1]] &= dist >= self.radius + self.margin
        return free

    def plan(self, start: AgentPose, goal: AgentPose) -> list[AgentPose] | None:
        """A collision-free path from start to goal, or None when start or goal is in collision or
        no path exists. The first waypoint is `start`, the last is at the goal with `goal.yaw`,
        and the ones in between face along the direction of travel. The path is validated with
        the exact disc test at points <= 5 cm apart.

        Away from start and goal the path keeps radius + margin / 2 from everything when it can.
        If this grid finds no path and `refine` is set, the query is retried once on a grid of
        half the resolution and a quarter of the margin (built on first need, then kept), so
        passages only a little wider than the agent are found too: with the defaults, any
        passage wider than 2 * radius + 3.5 cm (2 * (radius + margin / 4) + resolution / 2).
        """
        s, g = np.array([start.x, start.y]), np.array([goal.x, goal.y])
        if self.hits(np.stack([s, g]), self.radius).any():
            return None
        path = self._plan_free(start, goal, s, g)
        if path is None and self.refine:
            path = self.finer()._plan_free(start, goal, s, g)
        return path

    def finer(self) -> OccupancyGrid:
        """The grid of half the resolution and a quarter of the margin used to retry queries."""
        if not self._finer:
            self._finer.append(
                OccupancyGrid(
                    self.obstacles,
                    self.room_size,
                    self.radius,
                    0.5 * self.resolution,
                    0.25 * self.margin,
                    refine=False,
                )
            )
        return self._finer[0]

    def _plan_free(
        self, start: AgentPose, goal: AgentPose, s: np.ndarray, g: np.ndarray
    ) -> list[AgentPose] | None:
        inner = self.radius + 0.5 * self.margin
        # Segments touching start or goal may come as close to obstacles as those do.
        r_start = min(inner, self.exact_clearance(s, cap=inner + 1.0) - 1e-6)
        r_goal = min(inner, self.exact_clearance(g, cap=inner + 1.0) - 1e-6)
        if self.segment_free(s, g, min(r_start, r_goal)):
            return self._finish([s, g], start, goal)
        waypoints = self._grid_waypoints(s, g, r_start, r_goal)
        if waypoints is None:
            return None
        points = self._shortcut(waypoints, inner, r_start, r_goal)
        return self._finish(points, start, goal)

    def _grid_waypoints(
        self, s: np.ndarray, g: np.ndarray, r_start: float, r_goal: float
    ) -> list[np.ndarray] | None:
        starts = self._connections(s, r_start)
        if not starts:
            return None
        goal_cells = self._connections(g, r_goal)
        by_label = {int(self.labels[c]): c for c in reversed(goal_cells)}  # nearest wins
        for sc in starts:
            gc = by_label.get(int(self.labels[sc]))
            if gc is None:
                continue
            cells = self.cell_path(sc, gc)
            if cells is None:
                continue
            ids = np.array(cells)
            centers = self.cell_centers(ids // self.n, ids % self.n)
            return [s, *_corners_of(centers), g]
        return None

    def _shortcut(
        self, points: list[np.ndarray], inner: float, r_start: float, r_goal: float
    ) -> list[np.ndarray]:
        """From each kept waypoint, straight on to the farthest later one the disc reaches freely
        (radius `inner`, less near start and goal). The segments from one waypoint are tested
        together (`segments_free`): the first free one from the far end is the one the
        one-at-a-time loop stopped at (most tests fail: 28 of 34 a Task 3 solve)."""
        last = len(points) - 1
        out, i = [points[0]], 0
        while i < last:
            later = list(range(last, i + 1, -1))  # farthest first, as the loop tried them
            radii = [min(inner, r_start) if i == 0 else inner for _ in later]
            if later:
                radii[0] = min(radii[0], r_goal)  # the segment to the goal
            free = self.segments_free(points[i], [points[j] for j in later], radii)
            j = next((j for j, ok in zip(later, free, strict=True) if ok), i + 1)
            out.append(points[j])
            i = j
        return out

    def segments_free(self, a: np.ndarray, ends: list[np.ndarray], radii: list[float]) -> list[bool]:
        """`segment_free(a, end, radius)` for each end and radius, in one pass over all their
        points: the same points, the same clearance tests per segment and `hits` (a per-point
        answer) on the same points in doubt, at one radius at a time."""
        if not ends:
            return []
        segments = [self._segment_points(a, b) for b in ends]
        sizes = np.array([len(p) for p in segments])
        starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
        pts = np.concatenate(segments)
        cells = self.cell_of(pts)
        clear = self.clearance[cells[:, 0], cells[:, 1]]
        hd, radius = self.half_diagonal, np.array(radii, dtype=float)
        least = np.minimum.reduceat(clear, starts)
        blocked = least + hd < radius  # certainly in collision (points_free's first test)
        doubt = ~blocked & (least - hd < radius)
        if doubt.any():
            owner = np.repeat(np.arange(len(segments)), sizes)
            at_radius = np.repeat(radius, sizes)
            unsure = (clear - hd < at_radius) & np.repeat(doubt, sizes)
            for r in np.unique(radius[doubt]).tolist():
                sel = np.flatnonzero(unsure & (at_radius == r))
                if len(sel):
                    blocked[owner[sel[self.hits(pts[sel], r)]]] = True
        return (~blocked).tolist()

    def _finish(
        self, points: list[np.ndarray], start: AgentPose, goal: AgentPose
    ) -> list[AgentPose] | None:
        path = [start]
        for prev, cur in zip(points[:-2], points[1:-1], strict=True):
            yaw = math.atan2(cur[1] - prev[1], cur[0] - prev[0])
            path.append(AgentPose(float(cur[0]), float(cur[1]), yaw))
        path.append(AgentPose(goal.x, goal.y, goal.yaw))
        if self.any_hit(interpolate_path(path, 0.05), self.radius):
            log.debug("planned path failed exact validation: %s", path)
            return None
        return path


_CHUNK_GROWTH = 1.5  # _distance_blocks: a chunk's windows differ in cell count by at most this factor


def _distance_blocks(polys: np.ndarray, n: int, res: float, origin: float, cap: float) -> list:
    """`OccupancyGrid._footprint_distances`' blocks (lo, hi, distances) or None for footprints
    (m, k, 2) of one vertex count at once: the same operations on the same numbers per element
    (`_segment_distances_sq`, `_points_in_polygon`; tests/geometry/test_distance_blocks.py).

    The windows go in chunks of similar size, each padded to its largest window as one
    (footprints, x cells, y cells) array. A cell centre's x depends only on its row and y only
    on its column, so `ap` is an (m, x, 1) and an (m, 1, y) array, and the crossing abscissae of
    the inside test depend only on y: broadcasting does the rest, with no gathered (cells, k, 2)
    arrays (measured: 5.3 -> 2.0 ms for a Task 3 room's 24 footprints, 10,201 cells)."""
    lo = np.clip(np.floor((polys.min(axis=1) - cap - origin) / res).astype(int), 0, n)
    hi = np.clip(np.ceil((polys.max(axis=1) + cap - origin) / res).astype(int), 0, n)
    size = hi - lo
    blocks: list = [None] * len(polys)
    used = sorted((i for i in range(len(polys)) if not np.any(hi[i] <= lo[i])),
                  key=lambda i: int(size[i, 0] * size[i, 1]))  # fmt: skip
    chunks: list[list[int]] = []
    for i in used:
        if not chunks or size[i].prod() > _CHUNK_GROWTH * size[chunks[-1][0]].prod():
            chunks.append([])
        chunks[-1].append(i)
    b_all = np.concatenate([polys[:, 1:], polys[:, :1]], axis=1)
    ab_all = b_all - polys
    len_sq_all = np.maximum(np.einsum("mij,mij->mi", ab_all, ab_all), 1e-300)
    for chunk in chunks:
        c = np.array(chunk)
        x = origin + ((lo[c, 0, None] + np.arange(size[c, 0].max())) + 0.5) * res  # cell_centers
        y = origin + ((lo[c, 1, None] + np.arange(size[c, 1].max())) + 0.5) * res
        x, y = x[:, :, None], y[:, None, :]
        dist_sq = crossings = None
        for k in range(polys.shape[1]):
            ax, ay = polys[c, k, 0, None, None], polys[c, k, 1, None, None]
            bx, by = b_all[c, k, 0, None, None], b_all[c, k, 1, None, None]
            abx, aby = ab_all[c, k, 0, None, None], ab_all[c, k, 1, None, None]
            apx, apy = x - ax, y - ay
            t = apx * abx + apy * aby
            t /= len_sq_all[c, k, None, None]
            np.clip(t, 0.0, 1.0, out=t)
            dx, dy = apx - t * abx, apy - t * aby
            dx *= dx
            dy *= dy
            dx += dy
            dist_sq = dx if dist_sq is None else np.minimum(dist_sq, dx, out=dist_sq)
            with np.errstate(divide="ignore", invalid="ignore"):
                x_cross = ax + (y - ay) * (bx - ax) / (by - ay)
            crossed = ((ay > y) != (by > y)) & (x < x_cross)
            crossings = crossed.astype(np.int8) if crossings is None else crossings + crossed
        dist = np.sqrt(dist_sq)
        dist[(crossings % 2) == 1] = 0.0
        for j, i in enumerate(chunk):
            block = dist[j, : size[i, 0], : size[i, 1]].copy()
            block.flags.writeable = False
            blocks[i] = (lo[i], hi[i], block)
    return blocks


def _pair_tests(pts: np.ndarray, polys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per pair of a point (P, 2) and a polygon (P, k, 2): the least squared distance to its
    edges and the even-odd inside test, with `_segment_distances_sq`'s and `_points_in_polygon`'s
    operations on the same numbers (as `_distance_blocks`)."""
    b = np.concatenate([polys[:, 1:], polys[:, :1]], axis=1)
    ab = b - polys
    len_sq = np.maximum(np.einsum("mij,mij->mi", ab, ab), 1e-300)
    x, y = pts[:, 0, None], pts[:, 1, None]
    ax, ay, bx, by = polys[:, :, 0], polys[:, :, 1], b[:, :, 0], b[:, :, 1]
    apx, apy = x - ax, y - ay
    abx, aby = ab[:, :, 0], ab[:, :, 1]
    t = np.clip((apx * abx + apy * aby) / len_sq, 0.0, 1.0)
    dx, dy = apx - t * abx, apy - t * aby
    dist_sq = (dx * dx + dy * dy).min(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = ax + (y - ay) * (bx - ax) / (by - ay)
    crossed = ((ay > y) != (by > y)) & (x < x_cross)
    return dist_sq, (np.count_nonzero(crossed, axis=1) % 2) == 1


def _connections_in_order(grid: OccupancyGrid, xy: np.ndarray, radius: float, centers: np.ndarray,
                          cells: np.ndarray, labels: np.ndarray) -> list[int]:
    """`OccupancyGrid._connections`' answer cell by cell: the window's free cells nearest first
    (`centers`, `cells`, `labels` in that order), the first reached in a straight line of each
    component, at most _CONNECT_CELLS of them."""
    found: list[int] = []
    seen_labels: set[int] = set()
    for k, (cell, label) in enumerate(zip(cells.tolist(), labels.tolist(), strict=True)):
        if label in seen_labels:
            continue  # one (the nearest) connection per component is enough
        if grid.segment_free(xy, centers[k], radius):
            found.append(cell)
            seen_labels.add(label)
            if len(found) >= _CONNECT_CELLS:
                break
    return found


@functools.lru_cache(maxsize=256)
def _fractions(count: int) -> np.ndarray:
    """`np.linspace(0, 1, count + 1)` as a read-only column (segment_free asks for the same few
    counts thousands of times a solve)."""
    t = np.linspace(0.0, 1.0, count + 1)[:, None]
    t.flags.writeable = False
    return t


def _corners_of(centers: np.ndarray) -> list[np.ndarray]:
    """The cells' centres where the direction of travel changes (straight runs collapsed)."""
    if len(centers) <= 2:
        return list(centers)
    steps = np.round(np.diff(centers, axis=0), 9)
    turn = np.any(steps[1:] != steps[:-1], axis=1)
    keep = np.concatenate([[True], turn, [True]])
    return list(centers[keep])


_GRID_CACHE = 16
_GRIDS: LRUCache[OccupancyGrid] = LRUCache(_GRID_CACHE)


def obstacle_key(obstacles: Sequence[ObjectState]) -> tuple:
    """The obstacles' boxes, sorted: grids of equal keys are the same grid (see exact_clearance)."""
    return tuple(
        sorted(
            (
                tuple(float(v) for v in o.pose.position),
                tuple(float(v) for v in o.pose.orientation),
                tuple(float(v) for v in o.half_extents),
            )
            for o in obstacles
        )
    )


def occupancy_grid(
    obstacles: Sequence[ObjectState],
    *,
    room_size: float,
    radius: float,
    resolution: float = 0.05,
    margin: float = 0.02,
) -> OccupancyGrid:
    """The grid for this obstacle set, built once and kept in a small LRU cache (keyed by the
    obstacles' boxes, not their names, and by the other arguments)."""
    key = (
        obstacle_key(obstacles),
        float(room_size),
        float(radius),
        float(resolution),
        float(margin),
    )
    return _GRIDS.get(key, lambda: OccupancyGrid(obstacles, room_size, radius, resolution, margin))


def plan_path(
    start: AgentPose,
    goal: AgentPose,
    obstacles: Sequence[ObjectState],
    *,
    room_size: float,
    radius: float,
    resolution: float = 0.05,
    margin: float = 0.02,
) -> list[AgentPose] | None:
    """`OccupancyGrid.plan` on the (cached) grid of this obstacle set."""
    grid = occupancy_grid(
        obstacles, room_size=room_size, radius=radius, resolution=resolution, margin=margin
    )
    return grid.plan(start, goal)


def free_components(free: np.ndarray) -> np.ndarray:
    """Component labels (flattened; -1 where not free) of a free mask, as the grid's graph joins
    cells: 8-connected without corner cutting, which joins exactly what 4-connectivity joins (a
    diagonal step needs both side cells free)."""
    labels, _ = ndimage.label(free)
    return np.where(free, labels, -1).ravel()
