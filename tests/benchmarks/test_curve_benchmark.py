"""The curve benchmark's arguments: unknown types are refused before any learning starts, and the
generic line's training types always include the curve's own types (each left out of its model)."""

import pytest

from afford.benchmarks import curve


def test_an_unknown_curve_type_is_refused_with_the_catalogues_names(capsys):
    with pytest.raises(SystemExit) as stop:
        curve.main(["--types", "cube,nope", "--out", "unused"])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert "unknown object types: nope" in err and "tallbox" in err


def test_the_generic_line_trains_on_every_catalogue_object_and_leaves_each_curve_type_out(monkeypatch, tmp_path):
    seen = {}

    def fake_learn(cat, out, *, types, seed, jobs, collections):
        seen["learned"] = list(types)

    def fake_loo(cat, types, collections, attempts, seed):
        seen["loo"] = list(types)
        return {(t, a): f"model without {t}" for t in types for a in ("pickup", "drop")}

    def fake_curve(cat, types, *, sizes, seed, eval_trials, generic, jobs):
        seen["generic"] = generic
        return []

    import afford.affordances.curve as C
    import afford.affordances.learning as L
    import afford.cli.learn as CL

    monkeypatch.setattr(L, "learn_models", fake_learn)
    monkeypatch.setattr(CL, "_leave_one_out_generic", fake_loo)
    monkeypatch.setattr(C, "learning_curve", fake_curve)
    monkeypatch.setattr(C, "write_curve_csv", lambda points, path: path)
    monkeypatch.setattr(C, "plot_curve", lambda points, path: path)
    assert curve.main(["--types", "cube,teddy", "--sizes", "25", "--out", str(tmp_path)]) == 0
    from afford.config import load_catalogue

    assert seen["learned"] == list(load_catalogue().objects) == seen["loo"]
    assert set(seen["generic"]) == {(t, a) for t in ("cube", "teddy") for a in ("pickup", "drop")}

    curve.main(["--types", "cube", "--generic-types", "plank,can", "--sizes", "25", "--out", str(tmp_path)])
    assert seen["learned"] == ["plank", "can", "cube"]
