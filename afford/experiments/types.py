"""The values an experiment is made of: what one episode is asked to do, and what it did.

`EpisodeSpec` is everything an episode function needs; `EpisodeResult` repeats the spec's fields
(so one line of `episodes.jsonl` stands alone) and adds the outcome. Both are frozen and round-trip
through JSON (`to_json`/`from_json`), which is how they cross process boundaries and reach disk.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from afford.experiments.budget import DEFAULT_MAX_SEARCH_CALLS, DEFAULT_MAX_STREAM_CALLS

EpisodeKey = tuple[int, int, str, int]
"""(task, distractors, method, run): the identity of an episode within a sweep."""

TIMING_FIELDS = ("planning_time_s", "execution_time_s", "scene_time_s", "wall_time_s")
"""Fields that measure time; they are the only ones allowed to differ between two runs."""


class EpisodeError(StrEnum):
    """Whether the harness had to step in. `NONE` means the episode function returned a result
    (which may still be a failure of the plan); the others are failures the harness recorded."""

    NONE = "none"
    EXCEPTION = "exception"  # the episode function raised
    TIMEOUT = "timeout"  # the episode exceeded its hard time limit and its worker was killed
    CRASH = "crash"  # the worker process died (e.g. a segfault in the simulator)


@dataclass(frozen=True)
class EpisodeSpec:
    task: int
    distractors: int
    method: str
    run: int
    seed: int
    models_dir: str | None = None
    max_planning_time: float = 30.0  # s: a hard safety limit on planning, not the budget
    replan: int = 0  # replans allowed after a failed or missed step
    # The planning budget, in planner work (see afford.experiments.budget): None means unlimited.
    max_search_calls: int | None = DEFAULT_MAX_SEARCH_CALLS
    max_stream_calls: int | None = DEFAULT_MAX_STREAM_CALLS
    target_type: str | None = None  # the target's type (a balanced sweep's); None: the scene draws it
    world: dict[str, float] = field(default_factory=dict)  # WorldConfig overrides (a sensitivity sweep)

    @property
    def key(self) -> EpisodeKey:
        return (self.task, self.distractors, self.method, self.run)

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> EpisodeSpec:
        names = {f.name for f in dataclasses.fields(cls)}
        return cls(**{k: v for k, v in data.items() if k in names})

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), sort_keys=True)

    @classmethod
    def from_json(cls, text: str) -> EpisodeSpec:
        return cls.from_dict(json.loads(text))


_SPEC_FIELDS = tuple(f.name for f in dataclasses.fields(EpisodeSpec))


@dataclass(frozen=True)
class EpisodeResult:
    # the spec's fields
    task: int
    distractors: int
    method: str
    run: int
    seed: int
    models_dir: str | None
    max_planning_time: float
    # the outcome
    success: bool
    failed_step: int | None = None  # 1-based step number (in `plan`) of the action that failed
    failed_action: str | None = None  # that action's name (e.g. "drop"), or the stage ("plan")
    reason: str = ""
    plan: tuple[str, ...] = ()
    planning_time_s: float | None = None
    execution_time_s: float | None = None
    scene_time_s: float | None = None
    search_calls: int = 0
    stream_calls: dict[str, int] = field(default_factory=dict)
    iterations: int = 0
    error: EpisodeError = EpisodeError.NONE
    wall_time_s: float | None = None  # set by the executor: the episode's wall time in its worker
    replan: int = 0  # the spec's: replans allowed after a failed or missed step
    replans: int = 0  # replans used after a failed or missed step
    method_replans: int = 0  # replans the method asked for (its sampler's replan_after)
    max_search_calls: int | None = None  # the spec's planning budget (None in records made before it)
    max_stream_calls: int | None = None
    target_type: str | None = None  # the spec's
    world: dict[str, float] = field(default_factory=dict)  # the spec's
    target: str | None = None  # the type the scene's target had
    rules: dict[str, bool] = field(default_factory=dict)  # every success rule's verdict (task 1: footprint, centre)

    def __post_init__(self) -> None:
        object.__setattr__(self, "plan", tuple(str(a) for a in self.plan))
        object.__setattr__(
            self, "stream_calls", {str(k): int(v) for k, v in self.stream_calls.items()}
        )
        object.__setattr__(self, "error", EpisodeError(self.error))
        object.__setattr__(self, "success", bool(self.success))
        object.__setattr__(self, "rules", {str(k): bool(v) for k, v in self.rules.items()})
        object.__setattr__(self, "world", {str(k): float(v) for k, v in self.world.items()})

    @classmethod
    def from_spec(cls, spec: EpisodeSpec, *, success: bool, **outcome: Any) -> EpisodeResult:
        return cls(**spec.to_dict(), success=success, **outcome)

    @classmethod
    def harness_failure(cls, spec: EpisodeSpec, error: EpisodeError, reason: str) -> EpisodeResult:
        """A failure recorded by the harness (exception, timeout, crash), not by the episode."""
        return cls.from_spec(spec, success=False, reason=reason, error=error)

    @property
    def spec(self) -> EpisodeSpec:
        return EpisodeSpec(**{name: getattr(self, name) for name in _SPEC_FIELDS})

    @property
    def key(self) -> EpisodeKey:
        return (self.task, self.distractors, self.method, self.run)

    def to_dict(self) -> dict[str, Any]:
        data = dataclasses.asdict(self)
        data["plan"] = list(self.plan)
        data["error"] = self.error.value
        return {k: _jsonable(v) for k, v in data.items()}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> EpisodeResult:
        names = {f.name for f in dataclasses.fields(cls)}
        return cls(**{k: v for k, v in data.items() if k in names})

    def to_json(self) -> str:
        """One line of JSON (no NaN: an unknown time is null)."""
        return json.dumps(self.to_dict(), sort_keys=True, allow_nan=False)

    @classmethod
    def from_json(cls, text: str) -> EpisodeResult:
        return cls.from_dict(json.loads(text))


def _jsonable(value: Any) -> Any:
    """Plain JSON values; numpy scalars become Python numbers, NaN/inf become None."""
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if hasattr(value, "item") and callable(value.item):  # numpy scalar
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
