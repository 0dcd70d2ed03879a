import json
import subprocess
import sys
import zipfile

import numpy as np
import pytest

from afford.affordances.models import (
    ModelError,
    ModelStatus,
    ensure_models,
    fit_model,
    learn_models,
    load_models,
    model_paths,
    read_model,
    save_model,
)
from afford.config import Catalogue, ConfigError, WorldConfig


def _synthetic_model(catalogue, world, n=40, seed=0, action="drop"):
    rng = np.random.default_rng(seed)
    d = 4 if action == "drop" else 3
    data = np.c_[rng.normal(-0.45, 0.02, n), rng.normal(0, 0.02, n), rng.normal(0, 0.03, n)]
    if d == 4:
        data = np.c_[data, rng.uniform(0.05, 0.4, n)]
    return fit_model("cube", action, data, 3 * n, seed=seed, catalogue=catalogue, world=world)


def test_models_round_trip_through_their_files(tmp_path, catalogue, world):
    model = _synthetic_model(catalogue, world)
    save_model(model, tmp_path)
    back = load_models(tmp_path, catalogue, world=world)[("cube", "drop")]
    assert np.array_equal(back.successes, model.successes)
    assert back.bandwidth == model.bandwidth and back.attempts == model.attempts
    assert (back.type_hash, back.catalogue_hash, back.seed) == (model.type_hash, model.catalogue_hash, 0)
    a = model.sample(5, rng=np.random.default_rng(3))
    b = back.sample(5, rng=np.random.default_rng(3))
    assert np.array_equal(a, b)


def test_model_files_hold_no_pickle_and_load_with_allow_pickle_false(tmp_path, catalogue, world):
    npz, meta = save_model(_synthetic_model(catalogue, world), tmp_path)
    with np.load(npz, allow_pickle=False) as data:
        assert data["successes"].dtype == np.float64
    info = json.loads(meta.read_text())
    for key in ("object_type", "action", "parameters", "frame", "attempts", "successes",
                "bandwidth", "seed", "catalogue_hash", "afford_version"):
        assert key in info


