"""Mesh objects from pybullet_data: load, perception, pick and drop, mass properties, landings."""

import math

import numpy as np
import pytest
from PIL import Image

from afford.config import ObjectType, load_catalogue
from afford.geometry.agent import hand_point
from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectSpec, SceneSpec
from afford.sim import Camera, World
from afford.sim.bodies import aabb_of
from afford.sim.meshes import mesh_geometry
from afford.sim.quiet import pybullet as p
from afford.sim.random_objects import random_urdf_types, with_objects

MESHES = [name for name, t in load_catalogue().objects.items() if t.shape == "mesh"]
AABB_MARGIN = 0.006  # pybullet pads a mesh's AABB by its collision margin


def test_catalogue_has_at_least_eight_mesh_types_with_behaviours():
    cat = load_catalogue()
    assert len(MESHES) >= 8
    behaviours = {b for name in MESHES for b in cat.objects[name].behaviour}
    assert {"rolls", "topples", "bounces", "slides"} <= behaviours
    for name in MESHES:
        size = cat.objects[name].size
        assert 0.01 <= min(size) and max(size) <= 0.3, (name, size)  # household sizes


@pytest.mark.parametrize("name", MESHES)
def test_catalogue_size_of_a_mesh_is_its_files_bounding_box(name):
    kind = load_catalogue().objects[name]
    geo = mesh_geometry(kind.mesh, tuple(kind.scale), tuple(kind.upright))
    assert np.allclose(kind.size, 2 * np.asarray(geo.half_extents), atol=5e-4)


@pytest.fixture(scope="module")
def mesh_world():
    cat = load_catalogue()
    objects = []
    for i, name in enumerate(MESHES):
        z = cat.objects[name].size[2] / 2 + 1e-3
        objects.append(ObjectSpec(name, name, Pose.from_xyz_yaw(-2.0 + 0.45 * i, 1.0, z, 0.3 * i)))
    world = World(SceneSpec((), tuple(objects), AgentPose(0.0, -1.0, math.pi / 2)), cat,
                  rng=np.random.default_rng(0))
    world.settle()
    yield world
    world.close()


@pytest.mark.parametrize("name", MESHES)
def test_mesh_is_perceived_as_a_box_holding_its_mesh_with_its_pivot(mesh_world, name):
    obs = mesh_world.perceive().object(name)
    body = mesh_world.body(name)
    lo, hi = (np.asarray(v) for v in p.getAABB(body.body_id, physicsClientId=mesh_world.client))
    box_lo, box_hi = aabb_of(obs.half_extents, obs.pose)
    assert np.all(lo + AABB_MARGIN >= box_lo - 1e-4) and np.all(hi - AABB_MARGIN <= box_hi + 1e-4)
    if load_catalogue().objects[name].collision != "sphere":  # a turned sphere's AABB does not turn
        assert np.all(lo - AABB_MARGIN <= box_lo) and np.all(hi + AABB_MARGIN >= box_hi)  # and is tight
    assert obs.shape == "mesh" and obs.movable and obs.pickupable
    expected = np.asarray(obs.pose.position) + obs.pose.rotation() @ np.asarray(body.grip)
    assert np.allclose(obs.pivot, expected, atol=1e-9)
    assert obs.pose.upright_cosine() > 0.99  # placed at rest upright, it stays so


@pytest.mark.parametrize("name", MESHES)
def test_mesh_has_its_own_centre_of_mass_and_inertia(mesh_world, name):
    kind = load_catalogue().objects[name]
    geo = mesh_geometry(kind.mesh, tuple(kind.scale), tuple(kind.upright))
    info = p.getDynamicsInfo(mesh_world.body(name).body_id, -1, physicsClientId=mesh_world.client)
    assert math.isclose(info[0], kind.mass)
    com = (0.0, 0.0, 0.0) if kind.collision == "sphere" else geo.com  # a ball's is its centre
    assert np.allclose(info[3], com, atol=1e-9)
    assert np.allclose(info[2], kind.mass * np.diag(geo.inertia), rtol=1e-6)


