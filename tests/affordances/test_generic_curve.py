import numpy as np

from afford.affordances.curve import learning_curve, plot_curve, read_curve_csv, write_curve_csv
from afford.affordances.generic import fit_generic, perceived_features
from afford.affordances.learning import perceived_type


def test_the_curve_has_a_flat_generic_line_measured_on_the_same_trials(tmp_path, catalogue, world):
    from afford.affordances.collection import collect

    data = collect(catalogue, "brick", "drop", 60, seed=0, world=world)
    features = perceived_features(perceived_type(catalogue, "brick", world))
    model = fit_generic("drop", {"brick": (features, data.successes())}, seed=0, sharpen=8)
    points = learning_curve(catalogue, ["cube"], actions=("drop",), sizes=(10, 20), seed=0,
                            eval_trials=10, world=world, select_trials=5,
                            generic={("cube", "drop"): model})
    assert all(p.generic is not None and p.generic.trials == p.hand.trials == 10 for p in points)
    assert len({p.generic.successes for p in points}) == 1  # it does not learn from cube's attempts
    back = read_curve_csv(write_curve_csv(points, tmp_path / "c.csv"))
    assert [p.generic.rate for p in back] == [p.generic.rate for p in points]
    assert plot_curve(back, tmp_path / "c.png").read_bytes()[:4] == b"\x89PNG"
    # without a generic model the column stays empty and reads back as None
    plain = learning_curve(catalogue, ["cube"], actions=("drop",), sizes=(10,), seed=0,
                           eval_trials=5, world=world, select_trials=5)
    assert read_curve_csv(write_curve_csv(plain, tmp_path / "p.csv"))[0].generic is None
    assert np.isfinite(points[0].generic.rate)
