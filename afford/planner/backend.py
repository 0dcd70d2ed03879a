"""The discrete search behind one small interface; Fast Downward (from PyPI) is the default.

Everything about Fast Downward (where it is, how it is called, its exit codes and its plan
file format) lives in this module.

By default the translator (the ``fast-downward.translate`` package) runs in this process and
only the compiled search binary is started per call: a fresh Python process for the driver
and the translator costs about 0.15 s a call, which was most of the planning time of the
project's tasks (measured: 0.16 s per call through the driver, 0.02 s in-process, on the
Task 1 problems of the focused algorithm). ``FastDownward(in_process=False)`` keeps the
driver subprocess.
"""

from __future__ import annotations

import contextlib
import functools
import gc
import importlib.util
import io
import itertools
import logging
import math
import os
import pickle
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import Protocol

from afford.lru import LRUCache
from afford.planner.errors import BackendError
from afford.planner.sas_text import sas_text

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
    "astar-lmcut": "astar(lmcut())",
    "astar-hmax": "astar(hmax(axioms=approximate_negative))",
}
# "optimal" is resolved per domain: lmcut (admissible, strong) cannot read axioms (exit 34), so a
# domain with derived predicates is searched with hmax, whose approximate_negative axioms only
# ever over-approximate what is reachable (Fast Downward guarantees admissibility only without
# axioms; every optimal plan these tests replay agrees with blind A*).
OPTIMAL = "optimal"
OPTIMAL_CONFIGS = {False: "astar-lmcut", True: "astar-hmax"}

# The plugins of SEARCH_CONFIGS that take Fast Downward's ``verbosity`` option (see silenced).
LOGGING_PLUGINS = frozenset({"ff", "landmark_sum", "lm_rhw", "lm_reasonable_orders_hps", "lazy_greedy",
                             "eager_greedy", "lazy_wastar", "astar", "blind", "lmcut", "hmax"})  # fmt: skip


def silenced(config: str) -> str:
    """``config`` with ``verbosity=silent`` as the last argument of each of its plugins that
    logs (:data:`LOGGING_PLUGINS`; ``let`` and lists are left as they are).

    Why: every line the search binary logs is prefixed with its peak memory, read from
    ``/proc/self/status`` for that line, and at the default verbosity the search logs each
    new best heuristic value and each g layer. On Task 3's searches that made the search
    itself 0.54 ms instead of 0.14 ms and the child's wall 6.1 ms instead of 5.3 ms (median,
    n = 100, paired; see docs/planner_speed.md). Verbosity changes what is logged, not what is
    searched: the same plans and exit codes on every search of tasks 1-5 (tested, and the
    plans check). The search's errors (unsupported features, usage) are still printed."""
    out: list[str] = []
    stack: list[tuple[str, bool]] = []  # (plugin name, has arguments) of each open parenthesis
    for i, char in enumerate(config):
        if char == "(":
            j = len(out)
            while j > 0 and (out[j - 1].isalnum() or out[j - 1] == "_"):
                j -= 1
            stack.append(("".join(out[j:]), config[i + 1 : i + 2] != ")"))
        elif char == ")":
            name, has_args = stack.pop()
            if name in LOGGING_PLUGINS:
                out.append(",verbosity=silent" if has_args else "verbosity=silent")
        out.append(char)
    if stack:
        raise BackendError(f"unbalanced search configuration: {config!r}")
    return "".join(out)


def resolve_config(planner: str, domain_pddl: str, problem_pddl: str = "", sas: str | None = None) -> str:
    """The search configuration name for ``planner`` on this task (``optimal`` resolved: the
    translated task has axioms if its SAS text has rules; without it, if the domain has derived
    predicates or a quantifier or disjunction appears, which the translator turns into axioms)."""
    if planner != OPTIMAL:
        return planner
    if sas is not None:
        axioms = "\nbegin_rule\n" in sas
    else:
        text = (domain_pddl + problem_pddl).lower()
        axioms = any(word in text for word in (":derived", "(exists", "(forall", "(imply", "(or"))
    return OPTIMAL_CONFIGS[axioms]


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


def _search_binary() -> Path:
    binary = _driver().parent / "builds" / "release" / "bin" / "downward"
    if not binary.exists():
        raise BackendError(f"Fast Downward search binary missing at {binary}")
    return binary


RAM_DIRS = ("/dev/shm",)  # memory-backed directories for the search's files, if one is writable


