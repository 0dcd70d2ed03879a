import pytest

from afford.config import Catalogue, ConfigError, load_catalogue, load_model


def test_shipped_catalogue_loads_and_has_physical_variety():
    cat = load_catalogue()
    assert len(cat.objects) >= 6
    grips = {name: t.grip for name, t in cat.objects.items()}
    assert grips["cube"] == (0.0, 0.0, 0.0)
    assert abs(grips["plank"][0]) > 0.1  # gripped near one end
    assert any(t.shape == "cylinder" for t in cat.objects.values())
    assert len({t.restitution for t in cat.objects.values()}) > 1


def test_unknown_key_names_file_and_field(tmp_path):
    path = tmp_path / "objects.yaml"
    path.write_text("objects:\n  cube:\n    size: [0.1, 0.1, 0.1]\n    mass: 1\n    colour: red\nfurniture: {}\n")
    with pytest.raises(ConfigError, match=r"objects\.yaml: objects\.cube\.colour: unknown key"):
        load_model(Catalogue, path)


def test_wrong_type_and_bad_value_are_one_line_errors(tmp_path):
    path = tmp_path / "objects.yaml"
    path.write_text("objects:\n  cube:\n    size: [0.1, 0.1, 0.1]\n    mass: -1\nfurniture: {}\n")
    with pytest.raises(ConfigError) as info:
        load_model(Catalogue, path)
    assert "objects.cube.mass" in str(info.value)
    assert "\n" not in str(info.value)


def test_missing_and_malformed_files_are_clear(tmp_path):
    with pytest.raises(ConfigError, match="no such file"):
        load_model(Catalogue, tmp_path / "nope.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("objects: [unclosed\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_model(Catalogue, bad)
    listy = tmp_path / "list.yaml"
    listy.write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError, match="expected a mapping"):
        load_model(Catalogue, listy)


def test_world_hand_limits_default_to_ai2thor_like_figures_and_reject_inverted_limits():
    from afford.config import WorldConfig

    cfg = WorldConfig()
    assert cfg.min_hand_height <= cfg.default_hand_height <= cfg.max_hand_height
    assert cfg.min_hand_height >= 0.5  # no crane: the standing agent's hand stays high
    with pytest.raises(ValueError, match="min_hand_height"):
        WorldConfig(min_hand_height=1.2, max_hand_height=1.0)


def test_mesh_entry_gets_its_size_from_the_file():
    cat = load_catalogue()
    ball = cat.objects["soccerball"]
    assert ball.shape == "mesh" and all(abs(s - 0.22) < 0.003 for s in ball.size)
    assert ball.klass == "medium" and "rolls" in ball.behaviour
