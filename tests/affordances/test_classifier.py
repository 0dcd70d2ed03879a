import json

import numpy as np
import pytest

from afford.affordances.classifier import MIN_EACH, SuccessClassifier, fit_classifier
from afford.affordances.files import read_model, save_model
from afford.affordances.model import fit_model

ANGULAR = (False, False, True, False)


def _trials(seed=0, n=400):
    """Drop-like trials: success near (dx, dy) = (0.6, 0) released low, whatever the yaw."""
    rng = np.random.default_rng(seed)
    x = np.column_stack([rng.uniform(0.3, 0.9, n), rng.uniform(-0.3, 0.3, n),
                         rng.uniform(-np.pi, np.pi, n), rng.uniform(0.7, 1.3, n)])
    near = np.hypot(x[:, 0] - 0.6, x[:, 1]) < 0.1
    return x, near & (rng.uniform(size=n) < 1.4 - x[:, 3])


def test_the_classifier_ranks_likely_successes_above_unlikely_ones():
    clf = fit_classifier(*_trials(), ANGULAR)
    good, far, high = [0.6, 0.0, 1.0, 0.75], [0.35, 0.25, 1.0, 0.75], [0.6, 0.0, 1.0, 1.3]
    p = clf.probability(np.array([good, far, high]))
    assert p[0] > 100 * p[1] and p[0] > 3 * p[2]  # a ranking, not a calibrated rate


def test_the_same_trials_give_bit_identical_weights():
    a, b = fit_classifier(*_trials(), ANGULAR), fit_classifier(*_trials(), ANGULAR)
    assert a.weights.tobytes() == b.weights.tobytes()
    assert fit_classifier(*_trials(seed=1), ANGULAR).weights.tobytes() != a.weights.tobytes()


def test_no_classifier_without_enough_successes_and_failures():
    x, y = _trials()
    assert fit_classifier(x, np.zeros(len(y), dtype=bool), ANGULAR) is None
    few = np.zeros(len(y), dtype=bool)
    few[: MIN_EACH - 1] = True
    assert fit_classifier(x, few, ANGULAR) is None


def test_angles_are_features_on_the_circle():
    x, y = _trials()
    clf = fit_classifier(x, y, ANGULAR)
    turned = x.copy()
    turned[:, 2] += 2 * np.pi
    np.testing.assert_allclose(clf.logit(turned), clf.logit(x), atol=1e-9)


def test_a_ranked_model_keeps_the_draw_the_classifier_likes_and_survives_its_files(
        tmp_path, catalogue, world):
    x, y = _trials()
    clf = fit_classifier(x, y, ANGULAR)
    model = fit_model("plank", "drop", x[y], len(y), seed=0, catalogue=catalogue, world=world)
    from dataclasses import replace

    ranked = replace(model, sharpen=16, ranker="classifier", classifier=clf)
    plain = replace(model, sharpen=1)
    draws_ranked = ranked.sample(200, rng=np.random.default_rng(0))
    draws_plain = plain.sample(200, rng=np.random.default_rng(0))
    assert clf.probability(draws_ranked).mean() > clf.probability(draws_plain).mean() + 0.05
    save_model(ranked, tmp_path)
    back = read_model(tmp_path, "plank", "drop")
    assert back.ranker == "classifier" and back.classifier.weights.tobytes() == clf.weights.tobytes()
    np.testing.assert_array_equal(back.sample(20, rng=np.random.default_rng(3)),
                                  ranked.sample(20, rng=np.random.default_rng(3)))
    info = json.loads((tmp_path / "plank.drop.json").read_text())
    assert info["classifier"]["trials"] == len(y)


def _saved_with(tmp_path, catalogue, world, **fields):
    """A plank drop model saved to tmp_path, its JSON then edited to hold `fields`."""
    x, y = _trials()
    save_model(fit_model("plank", "drop", x[y], len(y), seed=0, catalogue=catalogue, world=world),
               tmp_path)
    path = tmp_path / "plank.drop.json"
    info = json.loads(path.read_text())
    info.update(fields)
    path.write_text(json.dumps(info))


def test_an_unknown_ranker_in_a_file_is_a_model_error(tmp_path, catalogue, world):
    from afford.affordances.model import ModelError

    _saved_with(tmp_path, catalogue, world, ranker="oracle")
    with pytest.raises(ModelError, match="ranker"):
        read_model(tmp_path, "plank", "drop")


def test_the_classifier_is_a_function_of_parameters_alone():
    # what it sees is the proposal's parameters: nothing about the simulator can reach it
    assert set(SuccessClassifier.__dataclass_fields__) == {
        "angular", "mean", "scale", "weights", "trials", "successes"}


def test_a_model_learned_over_another_feature_map_is_a_model_error(tmp_path, catalogue, world):
    from afford.affordances.model import ModelError

    _saved_with(tmp_path, catalogue, world, kde_feature_map="identity")  # the first pass's drop models
    with pytest.raises(ModelError, match="re-run"):
        read_model(tmp_path, "plank", "drop")
