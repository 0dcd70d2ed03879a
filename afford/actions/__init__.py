"""Actions, one module each (move, pickup, drop, open, close, pick-inside): the typed step bound from a plan's Action, its
execution in the World, its judgement, its description, and its affordance's learning part.

`registry.ACTIONS` maps PDDL action names to them; `registry.AFFORDANCES` maps learned affordance
names ("pickup", "drop", "open", "close") to the learning parts. The PDDL schemas stay in afford/domain/domain.pddl.
"""

from afford.actions.base import ActionType, Judgement, Learning, LearningRoom, Step
from afford.actions.registry import ACTIONS, AFFORDANCES, bind, learning, subjects
from afford.actions.space import ActionSpace

__all__ = [
    "ACTIONS",
    "AFFORDANCES",
    "ActionSpace",
    "ActionType",
    "Judgement",
    "Learning",
    "LearningRoom",
    "Step",
    "bind",
    "learning",
    "subjects",
]
