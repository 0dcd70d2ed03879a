"""Ranking a pickup KDE's draws by a classifier fitted on the collection's attempts."""

from dataclasses import replace

import numpy as np

from afford.affordances.collection import Collection
from afford.affordances.learning import attempt_ranked
from afford.affordances.model import fit_model
from afford.config import WorldConfig


def _collection(n=400, seed=0):
    """Pickup-like attempts: success within 1 m of the object (a hard edge), any heading."""
    rng = np.random.default_rng(seed)
    r, theta = 2.0 * np.sqrt(rng.uniform(size=n)), rng.uniform(-np.pi, np.pi, n)
    x = np.column_stack([r * np.cos(theta), r * np.sin(theta), rng.uniform(-np.pi, np.pi, n)])
    return Collection("cube", "pickup", x, r < 1.0)


def _model(catalogue, data):
    from afford.affordances.kde import BandwidthSelection

    model = fit_model("cube", "pickup", data.successes(), data.attempts, seed=0, catalogue=catalogue,
                      world=WorldConfig())
    return replace(model, bandwidth=BandwidthSelection(0.5, np.nan, np.nan, "test", (), ()))


def test_ranked_draws_stay_inside_the_success_region_more_often_than_plain_draws(catalogue):
    data = _collection()
    model = _model(catalogue, data)
    ranked = attempt_ranked(model, data, 8)
    assert ranked.ranker == "classifier" and ranked.sharpen == 8
    assert ranked.classifier.trials == data.attempts  # fitted on every attempt, failures included
    inside = {}
    for name, m in (("plain", model), ("ranked", ranked)):
        x = m.sample(400, rng=np.random.default_rng(1))
        inside[name] = float(np.mean(np.hypot(x[:, 0], x[:, 1]) < 1.0))
    assert inside["ranked"] > inside["plain"] + 0.05


def test_no_ranking_without_failures_to_learn_from_or_with_k_zero(catalogue):
    data = _collection()
    model = _model(catalogue, data)
    assert attempt_ranked(model, data, 0) is model
    no_failures = Collection("cube", "pickup", data.params, np.ones(data.attempts, dtype=bool))
    assert attempt_ranked(model, no_failures, 8) is model


def test_the_learning_benchmark_fits_the_attempts_classifier_once_and_ranks_by_it(monkeypatch):
    import afford.affordances.classifier as classifier_module
    import afford.affordances.learning as learning
    from afford.benchmarks.learning import measure_type

    fitted = []
    real = classifier_module.fit_classifier

    def counted(x, y, angular):
        fitted.append(len(y))
        return real(x, y, angular)

    monkeypatch.setattr(classifier_module, "fit_classifier", counted)
    monkeypatch.setattr(learning, "fit_classifier", counted)
    rows = measure_type("cube", actions=("pickup",), trials=3, attempts=30, enough=None, select_trials=3,
                        options=("chosen", "attempts8"))
    # one fit on the 30 attempts (the ranking's, reused for "attempts8"); the other is the
    # selection trials' classifier (6 candidates x 3 trials)
    assert sorted(fitted) == [18, 30]
    chosen = {r["sampler"]: r for r in rows}["chosen"]
    assert chosen["chosen"].startswith("classifier")
