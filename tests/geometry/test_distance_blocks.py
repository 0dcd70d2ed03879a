"""A grid's obstacle distance blocks computed for many footprints at once are the blocks computed
one footprint at a time, bit for bit (the grid's free cells, and so every planned path, depend on
them), and a grid built with the batch has the clearance field of one built without it."""

from __future__ import annotations

import numpy as np

from afford.geometry import motion
from afford.geometry.boxes import footprint
from afford.geometry.motion import OccupancyGrid, _distance_blocks
from afford.geometry.poses import Pose
from afford.scene import ObjectState


def _boxes(rng: np.random.Generator, m: int, room: float) -> list[ObjectState]:
    out = []
    for i in range(m):
        axis = rng.normal(size=3) if i % 3 == 0 else np.array([0.0, 0.0, 1.0])  # some tilted
        axis /= np.linalg.norm(axis)
        angle = rng.uniform(-np.pi, np.pi)
        q = (*(axis * np.sin(angle / 2)), np.cos(angle / 2))
        xy = rng.uniform(-0.5 * room - 0.5, 0.5 * room + 0.5, 2)  # a few beyond the walls
        out.append(ObjectState(f"o{i}", "box", Pose((float(xy[0]), float(xy[1]), 0.3), tuple(float(v) for v in q)),
                               tuple(float(v) for v in rng.uniform(0.02, 0.6, 3)), True, True))  # fmt: skip
    return out


def _one_at_a_time(grid: OccupancyGrid, poly: np.ndarray, cap: float):
    motion._DISTANCES.clear()
    return grid._footprint_distances(poly, grid.n, cap)


def test_batched_blocks_equal_the_blocks_of_one_footprint_bit_for_bit():
    rng = np.random.default_rng(0)
    compared = inside = 0
    for room, res in ((6.0, 0.05), (4.0, 0.025), (5.0, 0.05)):
        boxes = _boxes(rng, 60, room)
        grid = OccupancyGrid([], room, 0.2, res)
        cap = grid.radius + grid.margin + 2.0 * res
        polys = [footprint(o.pose, o.half_extents) for o in boxes]
        ks = {len(p) for p in polys}
        assert len(ks) > 1  # tilted boxes give 5- or 6-gons
        for k in ks:
            group = [p for p in polys if len(p) == k]
            batch = _distance_blocks(np.stack(group), grid.n, res, grid.origin, cap)
            for poly, got in zip(group, batch, strict=True):
                want = _one_at_a_time(grid, poly, cap)
                if want is None:
                    assert got is None
                    continue
                assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])
                assert got[2].shape == want[2].shape and not got[2].flags.writeable
                assert np.array_equal(got[2], want[2])  # bitwise for finite floats
                inside += bool((got[2] == 0.0).any())
                compared += 1
    assert compared > 100 and inside > 50  # footprints within the room, their cells inside them


def test_a_grid_built_with_the_batch_has_the_clearance_of_one_built_per_footprint(monkeypatch):
    boxes = _boxes(np.random.default_rng(1), 30, 6.0)
    motion._DISTANCES.clear()
    batched = OccupancyGrid(boxes, 6.0, 0.2)
    motion._DISTANCES.clear()
    monkeypatch.setattr(OccupancyGrid, "_prefetch_distances", lambda self, n, cap: None)
    single = OccupancyGrid(boxes, 6.0, 0.2)
    assert np.array_equal(batched.clearance, single.clearance)
    assert np.array_equal(batched.labels, single.labels)