def scratch_dir(candidates: tuple[str, ...] | None = None) -> str | None:
    """Where a search's temporary directory goes: the first writable memory-backed directory
    of ``candidates``, else None (the system's temporary directory). Why: each call writes the
    SAS task and reads the plan file there; on this machine's disk, creating, writing and
    removing that directory took 4 ms a call (0.14 ms in /dev/shm), 3-6% of a Task 1 or 3 solve."""
    for path in RAM_DIRS if candidates is None else candidates:
        if os.path.isdir(path) and os.access(path, os.W_OK | os.X_OK):
            return path
    return None


PIPE_CAPACITY = 65536  # bytes a Linux pipe holds by default (pipe(7)): a write that fits never blocks

_UNSOLVABLE = {10, 11, 12, 13}
_TIMEOUT = {21, 23, 24}
_MEMORY = {20, 22}


@dataclass(frozen=True)
class FastDownward:
    """Fast Downward in a private temporary directory.

    ``in_process`` (default): the translator runs in this process (its output captured), then
    the search binary runs as a subprocess with CPU-time and memory limits. Otherwise the whole
    driver (``fast-downward.py``) runs as a subprocess, as the planner's first version did.

    ``early_start`` (in process; off by default): the search child is started before the
    translator runs and handed the SAS text on a pipe when it is done. Why it was tried: half of
    the child's wall time is its own start (exec, loading, static initialisation, before it reads
    its input), which could overlap the translator on the other core. Measured on a quiet
    machine with a core free (2026-12-21, interleaved, Task 3, 20 extra, n = 40 each), it was
    not faster: wall ratio on/off 1.048 (q1-q3 0.93-1.11) hand, 1.019 (0.97-1.11) learned; so
    the default stays the old order (docs/planner_speed.md, "After round 1"). Its command is
    the one it would get after the translator (for ``optimal``, guessed from the PDDL text; if
    the SAS task says otherwise the child is ended and a new one started), and its CPU-time
    limit is set anew from the time then left, so the search runs as it would have. A child
    the translator's failure or timeout leaves unused is killed. ``early_start=False`` starts
    it after the translator, reading the SAS text from a file (the default).
    """

    planner: str = "lazy-greedy-ff-lm"
    memory_limit: str = "4G"
    in_process: bool = True
    cost_bound: int | None = None  # A* only: plans must cost less (Fast Downward's bound=)
    lean_rules: bool = True  # in-process translator: no redundant object-type atoms (see translate)
    quiet: bool = True  # the search logs nothing but its plan and statistics (see silenced)
    known_invariants: bool = True  # in-process translator: invariants once per domain (see translate)
    early_start: bool = False  # in-process: start the search child while the translator runs (measured, not kept)

    def __post_init__(self) -> None:
        if self.planner not in SEARCH_CONFIGS and self.planner != OPTIMAL:
            raise BackendError(
                f"unknown planner {self.planner!r}; choose one of {OPTIMAL}, {', '.join(SEARCH_CONFIGS)}"
            )

    @property
    def optimal(self) -> bool:
        """Whether plans are optimal (length, or cost where the domain has costs)."""
        return self.planner in (OPTIMAL, "astar-blind", "astar-lmcut", "astar-hmax")

    def search(self, domain_pddl: str, problem_pddl: str, *, time_limit: float) -> SearchResult:
        start = time.monotonic()
        if time_limit <= 0:
            return SearchResult(SearchStatus.TIMEOUT, None, 0.0)
        with tempfile.TemporaryDirectory(prefix="afford-fd-", dir=scratch_dir()) as tmp:
            d = Path(tmp)
            if self.in_process:
                return self._search_in_process(d, domain_pddl, problem_pddl, time_limit, start)
            return self._search_driver(d, domain_pddl, problem_pddl, time_limit, start)

    def _config(self, domain_pddl: str, problem_pddl: str = "", sas: str | None = None) -> str:
        config = SEARCH_CONFIGS[resolve_config(self.planner, domain_pddl, problem_pddl, sas)]
        if self.cost_bound is not None:
            if not config.startswith("astar("):
                raise BackendError(f"a cost bound needs an A* search, not {self.planner!r}")
            config = f"{config[:-1]},bound={self.cost_bound})"
        return silenced(config) if self.quiet else config

    # -- translator in this process, search binary as a subprocess ---------------------------
    def _search_in_process(
        self, d: Path, domain_pddl: str, problem_pddl: str, time_limit: float, start: float
    ) -> SearchResult:
        memory = _memory_bytes(self.memory_limit)
        early = None  # (its command, the child): started before the translator (see early_start)
        if self.early_start:
            cmd = self._search_command(self._config(domain_pddl, problem_pddl))
            early = (cmd, self._spawn(cmd, d, (_cpu_seconds(time_limit), memory), stdin=subprocess.PIPE))
        try:
            sas = translate(domain_pddl, problem_pddl, time_limit=time_limit, lean_rules=self.lean_rules,
                            known_invariants=self.known_invariants)  # fmt: skip
        except TranslateTimeout:
            _kill(early)
            return SearchResult(SearchStatus.TIMEOUT, None, time.monotonic() - start)
        except MemoryError:
            _kill(early)
            return SearchResult(SearchStatus.OUT_OF_MEMORY, None, time.monotonic() - start)
        except BaseException:
            _kill(early)
            raise
        remaining = time_limit - (time.monotonic() - start)
        if remaining <= 0:
            _kill(early)
            return SearchResult(SearchStatus.TIMEOUT, None, time.monotonic() - start)
        cmd = self._search_command(self._config(domain_pddl, problem_pddl, sas))
        limits = (_cpu_seconds(remaining), memory)
        if early is not None and early[0] == cmd:  # the limits it would have got if started now
            return self._run(cmd, d, remaining, start, limits=limits, proc=early[1], sas=sas)
        _kill(early)  # "optimal" guessed from the text, and the SAS task said otherwise
        (d / "output.sas").write_text(sas)
        with open(d / "output.sas") as stdin:
            return self._run(cmd, d, remaining, start, stdin=stdin, limits=limits)

    @staticmethod
    def _search_command(config: str) -> list[str]:
        return [str(_search_binary()), "--search", config, "--internal-plan-file", "sas_plan"]

    # -- the whole driver as a subprocess ----------------------------------------------------
    def _search_driver(
        self, d: Path, domain_pddl: str, problem_pddl: str, time_limit: float, start: float
    ) -> SearchResult:
        (d / "domain.pddl").write_text(domain_pddl)
        (d / "problem.pddl").write_text(problem_pddl)
        cmd = [
            sys.executable,
            str(_driver()),
            "--plan-file", "sas_plan",
            "--sas-file", "output.sas",
            *(("--overall-time-limit", str(max(1, math.ceil(time_limit))))
              if math.isfinite(time_limit) else ()),
            "--overall-memory-limit", self.memory_limit,
            "domain.pddl", "problem.pddl",
            "--search", self._config(domain_pddl, problem_pddl),
        ]  # fmt: skip
        return self._run(cmd, d, time_limit, start)

    @staticmethod
    def _spawn(cmd: list[str], d: Path, limits: tuple[int | None, int] | None = None, **popen) -> subprocess.Popen:
        proc = subprocess.Popen(
            cmd, cwd=d, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
            start_new_session=True, **popen,
        )  # fmt: skip
        if limits is not None:
            _limit(proc.pid, *limits)
        return proc

    def _run(
        self, cmd: list[str], d: Path, time_limit: float, start: float,
        limits: tuple[int | None, int] | None = None, proc: subprocess.Popen | None = None,
        sas: str | None = None, **popen,
    ) -> SearchResult:  # fmt: skip
        """Runs ``cmd`` (or waits for ``proc``, already started with it, after handing it
        ``sas`` on its standard input and setting ``limits`` anew) and reads its answer."""
        if proc is None:
            proc = self._spawn(cmd, d, limits, **popen)
        elif limits is not None:
            _limit(proc.pid, *limits)
        if sas is not None and sas.isascii() and len(sas) <= PIPE_CAPACITY:
            # fits an empty pipe of the default size: written at once, without waiting for the
            # child (communicate's chunked writes and polling cost 0.2 ms more a call); a larger
            # text goes through communicate. communicate then closes the pipe
            with contextlib.suppress(BrokenPipeError):  # a child that exited early: its code says why
                proc.stdin.write(sas)
            sas = None
        try:
            out, _ = proc.communicate(sas, timeout=time_limit + 0.5 if math.isfinite(time_limit) else None)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
            log.debug("Fast Downward killed after %.1f s", time_limit)
            return SearchResult(SearchStatus.TIMEOUT, None, time.monotonic() - start)
        elapsed = time.monotonic() - start
        code = proc.returncode
        log.debug("Fast Downward exit %s in %.3f s", code, elapsed)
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


