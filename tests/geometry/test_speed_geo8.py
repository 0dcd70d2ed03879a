"""geo8's cheaper grid queries answer as the code they replaced, kept here as the reference:
`_connections` per component (the same cells, in the same order, from the same segment_free
calls as the cell-by-cell loop), `hits` and `exact_clearance` over all nearby footprints at once
(the answers of one footprint at a time), `any_hit` (`hits(...).any()` with the clearance field's
certainly-free points skipped) and `boxes_overlap`'s plain-float sphere reject (the same booleans
as the numpy test alone)."""

from __future__ import annotations

import math

import numpy as np

from afford.geometry import boxes, motion
from afford.geometry.boxes import boxes_overlap
from afford.geometry.collision import (
    _points_in_polygon,
    _segment_distances_sq,
    discs_hit_polygon,
    discs_hit_walls,
)
from afford.geometry.motion import OccupancyGrid
from afford.geometry.poses import Pose

from .helpers import box
from .test_distance_blocks import _boxes

ROOM, RADIUS = 6.0, 0.2


def _reference_connections(grid: OccupancyGrid, xy: np.ndarray, radius: float) -> list[int]:
    """OccupancyGrid._connections before geo8: one Python step per free cell of the window (the
    loop motion keeps for windows of more than _CONNECT_CELLS components)."""
    window = grid._window(xy)
    return [] if window is None else motion._connections_in_order(grid, xy, radius, *window)


class _Counting:
    """Records a grid's segment_free calls (their end points and radius)."""

    def __init__(self, grid: OccupancyGrid, monkeypatch) -> None:
        self.calls: list[tuple] = []
        original = OccupancyGrid.segment_free

        def counted(g, a, b, radius):
            self.calls.append((tuple(a), tuple(b), radius))
            return original(g, a, b, radius)

        monkeypatch.setattr(OccupancyGrid, "segment_free", counted)


def _clutter(rng: np.random.Generator, count: int, size: tuple[float, float]) -> list:
    return [box(f"o{i}", *rng.uniform(-2.8, 2.8, 2), *rng.uniform(*size, 2), yaw=rng.uniform(-3, 3))
            for i in range(count)]  # fmt: skip


def test_connections_per_component_are_the_cell_by_cell_connections_and_calls(monkeypatch):
    rng = np.random.default_rng(8)
    compared = several = fallback = 0
    # at most 2 (or 1) connections: the cell-by-cell loop then answers for most windows
    cases = ((8, 25, (0.05, 0.6)), (8, 60, (0.02, 0.12)), (2, 120, (0.02, 0.08)), (1, 60, (0.05, 0.3)))
    for most, count, size in cases:
        for _ in range(2):
            grid = OccupancyGrid(_clutter(rng, count, size), ROOM, RADIUS)
            monkeypatch.setattr(motion, "_CONNECT_CELLS", most)
            counter = _Counting(grid, monkeypatch)
            for xy in rng.uniform(-3.0, 3.0, (40, 2)):
                for radius in (RADIUS, RADIUS - 0.05):
                    counter.calls.clear()
                    want = _reference_connections(grid, xy, radius)
                    want_calls = list(counter.calls)
                    counter.calls.clear()
                    got = grid._connections(xy, radius)
                    assert got == want
                    assert sorted(counter.calls) == sorted(want_calls)  # the same tests, any order
                    compared += 1
                    several += len(want) > 1
                    fallback += len(want) == motion._CONNECT_CELLS
            monkeypatch.undo()
    assert compared == 640 and several > 20 and fallback > 20