def test_mesh_mass_properties_match_solids_in_closed_form():
    ball = mesh_geometry("soccerball.obj", (0.22, 0.22, 0.22), (0.0, 0.0, 0.0))
    assert math.isclose(ball.volume, 4 / 3 * math.pi * 0.11**3, rel_tol=0.03)
    assert np.allclose(np.diag(ball.inertia), 0.4 * 0.11**2, rtol=0.03)
    block = mesh_geometry("jenga/jenga.obj", (0.03, 0.05, 0.15), (0.0, 0.0, 0.0))
    assert np.allclose(np.diag(block.inertia), [(0.05**2 + 0.15**2) / 12, (0.03**2 + 0.15**2) / 12,
                                                (0.03**2 + 0.05**2) / 12], rtol=1e-6)
    teddy = load_catalogue().objects["teddy"]
    assert np.linalg.norm(mesh_geometry(teddy.mesh, teddy.scale, teddy.upright).com) > 0.01


@pytest.mark.parametrize("name", MESHES)
def test_mesh_can_be_picked_up_and_dropped_from_the_lowest_release(make_world, specs, name):
    world = make_world([specs.obj(name, name, 1.0, 0.0)], agent=AgentPose(0.2, 0.0, 0.0))
    assert world.pickup(name).ok, world.pickup(name).reason
    held = world.object_pose(name)
    hand = hand_point(world.agent, world.config.hand_reach, world.config.default_hand_height)
    pivot = np.asarray(held.position) + held.rotation() @ np.asarray(world.body(name).grip)
    assert np.allclose(pivot, hand, atol=1e-6)  # held at its pivot, at the default hold
    assert world.drop(world.config.min_hand_height).ok
    rest = world.object_pose(name)
    assert world.holding is None and 0.0 < rest.z < 0.2
    assert world.last_settle_steps < world.config.max_settle_steps


def test_drop_outside_the_hands_limits_fails_with_a_reason(make_world, specs):
    world = make_world([specs.obj("mug", "mug", 1.0, 0.0)])
    world.hold("mug")
    cfg = world.config
    for height in (cfg.min_hand_height - 0.01, cfg.max_hand_height + 0.01):
        outcome = world.drop(height)
        assert not outcome.ok and "outside" in outcome.reason and f"{cfg.min_hand_height}" in outcome.reason
    assert world.holding == "mug"
    assert world.drop(cfg.min_hand_height).ok


def test_drop_fails_when_the_held_object_would_touch_the_agent(make_world, specs):
    world = make_world([specs.obj("teddy", "teddy", 1.0, 0.0)], hand_reach=0.25)
    world.hold("teddy")
    outcome = world.drop()
    assert not outcome.ok and "agent" in outcome.reason
    assert world.holding == "teddy"


def _landings(name, *, seeds, height=None):
    cat = load_catalogue()
    z = cat.objects[name].size[2] / 2 + 1e-3
    rests = []
    for seed in seeds:
        scene = SceneSpec((), (ObjectSpec(name, name, Pose.from_xyz_yaw(2.0, 2.0, z)),), AgentPose(0, 0, 0))
        with World(scene, cat, rng=np.random.default_rng(seed)) as world:
            world.hold(name)
            assert world.drop(height or world.config.min_hand_height).ok
            rests.append(world.object_pose(name))
    return rests


def test_same_seed_gives_the_same_mesh_landing():
    a, b = _landings("duck", seeds=[3, 3])
    assert a == b
    (c,) = _landings("duck", seeds=[4])
    assert c != a


def test_a_ball_bounces_to_rest_and_lands_differently_under_the_same_release():
    # A sphere (afford.sim.bodies: collision: sphere) bounces nearly in place; its 4526-vertex
    # hull used to scatter each bounce and roll it 0.3-1 m away.
    hand = hand_point(AgentPose(0, 0, 0), 0.45, 0.75)
    offsets = [float(np.hypot(*(r.xy - hand[:2]))) for r in _landings("soccerball", seeds=range(6))]
    assert max(offsets) > 0.05  # some drops miss the landing tolerance
    assert max(offsets) - min(offsets) > 0.05  # and where it ends differs from drop to drop


def test_standing_domino_and_jenga_topple_where_a_flat_mesh_stays_put():
    toppled = [r.upright_cosine() < 0.9 for name in ("domino", "jenga") for r in _landings(name, seeds=range(6))]
    assert sum(toppled) >= len(toppled) - 1
    assert all(r.upright_cosine() > 0.9 for r in _landings("random_000", seeds=range(6)))