def _cpu_seconds(time_limit: float) -> int | None:
    return math.ceil(time_limit) if math.isfinite(time_limit) else None


def _kill(early: tuple[list[str], subprocess.Popen] | None) -> None:
    """Ends a search child started before the translator that will not be used (its whole
    process group, as a timed-out search is ended) and reaps it."""
    if early is None:
        return
    proc = early[1]
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGKILL)
    proc.communicate()


def _memory_bytes(limit: str) -> int:
    units = {"K": 2**10, "M": 2**20, "G": 2**30}
    text = limit.strip().upper()
    if text and text[-1] in units:
        return int(float(text[:-1]) * units[text[-1]])
    return int(text)


def _limit(pid: int, cpu_seconds: int | None, memory: int) -> None:
    """CPU-time and memory limits on a started child, set from the parent with prlimit.

    Not set with ``preexec_fn``: that forces subprocess to fork the whole Python process (with
    pybullet and numpy loaded, 5-10 ms more per call, measured) instead of its vfork fast path.
    The child has then run for microseconds, reading its input; the wall-clock timeout of
    ``_run`` stays the outer guard. A child that has already exited needs no limits.
    """
    import resource

    try:
        if cpu_seconds is not None:
            resource.prlimit(pid, resource.RLIMIT_CPU, (max(1, cpu_seconds), max(1, cpu_seconds) + 1))
        resource.prlimit(pid, resource.RLIMIT_AS, (memory, memory))
    except (ProcessLookupError, PermissionError, OSError) as exc:
        log.debug("could not limit Fast Downward's search (pid %d): %s", pid, exc)


