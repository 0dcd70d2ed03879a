import pytest

from afford.config import CONFIG_DIR, ConfigError, load_catalogue
from afford.experiments.config import ExperimentConfig
from afford.tasks import TASKS, choices_text, generate, task_of
from afford.tasks.config import load_task

CATALOGUE = load_catalogue()


def test_every_shipped_task_config_names_a_registered_task():
    configs = sorted((CONFIG_DIR / "tasks").glob("task*.yaml"))
    assert sorted(load_task(p, CATALOGUE).task for p in configs) == sorted(TASKS)


def test_a_task_config_naming_an_unknown_task_fails_with_the_known_ones(tmp_path):
    path = tmp_path / "task.yaml"
    path.write_text("task: 9\nname: x\ntargets: [cube]\ndistractor_types: [cube]\n")
    with pytest.raises(ConfigError, match=f"unknown task 9 \\(known: {choices_text()}\\)"):
        load_task(path, CATALOGUE)


def test_an_experiment_config_accepts_registered_tasks_only():
    assert ExperimentConfig(name="t").tasks == list(TASKS)
    with pytest.raises(ValueError, match="unknown task"):
        ExperimentConfig(name="t", tasks=[1, 9])


@pytest.mark.parametrize("number", sorted(TASKS))
def test_each_task_generates_a_scene_with_its_goal(number):
    config = load_task(CONFIG_DIR / "tasks" / f"task{number}.yaml", CATALOGUE)
    instance = generate(config, CATALOGUE, seed=3)
    task = task_of(instance)
    assert task.id == number and instance.target in {o.name for o in instance.scene.objects}
    assert instance.target in _symbols(task.goal(instance))
    assert instance == generate(config, CATALOGUE, seed=3)  # same seed, same scene


def _symbols(formula) -> set:
    if isinstance(formula, tuple):
        return set().union(*(_symbols(f) for f in formula))
    return {formula}
