import math

import pytest

from afford.geometry.landing import LANDING_TOLERANCE, landing_error
from afford.geometry.poses import Pose


def test_landing_error_is_the_planar_distance_and_the_signed_height():
    landing = landing_error(Pose.from_xyz_yaw(0.3, 0.4, 0.12), Pose.from_xyz_yaw(0.0, 0.0, 0.10))
    assert landing.xy == pytest.approx(0.5) and landing.dz == pytest.approx(0.02)
    assert landing.missed and not landing.on_target


def test_a_drop_on_the_tolerance_is_on_target():
    landing = landing_error(Pose.from_xyz_yaw(LANDING_TOLERANCE, 0.0, 0.1), Pose.from_xyz_yaw(0.0, 0.0, 0.1))
    assert landing.on_target and landing.upright and landing.on_floor


def test_a_toppled_body_is_not_upright_nor_on_the_floor():
    tilt = math.radians(30)
    toppled = Pose((0.0, 0.0, 0.1), (math.sin(tilt / 2), 0.0, 0.0, math.cos(tilt / 2)))
    landing = landing_error(toppled, Pose.from_xyz_yaw(0.0, 0.0, 0.1))
    assert landing.on_target and not landing.upright and not landing.on_floor


def test_within_checks_height_either_way():
    planned = Pose.from_xyz_yaw(0.0, 0.0, 0.5)
    assert landing_error(Pose.from_xyz_yaw(0.0, 0.0, 0.48), planned).within(0.05, 0.03)
    assert not landing_error(Pose.from_xyz_yaw(0.0, 0.0, 0.46), planned).within(0.05, 0.03)
