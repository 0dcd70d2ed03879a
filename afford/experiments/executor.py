"""Run episodes in parallel workers, isolating each episode's faults.

Two executors share one interface (:class:`EpisodeExecutor`, made by :func:`make_executor`) and
the code that runs and records one episode (:func:`attempt_episode` and the ``*_result``
functions): :class:`LocalExecutor`, the process pool below, and
:class:`afford.experiments.ray_executor.RayExecutor`, the same pool as Ray actors.

In the local executor each worker is its own process (started with `spawn`, so it shares no state with the parent and
creates its own resources — its own pybullet client — inside the episode function). The parent
hands a worker one episode at a time over a pipe and waits with a deadline:

- the episode returns  -> its result, as the episode function made it;
- the episode raises   -> a failure recorded with `error=EXCEPTION` and the exception as reason
                          (the traceback goes to the worker log); the worker carries on;
- the deadline passes  -> the worker is killed (SIGKILL) and replaced; the episode is recorded as
                          a failure with `error=TIMEOUT`;
- the worker dies      -> (e.g. a segfault) recorded as `error=CRASH` with the exit status; the
                          worker is replaced.

An episode's result depends only on its spec, never on which worker ran it or when, so the set of
results does not depend on the number of workers (only their order of arrival does). A worker that
cannot even start (e.g. the episode function cannot be imported) is a fault of the harness, not of
an episode: it raises :class:`ExecutorError` and nothing is recorded.
"""

from __future__ import annotations

import enum
import logging
import multiprocessing as mp
import os
import pickle
import signal
import sys
import time
import traceback
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, replace
from multiprocessing.connection import Connection, wait
from pathlib import Path
from typing import Protocol

from afford.experiments.types import EpisodeError, EpisodeResult, EpisodeSpec

log = logging.getLogger(__name__)

EpisodeFn = Callable[[EpisodeSpec], EpisodeResult]

STARTUP_TIMEOUT_S = 120.0


class ExecutorError(RuntimeError):
    """The harness itself failed (a worker could not start), as opposed to an episode."""


class _State(enum.Enum):
    STARTING = "starting"
    IDLE = "idle"
    BUSY = "busy"


@dataclass
class _Worker:
    process: mp.process.BaseProcess
    conn: Connection
    state: _State
    deadline: float
    spec: EpisodeSpec | None = None
    started: float = 0.0


def _one_line(text: str, limit: int = 300) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _die_with_parent() -> None:
    """On Linux, have the kernel SIGKILL this worker if the parent dies (e.g. is SIGKILLed)."""
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes

        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


Reply = tuple[str, str, float]
"""What a worker sends back for one episode: ("ok", result JSON, wall s) or ("error", reason, s)."""


def attempt_episode(episode_fn: EpisodeFn, spec_json: str) -> tuple[Reply, str | None]:
    """Run one episode inside a worker, turning anything it raises into an "error" reply.

    Returns the reply and, when the episode raised, the text of its traceback (for the log).
    Shared by every executor, so an episode's faults are recorded the same way everywhere.
    """
    spec = EpisodeSpec.from_json(spec_json)
    start = time.perf_counter()
    try:
        result = episode_fn(spec)
        if not isinstance(result, EpisodeResult):
            raise TypeError(f"episode function returned {type(result).__name__}, not EpisodeResult")
        if result.spec != spec:
            raise ValueError(f"episode function returned the result of {result.spec}")
        return ("ok", result.to_json(), time.perf_counter() - start), None
    except Exception as exc:  # an episode's fault: record it, keep the worker
        trace = f"episode {spec.key} seed {spec.seed} raised:\n" + traceback.format_exc()
        reason = _one_line(f"{type(exc).__name__}: {exc}")
        return ("error", reason, time.perf_counter() - start), trace


def result_of_reply(spec: EpisodeSpec, reply: Reply) -> EpisodeResult:
    """The recorded result of an episode whose worker replied."""
    kind, payload, wall = reply
    if kind == "ok":
        return replace(EpisodeResult.from_json(payload), wall_time_s=wall)
    result = EpisodeResult.harness_failure(spec, EpisodeError.EXCEPTION, f"exception: {payload}")
    return replace(result, wall_time_s=wall)