def test_same_data_gives_byte_identical_files(tmp_path, catalogue, world):
    for sub in ("a", "b"):
        save_model(_synthetic_model(catalogue, world), tmp_path / sub)
    for name in ("cube.drop.npz", "cube.drop.json"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


def test_a_missing_data_file_is_a_clear_error(tmp_path, catalogue, world):
    npz, _ = save_model(_synthetic_model(catalogue, world), tmp_path)
    npz.unlink()
    with pytest.raises(ModelError, match="cube.drop.npz: model file missing"):
        load_models(tmp_path, catalogue)


@pytest.mark.parametrize("which", ["npz", "json"])
def test_a_corrupt_model_file_is_a_clear_error(tmp_path, catalogue, world, which):
    npz, meta = save_model(_synthetic_model(catalogue, world), tmp_path)
    target = npz if which == "npz" else meta
    target.write_bytes(target.read_bytes()[:40])
    with pytest.raises(ModelError, match=rf"cube\.drop\.{which}: corrupt"):
        load_models(tmp_path, catalogue)
    assert issubclass(ModelError, ConfigError)


def test_a_data_file_with_the_wrong_shape_is_a_clear_error(tmp_path, catalogue, world):
    npz, _ = save_model(_synthetic_model(catalogue, world), tmp_path)
    with zipfile.ZipFile(npz, "w") as zf, zf.open("successes.npy", "w") as fh:
        np.lib.format.write_array(fh, np.zeros((3, 4)))
    with pytest.raises(ModelError, match="expected 40 finite rows"):
        read_model(tmp_path, "cube", "drop")


def test_a_missing_or_empty_models_dir_is_a_clear_error(tmp_path, catalogue):
    with pytest.raises(ModelError, match="does not exist; run `afford learn --out"):
        load_models(tmp_path / "nope", catalogue)
    with pytest.raises(ModelError, match="holds no affordance model"):
        load_models(tmp_path, catalogue)


def test_a_stale_model_names_its_type_unless_allowed(tmp_path, catalogue, world, caplog):
    save_model(_synthetic_model(catalogue, world), tmp_path)
    data = catalogue.model_dump()
    data["objects"]["cube"]["mass"] = 0.9
    changed = Catalogue.model_validate(data)
    with pytest.raises(ModelError, match="stale models for cube"):
        load_models(tmp_path, changed)
    assert load_models(tmp_path, changed, allow_stale=True)
    assert "stale" in caplog.text
    with pytest.raises(ModelError, match="world config changed"):
        load_models(tmp_path, catalogue, world=WorldConfig(release_noise=0.2))


def test_editing_another_type_does_not_make_a_model_stale(tmp_path, catalogue, world):
    save_model(_synthetic_model(catalogue, world), tmp_path)
    data = catalogue.model_dump()
    data["objects"]["plank"]["mass"] = 0.9
    assert ("cube", "drop") in load_models(tmp_path, Catalogue.model_validate(data), world=world)


def test_too_few_successes_make_the_action_impossible(tmp_path, catalogue, world):
    model = fit_model("cube", "pickup", np.zeros((3, 3)), 100, seed=0, catalogue=catalogue, world=world)
    assert model.status is ModelStatus.IMPOSSIBLE and model.bandwidth is None
    save_model(model, tmp_path)
    assert not load_models(tmp_path, catalogue)[("cube", "pickup")].possible


def test_a_given_models_dir_that_does_not_exist_is_an_error_not_a_relearn(tmp_path):
    with pytest.raises(ModelError, match="does not exist; run `afford learn --out"):
        ensure_models(tmp_path / "missing")
    assert not (tmp_path / "missing").exists()


def test_the_default_dir_is_learned_on_first_use_and_then_reused(tmp_path, monkeypatch, catalogue):
    small = Catalogue(objects={"cube": catalogue.objects["cube"]}, furniture=catalogue.furniture)
    monkeypatch.setenv("AFFORD_MODELS", str(tmp_path / "default"))
    said = []

    class Console:
        def print(self, msg):
            said.append(msg)

    path = ensure_models(None, console=Console(), attempts=40, catalogue=small)
    assert path == tmp_path / "default" and "learning affordance models for cube" in said[0]
    assert set(load_models(path, small)) == {("cube", "pickup"), ("cube", "drop")}
    stamp = model_paths(path, "cube", "drop")[0].stat().st_mtime_ns
    ensure_models(None, console=Console(), attempts=40, catalogue=small)
    assert len(said) == 1 and model_paths(path, "cube", "drop")[0].stat().st_mtime_ns == stamp


def test_same_seed_learns_byte_identical_files(tmp_path, catalogue):
    for sub in ("a", "b"):
        learn_models(catalogue, tmp_path / sub, types=["plank"], attempts=60, seed=7, select_trials=20)
    names = sorted(p.name for p in (tmp_path / "a").iterdir())
    assert names == ["plank.drop.json", "plank.drop.npz", "plank.pickup.json", "plank.pickup.npz"]
    for name in names:
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


def test_loading_models_does_not_import_pybullet(tmp_path, catalogue, world):
    save_model(_synthetic_model(catalogue, world), tmp_path)
    code = (
        "import sys\nfrom afford.config import load_catalogue\n"
        "from afford.affordances.models import load_models\n"
        f"load_models({str(tmp_path)!r}, load_catalogue())\n"
        "assert 'pybullet' not in sys.modules\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_the_budget_counts_every_simulated_trial_and_survives_the_files(tmp_path, catalogue, world):
    from afford.affordances.learning import MODE_CANDIDATES, SHARPEN_CANDIDATES
    from afford.affordances.models import SUCCESS_MULTIPLIERS, learn_model

    model = learn_model(catalogue, "cube", "drop", attempts=30, seed=0, world=world, select_trials=7,
                        rank=False, probe_stop="exhaustive")  # every band's drops (a sequential probe's: tested apart)
    assert model.possible and model.sharpen in SHARPEN_CANDIDATES
    # 30 collection attempts, then 7 validation trials per bandwidth candidate, per sharpening
    # candidate if there are several to choose from (one is used without a trial), and per
    # mean-shift candidate
    selection = 7 * len(SUCCESS_MULTIPLIERS)
    sharpen = 7 * len(SHARPEN_CANDIDATES) if len(SHARPEN_CANDIDATES) > 1 else 0
    mode = 7 * len(MODE_CANDIDATES)
    # and the height probe's drops (HEIGHT_BANDS bands), when the default heights are chosen
    from afford.actions.drop import HEIGHT_BANDS
    from afford.affordances.collection import HEIGHT_PROBE_ATTEMPTS
    from afford.affordances.learning import DEFAULT_DROP_HEIGHTS

    heights = HEIGHT_BANDS * HEIGHT_PROBE_ATTEMPTS if DEFAULT_DROP_HEIGHTS == "chosen" else 0
    expected = {"collection": 30, "selection": selection, "mode": mode,
                **({"sharpen": sharpen} if sharpen else {}), **({"heights": heights} if heights else {})}
    assert dict(model.budget) == expected
    assert model.interactions == 30 + selection + sharpen + mode + heights
    save_model(model, tmp_path)
    info = json.loads(model_paths(tmp_path, "cube", "drop")[1].read_text())
    assert info["interactions"] == model.interactions and info["budget"] == dict(model.budget)
    back = read_model(tmp_path, "cube", "drop")
    assert back.budget == model.budget and back.sharpen == model.sharpen
    assert back.refinement == model.refinement and back.mode == model.mode


def test_a_loglik_bandwidth_costs_only_the_collection(catalogue, world):
    from afford.affordances.models import learn_model

    model = learn_model(catalogue, "cube", "drop", attempts=30, seed=0, world=world, criterion="loglik",
                        drop_heights="object")  # no height probe: its trials are counted apart
    assert dict(model.budget) == {"collection": 30} and model.interactions == 30
    probed = learn_model(catalogue, "cube", "drop", attempts=30, seed=0, world=world, criterion="loglik",
                         drop_heights="chosen")
    assert dict(probed.budget) == {"collection": 30, "heights": probed.proposal["height_probe"]["trials"]}


def test_sharpened_draws_concentrate_on_the_density_mode(catalogue, world):
    from dataclasses import replace

    model = _synthetic_model(catalogue, world, n=60)
    plain = model.sample(400, rng=np.random.default_rng(0))
    sharp = replace(model, sharpen=16).sample(400, rng=np.random.default_rng(0))
    assert sharp.shape == plain.shape
    spread = lambda x: float(np.std(x[:, 0]))  # noqa: E731
    assert spread(sharp) < 0.7 * spread(plain)
    assert abs(np.median(sharp[:, 0]) - (-0.45)) < 0.02


def test_a_scorer_that_saw_no_trial_has_no_successful_draws(catalogue, world):
    from afford.affordances.evaluation import SuccessScorer

    scorer = SuccessScorer(catalogue, "cube", "drop", trials=5, seed=0, world=world)
    assert scorer.successful_draws().shape == (0, 4)


def test_learning_types_in_two_processes_writes_the_same_bytes_as_one(tmp_path, catalogue):
    for sub, jobs in (("one", 1), ("two", 2)):
        learn_models(catalogue, tmp_path / sub, types=["plank", "cube"], attempts=30, seed=3,
                     select_trials=5, jobs=jobs)
    names = sorted(p.name for p in (tmp_path / "one").iterdir())
    assert len(names) == 8 and names == sorted(p.name for p in (tmp_path / "two").iterdir())
    for name in names:
        assert (tmp_path / "one" / name).read_bytes() == (tmp_path / "two" / name).read_bytes()


def test_learned_models_come_back_in_type_then_action_order_from_a_pool(tmp_path, catalogue):
    models = learn_models(catalogue, tmp_path, types=["slab", "cube"], actions=["drop"],
                          attempts=20, seed=0, select_trials=3, jobs=2)
    assert [(m.object_type, m.action) for m in models] == [("slab", "drop"), ("cube", "drop")]


def test_a_collection_stops_at_enough_successes_and_is_a_prefix_of_the_full_one(catalogue, world):
    from afford.affordances.collection import collect

    full = collect(catalogue, "brick", "drop", 40, seed=1, world=world)
    short = collect(catalogue, "brick", "drop", 40, seed=1, world=world, enough=10)
    assert int(short.success.sum()) == 10 and short.success[-1]
    assert short.attempts < full.attempts
    np.testing.assert_array_equal(short.params, full.params[: short.attempts])
    np.testing.assert_array_equal(short.success, full.success[: short.attempts])


def test_the_budget_counts_the_attempts_an_early_stopped_collection_made(tmp_path, catalogue, world):
    models = learn_models(catalogue, tmp_path, types=["brick"], actions=["drop"], attempts=60,
                          seed=0, world=world, select_trials=4, enough=12)
    (model,) = models
    assert model.n_successes == 12 and model.attempts == model.budget["collection"] < 60


def test_the_budget_counts_the_classifier_candidates_trials(catalogue, world):
    from afford.affordances.learning import CLASSIFIER_CANDIDATES, SHARPEN_CANDIDATES
    from afford.affordances.models import SUCCESS_MULTIPLIERS, learn_model

    model = learn_model(catalogue, "plank", "drop", attempts=60, seed=0, world=world, select_trials=20,
                        rank=True)
    assert model.budget["selection"] == 20 * len(SUCCESS_MULTIPLIERS)
    # the classifier is offered when the selection's trials hold enough successes and failures:
    # then every option (sharpenings and rankings) is measured on 20 "sharpen" trials
    options = len(SHARPEN_CANDIDATES) + len(CLASSIFIER_CANDIDATES)
    offered = model.budget.get("sharpen", 0) == 20 * options
    assert offered or model.budget.get("sharpen", 0) == (
        20 * len(SHARPEN_CANDIDATES) if len(SHARPEN_CANDIDATES) > 1 else 0)
    assert (model.ranker == "classifier") <= offered  # chosen only if it was measured
    assert (model.classifier is not None) == (model.ranker == "classifier")
    assert model.interactions == sum(model.budget.values())


def test_one_sharpening_candidate_is_used_without_a_trial(catalogue, world):
    from afford.affordances.learning import sharpened
    from afford.affordances.models import learn_model

    model = learn_model(catalogue, "cube", "drop", attempts=30, seed=0, world=world, select_trials=5,
                        rank=False)
    before = dict(model.budget)
    one = sharpened(model, catalogue, select_trials=5, seed=0, world=world, candidates=(16,))
    assert one.sharpen == 16 and dict(one.budget) == before
    two = sharpened(model, catalogue, select_trials=5, seed=0, world=world, candidates=(1, 16))
    assert two.budget["sharpen"] == 10 and two.interactions == one.interactions + 10
