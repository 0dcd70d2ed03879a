"""Execute a plan step by step in the physical world (each step as its action module says)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from afford.actions import bind


@dataclass(frozen=True)
class StepRecord:
    index: int  # 1-based
    action: str
    summary: str
    ok: bool
    reason: str = ""
    error_m: float | None = None  # how far off it came (drops: the landing error, x-y)
    label: str = ""  # a few words for a storyboard panel
    missed: bool = False  # executed, but came too far off what was planned
    miss: str = ""  # that, in words ("drop came to rest 16 cm from its planned pose")
    detail: str = ""  # the judgement in words ("rests 16.0 cm from the planned pose")

    @property
    def title(self) -> str:
        status = "" if self.ok else " FAILED"
        if self.error_m is not None:
            status += f" ({self.error_m * 100:.0f} cm off)"
        return f"{self.index}. {self.label}{status}"


@dataclass(frozen=True)
class Execution:
    steps: tuple[StepRecord, ...]

    @property
    def failed(self) -> StepRecord | None:
        return next((s for s in self.steps if not s.ok), None)


def describe(action) -> str:
    return bind(action).describe()


def execute_step(world, index: int, action) -> StepRecord:
    """Run one action in physics and judge it."""
    step = bind(action)
    outcome = step.execute(world)
    judgement = step.judge(world) if outcome.ok else None
    extra = {} if judgement is None else {
        "error_m": judgement.error_m, "missed": judgement.missed, "miss": judgement.miss,
        "detail": judgement.detail,
    }
    return StepRecord(index, action.name, step.describe(), outcome.ok, outcome.reason,
                      label=step.label(), **extra)


def execute_plan(world, plan: Sequence, *, on_step: Callable[[StepRecord], None] | None = None,
                 start: int = 1) -> Execution:
    """Run each action in physics; stop at the first action the world refuses."""
    records: list[StepRecord] = []
    for i, action in enumerate(plan, start=start):
        record = execute_step(world, i, action)
        records.append(record)
        if on_step is not None:
            on_step(record)
        if not record.ok:
            break
    return Execution(tuple(records))
