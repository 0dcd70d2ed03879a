"""afford: task-and-motion planning with learned affordances."""

__version__ = "0.1.0"
