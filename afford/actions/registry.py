"""The actions by PDDL name: the one table execution, data collection and held-out evaluation
read. Adding an action touches its module, this table, the PDDL and its tests."""

from __future__ import annotations

from afford.actions import close, drop, move, open, pickup, reach_in
from afford.actions.base import ActionType, Learning, Step, UnknownStep

ACTIONS: dict[str, ActionType] = {
    a.name: a for a in (move.ACTION, pickup.ACTION, drop.ACTION, open.ACTION, close.ACTION, reach_in.ACTION)
}
"""PDDL action name -> its parts."""

AFFORDANCES: dict[str, Learning] = {
    a.learning.affordance: a.learning for a in ACTIONS.values() if a.learning is not None
}
"""Affordance name ("pickup", "drop", "open", "close") -> the learning part of its action, in
learning order."""


def subjects(catalogue, affordance: str) -> tuple[str, ...]:
    """The catalogue types `affordance` is learned for: the cabinet types for a part whose
    `subject` is "cabinet" (open, close), else the object types (pickup, drop)."""
    part = learning(affordance)
    kinds = catalogue.cabinets if getattr(part, "subject", "object") == "cabinet" else catalogue.objects
    return tuple(kinds)


def bind(action) -> Step:
    """The typed step of a plan's Action (a step the world refuses if no module knows it)."""
    kind = ACTIONS.get(action.name)
    if kind is None:
        return UnknownStep(action.name, tuple(action.args))
    return kind.bind(action)


def learning(affordance: str) -> Learning:
    try:
        return AFFORDANCES[affordance]
    except KeyError:
        raise ValueError(f"unknown action {affordance!r} (known: {', '.join(AFFORDANCES)})") from None
