"""The drop collection's hand heights: the old span is one height in the default world, the
"lowest" span reaches DROP_SPAN above the lowest release, and a collection records its heights."""

import numpy as np
import pytest

from afford.actions.drop import DROP_SPAN, drop_height_range
from afford.affordances.collection import collect, collection_part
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
