import dataclasses
import inspect
import json

import numpy as np
import pytest

from afford.affordances import generic
from afford.affordances.generic import (
    FEATURES,
    fit_generic,
    leave_one_out,
    load_generic,
    perceived_features,
    save_generic,
)
from afford.affordances.learned import GenericSampler
from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectState, Observation


def _obj(type_="plank", half=(0.2, 0.04, 0.02), pivot=(-0.17, 0.0, 0.0), pose=None, shape="box"):
    pose = pose or Pose.from_xyz_yaw(0.0, 0.0, half[2])
    world_pivot = tuple(np.asarray(pose.position) + pose.rotation() @ np.asarray(pivot))
    return ObjectState("o", type_, pose, half, True, True, shape, world_pivot)


def test_features_come_from_perception_only_never_the_type_name():
    # two objects perceived alike, of different types (one no catalogue has): the same features
    a, b = _obj("plank"), _obj("never_seen_type")
    assert np.array_equal(perceived_features(a), perceived_features(b))
    assert perceived_features(a).shape == (len(FEATURES),)
    # the function takes an ObjectState and nothing else: no catalogue, no simulator
    assert list(inspect.signature(perceived_features).parameters) == ["obj"]
    # and the module reads no catalogue (grip, centre of mass, mass) and no simulator
    source = inspect.getsource(generic)
    assert "afford.config" not in source and "afford.sim" not in source and "pybullet" not in source


def test_features_are_invariant_to_the_objects_pose_and_see_its_pivot_and_shape():
    here = _obj(pose=Pose.from_xyz_yaw(1.0, -2.0, 0.02, 1.1))
    there = _obj(pose=Pose.from_xyz_yaw(-0.5, 0.3, 0.02, -2.0))
    assert np.allclose(perceived_features(here), perceived_features(there))
    f = perceived_features(_obj(pivot=(0.05, 0.0, 0.0), shape="cylinder"))
    named = dict(zip(FEATURES, f, strict=True))
    assert named["pivot_x"] == pytest.approx(0.05) and named["shape_cylinder"] == 1.0
    assert named["shape_box"] == 0.0


def _model(**options):
    rng = np.random.default_rng(0)
    near = perceived_features(_obj(pivot=(-0.17, 0, 0)))
    far = perceived_features(_obj(half=(0.05, 0.05, 0.05), pivot=(0, 0, 0)))
    return fit_generic("drop", {
        "plank": (near, rng.normal(size=(40, 4)) * 0.01 + [-0.4, 0, 0, 0.8]),
        "cube": (far, rng.normal(size=(40, 4)) * 0.01 + [-0.6, 0, 0, 0.8]),
        "rare": (far, np.zeros((2, 4))),  # too few successes: left out
    }, seed=0, budget={"collection": 600}, **options)


def test_draws_follow_the_nearest_training_types_features():
    model = _model(**generic.OLD_OPTIONS)  # a narrow feature bandwidth: the nearest type
    assert model.types == ("plank", "cube") and model.interactions == 600
    rng = np.random.default_rng(1)
    plank_like = model.sample(perceived_features(_obj(pivot=(-0.16, 0, 0))), 200, rng=rng)
    cube_like = model.sample(perceived_features(_obj(half=(0.05, 0.05, 0.05), pivot=(0, 0, 0))), 200, rng=rng)
    assert np.median(plank_like[:, 0]) == pytest.approx(-0.4, abs=0.02)
    assert np.median(cube_like[:, 0]) == pytest.approx(-0.6, abs=0.02)


def test_the_default_feature_bandwidth_pools_the_training_types():
    # the leave-one-type-out choice (16): features a plank's or a cube's apart weigh nearly alike
    near, far = perceived_features(_obj(pivot=(-0.17, 0, 0))), perceived_features(_obj(half=(0.05,) * 3))
    plain = _model(concentration=0.0)
    assert plain.feature_bandwidth == generic.FEATURE_BANDWIDTH == 16.0
    for f in (near, far):
        assert plain.weights(f) == pytest.approx([0.5, 0.5], abs=0.01)
    assert _model(**generic.OLD_OPTIONS).weights(far)[1] > 0.99


