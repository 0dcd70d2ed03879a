"""Learning rooms share one pybullet connection per process, and a room on it is the room a
fresh connection builds: a collection is the same whichever it ran on."""

import numpy as np

from afford.affordances.collection import collect, room_world
from afford.config import WorldConfig


def test_a_collection_on_the_reused_connection_equals_one_on_a_fresh_connection(catalogue):
    world = WorldConfig()
    reused = collect(catalogue, "teddy", "drop", 6, seed=0, world=world)
    again = collect(catalogue, "teddy", "drop", 6, seed=0, world=world)  # after other rooms on it
    with room_world(catalogue, "cube", world, rng=np.random.default_rng(0)) as held:
        # the process's connection is held by this open room: the collection gets a fresh one
        fresh = collect(catalogue, "teddy", "drop", 6, seed=0, world=world)
        assert not held.closed
    assert np.array_equal(reused.params, fresh.params, equal_nan=True)
    assert np.array_equal(again.params, fresh.params, equal_nan=True)
    assert np.array_equal(reused.success, fresh.success)


def test_rooms_built_one_after_another_reuse_the_processs_connection(catalogue):
    world = WorldConfig()
    with room_world(catalogue, "cube", world, rng=np.random.default_rng(0)) as first:
        client = first.client
    with room_world(catalogue, "teddy", world, rng=np.random.default_rng(0)) as second:
        assert second.client == client
        with room_world(catalogue, "cube", world, rng=np.random.default_rng(0)) as nested:
            assert nested.client != client
