import math

import numpy as np
import pytest

from afford.geometry.boxes import boxes_overlap, z_interval
from afford.geometry.placement import (
    Region,
    is_supported_by,
    sample_placement,
    support_bottom_gap,
    support_pose,
)
from afford.geometry.poses import Pose

from .helpers import box

HALF = (0.2, 0.04, 0.02)  # a plank


def test_region_contains_points_and_footprints():
    region = Region("goal", (1.0, 1.0), (0.5, 0.3))
    assert region.contains_point((1.4, 1.25))
    assert not region.contains_point((1.6, 1.0))
    assert region.contains_footprint(Pose.from_xyz_yaw(1.0, 1.0, 0.02), HALF)
    assert region.contains_footprint(Pose.from_xyz_yaw(1.0, 1.05, 0.02, math.pi / 2), HALF)
    assert not region.contains_footprint(Pose.from_xyz_yaw(1.0, 1.15, 0.02, math.pi / 2), HALF)


def test_placement_lands_inside_region_clear_of_obstacles():
    region = Region("table_top", (0.0, 0.0), (0.4, 0.3), z=0.7)
    table = box("table", 0.0, 0.0, 0.45, 0.35, 0.35)  # its top is the region's surface
    cup = box("cup", 0.1, 0.0, 0.05, 0.05, 0.06, z=0.76)
    rng = np.random.default_rng(0)
    for _ in range(50):
        pose = sample_placement(region, HALF, [table, cup], rng=rng)
        assert pose is not None
        assert region.contains_footprint(pose, HALF)
        assert pose.z == pytest.approx(0.7 + HALF[2])
        assert pose.upright_cosine() == pytest.approx(1.0)
        assert not boxes_overlap(pose, HALF, cup.pose, cup.half_extents, margin=0.01)
        assert not boxes_overlap(pose, HALF, table.pose, table.half_extents)


def test_placement_is_deterministic_for_a_seed():
    region = Region("floor", (1.0, -1.0), (0.6, 0.6))
    crate = box("crate", 1.0, -1.0, 0.15, 0.15, 0.125)

    def draws(seed: int) -> list:
        rng = np.random.default_rng(seed)
        return [sample_placement(region, HALF, [crate], rng=rng) for _ in range(5)]

    assert draws(5) == draws(5)
    assert draws(5) != draws(6)


def test_placement_fails_when_region_is_too_small_or_full():
    rng = np.random.default_rng(1)
    assert sample_placement(Region("tiny", (0, 0), (0.03, 0.03)), HALF, [], rng=rng) is None
    blocker = box("blocker", 0.0, 0.0, 0.5, 0.5, 0.2)
    assert sample_placement(Region("r", (0, 0), (0.3, 0.3)), HALF, [blocker], rng=rng) is None


def test_support_pose_puts_its_top_under_the_target():
    goal = Pose.from_xyz_yaw(1.0, 2.0, 0.25 + 0.05, 0.7)
    target_half, support_half = (0.05, 0.05, 0.05), (0.15, 0.15, 0.125)
    ps = support_pose(goal, target_half, support_half)
    assert ps.position == pytest.approx((1.0, 2.0, 0.3 - 0.05 - 0.125))
    assert ps.yaw == pytest.approx(goal.yaw)
    assert ps.upright_cosine() == pytest.approx(1.0)
    assert z_interval(ps, support_half)[1] == pytest.approx(z_interval(goal, target_half)[0])
    assert support_bottom_gap(goal, target_half, support_half) == pytest.approx(0.0)
    assert is_supported_by(goal, target_half, ps, support_half)


def test_is_supported_by_needs_contact_and_centre_over_support():
    support = Pose.from_xyz_yaw(0.0, 0.0, 0.125)
    support_half, half = (0.15, 0.15, 0.125), (0.05, 0.05, 0.05)
    assert is_supported_by(Pose.from_xyz_yaw(0.1, 0.1, 0.305), half, support, support_half)
    assert not is_supported_by(Pose.from_xyz_yaw(0.1, 0.1, 0.33), half, support, support_half)
    assert not is_supported_by(Pose.from_xyz_yaw(0.2, 0.0, 0.3), half, support, support_half)