def test_the_generic_sampler_serves_a_type_no_model_saw():
    sampler = GenericSampler({}, generic={"drop": _model()})
    obj = _obj("teapot")
    target = Pose.from_xyz_yaw(1.0, 1.0, 0.02, 0.0)
    assert sampler.can(obj, "drop") and not sampler.can(obj, "pickup")
    agent, height = next(sampler.drop_positions(obj, target, Observation((obj,), AgentPose(0, 0, 0)),
                                                rng=np.random.default_rng(0)))
    assert agent.x == pytest.approx(1.0 - 0.4, abs=0.05) and height == pytest.approx(0.82, abs=0.05)


def test_generic_models_round_trip_byte_identically(tmp_path):
    for sub in ("a", "b"):
        save_generic(_model(), tmp_path / sub)
    for name in ("drop.npz", "drop.json"):
        assert (tmp_path / "a/generic" / name).read_bytes() == (tmp_path / "b/generic" / name).read_bytes()
    back = load_generic(tmp_path / "a", ["drop"])["drop"]
    m = _model()
    assert back.types == m.types and np.array_equal(back.params, m.params)
    assert dataclasses.asdict(back)["budget"] == {"collection": 600}
    info = json.loads((tmp_path / "a/generic/drop.json").read_text())
    assert info["features"] == list(FEATURES) and info["interactions"] == 600
    f = perceived_features(_obj())
    assert np.array_equal(back.sample(f, 5, rng=np.random.default_rng(2)),
                          m.sample(f, 5, rng=np.random.default_rng(2)))


def test_leave_one_out_trains_on_every_type_but_the_held_out_one():
    splits = leave_one_out(["cube", "plank", "duck", "cube"])
    assert splits == [("cube", ("plank", "duck")), ("plank", ("cube", "duck")), ("duck", ("cube", "plank"))]
    for held, train in splits:
        assert held not in train
    with pytest.raises(ValueError):
        leave_one_out(["cube"])


def test_drop_draws_move_with_the_queried_objects_pivot():
    # trained on a centre-held type only; an unseen type held 0.1 m behind its centre (x) must be
    # dropped with the agent 0.1 m further back, as the hand's canonical hold implies
    rng = np.random.default_rng(0)
    centre = perceived_features(_obj(pivot=(0.0, 0.0, 0.0)))
    model = fit_generic("drop", {"cube": (centre, rng.normal(size=(40, 4)) * 0.01 + [-0.6, 0, 0, 0.8])},
                        seed=0)
    behind = perceived_features(_obj(pivot=(-0.1, 0.0, 0.0)))
    draws = model.sample(behind, 200, rng=np.random.default_rng(1))
    assert np.median(draws[:, 0]) == pytest.approx(-0.7, abs=0.02)


def test_sharpened_draws_gather_at_the_mixtures_densest_region():
    # one type whose successes are a tight cluster plus a broad scatter: the densest of 32 draws
    # lands in the cluster far more often than a plain mixture draw
    rng = np.random.default_rng(0)
    f = perceived_features(_obj(pivot=(0.0, 0.0, 0.0)))
    tight = rng.normal(size=(60, 4)) * 0.005 + [-0.5, 0.0, 0.0, 0.8]
    broad = rng.normal(size=(60, 4)) * [0.2, 0.2, 0.5, 0.1] + [-0.5, 0.0, 0.0, 0.8]
    data = {"a": (f, np.r_[tight, broad])}
    plain = fit_generic("drop", data, seed=0, sharpen=1, mode=0).sample(f, 300, rng=np.random.default_rng(1))
    sharp = fit_generic("drop", data, seed=0, sharpen=32, mode=0).sample(f, 300, rng=np.random.default_rng(1))

    def near(x):
        return np.mean(np.hypot(x[:, 0] + 0.5, x[:, 1]) < 0.03)

    assert near(sharp) > 0.9 and near(plain) < 0.8


def test_the_mixture_density_is_highest_at_the_training_successes():
    model = _model()
    f = perceived_features(_obj(pivot=(-0.17, 0, 0)))
    z = model.space.to_features(model.params[model.type_index == 0][:5])
    far = z + [0.5, 0.5, 0.0, 0.3]
    assert np.all(model.log_density(f, z) > model.log_density(f, far))


