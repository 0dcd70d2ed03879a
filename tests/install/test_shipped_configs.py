"""Shipped configs are found by name wherever afford is installed; paths still work."""

import pytest

from afford.config import CONFIG_DIR, ConfigError, resolve_config, shipped_configs


def test_a_shipped_experiment_config_is_found_by_name_from_any_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert resolve_config("paper", "experiments") == CONFIG_DIR / "experiments" / "paper.yaml"
    assert resolve_config("task2", "tasks") == CONFIG_DIR / "tasks" / "task2.yaml"


def test_a_path_is_taken_as_given_even_when_it_shadows_a_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "paper").write_text("name: mine\n")
    assert resolve_config("paper", "experiments").resolve() == (tmp_path / "paper").resolve()
    mine = tmp_path / "mine.yaml"
    mine.write_text("name: mine\n")
    assert resolve_config(str(mine), "experiments") == mine


def test_an_unknown_name_lists_the_shipped_names(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ConfigError) as info:
        resolve_config("papr", "experiments")
    message = str(info.value)
    assert "'papr'" in message and "paper, precise, sensitivity, smoke" in message


def test_a_missing_path_is_named_with_the_shipped_names(tmp_path):
    with pytest.raises(ConfigError, match=r"nope\.yaml: no such file .*paper"):
        resolve_config(tmp_path / "nope.yaml", "experiments")


def test_the_package_ships_every_default_config():
    assert shipped_configs("experiments") == ["cabinets", "paper", "precise", "sensitivity", "smoke"]
    assert shipped_configs("tasks") == ["task1", "task2", "task3", "task4", "task5"]
    assert (CONFIG_DIR / "objects.yaml").is_file()
