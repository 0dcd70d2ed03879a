import numpy as np
import pytest

from afford.seeding import Stream, derive_seed, rng


def test_episode_streams_keep_the_derivation_the_baselines_were_recorded_with():
    seed, task = 2333092236187763913, 1
    scene = np.random.Generator(np.random.PCG64(np.random.SeedSequence([seed, task, 0])))
    world, sampler = (np.random.Generator(np.random.PCG64(s))
                      for s in np.random.SeedSequence([seed, task, 1]).spawn(2))
    assert rng(Stream.SCENE, seed, task).random() == scene.random()
    assert rng("world", seed, task).random() == world.random()
    assert rng("sampler", seed, task).random() == sampler.random()


def test_named_streams_differ_and_repeat():
    draws = {s: rng(s, 7, 2).random() for s in (Stream.SCENE, Stream.WORLD, Stream.SAMPLER)}
    assert len(set(draws.values())) == 3
    assert rng(Stream.WORLD, 7, 2).random() == draws[Stream.WORLD]


def test_collection_streams_are_keyed_by_type_action_and_purpose():
    a = rng(Stream.COLLECTION, 0, "cube", "drop", "collect").random()
    assert a == rng(Stream.COLLECTION, 0, "cube", "drop", "collect").random()
    assert a != rng(Stream.COLLECTION, 0, "cube", "drop", "evaluate").random()
    with pytest.raises(ValueError):
        rng(Stream.COLLECTION, 0, "cube")


def test_derived_seeds_are_pinned():
    assert derive_seed(0, 1, 0, 0) == 2333092236187763913
