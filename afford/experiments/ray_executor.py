"""Run episodes on Ray: the local executor's pool, with Ray actors as the workers.

Each worker is one Ray actor (`num_cpus=1`, never restarted, no task retries) holding the
episode function. The driver hands each actor one episode at a time and waits with a deadline,
exactly as :class:`afford.experiments.executor.LocalExecutor` does, and records faults the same
way, through the same functions:

- the episode returns  -> its result;
- the episode raises   -> `error=EXCEPTION` (the traceback is appended to the driver's worker log);
- the deadline passes  -> the actor is killed (`ray.kill`) and replaced; `error=TIMEOUT`;
- the actor dies       -> (a segfault, `os._exit`, a lost node) `error=CRASH`; it is replaced.

Without an address, a private local Ray instance with `workers` CPUs is started (and shut down
at close); its workers import afford (and the episode function) from the driver's `sys.path`.
With an address (`ray://host:10001`, `host:6379` or `auto`), the sweep joins that cluster, whose
nodes must have afford installed (see the README's "Running on Ray"). If Ray is already
initialised in this process, that instance is used and left running.
"""

from __future__ import annotations

import logging
import os
import sys
import time
from collections import deque
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import ray
from ray.exceptions import GetTimeoutError, RayActorError, RayError

from afford.experiments.executor import (
    STARTUP_TIMEOUT_S,
    EpisodeFn,
    ExecutorError,
    Reply,
    attempt_episode,
    check_episode_fn,
    crash_result,
    result_of_reply,
    timeout_result,
)
from afford.experiments.types import EpisodeResult, EpisodeSpec

log = logging.getLogger(__name__)


class _EpisodeWorker:
    """The body of one actor: runs episodes one at a time with the shared fault handling."""

    def __init__(self, episode_fn: EpisodeFn):
        self.episode_fn = episode_fn

    def ready(self) -> int:
        return os.getpid()

    def run(self, spec_json: str) -> tuple[Reply, str | None]:
        return attempt_episode(self.episode_fn, spec_json)


_Actor = ray.remote(num_cpus=1, max_restarts=0, max_task_retries=0)(_EpisodeWorker)


@dataclass
class _Slot:
    actor: object
    ref: object | None  # the pending call: ready() while starting, run() while busy
    starting: bool
    deadline: float
    spec: EpisodeSpec | None = None
    started: float = 0.0


def _reason(exc: BaseException, limit: int = 200) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    first = text.split(". ")[0]
    return f"{type(exc).__name__}: {first}"[:limit]


