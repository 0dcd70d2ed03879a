import math

import numpy as np
import pytest
from scipy.optimize import linprog

from afford.geometry.boxes import boxes_overlap, corners, footprint, z_interval
from afford.geometry.poses import Pose


def quat_axis_angle(axis, angle):
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    s = math.sin(angle / 2)
    return (axis[0] * s, axis[1] * s, axis[2] * s, math.cos(angle / 2))


def polygon_area(poly):
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def test_corners_of_axis_aligned_box_span_its_extents():
    c = corners(Pose((1.0, 2.0, 3.0)), (0.1, 0.2, 0.3))
    assert c.shape == (8, 3)
    np.testing.assert_allclose(c.min(axis=0), (0.9, 1.8, 2.7))
    np.testing.assert_allclose(c.max(axis=0), (1.1, 2.2, 3.3))


def test_footprint_of_rotated_box_is_its_rotated_rectangle_ccw():
    poly = footprint(Pose.from_xyz_yaw(0.5, -0.5, 0.1, math.pi / 4), (0.2, 0.1, 0.1))
    assert len(poly) == 4
    assert polygon_area(poly) == pytest.approx(0.4 * 0.2)  # positive: counter-clockwise
    radii = np.linalg.norm(poly - (0.5, -0.5), axis=1)
    np.testing.assert_allclose(radii, math.hypot(0.2, 0.1))
    # x extent of a 45-degree-rotated rectangle: (hx + hy) / sqrt(2)
    assert poly[:, 0].max() - 0.5 == pytest.approx(0.3 / math.sqrt(2))


def test_footprint_of_toppled_box_uses_its_height():
    # A tall box lying on its side along x: the footprint is height x width.
    pose = Pose((0.0, 0.0, 0.05), quat_axis_angle((0, 1, 0), math.pi / 2))
    poly = footprint(pose, (0.05, 0.05, 0.3))
    assert polygon_area(poly) == pytest.approx(0.6 * 0.1)
    assert z_interval(pose, (0.05, 0.05, 0.3)) == pytest.approx((0.0, 0.1))


def test_footprint_of_tilted_box_is_convex_hexagon_ccw():
    pose = Pose((0.0, 0.0, 1.0), quat_axis_angle((1, 1, 0.3), 0.7))
    poly = footprint(pose, (0.2, 0.1, 0.3))
    assert len(poly) == 6
    assert polygon_area(poly) > 0
    edges = np.roll(poly, -1, axis=0) - poly
    cross = edges[:, 0] * np.roll(edges[:, 1], -1) - edges[:, 1] * np.roll(edges[:, 0], -1)
    assert np.all(cross > 0)  # strictly convex, counter-clockwise
    pts = corners(pose, (0.2, 0.1, 0.3))[:, :2]
    assert pts[:, 0].max() == pytest.approx(poly[:, 0].max())


def test_upside_down_box_footprint_is_still_ccw():
    pose = Pose((0.0, 0.0, 0.1), quat_axis_angle((1, 0, 0), math.pi))
    assert polygon_area(footprint(pose, (0.2, 0.1, 0.1))) == pytest.approx(0.08)


def test_z_interval_of_upright_box():
    assert z_interval(Pose.from_xyz_yaw(0, 0, 0.25, 1.0), (0.1, 0.2, 0.25)) == pytest.approx(
        (0, 0.5)
    )


HALF = (0.1, 0.1, 0.1)


@pytest.mark.parametrize(
    ("pose_b", "expected"),
    [
        (Pose.from_xyz_yaw(0.15, 0, 0.1), True),  # interpenetrating side by side
        (Pose.from_xyz_yaw(0.25, 0, 0.1), False),  # clear gap
        (Pose.from_xyz_yaw(0.2, 0, 0.1), False),  # touching faces exactly
        (Pose.from_xyz_yaw(0.0, 0, 0.3), False),  # stacked on top, touching
        (Pose.from_xyz_yaw(0.0, 0, 0.29), True),  # stacked, sunk 1 cm
        # rotated 45 degrees: its corner reaches 0.1 * sqrt(2) = 0.141 from its centre
        (Pose.from_xyz_yaw(0.23, 0, 0.1, math.pi / 4), True),
        (Pose.from_xyz_yaw(0.25, 0, 0.1, math.pi / 4), False),
        # diagonal neighbour: face axes overlap in x and y projections only via rotation
        (Pose.from_xyz_yaw(0.2, 0.2, 0.1, math.pi / 4), False),
    ],
)
def test_obb_overlap_known_cases(pose_b, expected):
    a = Pose.from_xyz_yaw(0, 0, 0.1)
    assert boxes_overlap(a, HALF, pose_b, HALF) is expected
    assert boxes_overlap(pose_b, HALF, a, HALF) is expected