def test_the_plain_float_sphere_reject_keeps_every_overlap_answer(monkeypatch):
    rng = np.random.default_rng(9)
    pairs = []
    for _ in range(3000):
        def pose():
            axis = rng.normal(size=3)
            axis /= np.linalg.norm(axis)
            angle = rng.uniform(-np.pi, np.pi)
            q = tuple(float(v) for v in (*(axis * np.sin(angle / 2)), np.cos(angle / 2)))
            return Pose(tuple(float(v) for v in rng.uniform(-1.0, 1.0, 3)), q)

        ha, hb = tuple(rng.uniform(0.01, 0.5, 3)), tuple(rng.uniform(0.01, 0.5, 3))
        pairs.append((pose(), ha, pose(), hb, float(rng.choice([0.0, -0.005, 0.02]))))
    # pairs just beyond their bounding spheres' reach, where the two computations could differ
    for _ in range(500):
        ha, hb = tuple(rng.uniform(0.01, 0.5, 3)), tuple(rng.uniform(0.01, 0.5, 3))
        reach = math.sqrt(sum(h * h for h in ha)) + math.sqrt(sum(h * h for h in hb))
        d = rng.normal(size=3)
        d *= reach * (1.0 + rng.choice([-1e-12, 0.0, 1e-12, 1e-8])) / np.linalg.norm(d)
        pairs.append((Pose((0.0, 0.0, 0.0)), ha, Pose(tuple(float(v) for v in d)), hb, 0.0))
    got = [boxes_overlap(*p[:4], margin=p[4]) for p in pairs]
    monkeypatch.setattr(boxes, "_spheres_apart", lambda *a: False)  # the numpy test alone
    want = [boxes_overlap(*p[:4], margin=p[4]) for p in pairs]
    assert got == want
    assert 100 < sum(got) < len(got) - 100


def _reference_exact_clearance(grid: OccupancyGrid, xy, cap: float) -> float:
    """OccupancyGrid.exact_clearance before geo8: the candidate footprints one at a time."""
    p = np.asarray(xy, dtype=float).reshape(1, 2)
    best = min(cap, 0.5 * grid.room_size - float(np.abs(p).max()))
    if best <= 0.0:
        return 0.0
    lower = np.hypot(*(grid._centers - p).T) - grid._reach
    for i in np.flatnonzero(lower < best + motion._BOUND_SLACK):
        poly = grid._polys[i]
        if _points_in_polygon(p, poly)[0]:
            return 0.0
        best = min(best, math.sqrt(float(_segment_distances_sq(p, poly).min())))
    return best


def _reference_hits(grid: OccupancyGrid, pts: np.ndarray, radius: float) -> np.ndarray:
    """OccupancyGrid.hits before geo8: one `discs_hit_polygon` call per nearby footprint."""
    hit = discs_hit_walls(pts, radius, grid.room_size)
    d_sq = ((pts[:, None, :] - grid._centers[None, :, :]) ** 2).sum(axis=2)
    near = d_sq < (grid._reach + radius) ** 2
    for i in np.flatnonzero(near.any(axis=0)):
        idx = np.flatnonzero(near[:, i] & ~hit)
        if len(idx):
            hit[idx] = discs_hit_polygon(pts[idx], radius, grid._polys[i])
    return hit


def test_batched_hits_and_clearances_are_the_one_footprint_at_a_time_answers():
    rng = np.random.default_rng(10)
    hit_points = inside = 0
    for room in (6.0, 4.0):
        grid = OccupancyGrid(_boxes(rng, 40, room), room, RADIUS)
        assert len({len(p) for p in grid._polys}) > 1  # tilted boxes: 5- and 6-gons too
        pts = rng.uniform(-0.5 * room - 0.3, 0.5 * room + 0.3, (3000, 2))
        # points on and just off footprint edges and corners, where rounding could tell
        corners = np.concatenate(grid._polys)
        pts = np.concatenate([pts, corners, corners + rng.normal(0, 1e-9, corners.shape),
                              corners + rng.normal(0, RADIUS, corners.shape)])  # fmt: skip
        for radius in (RADIUS, 0.05, 1e-12):
            want = _reference_hits(grid, pts, radius)
            assert np.array_equal(grid.hits(pts, radius), want)
            hit_points += int(want.sum())
            for chunk in np.array_split(pts, 200):
                assert grid.any_hit(chunk, radius) == bool(_reference_hits(grid, chunk, radius).any())
        for xy in pts[::7]:
            for cap in (math.inf, 0.3):
                got, want = grid.exact_clearance(xy, cap), _reference_exact_clearance(grid, xy, cap)
                assert got == want
                inside += got == 0.0
    assert hit_points > 1000 and inside > 50