def test_frame_and_sharpening_are_kept_in_the_file_and_checked(tmp_path):
    rng = np.random.default_rng(0)
    f = perceived_features(_obj())
    m = fit_generic("drop", {"a": (f, rng.normal(size=(30, 4)) * 0.01 + [-0.4, 0, 0, 0.8])}, seed=0,
                    sharpen=8, frame="params", feature_bandwidth=1.0)
    save_generic(m, tmp_path)
    back = load_generic(tmp_path, ["drop"])["drop"]
    assert (back.sharpen, back.frame, back.feature_bandwidth) == (8, "params", 1.0)
    with pytest.raises(ValueError):
        fit_generic("drop", {"a": (f, rng.normal(size=(30, 4)))}, seed=0, frame="world")
    with pytest.raises(ValueError):
        fit_generic("drop", {"a": (f, rng.normal(size=(30, 4)))}, seed=0, sharpen=0)


def test_hidden_physics_does_not_reach_the_features_of_an_object_perceived_in_the_world(catalogue):
    # the cube perceived in a real world, then the same box with a hidden mass, friction and
    # restitution changed: perception (and so the generic model) sees no difference
    from afford.affordances.learning import perceived_type
    from afford.config import Catalogue, WorldConfig

    world = WorldConfig()
    cube = catalogue.objects["cube"]
    heavy = cube.model_copy(update={"mass": cube.mass * 20, "friction": 1.2, "restitution": 0.7})
    other = Catalogue(objects={**catalogue.objects, "cube": heavy}, furniture=catalogue.furniture)
    a = perceived_features(perceived_type(catalogue, "cube", world))
    b = perceived_features(perceived_type(other, "cube", world))
    assert np.allclose(a, b, atol=1e-6)
    # the grip, which perception reports as the pivot (AI2-Thor's `position`), does show
    gripped = cube.model_copy(update={"grip": (0.03, 0.0, 0.0)})
    moved = Catalogue(objects={**catalogue.objects, "cube": gripped}, furniture=catalogue.furniture)
    c = dict(zip(FEATURES, perceived_features(perceived_type(moved, "cube", world)), strict=True))
    assert c["pivot_x"] == pytest.approx(0.03, abs=1e-3)


def _two_landings():
    """Two types perceived alike: one lands where it is released (tight), one scatters widely."""
    rng = np.random.default_rng(0)
    f = perceived_features(_obj(pivot=(0.0, 0.0, 0.0)))
    tight = rng.normal(size=(60, 4)) * [0.005, 0.005, 0.01, 0.05] + [-0.5, 0.0, 0.0, 0.8]
    wide = rng.normal(size=(60, 4)) * [0.15, 0.15, 0.01, 0.05] + [-0.5, 0.0, 0.0, 0.8]
    return f, {"tight": (f, tight), "wide": (f, wide)}


def test_concentration_leans_on_the_type_whose_landings_scatter_least():
    f, data = _two_landings()
    plain = fit_generic("drop", data, seed=0, concentration=0.0)
    leaning = fit_generic("drop", data, seed=0, concentration=1.0)
    assert plain.weights(f) == pytest.approx([0.5, 0.5])
    spread = leaning.spreads()
    assert spread[0] < spread[1] / 10
    w = leaning.weights(f)
    assert w[0] == pytest.approx(spread[1] / (spread[0] + spread[1]))
    with pytest.raises(ValueError):
        fit_generic("drop", data, seed=0, concentration=-1.0)


def test_selection_validates_each_candidate_on_types_left_out_of_its_training():
    f, data = _two_landings()
    data["third"] = (f + 0.1, data["tight"][1])
    fits = generic.selection_fits("drop", data, generic.SELECTION_CANDIDATES[:2], seed=0)
    assert [(c, held) for c, held, _ in fits] == [(c, t) for c in (0, 1) for t in data]
    for c, held, model in fits:
        assert held not in model.types and len(model.types) == 2
        assert model.feature_bandwidth == generic.SELECTION_CANDIDATES[c]["feature_bandwidth"]


