"""The small helpers PDDLStream's examples import besides its language (``pddlstream.utils``,
``pddlstream.language.generator``, ``.temporal``, ``.optimizer``, ``pddlstream.algorithms.meta``
and ``.visualization``), so that their ``run.py`` files port by changing import lines only.

These are conveniences of the examples (reading files, timing, printing, retiming a plan for a
viewer), written for afford. What afford does not implement is not faked:
PDDLStream's optimizers (``:optimizer`` blocks, ``OptimizerOutput``, ``partition_facts``,
``get_constraints``) raise :class:`PlannerError` naming the feature.
"""

from __future__ import annotations

import cProfile
import io
import logging
import math
import pstats
import shutil
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from afford.planner.errors import PlannerError

log = logging.getLogger("afford.planner")

INF = math.inf
NOT = "not"
MINIMIZE = "minimize"
FOCUSED_ALGORITHMS = ("focused", "binding", "adaptive")
VISUALIZATIONS_DIR = "visualizations/"


# -- files --------------------------------------------------------------------------------------
def read(filename: str | Path) -> str:
    return Path(filename).read_text()


def get_file_path(file: str, rel_path: str) -> str:
    """``rel_path`` next to the module whose ``__file__`` is ``file``."""
    return str(Path(file).resolve().parent / rel_path)


def ensure_dir(path: str) -> None:
    """Create the directory part of ``path`` (a path ending in ``/`` is itself the directory)."""
    directory = Path(path) if str(path).endswith("/") else Path(path).parent
    directory.mkdir(parents=True, exist_ok=True)


def safe_rm_dir(path: str) -> None:
    if Path(path).exists():
        shutil.rmtree(path)


# -- small functions --------------------------------------------------------------------------
def implies(a: Any, b: Any) -> bool:
    return bool(not a or b)


def str_eq(s1: str, s2: str, ignore_case: bool = True) -> bool:
    return s1.lower() == s2.lower() if ignore_case else s1 == s2


def elapsed_time(start_time: float) -> float:
    return time.time() - start_time


def inclusive_range(start: float, stop: float, step: float = 1) -> list:
    """``start, start+step, ...`` and ``stop`` itself last (for a viewer's time steps)."""
    values = [float(v) for v in np.arange(start, stop, step)]
    if start <= stop and (not values or not math.isclose(values[-1], stop)):
        values.append(float(stop))
    return values


def outputs_from_boolean(boolean: bool) -> tuple | None:
    """A test's result as a stream's outputs: ``()`` when it holds, ``None`` when not."""
    return () if boolean else None


def user_input(message: str = "") -> str:
    """``input`` that answers ``""`` when there is no terminal (a ported example run headless)."""
    try:
        return input(message)
    except EOFError:
        return ""


def is_parameter(expression: Any) -> bool:
    return isinstance(expression, str) and expression.startswith("?")


def str_from_object(obj: Any, ndigits: int | None = None) -> str:
    """A deterministic text of nested containers (sets and dicts sorted)."""
    if isinstance(obj, list):
        return "[" + ", ".join(str_from_object(x, ndigits) for x in obj) + "]"
    if isinstance(obj, tuple):
        return "(" + ", ".join(str_from_object(x, ndigits) for x in obj) + ")"
    if isinstance(obj, dict):
        items = sorted((str_from_object(k, ndigits), str_from_object(v, ndigits)) for k, v in obj.items())
        return "{" + ", ".join(f"{k}: {v}" for k, v in items) + "}"
    if isinstance(obj, set | frozenset):
        return "{" + ", ".join(sorted(str_from_object(x, ndigits) for x in obj)) + "}"
    if ndigits is not None and isinstance(obj, float):
        return str(round(obj, ndigits))
    return str(obj)


def sorted_str_from_list(obj: Iterable, **kwargs: Any) -> str:
    return "[" + ", ".join(sorted(str_from_object(x, **kwargs) for x in obj)) + "]"


# -- profiling ---------------------------------------------------------------------------------
class Profiler:
    """A context manager that profiles its block with cProfile and logs the top ``num`` entries
    sorted by ``field`` (``tottime`` or ``cumtime``) at INFO level."""

    FIELDS = ("tottime", "cumtime")

    def __init__(self, field: str = "tottime", num: int | None = 10):
        if field not in self.FIELDS:
            raise PlannerError(f"Profiler(field={field!r}): choose one of {', '.join(self.FIELDS)}")
        self.field, self.num = field, num
        self.profile = cProfile.Profile()

    def __enter__(self) -> Profiler:
        self.profile.enable()
        return self

    def __exit__(self, *exc: object) -> None:
        self.profile.disable()
        if self.num is not None and log.isEnabledFor(logging.INFO):
            text = io.StringIO()
            pstats.Stats(self.profile, stream=text).sort_stats(self.field).print_stats(self.num)
            log.info("%s", text.getvalue())


# -- plans for viewers (pddlstream.language.temporal) ------------------------------------------
@dataclass(frozen=True)
class DurativeAction:
    name: str
    args: tuple
    start: float
    duration: float

    def __iter__(self):  # unpacks as PDDLStream's namedtuple does
        return iter((self.name, self.args, self.start, self.duration))


def retime_plan(plan: Sequence | None, duration: float = 1) -> list[DurativeAction] | None:
    """A sequential plan as back-to-back actions of ``duration`` each (for a viewer)."""
    if plan is None:
        return None
    return [DurativeAction(name, tuple(args), i * duration, duration) for i, (name, args) in enumerate(plan)]


def get_end(action: DurativeAction) -> float:
    return action.start + action.duration


def compute_duration(plan: Sequence[DurativeAction] | None) -> float:
    if not plan:
        return 0.0
    return max(get_end(a) for a in plan) - min(a.start for a in plan)


# -- optimizers: not supported ----------------------------------------------------------------
OPTIMIZERS = "PDDLStream's optimizers (:optimizer blocks, OptimizerOutput) are not supported by afford.planner"


def partition_facts(*args: Any, **kwargs: Any):
    raise PlannerError(OPTIMIZERS)


def get_constraints(*args: Any, **kwargs: Any):
    raise PlannerError(OPTIMIZERS)


class OptimizerOutput:
    def __init__(self, *args: Any, **kwargs: Any):
        raise PlannerError(OPTIMIZERS)
