import pytest

from afford.config import ConfigError
from afford.experiments.config import EXPERIMENTS_DIR, ExperimentConfig, load_experiment_config


def test_shipped_configs_load():
    paper = load_experiment_config()
    assert (paper.tasks, paper.distractors, paper.methods, paper.runs) == (
        [1, 2, 3, 4, 5], [0, 20], ["hand", "careful", "learned"], 100,
    )  # fmt: skip
    assert load_experiment_config(EXPERIMENTS_DIR / "precise.yaml").runs == 100
    smoke = load_experiment_config(EXPERIMENTS_DIR / "smoke.yaml")
    assert len(smoke.tasks) * len(smoke.distractors) * len(smoke.methods) * smoke.runs <= 12


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("name: x\nrunz: 3\n", "unknown key"),
        ("name: x\nruns: three\n", "runs"),
        ("name: x\nruns: '3'\n", "runs"),
        ("name: x\nruns: 0\n", "runs"),
        ("name: x\nworkers: -1\n", "workers"),
        ("name: x\ntasks: [9]\n", "tasks"),
        ("name: x\nmethods: [magic]\n", "methods"),
        ("name: x\ndistractors: [-3]\n", "distractors"),
        ("name: x\nmax_planning_time: 0\n", "max_planning_time"),
        ("name: x\nmax_planning_time: 50\nepisode_timeout: 40\n", "episode_timeout"),
        ("[1, 2]\n", "mapping"),
        ("name: [unclosed\n", "YAML"),
        ("runs: 3\n", "name"),
    ],
)
def test_bad_config_is_one_line_naming_the_problem(tmp_path, text, needle):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as info:
        load_experiment_config(path)
    message = str(info.value)
    assert "\n" not in message
    assert needle in message
    assert str(path) in message


def test_missing_config_names_the_file(tmp_path):
    with pytest.raises(ConfigError, match="no such file"):
        load_experiment_config(tmp_path / "nope.yaml")


def test_overrides_are_validated():
    config = ExperimentConfig(name="x")
    assert config.with_overrides(runs=3, workers=None).runs == 3
    with pytest.raises(ConfigError, match="runs"):
        config.with_overrides(runs=0)
