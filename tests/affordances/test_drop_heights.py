"""The drop collection's hand heights: the old span is one height in the default world, the
"lowest" span reaches DROP_SPAN above the lowest release, and a collection records its heights."""

import numpy as np
import pytest

from afford.actions.drop import DROP_SPAN, DropLearning, drop_height_range, height_bands
from afford.affordances.collection import (
    HEIGHT_MARGIN,
    HEIGHT_PROBE_ATTEMPTS,
    chosen_band,
    collect,
    collection_part,
    concentration,
    landing_offsets,
    probe_budget,
    probe_heights,
)
from afford.config import WorldConfig


def test_in_the_default_world_the_old_span_is_the_lowest_height_alone_for_every_type(catalogue):
    world = WorldConfig()
    for kind in catalogue.objects.values():
        assert drop_height_range(kind.size[2], world) == (world.min_hand_height,) * 2


def test_the_lowest_span_reaches_drop_span_above_the_lowest_release(catalogue):
    world = WorldConfig()
    lo, hi = drop_height_range(catalogue.objects["tallbox"].size[2], world, "lowest")
    assert (lo, hi) == (world.min_hand_height, pytest.approx(world.min_hand_height + DROP_SPAN))


def test_an_unknown_span_is_refused():
    with pytest.raises(ValueError, match="height span"):
        drop_height_range(0.1, WorldConfig(), "highest")


def test_only_the_drop_collection_has_a_part_of_its_own():
    assert collection_part("pickup", "lowest") is None
    assert collection_part("drop", "lowest").heights == "lowest"


def test_a_lowest_span_collection_releases_from_many_heights_and_the_old_from_one(catalogue):
    world = WorldConfig()
    spread = {}
    for span in ("object", "lowest"):
        data = collect(catalogue, "cube", "drop", 12, seed=0, world=world, part=collection_part("drop", span))
        dz = data.params[np.isfinite(data.params[:, 3]), 3]
        spread[span] = float(np.ptp(dz))
    assert spread["object"] < 1e-9 < 0.1 < spread["lowest"] <= DROP_SPAN + 1e-9


def test_the_height_bands_cut_the_lowest_span_into_equal_bands_lowest_first():
    world = WorldConfig()
    bands = height_bands(world, 4)
    assert bands[0][0] == world.min_hand_height
    assert bands[-1][1] == pytest.approx(world.min_hand_height + DROP_SPAN)
    assert all(a[1] == b[0] for a, b in zip(bands[:-1], bands[1:], strict=True))


def test_concentration_counts_the_landings_around_the_densest_mode_only():
    rng = np.random.default_rng(0)
    tight = rng.normal(0.0, 0.005, size=(20, 2))
    far = rng.normal(0.0, 0.005, size=(8, 2)) + (0.3, 0.0)
    assert concentration(np.vstack([tight, far]), 0.05) == 20
    assert concentration(rng.uniform(-1, 1, size=(20, 2)), 0.05) < 5
    assert concentration(np.zeros((0, 2)), 0.05) == 0


def test_a_higher_band_is_chosen_only_with_more_than_the_margin_more_hits():
    assert chosen_band((40, 44, 43, 44), 4) == 0  # a tie within the margin stays low
    assert chosen_band((36, 42, 33, 42), 4) == 1
    assert chosen_band((30, 36, 41, 30), 4) == 2  # beats band 1, which beat band 0
    assert chosen_band((30, 33, 50, 30), 4) == 2


def test_landing_offsets_are_in_the_agents_frame_whatever_the_rest_heading():
    # an agent 0.5 m behind the rest point, facing it, in rest frames turned by any angle:
    # the hand point is HAND_REACH ahead of the agent, so the landing is 0.5 - r ahead of it
    from afford.actions.drop import HAND_REACH

    rows = []
    for turn in (0.0, 1.0, -2.5):
        c, s = np.cos(turn), np.sin(turn)
        rows.append((-0.5 * c, -0.5 * s, turn, 0.1))
    assert np.allclose(landing_offsets(np.array(rows)), [(0.5 - HAND_REACH, 0.0)] * 3)


