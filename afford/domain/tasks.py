"""Moved to :mod:`afford.tasks.config`; these names stay importable from here."""

from afford.tasks.config import TaskConfig, TaskInstance, load_task, task_config_path

__all__ = ["TaskConfig", "TaskInstance", "load_task", "task_config_path"]
