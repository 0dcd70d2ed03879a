"""The discrete search behind one small interface; Fast Downward (from PyPI) is the default.

Everything about Fast Downward (where it is, how it is called, its exit codes and its plan
file format) lives in this module.
"""

from __future__ import annotations

import importlib.util
import logging
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import Protocol

from afford.planner.errors import BackendError

log = logging.getLogger(__name__)

# Every relaxation heuristic uses axioms=approximate_negative: the default hangs on negated
# derived predicates (see shared/notes/planners.md).
_FF = "ff(axioms=approximate_negative)"
_LM = "landmark_sum(lm_factory=lm_reasonable_orders_hps(lm_rhw()),axioms=approximate_negative)"
SEARCH_CONFIGS: dict[str, str] = {
    "lazy-greedy-ff-lm": f"let(hff,{_FF},let(hlm,{_LM},"
    "lazy_greedy([hff,hlm],preferred=[hff,hlm],reopen_closed=false)))",
    "lazy-greedy-ff": f"let(hff,{_FF},lazy_greedy([hff],preferred=[hff],reopen_closed=false))",
    "eager-greedy-ff": f"let(hff,{_FF},eager_greedy([hff],preferred=[hff]))",
    "lazy-wastar-ff": f"let(hff,{_FF},lazy_wastar([hff],preferred=[hff],w=3))",
    "astar-blind": "astar(blind())",
}


class SearchStatus(Enum):
    SOLVED = "solved"
    UNSOLVABLE = "unsolvable"
    TIMEOUT = "timeout"
    OUT_OF_MEMORY = "out of memory"


@dataclass(frozen=True)
class SearchResult:
    status: SearchStatus
    plan: tuple[tuple[str, tuple[str, ...]], ...] | None
    time: float


class SearchBackend(Protocol):
    """Solves one grounded-object PDDL problem: text in, names out."""

    def search(self, domain_pddl: str, problem_pddl: str, *, time_limit: float) -> SearchResult: ...


def _driver() -> Path:
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise BackendError("Fast Downward not found: pip install up-fast-downward")
    driver = Path(list(spec.submodule_search_locations)[0]) / "downward" / "fast-downward.py"
    if not driver.exists():
        raise BackendError(f"Fast Downward driver missing at {driver}")
    return driver


_UNSOLVABLE = {10, 11, 12, 13}
_TIMEOUT = {21, 23, 24}
_MEMORY = {20, 22}


@dataclass(frozen=True)
class FastDownward:
    """Fast Downward run as a subprocess in a private temporary directory."""

    planner: str = "lazy-greedy-ff-lm"
    memory_limit: str = "4G"

    def __post_init__(self) -> None:
        if self.planner not in SEARCH_CONFIGS:
            raise BackendError(
                f"unknown planner {self.planner!r}; choose one of {', '.join(SEARCH_CONFIGS)}"
            )

    def search(self, domain_pddl: str, problem_pddl: str, *, time_limit: float) -> SearchResult:
        start = time.monotonic()
        if time_limit <= 0:
            return SearchResult(SearchStatus.TIMEOUT, None, 0.0)
        with tempfile.TemporaryDirectory(prefix="afford-fd-") as tmp:
            d = Path(tmp)
            (d / "domain.pddl").write_text(domain_pddl)
            (d / "problem.pddl").write_text(problem_pddl)
            cmd = [
                sys.executable,
                str(_driver()),
                "--plan-file", "sas_plan",
                "--sas-file", "output.sas",
                "--overall-time-limit", str(max(1, math.ceil(time_limit))),
                "--overall-memory-limit", self.memory_limit,
                "domain.pddl", "problem.pddl",
                "--search", SEARCH_CONFIGS[self.planner],
            ]  # fmt: skip
            proc = subprocess.Popen(
                cmd, cwd=d, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                start_new_session=True,
            )  # fmt: skip
            try:
                out, _ = proc.communicate(timeout=time_limit + 0.5)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.communicate()
                log.debug("Fast Downward killed after %.1f s", time_limit)
                return SearchResult(SearchStatus.TIMEOUT, None, time.monotonic() - start)
            elapsed = time.monotonic() - start
            code = proc.returncode
            log.debug("Fast Downward exit %s in %.2f s", code, elapsed)
            if code in (0, 1, 2, 3):
                return SearchResult(SearchStatus.SOLVED, parse_plan((d / "sas_plan").read_text()), elapsed)
            if code in _UNSOLVABLE:
                return SearchResult(SearchStatus.UNSOLVABLE, None, elapsed)
            if code in _TIMEOUT:
                return SearchResult(SearchStatus.TIMEOUT, None, elapsed)
            if code in _MEMORY:
                return SearchResult(SearchStatus.OUT_OF_MEMORY, None, elapsed)
            killed = {-signal.SIGXCPU, -signal.SIGKILL, 256 - signal.SIGXCPU, 256 - signal.SIGKILL}
            if code in killed:  # a component hit the CPU-time limit
                return SearchResult(SearchStatus.TIMEOUT, None, elapsed)
            kind = {31: "rejected the generated PDDL", 33: "rejected the search configuration",
                    34: "does not support a feature of this domain"}.get(code, "failed")  # fmt: skip
            raise BackendError(f"Fast Downward {kind} (exit {code}):\n{out[-3000:]}")


def parse_plan(text: str) -> tuple[tuple[str, tuple[str, ...]], ...]:
    """Parse a ``sas_plan`` file: one ``(name arg ...)`` per line, ``;`` comments."""
    steps = []
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith(";"):
            continue
        parts = line.strip("()").split()
        steps.append((parts[0].lower(), tuple(p.lower() for p in parts[1:])))
    return tuple(steps)
