import subprocess
import sys
import textwrap

import numpy as np

from afford.geometry.poses import AgentPose, Pose


def _clutter(specs, n=12):
    types = ["cube", "plank", "slab", "tallbox", "can", "rubberblock", "icebox", "brick", "crate"]
    return [specs.obj(f"o{i}", types[i % len(types)], -2.0 + 0.45 * (i % 6), -2.0 + 0.6 * (i // 6), yaw=0.4 * i)
            for i in range(n)]


def _episode(world):
    world.settle()
    world.set_agent(AgentPose(1.0, 1.0, -2.0))
    world.hold("o3", 1.2)
    world.drop(1.2)
    world.set_agent(AgentPose(-1.5, -0.5, -1.7))
    world.pickup("o1")
    world.move_agent([AgentPose(-1.0, 0.5, 0.3)])
    world.drop(0.8)
    return [world.object_pose(n) for n in world.names()]


def test_same_seed_gives_bit_identical_final_state(make_world, specs):
    a = _episode(make_world(_clutter(specs), seed=3))
    b = _episode(make_world(_clutter(specs), seed=3))
    assert a == b
    c = _episode(make_world(_clutter(specs), seed=4))
    assert a != c


def test_same_seed_is_bit_identical_across_processes(make_world, specs):
    here = _episode(make_world(_clutter(specs), seed=3))
    script = textwrap.dedent(
        """
        import sys
        sys.path.insert(0, sys.argv[1])
        import numpy as np
        import afford.geometry
        from afford.config import WorldConfig, load_catalogue
        from afford.scene import SceneSpec
        from afford.geometry.poses import AgentPose
        from afford.sim import World
        import conftest, test_state
        specs = conftest.Specs(load_catalogue())
        scene = SceneSpec((), tuple(test_state._clutter(specs)), AgentPose(0.0, 0.0, 0.0))
        with World(scene, specs.catalogue, WorldConfig(), rng=np.random.default_rng(3)) as w:
            poses = test_state._episode(w)
        print(repr([(p.position, p.orientation) for p in poses]))
        """
    )
    import pathlib

    out = subprocess.run(
        [sys.executable, "-c", script, str(pathlib.Path(__file__).parent)],
        capture_output=True, text=True, check=True,
    )
    assert out.stdout.strip() == repr([(p.position, p.orientation) for p in here])


def test_snapshot_restore_returns_exact_poses_and_hold(make_world, specs):
    world = make_world(_clutter(specs))
    world.settle()
    world.hold("o0", 1.0)
    snap = world.snapshot()
    before = [world.object_pose(n) for n in world.names()]
    agent = world.agent
    world.drop(1.0)
    world.set_agent(AgentPose(2.0, 2.0, 1.0))
    world.set_object_pose("o5", Pose.from_xyz_yaw(0.0, 2.5, 0.5))
    world.settle()
    world.restore(snap)
    assert [world.object_pose(n) for n in world.names()] == before
    assert world.holding == "o0" and world.agent == agent and world.hand_height == 1.0
    world.step(60)  # the hold is real again: the object does not fall
    assert np.allclose(world.object_pose("o0").position, before[0].position, atol=1e-3)


def _poses(world):
    return [world.object_pose(n) for n in world.names()]


def test_restored_snapshot_replays_a_drop_bit_identically(make_world, specs):
    world = make_world(_clutter(specs, 6) + [specs.obj("t", "tallbox", 2.0, 2.0)], release_noise=0.1)
    world.settle()
    world.set_agent(AgentPose(-1.6, -1.0, -1.6))  # the tall box falls among the clutter
    world.hold("t", 1.3)
    snap = world.snapshot()
    rng_state = world._rng.bit_generator.state
    world.drop(1.3)
    first = _poses(world)
    for _ in range(2):
        world.restore(snap)
        world._rng.bit_generator.state = rng_state  # rewind the release noise too
        world.drop(1.3)
        assert _poses(world) == first
    # A teleport in between drops a contact cache restoreState cannot bring back: sub-micron.
    world.set_object_pose("o1", Pose.from_xyz_yaw(1.0, 1.0, 0.5))
    world.settle()
    world.restore(snap)
    world._rng.bit_generator.state = rng_state
    world.drop(1.3)
    for a, b in zip(_poses(world), first, strict=True):
        assert np.allclose(a.position, b.position, atol=1e-5)


def test_sleeping_bodies_stay_put(make_world, specs):
    world = make_world(_clutter(specs, 20))
    world.settle()
    world.step(100)
    before = [world.object_pose(n) for n in world.names()]
    world.step(300)
    assert [world.object_pose(n) for n in world.names()] == before


def test_body_resting_on_a_teleported_one_falls(make_world, specs):
    world = make_world([specs.obj("crate", "crate", 1.0, 1.0), specs.obj("cube", "cube", 1.0, 1.0, z=0.25 + 0.05)])
    world.settle()
    world.step(200)  # both asleep now
    assert world.object_pose("cube").z > 0.29
    world.set_object_pose("crate", Pose.from_xyz_yaw(-2.0, -2.0, 0.125))
    world.settle()
    assert abs(world.object_pose("cube").z - 0.05) < 3e-3


def test_restore_after_a_pickup_updates_the_broadphase(make_world, specs):
    """restoreState moves bodies back without refreshing the broadphase: a restored scene must
    still report the collisions (and block the rays) of the restored poses, not the old ones."""
    world = make_world([specs.obj("o0", "crate", 1.0, 0.0)], agent=AgentPose(0.3, 0.0, 0.0))
    world.settle()
    snap = world.snapshot()
    assert world.pickup("o0").ok  # the crate jumps to the hand (its AABB with it)
    world.set_agent(AgentPose(-2.0, -2.0, 0.0))  # the crate rides along, far from where it was
    world.restore(snap)
    assert world.holding is None
    assert world.agent_collisions(AgentPose(1.0, 0.0, 0.0)) == ["o0"]  # on the restored crate
    assert world.agent_collisions(AgentPose(-2.0 + 0.6, -2.0, 0.0)) == []  # where the hand was



def test_a_world_on_a_reused_client_replays_a_fresh_world_bit_identically(catalogue, specs):
    from afford.config import WorldConfig
    from afford.scene import SceneSpec
    from afford.sim import World
    from afford.sim.world import PhysicsClient

    scene = SceneSpec((), tuple(_clutter(specs)), AgentPose(0.0, 0.0, 0.0))
    other = SceneSpec((), tuple(_clutter(specs, 5)), AgentPose(1.0, 0.0, 0.0))
    with World(scene, catalogue, WorldConfig(), rng=np.random.default_rng(3)) as fresh:
        alone = _episode(fresh)
        ids = [fresh.body(n).body_id for n in fresh.names()]
    client = PhysicsClient()
    try:
        with World(other, catalogue, WorldConfig(), rng=np.random.default_rng(9), client=client) as first:
            _episode(first)
            first.snapshot()  # a saved state left behind
            first.add_marker(Pose.from_xyz_yaw(0.0, 0.0, 1.0), (0.1, 0.1, 0.1))
        with World(scene, catalogue, WorldConfig(), rng=np.random.default_rng(3), client=client) as reused:
            assert reused.client == first.client
            assert [reused.body(n).body_id for n in reused.names()] == ids
            assert _episode(reused) == alone
    finally:
        client.close()


def test_a_reused_client_serves_one_open_world_at_a_time(catalogue, specs):
    import pytest

    from afford.config import WorldConfig
    from afford.scene import SceneSpec
    from afford.sim import World
    from afford.sim.world import PhysicsClient

    scene = SceneSpec((), (), AgentPose(0.0, 0.0, 0.0))
    client = PhysicsClient()
    try:
        with World(scene, catalogue, WorldConfig(), rng=np.random.default_rng(0), client=client):
            with pytest.raises(RuntimeError, match="in use"):
                World(scene, catalogue, WorldConfig(), rng=np.random.default_rng(0), client=client)
    finally:
        client.close()