def test_a_brick_lands_on_its_back_only_sometimes_under_the_same_release():
    upright = [r.upright_cosine() > 0.9 for r in _landings("lego", seeds=range(12))]
    assert 0 < sum(upright) < len(upright)


def test_random_urdf_entries_are_household_sized_and_load():
    types = random_urdf_types([1, 17, 402], extent=0.12)
    assert set(types) == {"random_001", "random_017", "random_402"}
    for kind in types.values():
        assert kind.shape == "mesh" and math.isclose(max(kind.size), 0.12, rel_tol=1e-3) and kind.mass > 0
    cat = with_objects(load_catalogue(), types)
    objects = tuple(ObjectSpec(n, n, Pose.from_xyz_yaw(0.5 * i, 1.0, t.size[2] / 2 + 1e-3))
                    for i, (n, t) in enumerate(types.items()))
    with World(SceneSpec((), objects, AgentPose(0, 0, 0)), cat, rng=np.random.default_rng(0)) as world:
        world.settle()
        assert {o.name for o in world.perceive().movable} == set(types)
    with pytest.raises(ValueError, match="outside"):
        random_urdf_types([1000])
    with pytest.raises(ValueError, match="already"):
        with_objects(cat, random_urdf_types([1]))


def test_mesh_entry_without_a_file_is_refused():
    with pytest.raises(ValueError, match="mesh"):
        ObjectType(shape="mesh", mass=0.1)
    with pytest.raises(ValueError, match="no mesh file"):
        ObjectType(shape="mesh", mesh="nope/nope.obj", mass=0.1)


def test_render_of_every_mesh_object_shows_them(mesh_world, tmp_path):
    path = mesh_world.render(tmp_path / "meshes.png", width=480, height=360,
                             camera=Camera.framing((0.0, 1.0, 0.1), distance=2.6, yaw_deg=0.0, pitch_deg=-35.0))
    img = np.asarray(Image.open(path).convert("RGB")).astype(int)
    floor = np.median(img.reshape(-1, 3), axis=0)
    differs = np.abs(img - floor).sum(axis=2) > 60
    assert differs.mean() > 0.02  # objects, not just floor


def _hull_properties_one_by_one(points):
    """The reference: every tetrahedron's terms added one at a time."""
    from scipy.spatial import ConvexHull

    hull = ConvexHull(points)
    apex = points[hull.vertices].mean(axis=0)
    vol, first, second = 0.0, np.zeros(3), np.zeros((3, 3))
    for simplex in hull.simplices:
        a, b, c = points[simplex]
        tet = np.array([apex, a, b, c])
        v = abs(np.linalg.det(np.array([a - apex, b - apex, c - apex]))) / 6.0
        if v <= 0:
            continue
        vol += v
        first += v * tet.mean(axis=0)
        s = tet.sum(axis=0)
        second += v / 20.0 * (tet.T @ tet + np.outer(s, s))
    return vol, first / vol, second


@pytest.mark.parametrize("name", MESHES)
def test_hull_mass_properties_equal_the_one_by_one_sums_bit_for_bit(name):
    from afford.sim.meshes import _hull_properties, data_path, read_obj_parts

    kind = load_catalogue().objects[name]
    for part in read_obj_parts(data_path() / kind.mesh)[:20]:
        part = part * np.asarray(kind.scale)
        if len(np.unique(part, axis=0)) < 4 or np.linalg.matrix_rank(part - part.mean(axis=0)) < 3:
            continue  # degenerate part: no hull
        vol, centroid, second = _hull_properties(part)
        ref = _hull_properties_one_by_one(part)
        assert vol == ref[0] and np.array_equal(centroid, ref[1]) and np.array_equal(second, ref[2])


def test_a_sphere_collision_is_only_for_a_round_mesh():
    with pytest.raises(ValueError, match="round mesh"):
        ObjectType(size=(0.1, 0.1, 0.2), mass=0.1, collision="sphere")
    ball = load_catalogue().objects["soccerball"]
    assert ball.collision == "sphere"