@contextmanager
def _driver_sys_path_exported(local: bool) -> Iterator[None]:
    """While a local Ray instance starts, export the driver's sys.path as PYTHONPATH: its
    processes inherit the environment, so its workers import afford (and the episode function)
    from where the driver does, as the local executor's spawned workers do. (A runtime_env with
    the same variable works too, but costs about 2 s more per worker start on 2 cores.)"""
    if not local:
        yield
        return
    before = os.environ.get("PYTHONPATH")
    os.environ["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
    try:
        yield
    finally:
        if before is None:
            os.environ.pop("PYTHONPATH", None)
        else:
            os.environ["PYTHONPATH"] = before


class RayExecutor:
    """A pool of Ray actors with a hard per-episode timeout. Use as a context manager."""

    def __init__(
        self,
        episode_fn: EpisodeFn,
        *,
        workers: int,
        timeout: float,
        log_path: Path | str | None = None,
        address: str | None = None,
    ):
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        if timeout <= 0:
            raise ValueError(f"timeout must be > 0, got {timeout}")
        check_episode_fn(episode_fn)
        self.episode_fn = episode_fn
        self.workers = workers
        self.timeout = float(timeout)
        self.log_path = Path(log_path) if log_path is not None else None
        self.address = address
        self._owns_ray = False
        self._slots: list[_Slot] = []
        self._connect()

    # -- the Ray instance ------------------------------------------------------------------

    def _connect(self) -> None:
        if ray.is_initialized():
            return
        options: dict = {"log_to_driver": False, "logging_level": logging.WARNING}
        if self.address is None:
            options |= {"num_cpus": self.workers, "include_dashboard": False}
        try:
            with _driver_sys_path_exported(self.address is None):
                ray.init(address=self.address, **options)
        except (ConnectionError, RuntimeError, ValueError) as exc:
            where = self.address or "a local Ray instance"
            raise ExecutorError(f"cannot start or reach {where}: {_reason(exc)}") from None
        self._owns_ray = True

    def __enter__(self) -> RayExecutor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        for slot in list(self._slots):
            self._discard(slot)
        if self._owns_ray and ray.is_initialized():
            ray.shutdown()
        self._owns_ray = False

    # -- actors ----------------------------------------------------------------------------

    def _start_worker(self) -> _Slot:
        actor = _Actor.remote(self.episode_fn)
        slot = _Slot(actor, actor.ready.remote(), True, time.monotonic() + STARTUP_TIMEOUT_S)
        self._slots.append(slot)
        return slot

    def _discard(self, slot: _Slot) -> None:
        try:
            ray.kill(slot.actor, no_restart=True)
        except RayError:
            pass
        self._slots.remove(slot)

    def _write_log(self, text: str) -> None:
        if self.log_path is None:
            log.info("%s", text)
            return
        with open(self.log_path, "a") as f:
            f.write(text)

    # -- running ---------------------------------------------------------------------------

    def run(self, specs: Iterable[EpisodeSpec]) -> Iterator[EpisodeResult]:
        """Yield one result per spec, in order of completion."""
        pending = deque(specs)
        for _ in range(min(self.workers, len(pending)) - len(self._slots)):
            self._start_worker()
        while pending or any(s.spec is not None for s in self._slots):
            for slot in self._slots:
                if not slot.starting and slot.spec is None and pending:
                    spec = pending.popleft()
                    slot.ref = slot.actor.run.remote(spec.to_json())
                    slot.spec, slot.started = spec, time.monotonic()
                    slot.deadline = slot.started + self.timeout
            waiting = [s for s in self._slots if s.ref is not None]
            if not waiting:
                raise ExecutorError("no worker available")
            timeout = max(0.0, min(s.deadline for s in waiting) - time.monotonic())
            ray.wait([s.ref for s in waiting], num_returns=1, timeout=timeout)
            done, _ = ray.wait([s.ref for s in waiting], num_returns=len(waiting), timeout=0)
            done_ids = {ref.hex() for ref in done}
            for slot in waiting:
                result = self._check(slot, slot.ref.hex() in done_ids, replace_if_lost=bool(pending))
                if result is not None:
                    yield result

    def _check(self, slot: _Slot, done: bool, *, replace_if_lost: bool) -> EpisodeResult | None:
        """Advance one actor's state; return the result of its episode if it ended."""
        if not done and time.monotonic() < slot.deadline:
            return None
        if slot.starting:
            try:
                ray.get(slot.ref, timeout=0 if done else 0.001)
            except (RayError, GetTimeoutError) as exc:
                status = "did not start in time" if not done else _reason(exc)
                self._discard(slot)
                raise ExecutorError(f"an episode worker (Ray actor) failed to start ({status})") from None
            slot.starting, slot.ref = False, None
            return None
        spec = slot.spec
        assert spec is not None
        elapsed = time.monotonic() - slot.started
        if done:
            try:
                reply, trace = ray.get(slot.ref)
            except RayActorError as exc:
                log.info("the actor running episode %s died (%s)", spec.key, _reason(exc))
                result = crash_result(spec, _reason(exc), elapsed)
            except RayError as exc:  # the call itself failed (e.g. the result could not travel)
                result = crash_result(spec, _reason(exc), elapsed)
            else:
                if trace is not None:
                    self._write_log(trace)
                slot.ref, slot.spec = None, None
                return result_of_reply(spec, reply)
        else:
            log.info("episode %s exceeded %.1f s; killing its actor", spec.key, self.timeout)
            result = timeout_result(spec, self.timeout, elapsed)
        self._discard(slot)
        if replace_if_lost:
            self._start_worker()
        return result


__all__ = ["RayExecutor"]
