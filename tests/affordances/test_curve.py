from afford.affordances.curve import learning_curve, plot_curve, read_curve_csv, write_curve_csv


def test_the_learning_curve_is_written_read_back_and_plotted(tmp_path, catalogue, world):
    points = learning_curve(catalogue, ["cube"], actions=("drop",), sizes=(10, 20), seed=0,
                            eval_trials=10, world=world, select_trials=5)
    assert [(p.attempts, p.hand.trials) for p in points] == [(10, 10), (20, 10)]
    csv_path = write_curve_csv(points, tmp_path / "curve.csv")
    back = read_curve_csv(csv_path)
    assert [(p.attempts, p.learned.rate, p.hand.rate, p.careful.rate, p.interactions)
            for p in back] == [
        (p.attempts, p.learned.rate, p.hand.rate, p.careful.rate, p.interactions) for p in points
    ]
    # careful learns nothing: one flat line, measured on the same trials as the others
    assert len({(p.careful.successes, p.careful.trials) for p in points}) == 1
    assert points[0].careful.trials == points[0].hand.trials
    # the budget of a point counts its attempts and, for a possible model, its validation trials
    for p in points:
        assert p.interactions >= p.attempts and (p.interactions > p.attempts) == p.possible
    png = plot_curve(back, tmp_path / "learning_curve.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_curve_is_the_same_in_two_processes_as_in_one():
    from afford.affordances.curve import learning_curve
    from afford.config import load_catalogue

    cat = load_catalogue()
    kwargs = dict(actions=("pickup",), sizes=(30,), eval_trials=4, select_trials=4)
    one = learning_curve(cat, ["cube", "brick"], **kwargs)
    two = learning_curve(cat, ["cube", "brick"], jobs=2, **kwargs)
    assert [(p.object_type, p.learned.successes, p.careful.successes, p.interactions) for p in one] == \
        [(p.object_type, p.learned.successes, p.careful.successes, p.interactions) for p in two]


def test_a_size_whose_kde_cannot_be_fitted_is_left_out_of_the_curve_not_fatal(monkeypatch):
    import afford.affordances.curve as curve
    from afford.affordances.kde import KDEError
    from afford.config import load_catalogue

    real = curve.learn_model

    def fails_at_30(*args, attempts, **kwargs):
        if attempts == 30:
            raise KDEError("the data's covariance is singular")
        return real(*args, attempts=attempts, **kwargs)

    monkeypatch.setattr(curve, "learn_model", fails_at_30)
    points = curve.learning_curve(load_catalogue(), ["cube"], actions=("pickup",), sizes=(30, 40),
                                  eval_trials=2, select_trials=2)
    assert [p.attempts for p in points] == [40]


def test_budget_labels_closer_than_the_gap_on_the_log_axis_are_left_blank():
    from afford.affordances.curve import _tick_labels

    labels = _tick_labels([25, 325, 400, 525, 600, 675, 900, 1050])
    assert labels == ["25", "325", "400", "525", "", "675", "900", ""]
    assert _tick_labels([25, 26], gap=0.0) == ["25", "26"]
