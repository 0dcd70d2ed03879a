import csv

from typer.testing import CliRunner

from afford.cli import app

runner = CliRunner()


def test_learn_writes_models_and_a_summary_table(tmp_path):
    out = tmp_path / "models"
    result = runner.invoke(app, ["learn", "--objects", "cube", "--attempts", "40", "--out", str(out),
                                 "--eval-trials", "20", "--select-trials", "10"])
    assert result.exit_code == 0, result.output
    assert "cube" in result.output and "learned" in result.output
    names = sorted(p.name for p in out.iterdir())
    assert names == ["cube.drop.json", "cube.drop.npz", "cube.pickup.json", "cube.pickup.npz",
                     "summary.csv"]
    rows = list(csv.DictReader(open(out / "summary.csv")))
    assert [(r["object_type"], r["action"]) for r in rows] == [("cube", "pickup"), ("cube", "drop")]
    for r in rows:
        assert 0 <= float(r["learned_success"]) <= 1 and 0 <= float(r["hand_success"]) <= 1
        assert r["attempts"] == "40" and r["eval_trials"] == "20"
        # the interaction budget: 40 attempts, and 10 validation trials per bandwidth candidate
        # and per sharpening candidate
        selection = int(r["selection_trials"])
        assert r["collection_trials"] == "40" and int(r["interactions"]) >= 40 + selection
        assert selection % 10 == 0 and (selection > 0) == (r["status"] == "possible")


def _fails_cleanly(args, fragment):
    result = runner.invoke(app, ["learn", *args])
    assert result.exit_code == 2, result.output
    assert fragment in result.output
    assert "Traceback" not in result.output
    assert len(result.output.strip().splitlines()) <= 2


def test_an_unknown_object_type_is_a_one_line_error(tmp_path):
    _fails_cleanly(["--objects", "cube,teapot", "--out", str(tmp_path)], "unknown object type(s) teapot")


def test_non_positive_attempts_are_a_one_line_error(tmp_path):
    _fails_cleanly(["--attempts", "0", "--out", str(tmp_path)], "--attempts must be positive")


def test_a_bad_catalogue_is_a_one_line_error(tmp_path):
    bad = tmp_path / "objects.yaml"
    bad.write_text("objects:\n  cube: {size: [0.1, 0.1], mass: 1}\nfurniture: {}\n")
    _fails_cleanly(["--catalogue", str(bad), "--out", str(tmp_path)], "objects.yaml")
    _fails_cleanly(["--catalogue", str(tmp_path / "none.yaml"), "--out", str(tmp_path)], "no such file")


def test_an_unknown_bandwidth_criterion_is_a_one_line_error(tmp_path):
    _fails_cleanly(["--bandwidth", "silverman", "--out", str(tmp_path)], "--bandwidth must be one of")


def test_learn_generic_writes_one_model_per_action_that_the_method_loads(tmp_path):
    from afford.affordances.registry import make_sampler
    from afford.config import WorldConfig

    out = tmp_path / "models"
    result = runner.invoke(app, ["learn", "--objects", "cube,plank", "--attempts", "30", "--out", str(out),
                                 "--eval-trials", "5", "--select-trials", "5", "--generic"])
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in (out / "generic").iterdir()) == [
        "drop.json", "drop.npz", "pickup.json", "pickup.npz"]
    rows = list(csv.DictReader(open(out / "summary.csv")))
    assert all(0 <= float(r["generic_success"]) <= 1 for r in rows)
    sampler = make_sampler("learned-generic", world=WorldConfig(), models_dir=out)
    assert sampler.name == "learned-generic" and set(sampler.generic) == {"pickup", "drop"}


def test_learn_generic_selection_counts_its_trials_in_the_drop_models_budget(tmp_path):
    import json

    out = tmp_path / "models"
    result = runner.invoke(app, ["learn", "--objects", "cube,plank,brick", "--attempts", "30", "--out",
                                 str(out), "--eval-trials", "0", "--select-trials", "3", "--generic",
                                 "--generic-select-trials", "1", "--generic-select", "mode"])
    assert result.exit_code == 0, result.output
    drop = json.loads((out / "generic/drop.json").read_text())
    pickup = json.loads((out / "generic/pickup.json").read_text())
    # one trial per mean-shift candidate and type left out of its fit (types with successes)
    assert drop["budget"]["mode"] == 3 * len(drop["types"]) and "selection" not in drop["budget"]
    assert drop["mode"] == drop["mode_selection"]["candidates"][drop["mode_selection"]["chosen"]]["mode"]
    assert drop["interactions"] == sum(drop["budget"].values()) and "mode" not in pickup["budget"]


def test_an_unknown_generic_selection_stage_is_a_one_line_error(tmp_path):
    _fails_cleanly(["--generic", "--generic-select", "bandwidth", "--out", str(tmp_path)],
                   "--generic-select must name stages")


def test_learn_heights_sets_the_drop_collections_hand_heights(tmp_path):
    import json

    out = tmp_path / "models"
    result = runner.invoke(app, ["learn", "--objects", "cube", "--attempts", "20", "--out", str(out),
                                 "--eval-trials", "0", "--select-trials", "4", "--heights", "lowest"])
    assert result.exit_code == 0, result.output
    proposal = json.loads((out / "cube.drop.json").read_text())["proposal"]
    lo, hi = (float(v) for v in proposal["hand_height"].split("[")[1].split("]")[0].split(","))
    assert hi - lo > 0.1 and "height_probe" not in proposal  # a span of heights, no probe
    budget = json.loads((out / "cube.drop.json").read_text())["budget"]
    assert "heights" not in budget


def test_an_unknown_drop_heights_span_is_a_one_line_error(tmp_path):
    _fails_cleanly(["--objects", "cube", "--out", str(tmp_path), "--heights", "highest"],
                   "--heights must be one of")