def test_selection_keeps_the_best_pooled_candidate_counts_its_trials_and_writes_why(tmp_path):
    f, data = _two_landings()
    cands = ({"feature_bandwidth": 0.5, "concentration": 0.0}, {"feature_bandwidth": 4.0, "concentration": 1.0},
             {"feature_bandwidth": 2.0, "concentration": 0.0})
    results = {(0, "tight"): (3, 10), (0, "wide"): (4, 10), (1, "tight"): (9, 10), (1, "wide"): (2, 10),
               (2, "tight"): (5, 10), (2, "wide"): (6, 10)}
    model = generic.select_options("drop", data, results, cands, seed=0, budget={"collection": 300})
    # 7, 11 and 11 of 20: the tie between the last two goes to the earlier one
    assert model.selection["successes"] == [7, 11, 11] and model.selection["trials"] == [20, 20, 20]
    assert model.selection["chosen"] == 1 and (model.feature_bandwidth, model.concentration) == (4.0, 1.0)
    assert model.budget == {"collection": 300, "selection": 60} and model.interactions == 360
    assert model.types == ("tight", "wide")  # the chosen options fitted on every type
    for sub in ("a", "b"):
        save_generic(generic.select_options("drop", data, results, cands, seed=0,
                                            budget={"collection": 300}), tmp_path / sub)
    assert (tmp_path / "a/generic/drop.json").read_bytes() == (tmp_path / "b/generic/drop.json").read_bytes()
    back = load_generic(tmp_path / "a", ["drop"])["drop"]
    assert back.selection == model.selection and back.concentration == model.concentration


def test_low_release_fits_only_each_types_lowest_releases():
    rng = np.random.default_rng(0)
    f = perceived_features(_obj(pivot=(0.0, 0.0, 0.0)))
    x = np.c_[rng.normal(size=(80, 3)) * 0.01 + [-0.5, 0.0, 0.0], rng.uniform(0.6, 1.2, 80)]
    full = fit_generic("drop", {"a": (f, x)}, seed=0)
    low = fit_generic("drop", {"a": (f, x)}, seed=0, low_release=0.25)
    assert full.params.shape[0] == 80 and low.params.shape[0] == 20
    assert low.params[:, 3].max() <= np.sort(x[:, 3])[19] + 1e-12
    assert np.all(low.sample(f, 50, rng=np.random.default_rng(1))[:, 3] < 0.85)
    # a type with few successes keeps enough for a kernel
    few = fit_generic("drop", {"a": (f, x[:12])}, seed=0, low_release=0.25)
    assert few.params.shape[0] >= generic.min_points(4)
    with pytest.raises(ValueError):
        fit_generic("drop", {"a": (f, x)}, seed=0, low_release=0.0)


def _cluster(rng, centre, sd, n=80):
    return rng.normal(size=(n, 4)) * [sd, sd, 0.05, 0.0] + [*centre, 0.0, 0.8]


def test_the_mode_stage_pulls_draws_to_where_the_landings_centre():
    # one type whose landings scatter about (-0.5, 0): shifted draws sit far nearer that centre
    rng = np.random.default_rng(0)
    f = perceived_features(_obj(pivot=(0.0, 0.0, 0.0)))
    data = {"a": (f, _cluster(rng, (-0.5, 0.0), 0.05))}
    plain = fit_generic("drop", data, seed=0, sharpen=1, mode=0).sample(f, 200, rng=np.random.default_rng(1))
    moded = fit_generic("drop", data, seed=0, sharpen=1, mode=2.0).sample(f, 200, rng=np.random.default_rng(1))

    def miss(x):
        return np.median(np.hypot(x[:, 0] + 0.5, x[:, 1]))

    assert miss(moded) < miss(plain) / 3
    unshifted = fit_generic("drop", data, seed=0, sharpen=1, mode=0)._mixture_draws(
        np.ones(1), 200, np.random.default_rng(1))
    assert np.allclose(fit_generic("drop", data, seed=0, sharpen=1, mode=0).space.from_features(unshifted), plain)
    with pytest.raises(ValueError):
        fit_generic("drop", data, seed=0, mode=-1.0)