class TranslateTimeout(Exception):
    """The in-process translator ran past its time limit."""


_TRANSLATOR_LOCK = threading.Lock()


def translate(
    domain_pddl: str, problem_pddl: str, *, time_limit: float = math.inf, lean_rules: bool = True,
    known_invariants: bool = True,
) -> str:  # fmt: skip
    """Fast Downward's translator, in this process: PDDL text in, SAS text out.

    The translator keeps its options in a module global and prints its progress; both are
    handled here (a lock, captured output). In the main thread a timer interrupts it after
    ``time_limit`` (raising :class:`TranslateTimeout`); elsewhere it runs to completion.
    ``lean_rules``: its grounding program without the object-type atoms that cannot filter
    anything (:func:`_lean_rules`); the same SAS text, with less grounding work.
    ``known_invariants``: the invariant synthesis done once per domain and set of inequality
    preconditions (:func:`_known_invariants`); the same SAS text.
    """
    from fast_downward.translate import main as fd_main
    from fast_downward.translate import normalize, options
    from fast_downward.translate.pddl_parser import lisp_parser, parse_error

    with _TRANSLATOR_LOCK, _alarm(time_limit), _no_gc():
        if options.options is None:
            options.set_options(["domain.pddl", "problem.pddl"])
        captured = io.StringIO()
        try:
            with contextlib.redirect_stdout(captured):
                problem = lisp_parser.parse_nested_list(problem_pddl.splitlines())
                task = _parse_task(domain_pddl, problem)
                normalize.normalize(task)
                with _lean_rules(lean_rules), _known_invariants(domain_pddl, known_invariants):
                    sas_task = fd_main.pddl_to_sas(task)
                text = sas_text(sas_task)
        except (TranslateTimeout, MemoryError):
            raise
        except (parse_error.ParseError, SystemExit, Exception) as exc:  # its errors have no family
            raise BackendError(
                f"Fast Downward's translator rejected the generated PDDL: {exc!r}\n"
                f"{captured.getvalue()[-2000:]}"
            ) from exc
    return text


