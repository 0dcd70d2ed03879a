"""The `afford` command line."""

from afford.cli.app import app, main

__all__ = ["app", "main"]

from afford.cli import evaluate as _evaluate  # noqa: F401,E402
from afford.cli import learn as _learn  # noqa: F401,E402
from afford.cli import plan as _plan  # noqa: F401,E402