def timeout_result(spec: EpisodeSpec, timeout: float, elapsed: float) -> EpisodeResult:
    """The recorded result of an episode whose worker was killed at its deadline."""
    reason = f"timeout: no result after {timeout:g} s (worker killed)"
    result = EpisodeResult.harness_failure(spec, EpisodeError.TIMEOUT, reason)
    return replace(result, wall_time_s=elapsed)


def crash_result(spec: EpisodeSpec, status: str, elapsed: float) -> EpisodeResult:
    """The recorded result of an episode whose worker died under it."""
    reason = f"crash: worker process died ({status})"
    return replace(EpisodeResult.harness_failure(spec, EpisodeError.CRASH, reason), wall_time_s=elapsed)


def check_episode_fn(episode_fn: EpisodeFn) -> None:
    """Workers get the episode function by import: refuse what cannot be pickled."""
    try:
        pickle.dumps(episode_fn)
    except Exception as exc:
        raise TypeError(
            "the episode function must be picklable (a module-level function) to reach "
            f"worker processes: {exc}"
        ) from None


def _worker_main(conn: Connection, episode_fn: EpisodeFn, log_path: str | None) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    _die_with_parent()
    if log_path is not None:  # the simulator writes to the C-level stdout; keep it off the terminal
        fd = os.open(log_path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(fd, 1)
        os.dup2(fd, 2)
        os.close(fd)
    conn.send(("ready", os.getpid()))
    while True:
        try:
            message = conn.recv()
        except (EOFError, OSError):
            return
        if message is None:
            return
        reply, trace = attempt_episode(episode_fn, message)
        if trace is not None:  # the traceback goes to the worker log (stderr)
            print(trace, file=sys.stderr, end="")
            sys.stderr.flush()
        try:
            conn.send(reply)
        except (EOFError, OSError):
            return


def _exit_description(code: int | None) -> str:
    if code is None:
        return "unknown exit status"
    if code < 0:
        try:
            return f"killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exit code {code}"


class LocalExecutor:
    """A pool of local episode worker processes with a hard per-episode timeout. Use as a context manager."""

    def __init__(
        self,
        episode_fn: EpisodeFn,
        *,
        workers: int,
        timeout: float,
        log_path: Path | str | None = None,
        start_method: str = "spawn",
    ):
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        if timeout <= 0:
            raise ValueError(f"timeout must be > 0, got {timeout}")
        check_episode_fn(episode_fn)
        self.episode_fn = episode_fn
        self.workers = workers
        self.timeout = float(timeout)
        self.log_path = str(log_path) if log_path is not None else None
        self._ctx = mp.get_context(start_method)
        self._pool: list[_Worker] = []

    def __enter__(self) -> LocalExecutor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- workers ---------------------------------------------------------------------------

    def _start_worker(self) -> _Worker:
        parent_conn, child_conn = self._ctx.Pipe(duplex=True)
        process = self._ctx.Process(
            target=_worker_main,
            args=(child_conn, self.episode_fn, self.log_path),
            name="afford-episode-worker",
            daemon=True,
        )
        process.start()
        child_conn.close()
        worker = _Worker(
            process, parent_conn, _State.STARTING, time.monotonic() + STARTUP_TIMEOUT_S
        )
        self._pool.append(worker)
        return worker

    def _discard(self, worker: _Worker) -> None:
        if worker.process.is_alive():
            worker.process.kill()
        worker.process.join(timeout=10)
        worker.conn.close()
        self._pool.remove(worker)

    def close(self) -> None:
        """Stop every worker: idle ones are asked to exit, the rest are killed."""
        for worker in list(self._pool):
            if worker.state is _State.IDLE:
                try:
                    worker.conn.send(None)
                except OSError:
                    pass
        for worker in list(self._pool):
            if worker.state is _State.IDLE:
                worker.process.join(timeout=5)
            self._discard(worker)

    # -- running ---------------------------------------------------------------------------

    def run(self, specs: Iterable[EpisodeSpec]) -> Iterator[EpisodeResult]:
        """Yield one result per spec, in order of completion."""
        pending = deque(specs)
        for _ in range(min(self.workers, len(pending)) - len(self._pool)):
            self._start_worker()
        while pending or any(w.state is _State.BUSY for w in self._pool):
            for worker in self._pool:
                if worker.state is _State.IDLE and pending:
                    spec = pending.popleft()
                    worker.conn.send(spec.to_json())
                    worker.state, worker.spec = _State.BUSY, spec
                    worker.started = time.monotonic()
                    worker.deadline = worker.started + self.timeout
            waiting = [w for w in self._pool if w.state is not _State.IDLE]
            if not waiting:  # nothing busy, nothing starting, but work pending: cannot happen
                raise ExecutorError("no worker available")
            timeout = max(0.0, min(w.deadline for w in waiting) - time.monotonic())
            wait([w.conn for w in waiting] + [w.process.sentinel for w in waiting], timeout)
            for worker in waiting:
                result = self._check(worker, replace_if_lost=bool(pending))
                if result is not None:
                    yield result

    def _check(self, worker: _Worker, *, replace_if_lost: bool) -> EpisodeResult | None:
        """Advance one worker's state; return the result of its episode if it ended."""
        message = None
        if worker.conn.poll():
            try:
                message = worker.conn.recv()
            except (EOFError, OSError):
                message = None
        if message is None and worker.process.is_alive() and time.monotonic() < worker.deadline:
            return None  # still working
        if worker.state is _State.STARTING:
            if message is not None and message[0] == "ready":
                worker.state = _State.IDLE
                return None
            status = (
                "did not start in time"
                if worker.process.is_alive()
                else _exit_description(worker.process.exitcode)
            )
            self._discard(worker)
            where = f"; see {self.log_path}" if self.log_path else ""
            raise ExecutorError(f"an episode worker failed to start ({status}){where}")
        spec = worker.spec
        assert spec is not None
        elapsed = time.monotonic() - worker.started
        if message is not None:
            worker.state, worker.spec = _State.IDLE, None
            return result_of_reply(spec, message)
        if worker.process.is_alive():  # past its deadline
            log.info("episode %s exceeded %.1f s; killing its worker", spec.key, self.timeout)
            result = timeout_result(spec, self.timeout, elapsed)
        else:
            status = _exit_description(worker.process.exitcode)
            log.info("the worker running episode %s died (%s)", spec.key, status)
            result = crash_result(spec, status, elapsed)
        self._discard(worker)
        if replace_if_lost:
            self._start_worker()
        return result


# -- one interface, several executors ---------------------------------------------------------


class ExecutorKind(enum.StrEnum):
    LOCAL = "local"  # worker processes on this machine (the default)
    RAY = "ray"  # Ray actors, on a local Ray instance or a cluster (`pip install 'afford[ray]'`)


class EpisodeExecutor(Protocol):
    """Runs episodes with per-episode fault isolation; yields one result per spec, in order of
    completion. An episode that raises, passes its timeout or kills its worker is recorded as
    that episode's failure (see the module doc); only a harness fault raises ExecutorError."""

    def run(self, specs: Iterable[EpisodeSpec]) -> Iterator[EpisodeResult]: ...

    def close(self) -> None: ...

    def __enter__(self) -> EpisodeExecutor: ...

    def __exit__(self, *exc: object) -> None: ...


def make_executor(
    kind: ExecutorKind | str,
    episode_fn: EpisodeFn,
    *,
    workers: int,
    timeout: float,
    log_path: Path | str | None = None,
    address: str | None = None,
) -> EpisodeExecutor:
    """The executor of that kind. `address` (Ray only) names a running Ray cluster; without it,
    Ray starts a private local instance with `workers` CPUs."""
    try:
        kind = ExecutorKind(kind)
    except ValueError:
        allowed = ", ".join(k.value for k in ExecutorKind)
        raise ValueError(f"unknown executor {kind!r}; choose one of {allowed}") from None
    if kind is ExecutorKind.LOCAL:
        if address is not None:
            raise ValueError("an address is for the ray executor only")
        return LocalExecutor(episode_fn, workers=workers, timeout=timeout, log_path=log_path)
    try:
        from afford.experiments.ray_executor import RayExecutor
    except ImportError as exc:
        raise ExecutorError(
            f"the ray executor needs Ray ({exc}); install it with: pip install 'afford[ray]'"
        ) from None
    return RayExecutor(
        episode_fn, workers=workers, timeout=timeout, log_path=log_path, address=address
    )
