"""The parameter spaces of the learned affordances, by affordance name ("pickup", "drop").

Each is defined in its action's module (afford/actions/); this is the view models and files use.
"""

from __future__ import annotations

from afford.actions import AFFORDANCES, ActionSpace

SPACES: dict[str, ActionSpace] = {name: part.space for name, part in AFFORDANCES.items()}
ACTIONS: tuple[str, ...] = tuple(SPACES)
"""The learned affordances, in learning order."""

__all__ = ["ACTIONS", "SPACES", "ActionSpace"]
