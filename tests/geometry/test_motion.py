import math

import numpy as np
import pytest

from afford.geometry.collision import agent_collides, interpolate_path
from afford.geometry.motion import OccupancyGrid, occupancy_grid, plan_path
from afford.geometry.poses import AgentPose

from .helpers import box

ROOM, RADIUS = 6.0, 0.2


def assert_exactly_free(path, obstacles, step=0.01):
    for x, y in interpolate_path(path, step):
        assert not agent_collides(AgentPose(x, y), obstacles, radius=RADIUS, room_size=ROOM)


def gap_walls(gap: float) -> list:
    """A wall across the room along x = 0 with one opening of width `gap` centred at y = 0."""
    half_len = (ROOM / 2 - gap / 2) / 2
    centre = gap / 2 + half_len
    return [box("south", 0.0, -centre, 0.05, half_len), box("north", 0.0, centre, 0.05, half_len)]


def test_path_around_wall_is_found_and_exactly_collision_free():
    wall = [box("wall", 0.0, -0.5, 0.05, 2.5)]
    start, goal = AgentPose(-1.0, -1.0, 0.3), AgentPose(1.0, -1.0, -2.0)
    path = plan_path(start, goal, wall, room_size=ROOM, radius=RADIUS)
    assert path is not None
    assert path[0] == start
    assert (path[-1].x, path[-1].y, path[-1].yaw) == (goal.x, goal.y, goal.yaw)
    assert max(q.y for q in path) > 2.0  # it went round the wall's end
    assert_exactly_free(path, wall)


def test_waypoints_face_the_direction_of_travel():
    wall = [box("wall", 0.0, -0.5, 0.05, 2.5)]
    path = plan_path(AgentPose(-1, 0), AgentPose(1, 0, 1.0), wall, room_size=ROOM, radius=RADIUS)
    assert path is not None and len(path) > 2
    for prev, cur in zip(path[:-2], path[1:-1], strict=True):
        assert cur.yaw == pytest.approx(math.atan2(cur.y - prev.y, cur.x - prev.x))


def test_straight_line_when_nothing_is_in_the_way():
    path = plan_path(AgentPose(-2, -2), AgentPose(2, 2, 0.5), [], room_size=ROOM, radius=RADIUS)
    assert path == [AgentPose(-2, -2), AgentPose(2, 2, 0.5)]


def test_no_path_through_gap_narrower_than_agent():
    walls = gap_walls(2 * RADIUS - 0.02)
    grid = OccupancyGrid(walls, ROOM, RADIUS)
    assert grid.plan(AgentPose(-1, 0), AgentPose(1, 0)) is None


def test_path_through_gap_wider_than_agent():
    walls = gap_walls(2 * RADIUS + 0.1)
    grid = OccupancyGrid(walls, ROOM, RADIUS)
    path = grid.plan(AgentPose(-1, 0.5), AgentPose(1, -0.5))
    assert path is not None
    assert_exactly_free(path, walls)
    assert all(abs(q.y) < 0.6 for q in path)  # through the gap


def test_start_or_goal_in_collision_gives_none():
    crate = [box("crate", 1.0, 1.0, 0.15, 0.15)]
    grid = OccupancyGrid(crate, ROOM, RADIUS)
    assert grid.plan(AgentPose(1.0, 1.3), AgentPose(-1, -1)) is None
    assert grid.plan(AgentPose(-1, -1), AgentPose(1.2, 1.2)) is None
    assert grid.plan(AgentPose(-1, -1), AgentPose(2.9, 0.0)) is None  # in the wall


def test_start_closer_to_obstacle_than_margin_still_plans():
    # Pick positions hug objects: the start is free but inside the grid's inflated margin.
    crate = box("crate", 0.0, 0.0, 0.15, 0.15)
    start = AgentPose(0.0, 0.15 + RADIUS + 0.005)
    path = plan_path(start, AgentPose(0.0, -1.0), [crate], room_size=ROOM, radius=RADIUS)
    assert path is not None
    assert_exactly_free(path, [crate])


def test_random_cluttered_rooms_give_exactly_free_paths():
    rng = np.random.default_rng(11)
    found = 0
    for _ in range(8):
        obstacles = [
            box(
                f"o{i}",
                *rng.uniform(-2.5, 2.5, 2),
                *rng.uniform(0.05, 0.5, 2),
                yaw=rng.uniform(-3, 3),
            )
            for i in range(20)
        ]
        grid = OccupancyGrid(obstacles, ROOM, RADIUS)
        for _ in range(5):
            start, goal = (
                AgentPose(*rng.uniform(-2.7, 2.7, 2), rng.uniform(-3, 3)) for _ in range(2)
            )
            path = grid.plan(start, goal)
            if path is not None:
                found += 1
                assert path[0] == start and path[-1] == goal
                assert_exactly_free(path, obstacles, step=0.02)
    assert found >= 10


def test_grid_cache_returns_the_same_grid_for_the_same_boxes():
    a = [box("a", 1.0, 1.0, 0.2, 0.2), box("b", -1.0, 0.0, 0.3, 0.1)]
    renamed = [box("x", -1.0, 0.0, 0.3, 0.1), box("y", 1.0, 1.0, 0.2, 0.2)]
    g1 = occupancy_grid(a, room_size=ROOM, radius=RADIUS)
    assert occupancy_grid(renamed, room_size=ROOM, radius=RADIUS) is g1
    assert occupancy_grid(a[:1], room_size=ROOM, radius=RADIUS) is not g1


def test_gap_only_slightly_wider_than_agent_is_found_on_the_refined_grid():
    # 2 cm each side: inside the coarse grid's margin, wider than 2 r + margin / 2 + resolution / 2
    walls = gap_walls(2 * RADIUS + 0.04)
    start, goal = AgentPose(-1, 0.2), AgentPose(1, -0.2)
    assert OccupancyGrid(walls, ROOM, RADIUS, refine=False).plan(start, goal) is None
    path = OccupancyGrid(walls, ROOM, RADIUS).plan(start, goal)
    assert path is not None
    assert_exactly_free(path, walls)


def test_grid_is_reusable_across_many_queries():
    wall = [box("wall", 0.0, -0.5, 0.05, 2.5)]
    grid = OccupancyGrid(wall, ROOM, RADIUS)
    start = AgentPose(-1.0, -1.0)
    goals = [AgentPose(1.0, y) for y in np.linspace(-2.5, 2.5, 7)]
    for goal in goals + goals[::-1]:
        path = grid.plan(start, goal)
        assert path is not None and path[-1] == goal
        assert_exactly_free(path, wall)
        back = grid.plan(goal, start)  # reuses the cached shortest-path tree in reverse
        assert back is not None and back[-1] == start
        assert_exactly_free(back, wall)


def test_plan_to_the_same_place_only_turns():
    start = AgentPose(0.5, 0.5, 0.0)
    path = plan_path(start, AgentPose(0.5, 0.5, 2.0), [], room_size=ROOM, radius=RADIUS)
    assert path == [start, AgentPose(0.5, 0.5, 2.0)]
