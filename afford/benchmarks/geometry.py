"""Timings of the geometric streams' maths: grid build, plan queries, path_collides.

python -m afford.benchmarks.geometry [--seed N] [--obstacles N] [--queries N]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from afford.geometry.collision import agent_collides, path_collides
from afford.geometry.motion import OccupancyGrid
from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectState

ROOM, RADIUS = 6.0, 0.2


def random_scene(n: int, *, rng: np.random.Generator) -> list[ObjectState]:
    """A third furniture-sized boxes, the rest small objects, some of them toppled."""
    out = []
    for i in range(n):
        big = i < n // 3
        half = rng.uniform(0.2, 0.6, 3) if big else rng.uniform(0.03, 0.15, 3)
        x, y = rng.uniform(-2.6, 2.6, 2)
        if not big and rng.random() < 0.3:
            q = rng.normal(size=4)
            pose = Pose((x, y, 0.1), tuple(q / np.linalg.norm(q)))
        else:
            pose = Pose.from_xyz_yaw(x, y, half[2], rng.uniform(-math.pi, math.pi))
        out.append(ObjectState(f"o{i}", "box", pose, tuple(half), not big, not big))
    return out


def free_pose(obstacles, *, rng: np.random.Generator) -> AgentPose:
    while True:
        q = AgentPose(*rng.uniform(-2.75, 2.75, 2), rng.uniform(-math.pi, math.pi))
        if not agent_collides(q, obstacles, radius=RADIUS, room_size=ROOM):
            return q


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--obstacles", type=int, default=25)
    parser.add_argument("--scenes", type=int, default=10)
    parser.add_argument("--queries", type=int, default=30)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    builds, cold, warm, checks, found = [], [], [], [], 0
    for _ in range(args.scenes):
        obstacles = random_scene(args.obstacles, rng=rng)
        t = time.perf_counter()
        grid = OccupancyGrid(obstacles, ROOM, RADIUS)
        builds.append(time.perf_counter() - t)
        home = free_pose(obstacles, rng=rng)
        paths = []
        for _ in range(args.queries):
            start, goal = free_pose(obstacles, rng=rng), free_pose(obstacles, rng=rng)
            t = time.perf_counter()
            path = grid.plan(start, goal)
            cold.append(time.perf_counter() - t)
            t = time.perf_counter()
            grid.plan(home, goal)  # the same start again and again, as a planner asks
            warm.append(time.perf_counter() - t)
            if path is not None:
                found += 1
                paths.append(path)
        for path in paths:
            for obstacle in obstacles:
                t = time.perf_counter()
                path_collides(path, obstacle, radius=RADIUS)
                checks.append(time.perf_counter() - t)

    def ms(values, q=50) -> str:
        return f"{np.percentile(values, q) * 1e3:.2f} ms"

    n_queries = args.scenes * args.queries
    print(f"{args.obstacles} obstacles, {args.scenes} scenes, {n_queries} queries, {found} found")
    print(f"grid build        median {ms(builds)}  max {ms(builds, 100)}")
    print(f"plan (new start)  median {ms(cold)}  p90 {ms(cold, 90)}  max {ms(cold, 100)}")
    print(f"plan (same start) median {ms(warm)}  p90 {ms(warm, 90)}")
    us = np.array(checks) * 1e6
    print(f"path_collides     median {np.median(us):.1f} us  p90 {np.percentile(us, 90):.1f} us")


if __name__ == "__main__":
    main()
