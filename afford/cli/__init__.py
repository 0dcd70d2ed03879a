"""The `afford` command line."""

from afford.cli.app import app, main

__all__ = ["app", "main"]
