"""The pybullet world with AI2-Thor action semantics (see docs/architecture.md, "afford.sim")."""

from afford.sim.render import Camera, storyboard
from afford.sim.world import Snapshot, World

__all__ = ["Camera", "Snapshot", "World", "storyboard"]