def test_margin_inflates_both_boxes():
    a, b = Pose.from_xyz_yaw(0, 0, 0.1), Pose.from_xyz_yaw(0.21, 0, 0.1)
    assert not boxes_overlap(a, HALF, b, HALF, margin=0.004)
    assert boxes_overlap(a, HALF, b, HALF, margin=0.006)


def test_edge_edge_axis_separates_crossed_diamond_bars():
    # A bar along x and a bar along y, each turned 45 degrees about its long axis, one above the
    # other: their ridges cross at right angles. No face axis separates them; only the
    # cross product of the two ridges (the z axis) does, once the gap exceeds 2 * h * sqrt(2).
    h, length = 0.05, 1.0
    a = Pose((0.0, 0.0, 0.0), quat_axis_angle((1, 0, 0), math.pi / 4))
    b_rot = quat_axis_angle((0, 1, 0), math.pi / 4)
    ridge = 2 * h * math.sqrt(2)
    half_a, half_b = (length, h, h), (h, length, h)
    assert not boxes_overlap(a, half_a, Pose((0.0, 0.0, ridge + 0.005), b_rot), half_b)
    assert boxes_overlap(a, half_a, Pose((0.0, 0.0, ridge - 0.005), b_rot), half_b)


def test_toppled_box_under_upright_one():
    lying = Pose((0.0, 0.0, 0.05), quat_axis_angle((0, 1, 0), math.pi / 2))
    lying_half = (0.05, 0.05, 0.3)
    above = Pose.from_xyz_yaw(0.25, 0.0, 0.1 + 0.1, 0.3)  # bottom at z=0.1, the lying top
    assert not boxes_overlap(lying, lying_half, above, HALF)
    assert boxes_overlap(lying, lying_half, Pose.from_xyz_yaw(0.25, 0.0, 0.19, 0.3), HALF)
    assert not boxes_overlap(lying, lying_half, Pose.from_xyz_yaw(0.41, 0.0, 0.1, 0.0), HALF)


def _boxes_intersect_by_lp(pose_a, half_a, pose_b, half_b) -> bool:
    """Oracle: the largest s such that a point lies in both boxes shrunk by s is positive."""
    rows, rhs = [], []
    for pose, half in ((pose_a, half_a), (pose_b, half_b)):
        rot, c = pose.rotation(), np.asarray(pose.position)
        for i in range(3):
            for sign in (1.0, -1.0):  # sign * axis . (x - c) + s <= half_i
                rows.append([*(sign * rot[:, i]), 1.0])
                rhs.append(half[i] + sign * rot[:, i] @ c)
    res = linprog([0, 0, 0, -1], A_ub=rows, b_ub=rhs, bounds=[(None, None)] * 3 + [(None, 1.0)])
    return -res.fun > 1e-7


def test_obb_overlap_agrees_with_linear_programming_oracle_on_random_boxes():
    rng = np.random.default_rng(3)
    overlaps = 0
    for _ in range(300):
        poses, halves = [], []
        for _ in range(2):
            q = rng.normal(size=4)
            poses.append(Pose(tuple(rng.uniform(-0.3, 0.3, 3)), tuple(q / np.linalg.norm(q))))
            halves.append(tuple(rng.uniform(0.02, 0.25, 3)))
        expected = _boxes_intersect_by_lp(poses[0], halves[0], poses[1], halves[1])
        assert boxes_overlap(poses[0], halves[0], poses[1], halves[1]) is expected
        overlaps += expected
    assert 50 < overlaps < 250  # both outcomes well represented