def test_the_mode_follows_the_queried_objects_own_mixture_and_stays_local():
    # two types with different features and landing centres: a narrow feature bandwidth sends an
    # object like "near" to its centre, and a narrow kernel keeps each draw on its own mode
    rng = np.random.default_rng(0)
    near, far = perceived_features(_obj(pivot=(0.0, 0.0, 0.0))), perceived_features(_obj(half=(0.05, 0.05, 0.05), pivot=(0.0, 0.0, 0.0)))
    data = {"near": (near, _cluster(rng, (-0.5, 0.0), 0.03)), "far": (far, _cluster(rng, (-0.8, 0.0), 0.03))}
    model = fit_generic("drop", data, seed=0, sharpen=1, mode=1.0, feature_bandwidth=0.1, concentration=0.0)
    space = model.space  # the model's frame is the hand point: map the rows in and out

    def shifted(m, f, rows):
        return space.from_features(m.toward_mode(f, space.to_features(np.array(rows))))

    z = shifted(model, near, [[-0.48, 0.01, 0.0, 0.8]])
    assert z[0, 0] == pytest.approx(-0.5, abs=0.01)
    pooled = fit_generic("drop", data, seed=0, sharpen=1, mode=1.0, feature_bandwidth=100.0, concentration=0.0)
    both = shifted(pooled, near, [[-0.52, 0.0, 0.0, 0.8], [-0.78, 0.0, 0.0, 0.8]])
    assert both[0, 0] == pytest.approx(-0.5, abs=0.03) and both[1, 0] == pytest.approx(-0.8, abs=0.03)


def test_the_mode_stage_is_chosen_on_top_of_the_options_counted_and_kept_in_the_file(tmp_path):
    f, data = _two_landings()
    base = {"feature_bandwidth": 4.0, "concentration": 1.0}
    fits = generic.selection_fits("drop", data, generic.MODE_CANDIDATES, seed=0, base=base)
    assert {(m.mode, m.feature_bandwidth) for _, _, m in fits} == {(0.0, 4.0), (1.0, 4.0), (2.0, 4.0)}
    results = {(0, "tight"): (3, 10), (0, "wide"): (4, 10), (1, "tight"): (5, 10), (1, "wide"): (5, 10),
               (2, "tight"): (6, 10), (2, "wide"): (4, 10)}
    model = generic.select_options("drop", data, results, generic.MODE_CANDIDATES, seed=0,
                                   budget={"collection": 300, "selection": 60}, base=base, stage="mode")
    assert model.mode == 1.0 and (model.feature_bandwidth, model.concentration) == (4.0, 1.0)
    assert model.budget == {"collection": 300, "selection": 60, "mode": 60}
    assert model.mode_selection["successes"] == [7, 10, 10] and model.selection is None
    save_generic(model, tmp_path)
    back = load_generic(tmp_path, ["drop"])["drop"]
    assert back.mode == 1.0 and back.mode_selection == model.mode_selection
    meta = json.loads((tmp_path / "generic/drop.json").read_text())
    del meta["mode"]  # a file from before the stage: its draws are used as drawn
    (tmp_path / "generic/drop.json").write_text(json.dumps(meta))
    assert load_generic(tmp_path, ["drop"])["drop"].mode == 0.0
    with pytest.raises(ValueError):
        generic.select_options("drop", data, results, generic.MODE_CANDIDATES, seed=0, stage="other")


def test_an_adapted_model_leans_on_the_objects_own_successes_as_they_accumulate():
    rng = np.random.default_rng(0)
    f = perceived_features(_obj(pivot=(0.0, 0.0, 0.0)))
    prior = fit_generic("drop", {"a": (f, _cluster(rng, (-0.5, 0.0), 0.02)),
                                 "b": (f, _cluster(rng, (-0.5, 0.02), 0.02))}, seed=0,
                        budget={"collection": 300}, sharpen=1)  # plain draws: shares show as rates
    own = _cluster(rng, (-0.5, 0.15), 0.01, n=20)  # this object topples 15 cm to one side
    few, many = generic.adapted(prior, f, own[:3], trials=10), generic.adapted(prior, f, own, trials=50)
    assert few.weights(f)[-1] == pytest.approx(3 / 8) and many.weights(f)[-1] == pytest.approx(20 / 25)
    assert many.types[-1] == generic.OWN and many.budget == {"collection": 300, "adapt": 50}

    def sideways(m):
        return np.mean(m.sample(f, 200, rng=np.random.default_rng(1))[:, 1] > 0.1)

    assert sideways(prior) < 0.05 < sideways(few) < sideways(many)
    none = generic.adapted(prior, f, np.empty((0, 4)), trials=10)
    assert none.types == prior.types and none.budget["adapt"] == 10
    assert np.array_equal(none.sample(f, 20, rng=np.random.default_rng(2)),
                          prior.sample(f, 20, rng=np.random.default_rng(2)))


