"""Tasks, one class each (place.py: task 1, unblock.py: task 2, stack.py: task 3): scene
generation, the facts and goal the planner is told, the judgement of the goal from physics, and
render markers. `registry.TASKS` maps task numbers to them."""

from afford.tasks.base import Marker, Task, Verdict
from afford.tasks.registry import TASKS, choices_text, generate, judge, task_ids, task_of

__all__ = ["TASKS", "Marker", "Task", "Verdict", "choices_text", "generate", "judge", "task_ids",
           "task_of"]
