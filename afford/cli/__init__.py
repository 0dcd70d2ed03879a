"""The `afford` command line."""

from afford.cli.app import app, main

__all__ = ["app", "main"]

from afford.cli import plan as _plan  # noqa: F401,E402