@contextlib.contextmanager
def _lean_rules(enabled: bool):
    """Fast Downward's grounding program (its datalog rules) without the ``type@object`` atom
    of a variable that a positive atom of the same rule body binds, while the translator runs.

    Why: the translator gives every parameter of every action, axiom and existential a type
    atom, and ``type@object`` holds for every object, so where another atom binds the variable
    (to an object: the translator's parser rejects a fact naming an undeclared one) it
    filters nothing, yet each one is one more join per grounding. Task 3's
    first search: two joins per move instead of five; the translator's median over the searches of
    tasks 1-5 (seeds 0-9) took 13.9 -> 9.4 ms on Task 3's, 28.2 -> 16.8 ms on Task 4's. The model (the set of reachable atoms, actions
    and axioms) is the same; only the order atoms are found in changes, which the translator
    makes no use of: it sorts the SAS operators and axioms, and its variables and mutex groups
    come from sorted groups (it has to be independent of the order of its hash-ordered sets).
    A variable bound only by a negated atom keeps its type atom. Measured: the same SAS text
    as without this on every translator input of tasks 1-5 (seeds 0-9, hand and learned; see
    docs/planner_speed.md) and in tests/planner/test_speed_translate.py.
    ``FastDownward(lean_rules=False)`` translates with every type atom."""
    if not enabled:
        yield
        return
    from fast_downward.translate import normalize
    from fast_downward.translate.pddl.pddl_types import _get_type_predicate_name

    original = normalize.condition_to_rule_body
    object_type = _get_type_predicate_name("object")

    def rule_body(parameters, condition, pne=None):
        body = original(parameters, condition, pne)
        bound = {a for atom in body if atom.predicate != object_type for a in atom.args}
        return [atom for atom in body if atom.predicate != object_type or atom.args[0] not in bound]

    normalize.condition_to_rule_body = rule_body
    try:
        yield
    finally:
        normalize.condition_to_rule_body = original


INVARIANTS_CACHED = 16  # invariant sets kept by the translator front end (see _known_invariants)
_INVARIANTS: LRUCache[tuple] = LRUCache(INVARIANTS_CACHED)


@contextlib.contextmanager
def _known_invariants(domain_pddl: str, enabled: bool):
    """Fast Downward's invariant synthesis (``invariant_finder.find_invariants``) run once per
    domain text and set of inequality preconditions, while the translator runs.

    Why: every search of a solve hands the translator the same domain, and the synthesis was
    6-7% of its time on Task 3's searches. What it finds depends on the normalised task's
    actions and predicates, which come from the domain text alone (the problem adds objects,
    facts and a goal, which normalisation turns into axioms, not actions), and on the
    reachable action parameters only through the inequality preconditions it adds to an action
    whose two parameters are never equal in any reachable instance
    (``BalanceChecker.add_inequality_preconds``, mirrored in :func:`_inequalities`); its random
    order of checking actions is seeded afresh for each call. So the key is (domain text,
    those inequalities), and a cached result is the sequence the synthesis yields for it. The
    invariants are only read afterwards (instantiated with the problem's initial facts). Measured:
    the same SAS text as without this on every translator input of tasks 1-5 (seeds 0-9, hand
    and learned; docs/planner_speed.md) and in tests/planner/test_known_invariants.py.
    ``FastDownward(known_invariants=False)`` synthesises them for every call."""
    if not enabled:
        yield
        return
    from fast_downward.translate import invariant_finder

    original = invariant_finder.find_invariants

    def find_invariants(task, reachable_action_params):
        key = (domain_pddl, _inequalities(task, reachable_action_params))
        return iter(_INVARIANTS.get(key, lambda: tuple(original(task, reachable_action_params))))

    invariant_finder.find_invariants = find_invariants
    try:
        yield
    finally:
        invariant_finder.find_invariants = original


def _inequalities(task, reachable_action_params) -> tuple | None:
    """Per action of ``task`` (in order), the parameter position pairs that no reachable
    instance binds to the same object: the pairs ``BalanceChecker.add_inequality_preconds``
    turns into preconditions (none for an action of fewer than two parameters)."""
    if reachable_action_params is None:
        return None
    pairs = []
    for action in task.actions:
        arity = len(action.parameters)
        if arity < 2:
            pairs.append(())
            continue
        instances = reachable_action_params[action]
        pairs.append(tuple((i, j) for i, j in itertools.combinations(range(arity), 2)
                           if all(params[i] != params[j] for params in instances)))  # fmt: skip
    return tuple(pairs)


