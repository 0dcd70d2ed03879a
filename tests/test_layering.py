"""The rooms of docs/architecture.md keep to their imports (read from the source, not run)."""

import ast
from pathlib import Path

import pytest

import afford

PACKAGE = Path(afford.__file__).parent
NEVER = {
    "planner": {"pybullet", "typer", "yaml", "sim", "actions", "tasks", "domain", "affordances",
                "experiments", "cli"},
    "geometry": {"pybullet", "typer", "sim", "planner", "actions", "tasks", "domain", "affordances",
                 "experiments", "cli"},
    "sim": {"typer", "planner", "actions", "tasks", "domain", "affordances", "experiments", "cli"},
    "actions": {"pybullet", "typer", "sim", "planner", "tasks", "domain", "affordances",
                "experiments", "cli"},
    "tasks": {"pybullet", "typer", "sim", "planner", "actions", "domain", "affordances",
              "experiments", "cli"},
    "domain": {"pybullet", "typer", "sim", "experiments", "cli"},
    "affordances": {"typer", "planner", "tasks", "domain", "experiments", "cli"},
    "experiments": {"typer", "cli"},
}


def _imports(room: str) -> set[str]:
    """Top-level names (pybullet, typer, ...) and afford rooms imported anywhere in `room`."""
    out = set()
    for path in (PACKAGE / room).rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = [node.module] if isinstance(node, ast.ImportFrom) and node.module else []
            names += [a.name for a in node.names] if isinstance(node, ast.Import) else []
            for name in names:
                parts = name.split(".")
                out.add(parts[1] if parts[0] == "afford" and len(parts) > 1 else parts[0])
    return out - {room}


@pytest.mark.parametrize("room", sorted(NEVER))
def test_a_room_never_imports_what_the_architecture_forbids(room):
    assert not _imports(room) & NEVER[room]
