"""What :func:`solve` returns."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Any


class Status(Enum):
    SOLVED = "solved"
    UNSOLVABLE = "unsolvable"  # proven: no plan exists with the streams' possible outputs
    UNREACHABLE = "unreachable"  # the goal cannot be reached even optimistically (see message)
    BUDGET_EXHAUSTED = "budget exhausted"  # the work budget (search or stream calls) is spent
    TIMEOUT = "timeout"  # the wall-clock safety limit (max_time) was reached
    ITERATION_LIMIT = "iteration limit"
    OUT_OF_MEMORY = "out of memory"


@dataclass(frozen=True)
class Action:
    """One plan step, with the real Python values as arguments."""

    name: str
    args: tuple[Any, ...]

    def __iter__(self):
        """Unpacks as PDDLStream's action: ``name, args = action``."""
        return iter((self.name, self.args))


@dataclass
class StreamStats:
    calls: int = 0
    successes: int = 0
    time: float = 0.0


@dataclass
class Stats:
    status: Status = Status.TIMEOUT
    message: str = ""
    algorithm: str = ""
    iterations: int = 0
    search_calls: int = 0
    search_time: float = 0.0
    sampling_time: float = 0.0
    total_time: float = 0.0
    complexity: int = 0
    focus_values: int = 0
    streams: dict[str, StreamStats] = field(default_factory=dict)

    @property
    def stream_calls(self) -> dict[str, int]:
        return {k: v.calls for k, v in self.streams.items()}


@dataclass(frozen=True)
class Solution:
    plan: list[Action] | None
    cost: float
    certificate: tuple[tuple, ...]
    stats: Stats

    @property
    def solved(self) -> bool:
        return self.plan is not None

    def __iter__(self):
        """Unpacks as PDDLStream's solution: ``plan, cost, certificate = solution``."""
        return iter((self.plan, self.cost, self.certificate))

    def __getitem__(self, index: int):
        return (self.plan, self.cost, self.certificate)[index]

    def __len__(self) -> int:
        return 3