@contextlib.contextmanager
def _no_gc():
    """The cyclic garbage collector paused while the translator runs (restored after, as it
    was). Why: the translator allocates a great many small objects that live until it returns,
    so each of the collector's young-generation passes walked them again and found little to
    free; on Task 3's searches (20 extra objects) that was 9 of the 11 ms a solve spent in the
    collector, with a full collection in about one solve of seven. What it leaves behind is
    freed by reference counting, or by the collector's next pass once it runs again; the
    translator's output does not depend on when the collector runs."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


DOMAINS_CACHED = 16  # parsed domains kept by the translator front end (see _parse_task)
_DOMAINS: LRUCache[bytes] = LRUCache(DOMAINS_CACHED)


def _parse_task(domain_pddl: str, problem: list):
    """The translator's ``parsing_functions.parse_task`` with the domain parsed once per text.

    Why: every search of a solve (and every solve of an episode) hands the translator the same
    domain text, and parsing it was about 6% of the translator's time on Task 3's searches. The
    parse is kept pickled and a fresh copy unpickled for each call (7x faster than parsing),
    because the translator's normalisation rewrites the task's actions and axioms in place.
    Otherwise the steps of ``parse_task`` (the problem parsed against the domain's types and
    predicates, duplicate checks, the ``=`` atoms), so the task is the one it builds."""
    from fast_downward.translate import pddl
    from fast_downward.translate.pddl_parser import lisp_parser
    from fast_downward.translate.pddl_parser import parsing_functions as pf

    def parse() -> bytes:
        parsed = tuple(pf.parse_domain_pddl(pf.Context(), lisp_parser.parse_nested_list(domain_pddl.splitlines())))
        return pickle.dumps(parsed, protocol=pickle.HIGHEST_PROTOCOL)

    blob = _DOMAINS.get(domain_pddl, parse)
    (domain_name, domain_requirements, types, type_dict, constants, predicates, predicate_dict,
     functions, actions, axioms) = pickle.loads(blob)  # fmt: skip
    context = _context_class()()
    if not isinstance(problem, list):
        context.error("Invalid definition of a PDDL problem.")
    problem_name, problem_domain_name, problem_requirements, objects, init, goal, use_metric = pf.parse_problem_pddl(
        context, problem, type_dict, predicate_dict, {c.name for c in constants})
    if domain_name != problem_domain_name:
        context.error(f"The domain name specified by the problem file ({problem_domain_name}) does not "
                      f"match the name specified by the domain file ({domain_name}).")  # fmt: skip
    requirements = pddl.Requirements(sorted(set(domain_requirements.requirements + problem_requirements.requirements)))
    objects = constants + objects
    pf.check_for_duplicates(context, [o.name for o in objects], "object")
    pf.check_for_duplicates(context, [a.name for a in actions], "action")
    init += [pddl.Atom("=", (obj.name, obj.name)) for obj in objects]
    return pddl.Task(domain_name, problem_name, requirements, types, objects, predicates, functions, init, goal, actions,
                     axioms, use_metric)  # fmt: skip


@functools.cache
def _context_class():
    """The translator parser's ``Context`` with a cheaper ``layer`` (see :class:`_Layer`)."""
    from fast_downward.translate.pddl_parser import parsing_functions as pf

    class Context(pf.Context):
        def layer(self, message: str) -> _Layer:
            return _Layer(self._traceback, message)

    return Context


class _Layer:
    """``Context.layer`` of the translator's parser as a plain context manager.

    Why: the parser enters one layer (the message its errors name) per object and initial
    fact, through ``contextlib.contextmanager``, whose generator made that about 1 us a layer,
    some 300 a Task 3 problem; this is a third of that. The same trace: the message is
    pushed on entry and popped on a normal exit (checked, as the original asserts); when the
    block raises, the original's generator never resumes, so the message stays, as here."""

    __slots__ = ("message", "trace")

    def __init__(self, trace: list, message: str) -> None:
        self.trace = trace
        self.message = message

    def __enter__(self) -> None:
        self.trace.append(self.message)

    def __exit__(self, kind, value, traceback) -> bool:
        if kind is None and self.trace.pop() != self.message:
            raise AssertionError(f"parser layers out of order at {self.message!r}")
        return False


@contextlib.contextmanager
def _alarm(seconds: float):
    usable = (
        math.isfinite(seconds)
        and threading.current_thread() is threading.main_thread()
        and signal.getsignal(signal.SIGALRM) in (signal.SIG_DFL, None)
    )
    if not usable:
        yield
        return

    def fire(signum, frame):
        raise TranslateTimeout

    signal.signal(signal.SIGALRM, fire)
    signal.setitimer(signal.ITIMER_REAL, max(seconds, 1e-3))
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, signal.SIG_DFL)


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