def _reference_points_free(grid: OccupancyGrid, pts: np.ndarray, radius: float) -> bool:
    """OccupancyGrid.points_free before geo8: both clearance tests over every point."""
    cells = grid.cell_of(pts)
    clear = grid.clearance[cells[:, 0], cells[:, 1]]
    hd = grid.half_diagonal
    if np.any(clear + hd < radius):
        return False
    unsure = clear - hd < radius
    if not unsure.any():
        return True
    return not _reference_hits(grid, pts[unsure], radius).any()


def test_points_free_from_the_least_clearance_is_the_test_over_every_point():
    rng = np.random.default_rng(11)
    grid = OccupancyGrid(_boxes(rng, 30, 6.0), 6.0, RADIUS)
    answers = set()
    assert grid.points_free(np.empty((0, 2)), RADIUS) and _reference_points_free(grid, np.empty((0, 2)), RADIUS)
    for _ in range(3000):
        a, b = rng.uniform(-3.1, 3.1, 2), rng.uniform(-3.1, 3.1, 2)
        b = a + (b - a) * rng.choice([1.0, 0.1, 0.02])
        pts = a + np.linspace(0.0, 1.0, int(rng.integers(2, 60)))[:, None] * (b - a)
        radius = float(rng.choice([RADIUS, 0.1, grid.radius + 0.5 * grid.margin]))
        got = grid.points_free(pts, radius)
        assert got == _reference_points_free(grid, pts, radius)
        answers.add(got)
    assert answers == {True, False}


def _reference_shortcut(grid: OccupancyGrid, points, inner, r_start, r_goal):
    """OccupancyGrid._shortcut before geo8: one segment_free call at a time, farthest first."""
    last = len(points) - 1
    out, i = [points[0]], 0
    while i < last:
        j = last
        while j > i + 1:
            radius = inner
            if i == 0:
                radius = min(radius, r_start)
            if j == last:
                radius = min(radius, r_goal)
            if grid.segment_free(points[i], points[j], radius):
                break
            j -= 1
        out.append(points[j])
        i = j
    return out


def test_segments_tested_together_answer_and_shortcut_as_one_at_a_time():
    rng = np.random.default_rng(12)
    grid = OccupancyGrid(_boxes(rng, 30, 6.0), 6.0, RADIUS)
    inner = grid.radius + 0.5 * grid.margin
    kept = answers = 0
    for _ in range(400):
        a = rng.uniform(-3.0, 3.0, 2)
        ends = list(rng.uniform(-3.0, 3.0, (int(rng.integers(0, 8)), 2)))
        radii = [float(r) for r in rng.choice([inner, RADIUS, 0.15, 0.05], len(ends))]
        got = grid.segments_free(a, ends, radii)
        assert got == [grid.segment_free(a, b, r) for b, r in zip(ends, radii, strict=True)]
        answers += sum(got)
        points = [a, *ends]
        r_start, r_goal = (float(r) for r in rng.choice([inner, 0.15, 0.1], 2))
        short = grid._shortcut(points, inner, r_start, r_goal)
        want = _reference_shortcut(grid, points, inner, r_start, r_goal)
        assert len(short) == len(want) and all(np.array_equal(p, q) for p, q in zip(short, want, strict=True))
        kept += len(points) - len(short)
    assert answers > 100 and kept > 100


def test_one_agent_disc_in_plain_floats_collides_as_the_array_test():
    from afford.geometry.collision import agent_collides, discs_hit_obstacles
    from afford.geometry.poses import AgentPose

    rng = np.random.default_rng(13)
    obstacles = _boxes(rng, 30, 6.0)
    answers = []
    for x, y in rng.uniform(-3.2, 3.2, (4000, 2)):
        q = AgentPose(float(x), float(y), 0.0)
        radius = float(rng.choice([RADIUS, 0.05]))
        room = None if rng.random() < 0.3 else 6.0
        want = bool(discs_hit_obstacles(np.array([[q.x, q.y]]), obstacles, radius=radius, room_size=room)[0])
        assert agent_collides(q, obstacles, radius=radius, room_size=room) == want
        answers.append(want)
    assert 200 < sum(answers) < len(answers) - 200
