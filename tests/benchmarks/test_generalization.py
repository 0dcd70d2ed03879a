import dataclasses

import numpy as np
import pytest

from afford.benchmarks import generalization as gen
from afford.benchmarks.generalization import Training, generic_models, measure_cell, summary


def _training():
    rng = np.random.default_rng(0)
    out = []
    for k, t in enumerate(("cube", "plank", "brick")):
        f = np.r_[[0.05 * (k + 1)] * 3, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        out.append(Training(t, "drop", f, rng.normal(size=(20, 4)) * 0.01 + [-0.4, 0, 0, 0.8], 100 + k))
    return out


def test_leave_one_out_generic_never_trains_on_the_held_out_type():
    models = generic_models(_training(), "drop", seed=0, variants=("generic", "generic-plain"),
                            leave_out="plank")
    for m in models.values():
        assert m.types == ("cube", "brick") and m.interactions == 100 + 102
    assert models["generic-plain"].sharpen == 1 and models["generic-plain"].frame == "params"
    every = generic_models(_training(), "drop", seed=0, variants=("generic",))["generic"]
    assert every.types == ("cube", "plank", "brick") and every.interactions == 303


def _row(t, sampler, s, n=100):
    from afford.experiments.stats import wilson_interval

    lo, hi = wilson_interval(s, n)
    return {"split": "unseen", "object_type": t, "action": "drop", "sampler": sampler,
            "successes": s, "trials": n, "low": f"{lo:.3f}", "high": f"{hi:.3f}",
            "collection_successes": 150, "attempts": 160}


def test_summary_pools_types_and_counts_clear_wins_over_careful():
    rows = [_row("a", "careful", 50), _row("a", "learned", 80), _row("a", "generic", 80),
            _row("b", "careful", 90), _row("b", "learned", 40), _row("b", "generic", 20)]
    got = {r["sampler"]: r for r in summary(rows)}
    assert got["generic"]["successes"] == 100 and got["generic"]["trials"] == 200
    assert got["generic"]["ratio_to_learned"] == f"{100 / 120:.3f}"
    assert got["generic"]["median_type_ratio"] == f"{(1.0 + 0.5) / 2:.3f}"
    assert (got["generic"]["types_above_careful"], got["generic"]["types_below_careful"]) == (1, 1)
    assert "generic / learned" in gen.type_table(rows)


def test_unknown_variant_is_refused(tmp_path):
    with pytest.raises(ValueError, match="unknown generic variants"):
        gen.run(out=tmp_path, variants=("generic-bogus",))


def test_an_unseen_cell_measures_every_sampler_on_paired_trials_reproducibly():
    name = gen.random_urdf_name(gen.UNSEEN_INDICES[0])
    model = generic_models(_training(), "drop", seed=0, variants=("generic",))
    kwargs = dict(trials=6, seed=0, indices=gen.UNSEEN_INDICES[:1], attempts=30, select_trials=3)
    rows = measure_cell("unseen", name, "drop", model, **kwargs)
    assert [r["sampler"] for r in rows] == ["hand", "careful", "learned", "generic"]
    assert all(r["trials"] == 6 and r["object_type"] == name for r in rows)
    assert rows[-1]["training_types"] == 3
    assert measure_cell("unseen", name, "drop", model, **kwargs) == rows


def test_generic_only_cells_learn_nothing_and_match_the_full_cells_generic_rows():
    name = gen.random_urdf_name(gen.UNSEEN_INDICES[0])
    models = generic_models(_training(), "drop", seed=0, variants=("generic", "generic-s8"))
    kwargs = dict(trials=5, seed=0, indices=gen.UNSEEN_INDICES[:1])
    rows = measure_cell("unseen", name, "drop", models, baselines=False, **kwargs)
    assert [r["sampler"] for r in rows] == ["generic", "generic-s8"]
    assert all(r["attempts"] == "" for r in rows)
    # the same trials whether or not the baselines ran: the generic row is the same
    full = measure_cell("unseen", name, "drop", {"generic": models["generic"]}, attempts=30,
                        select_trials=3, **kwargs)
    assert full[-1]["successes"] == rows[0]["successes"]


class _Serial:
    map = staticmethod(lambda fn, items: list(map(fn, items)))


def test_the_selected_model_never_trains_or_validates_on_the_held_out_type():
    from afford.affordances.generic import SELECTION_CANDIDATES

    model = gen.selected_model(_training(), "drop", seed=0, pool=_Serial(), trials=1, leave_out="plank")
    assert model.types == ("cube", "brick")
    # every candidate validated once on each of the two other types, and those trials counted
    assert model.budget == {"collection": 100 + 102, "selection": 2 * len(SELECTION_CANDIDATES)}
    assert model.selection["trials"] == [2] * len(SELECTION_CANDIDATES)
    rows = gen.selection_rows("leave-one-out", "plank", model)
    assert len(rows) == len(SELECTION_CANDIDATES) and sum(r["chosen"] for r in rows) == 1
    again = gen.selected_model(_training(), "drop", seed=0, pool=_Serial(), trials=1, leave_out="plank")
    assert again.selection == model.selection


def test_the_mode_stage_keeps_the_options_before_it_and_counts_its_own_trials():
    from afford.affordances.generic import MODE_CANDIDATES

    base = generic_models(_training(), "drop", seed=0, variants=("generic-fb0.5-c0-q1",),
                          leave_out="plank")["generic-fb0.5-c0-q1"]
    model = gen.selected_model(_training(), "drop", seed=0, pool=_Serial(), trials=1, leave_out="plank",
                               base=base, stage="mode")
    assert model.types == ("cube", "brick") and model.feature_bandwidth == 0.5
    assert model.budget == {"collection": 100 + 102, "mode": 2 * len(MODE_CANDIDATES)}
    assert model.mode == MODE_CANDIDATES[model.mode_selection["chosen"]]["mode"]
    rows = gen.selection_rows("leave-one-out", "plank", model, "mode")
    assert [r["candidate"] for r in rows] == ["mode=0", "mode=1", "mode=2"] and rows[0]["stage"] == "mode"


def test_budget_rows_spend_k_interactions_on_the_object_and_the_adapted_one_keeps_its_prior():
    name = gen.random_urdf_name(gen.UNSEEN_INDICES[0])
    models = generic_models(_training(), "drop", seed=0, variants=("generic",))
    rows = measure_cell("unseen", name, "drop", models, baselines=False, trials=3, seed=0,
                        indices=gen.UNSEEN_INDICES[:1], budgets=(8,))
    got = {r["sampler"]: r for r in rows}
    assert list(got) == ["generic", "generic-adapt8", "generic-adapt8-rescaled", "own8", "learned8"]
    prior = models["generic"].interactions
    assert got["generic-adapt8"]["interactions"] == prior + 8 and got["own8"]["interactions"] == 8
    assert int(got["learned8"]["interactions"]) >= 8 and all(r["trials"] == 3 for r in rows)
    again = measure_cell("unseen", name, "drop", models, baselines=False, trials=3, seed=0,
                         indices=gen.UNSEEN_INDICES[:1], budgets=(8,))
    assert again == rows


def test_the_training_budget_counts_the_height_probes_and_the_cache_keeps_them(tmp_path):
    probed = [dataclasses.replace(t, heights=200 * (t.object_type == "plank")) for t in _training()]
    assert gen.training_budget(probed, "drop") == {"collection": 303, "heights": 200}
    assert gen.training_budget(probed, "drop", leave_out="plank") == {"collection": 202}
    models = generic_models(probed, "drop", seed=0, variants=("generic",))
    assert models["generic"].interactions == 503

    class Pool:  # what the workers would return, without collecting
        calls = 0  # types collected

        def map(self, fn, args):
            args = list(args)
            Pool.calls += len(args)
            return [[t for t in probed if t.object_type == a[0]] for a in args]

    types = [t.object_type for t in probed]
    first = gen.training_data(types, ("drop",), seed=0, pool=Pool(), cache=tmp_path)
    again = gen.training_data(types, ("drop",), seed=0, pool=Pool(), cache=tmp_path)
    assert Pool.calls == 3 and [t.heights for t in again] == [t.heights for t in first] == [0, 200, 0]
    # a cache made at other heights is another file: never read for the shipped ones
    assert gen._cache_path(tmp_path, "cube", "drop", 0, "chosen") != gen._cache_path(tmp_path, "cube", "drop", 0, "object")
    gen.training_data(types, ("drop",), seed=0, pool=Pool(), cache=tmp_path, drop_heights="object")
    assert Pool.calls == 6


def test_the_benchmarks_collections_are_the_shipped_ones_with_their_height_probe():
    from afford.affordances.collection import probe_budget
    from afford.config import WorldConfig, load_catalogue

    data = gen.type_collection(load_catalogue(), "cube", "drop", seed=0, world=WorldConfig(), attempts=3)
    # the sequential probe (collection.DEFAULT_PROBE_STOP): the cube's lowest band scores at least
    # 46 of 50, so no other band can win and the probe stops after its 50 drops
    assert probe_budget(data) == {"heights": 50} and data.attempts <= 3
    old = gen.type_collection(load_catalogue(), "cube", "drop", seed=0, world=WorldConfig(), attempts=3,
                              drop_heights="object")
    assert probe_budget(old) == {}



def test_a_twin_is_perceived_as_its_original_and_its_rows_measure_both_ways():
    from afford.affordances.generic import perceived_features
    from afford.affordances.learning import perceived_type
    from afford.config import WorldConfig

    index = gen.UNSEEN_INDICES[1]
    name = gen.random_urdf_name(index)
    cat, world = gen.twin_catalogue((index,)), WorldConfig()
    a, b = (perceived_type(cat, n, world) for n in (name, name + gen.TWIN))
    assert np.allclose(perceived_features(a), perceived_features(b), atol=1e-9)
    assert cat.objects[name + gen.TWIN].mass == pytest.approx(cat.objects[name].mass)
    models = generic_models(_training(), "drop", seed=0, variants=("generic",))
    rows = gen.measure_twin(index, models, trials=2, seed=0, attempts=12)
    assert [(r["object_type"], r["sampler"]) for r in rows] == [
        (n, s) for n in (name, name + gen.TWIN) for s in ("own12", "own12-twin", "generic")]
    assert all(r["split"] == "twin" and r["trials"] == 2 and float(r["feature_gap"]) < 1e-9 for r in rows)
    assert gen.measure_twin(index, models, trials=2, seed=0, attempts=12) == rows
