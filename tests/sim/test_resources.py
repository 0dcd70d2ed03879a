from pathlib import Path

import numpy as np

from afford.geometry.poses import AgentPose
from afford.scene import SceneSpec
from afford.sim import World


def _rss_mb():
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise AssertionError("no VmRSS")


def _scene(specs):
    objects = [specs.obj(f"o{i}", t, -2.0 + 0.5 * i, 1.0) for i, t in enumerate(["cube", "plank", "crate", "can"])]
    return SceneSpec((specs.furniture("sofa", "sofa", 0.0, 2.0),), tuple(objects), AgentPose(0.0, 0.0, 0.0))


def test_build_close_cycles_do_not_grow_memory(specs):
    scene = _scene(specs)
    for i in range(10):
        World(scene, specs.catalogue, rng=np.random.default_rng(i)).close()
    before = _rss_mb()
    for i in range(200):
        with World(scene, specs.catalogue, rng=np.random.default_rng(i)) as world:
            world.snapshot()
            world.pickup("o0")
    assert _rss_mb() - before < 15


def test_dropped_snapshots_free_their_saved_state(specs):
    with World(_scene(specs), specs.catalogue, rng=np.random.default_rng(0)) as world:
        for _ in range(20):
            world.snapshot()
        before = _rss_mb()
        for _ in range(400):
            world.restore(world.snapshot())
        assert _rss_mb() - before < 15


def test_closed_world_is_closed_and_close_is_idempotent(specs):
    world = World(_scene(specs), specs.catalogue, rng=np.random.default_rng(0))
    snap = world.snapshot()
    world.close()
    world.close()
    assert world.closed
    del snap  # freeing a snapshot of a closed world is harmless
