import csv

from typer.testing import CliRunner

from afford.cli import app

runner = CliRunner()


def test_learn_covers_open_and_close_for_a_cabinet_type_beside_an_object_type(tmp_path):
    out = tmp_path / "models"
    result = runner.invoke(app, ["learn", "--objects", "cube,glasscabinet", "--attempts", "60", "--out", str(out),
                                 "--eval-trials", "20", "--select-trials", "10"])
    assert result.exit_code == 0, result.output
    names = sorted(p.name for p in out.iterdir() if p.suffix == ".json")
    assert names == ["cube.drop.json", "cube.pickup.json", "glasscabinet.close.json", "glasscabinet.open.json"]
    rows = list(csv.DictReader(open(out / "summary.csv")))
    assert [(r["object_type"], r["action"]) for r in rows] == [
        ("cube", "pickup"), ("cube", "drop"), ("glasscabinet", "open"), ("glasscabinet", "close")]
    for r in rows[2:]:
        assert r["collection_trials"] == "60" and int(r["interactions"]) > 60
        assert 0 <= float(r["hand_success"]) <= 1 and r["eval_trials"] == "20"


def test_an_unknown_type_error_names_the_cabinet_types_too(tmp_path):
    result = runner.invoke(app, ["learn", "--objects", "wardrobe", "--out", str(tmp_path)])
    assert result.exit_code == 2 and "glasscabinet" in result.output