def test_adapting_keeps_the_priors_weights_among_the_training_types():
    # the object's own row must not reshape the prior: its training types keep their relative
    # weights (the features' spread is the training types'); rescale=True is the model before
    prior = _model(feature_bandwidth=0.5, concentration=0.0)
    f = perceived_features(_obj(half=(0.5, 0.3, 0.3), pivot=(0.1, 0.0, 0.0)))  # far from both
    own = np.random.default_rng(3).normal(size=(10, 4)) * 0.01 + [-0.5, 0.1, 0, 0.8]
    kept = generic.adapted(prior, f, own, trials=20)
    old = generic.adapted(prior, f, own, trials=20, rescale=True)
    w = kept.weights(f)
    assert w[-1] == pytest.approx(10 / 15)
    assert np.allclose(w[:-1] / w[:-1].sum(), prior.weights(f))
    assert np.allclose(kept._scale(), prior._scale())
    wo = old.weights(f)
    assert not np.allclose(wo[:-1] / wo[:-1].sum(), prior.weights(f), atol=1e-3)


def test_learn_generic_counts_the_height_probes_of_the_collections_it_reuses():
    from afford.affordances.collection import Collection
    from afford.affordances.learning import learn_generic
    from afford.config import WorldConfig, load_catalogue

    rng = np.random.default_rng(0)

    def data(t, n, probe):
        params = rng.normal(size=(n, 4)) * 0.01 + [-0.5, 0, 0, 0.8]
        proposal = {"height_probe": {"trials": probe}} if probe else {}
        return Collection(t, "drop", params, np.ones(n, dtype=bool), proposal)

    collections = {("cube", "drop"): data("cube", 30, 0), ("tallbox", "drop"): data("tallbox", 40, 200)}
    models = learn_generic(load_catalogue(), None, types=["cube", "tallbox"], actions=["drop"],
                           world=WorldConfig(), collections=collections)
    assert models["drop"].budget == {"collection": 70, "heights": 200}
    assert models["drop"].interactions == 270


def test_support_release_gives_a_taller_object_the_training_types_hand_height():
    # a short type released with the hand at 0.75 m (dz = 0.75 - its half height 0.02): "support"
    # keeps the hand's 0.75 m for a taller object (dz = 0.75 - 0.09), "centre" its dz (0.73)
    rng = np.random.default_rng(0)
    short = perceived_features(_obj(half=(0.05, 0.05, 0.02), pivot=(0, 0, 0)))
    tall = perceived_features(_obj(half=(0.05, 0.05, 0.09), pivot=(0, 0, 0)))
    data = {"short": (short, np.c_[rng.normal(size=(40, 3)) * 0.01 + [-0.5, 0, 0], np.full(40, 0.73)])}
    for release, dz in (("support", 0.66), ("centre", 0.73)):
        model = fit_generic("drop", data, seed=0, release=release)
        draws = model.sample(tall, 20, rng=np.random.default_rng(1))
        assert np.allclose(draws[:, 3], dz)
        assert np.allclose(model.sample(short, 5, rng=np.random.default_rng(1))[:, 3], 0.73)
        own = generic.adapted(model, tall, draws[:10], trials=10)  # the object's own dz back as given
        assert np.allclose(own.sample(tall, 5, rng=np.random.default_rng(2))[:, 3], dz)
    with pytest.raises(ValueError):
        fit_generic("drop", data, seed=0, release="floor")
