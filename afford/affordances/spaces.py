"""The parameter spaces of the learned affordances, by affordance name ("pickup", "drop").

Each is defined in its action's module (afford/actions/); this is the view models and files use.
"""

from __future__ import annotations

from afford.actions import AFFORDANCES, ActionSpace

SPACES: dict[str, ActionSpace] = {name: part.space for name, part in AFFORDANCES.items()}
ACTIONS: tuple[str, ...] = tuple(SPACES)
"""The learned affordances, in learning order."""

DEFAULT_RULE = "succeeds"
"""The success rule of an action whose learning part names none: the action's outcome is ok."""


def success_rule(action: str) -> str:
    """What the learning of `action` counts as a success now (its part's `success_rule`)."""
    return str(getattr(AFFORDANCES.get(action), "success_rule", DEFAULT_RULE))


def legacy_rule(action: str) -> str:
    """The rule a model file of `action` that names none was learned under."""
    return str(getattr(AFFORDANCES.get(action), "legacy_rule", success_rule(action)))

__all__ = ["ACTIONS", "SPACES", "ActionSpace", "legacy_rule", "success_rule"]
