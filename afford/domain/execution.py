"""Execute a plan step by step in the physical world, and judge the goal from physics alone."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from afford.domain.tasks import TaskInstance
from afford.geometry.poses import Pose
from afford.scene import Outcome

REGION_TOLERANCE = 0.01  # m: how far a footprint may reach past the goal region's edge
DROP_MISS = 0.05  # m (x-y): a drop resting farther than this from its planned pose missed it


@dataclass(frozen=True)
class StepRecord:
    index: int  # 1-based
    action: str
    summary: str
    ok: bool
    reason: str = ""
    drop_error_m: float | None = None  # for drops: how far (x-y) it came to rest from the planned pose
    label: str = ""  # a few words for a storyboard panel

    @property
    def missed(self) -> bool:
        """A drop that came to rest away from its planned pose."""
        return self.drop_error_m is not None and self.drop_error_m > DROP_MISS

    @property
    def title(self) -> str:
        status = "" if self.ok else " FAILED"
        if self.drop_error_m is not None:
            status += f" ({self.drop_error_m * 100:.0f} cm off)"
        return f"{self.index}. {self.label}{status}"


@dataclass(frozen=True)
class Execution:
    steps: tuple[StepRecord, ...]

    @property
    def failed(self) -> StepRecord | None:
        return next((s for s in self.steps if not s.ok), None)


def describe(action) -> str:
    name, args = action.name, action.args
    if name == "move":
        return f"move along {args[1]!r} to {args[2]!r}"
    if name == "pick":
        return f"pick {args[0]}"
    if name == "drop":
        return f"drop {args[0]} at {args[1]!r} from hand height {args[3]:.2f} m"
    return f"{name} {args}"


def label(action) -> str:
    name, args = action.name, action.args
    if name == "move":
        return f"move {args[1].length:.1f} m"
    if name in ("pick", "drop"):
        return f"{name} {args[0]}"
    return name


def execute_plan(world, plan: Sequence, *, on_step: Callable[[StepRecord], None] | None = None) -> Execution:
    """Run each action in physics; stop at the first action the world refuses."""
    records: list[StepRecord] = []
    for i, action in enumerate(plan, start=1):
        name, args = action.name, action.args
        error = None
        if name == "move":
            outcome: Outcome = world.move_agent(list(args[1].waypoints))
        elif name == "pick":
            outcome = world.pickup(args[0])
        elif name == "drop":
            outcome = world.drop(float(args[3]))
            if outcome.ok:
                error = planar_distance(world.object_pose(args[0]), args[1])
        else:
            outcome = Outcome.failure(f"unknown action {name!r}")
        record = StepRecord(i, name, describe(action), outcome.ok, outcome.reason, error, label(action))
        records.append(record)
        if on_step is not None:
            on_step(record)
        if not outcome.ok:
            break
    return Execution(tuple(records))


def planar_distance(a: Pose, b: Pose) -> float:
    return math.hypot(a.x - b.x, a.y - b.y)


@dataclass(frozen=True)
class Verdict:
    success: bool
    reason: str


def judge(world, task: TaskInstance) -> Verdict:
    """Is the goal true in the final physical state?"""
    cfg = task.config
    if task.task == 1:
        target = world.perceive().object(task.target)
        region = task.goal_region
        if world.holding == task.target:
            return Verdict(False, "target still held")
        if not region.contains_footprint(target.pose, target.half_extents, tol=REGION_TOLERANCE):
            return Verdict(False, f"target does not lie in the goal region ({_beyond(target, region)})")
        return Verdict(True, "target lies in the goal region")
    if task.task == 2:
        if world.holding == task.target:
            return Verdict(True, "holding the target")
        return Verdict(False, f"holding {world.holding or 'nothing'}, not the target")
    pose, goal = world.object_pose(task.target), task.goal_pose
    dxy, dz = planar_distance(pose, goal), abs(pose.z - goal.z)
    if world.holding == task.target:
        return Verdict(False, "target still held")
    if dxy <= cfg.tolerance_xy and dz <= cfg.tolerance_z:
        return Verdict(True, f"target rests {dxy * 100:.1f} cm (x-y), {dz * 100:.1f} cm (z) from the goal")
    return Verdict(False, f"target rests {dxy * 100:.1f} cm (x-y), {dz * 100:.1f} cm (z) from the goal pose")


def _beyond(target, region) -> str:
    from afford.geometry.boxes import footprint

    d = np.abs(footprint(target.pose, target.half_extents) - np.asarray(region.center))
    over = np.clip(d - np.asarray(region.half_size), 0.0, None).max()
    return f"it reaches {over * 100:.1f} cm beyond the region's edge"
