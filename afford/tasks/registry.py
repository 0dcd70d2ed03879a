"""The tasks by number: the one table the CLI's choices, the configs' validation, the sweep and
the episode runner read. Adding a task touches its module, this table, its config and its tests."""

from __future__ import annotations

from afford.config import Catalogue
from afford.seeding import Stream, rng
from afford.tasks.base import Task, Verdict
from afford.tasks.config import TaskConfig, TaskInstance
from afford.tasks.place import PlaceInRegion
from afford.tasks.scenes import SceneError
from afford.tasks.stack import StackInMidAir
from afford.tasks.task4_cabinet import CabinetTask
from afford.tasks.task5_search import SearchCabinets
from afford.tasks.unblock import ReachPastBlocker

TASKS: dict[int, Task] = {
    t.id: t for t in (PlaceInRegion(), ReachPastBlocker(), StackInMidAir(), CabinetTask(), SearchCabinets())
}
"""Task number -> its class."""

SCENE_RETRIES = 20  # generation attempts per seed before a SceneError reaches the caller


def task_ids() -> tuple[int, ...]:
    return tuple(TASKS)


def choices_text(ids=None) -> str:
    """'1, 2 or 3': the task numbers for messages."""
    names = [str(i) for i in (ids if ids is not None else TASKS)]
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} or {names[-1]}"


def task_of(key: int | TaskConfig | TaskInstance) -> Task:
    """The Task of a number, a task config or an instance."""
    if isinstance(key, TaskInstance):
        key = key.config
    number = key.task if isinstance(key, TaskConfig) else key
    try:
        return TASKS[number]
    except KeyError:
        raise KeyError(f"unknown task {number!r} (known: {choices_text()})") from None


def generate(config: TaskConfig, catalogue: Catalogue, *, seed: int) -> TaskInstance:
    """The episode of `config` for `seed`: same seed, same scene."""
    task = task_of(config)
    gen = rng(Stream.SCENE, seed, config.task)
    for _ in range(SCENE_RETRIES - 1):
        try:
            return task.generate(config, catalogue, seed=seed, rng=gen)
        except SceneError:
            continue  # the same generator, further along: still deterministic for the seed
    return task.generate(config, catalogue, seed=seed, rng=gen)


def judge(world, instance: TaskInstance) -> Verdict:
    """Is the instance's goal true in the world's final physical state?"""
    return task_of(instance).judge(world, instance)