def test_the_chosen_heights_are_probed_on_their_own_streams_recorded_and_counted(catalogue):
    world = WorldConfig()
    part = collection_part("drop", "chosen", catalogue=catalogue, object_type="cube", seed=0, world=world,
                           probe_stop="exhaustive")
    probe = dict(part.probe)
    assert probe["trials"] == 4 * HEIGHT_PROBE_ATTEMPTS and len(probe["scores"]) == 4
    assert probe["made"] == (HEIGHT_PROBE_ATTEMPTS,) * 4 and None not in probe["hits"]
    data = collect(catalogue, "cube", "drop", 12, seed=0, world=world, part=part)
    assert probe_budget(data) == {"heights": 4 * HEIGHT_PROBE_ATTEMPTS}
    assert data.proposal["height_probe"]["hits"] == probe["hits"]
    if part.band is None:  # the lowest won: exactly the old collection
        old = collect(catalogue, "cube", "drop", 12, seed=0, world=world, part=collection_part("drop", "object"))
        assert np.array_equal(data.params, old.params, equal_nan=True)
    with pytest.raises(ValueError, match="probe"):
        collection_part("drop", "chosen")


def test_a_chosen_band_restricts_the_collection_to_it(catalogue):
    world = WorldConfig()
    band = height_bands(world, 4)[2]
    data = collect(catalogue, "cube", "drop", 12, seed=0, world=world,
                   part=DropLearning(heights="chosen", band=band))
    heights = data.params[np.isfinite(data.params[:, 3]), 3] + catalogue.objects["cube"].size[2] / 2
    assert np.all((heights >= band[0] - 1e-9) & (heights <= band[1] + 1e-9))
    assert f"[{band[0]:g}, {band[1]:g}]" in data.proposal["hand_height"]


def test_a_sequential_probe_chooses_the_exhaustive_probes_band_and_counts_only_the_drops_it_made(catalogue):
    world = WorldConfig()
    for object_type in ("cube", "tallbox"):  # the lowest band wins by 46 of 50 / loses to 0.85-0.95 m
        full = probe_heights(catalogue, object_type, seed=0, world=world, stop="exhaustive")
        seq = probe_heights(catalogue, object_type, seed=0, world=world, stop="sequential")
        assert (seq.heights, seq.band) == (full.heights, full.band)
        f, s = dict(full.probe), dict(seq.probe)
        assert s["chosen"] == f["chosen"] and s["trials"] == sum(s["made"]) <= f["trials"]
        # a band dropped to its end scores what it scored in the exhaustive probe
        assert all(h is None or h == g for h, g in zip(s["hits"], f["hits"], strict=True))
    cube = dict(probe_heights(catalogue, "cube", seed=0, world=world).probe)
    assert cube["hits"][0] + round(HEIGHT_MARGIN * HEIGHT_PROBE_ATTEMPTS) >= HEIGHT_PROBE_ATTEMPTS
    assert cube["made"] == (HEIGHT_PROBE_ATTEMPTS, 0, 0, 0)  # no higher band could beat it


def test_a_collection_that_gives_up_is_the_prefix_of_the_full_one(catalogue):
    world = WorldConfig()
    full = collect(catalogue, "cube", "drop", 10, seed=0, world=world)
    asked = []

    def give_up(ok, tried):
        asked.append((ok, tried))
        return tried == 4

    short = collect(catalogue, "cube", "drop", 10, seed=0, world=world, give_up=give_up)
    assert short.attempts == 4 and [t for _, t in asked] == [1, 2, 3, 4]
    assert np.array_equal(short.params, full.params[:4], equal_nan=True)
    assert asked[-1][0] == int(full.success[:4].sum())
    with pytest.raises(ValueError, match="probe stop"):
        probe_heights(catalogue, "cube", seed=0, world=world, stop="never")
