"""One run directory, one writer: an exclusive OS lock on `<run dir>/.afford.lock`.

The lock is `flock(2)` on an open file, so the kernel releases it the moment its holder exits,
however it exits: a lock left behind by a killed run is not held by anyone, and the next run simply
takes it (and writes its own pid into the file). While a run holds it, a second run on the same
directory fails at once with :class:`RunDirLockedError`, naming the directory and the holder's
pid (read from the file).

Within one process the lock is re-entrant (the CLI takes it before learning models, and
`run_sweep` takes it again): a second `RunDirLock` on a directory this process already holds
shares the first one's lock. The file descriptor is not inheritable, so spawned worker processes
never hold it. A directory that the lock created and that holds nothing else when it is released
is removed again, so a run that fails before writing anything leaves nothing behind.
"""

from __future__ import annotations

import fcntl
import logging
import os
import threading
from pathlib import Path

from afford.config import ConfigError

log = logging.getLogger(__name__)

LOCK_FILE = ".afford.lock"

_held: dict[Path, tuple[int, int]] = {}  # resolved lock path -> (fd, depth) in this process
_guard = threading.Lock()


class RunDirLockedError(ConfigError):
    """Another process is writing to the run directory."""


def _holder(path: Path) -> str:
    try:
        text = path.read_text().strip()
    except OSError:
        return "pid unknown"
    return f"pid {text}" if text.isdigit() else "pid unknown"


class RunDirLock:
    """Exclusive lock on a run directory (created if missing). Use as a context manager."""

    def __init__(self, out_dir: Path | str):
        self.out_dir = Path(out_dir)
        self.path = self.out_dir / LOCK_FILE
        self._key: Path | None = None
        self._created = False

    def acquire(self) -> RunDirLock:
        self._created = not self.out_dir.exists()
        self.out_dir.mkdir(parents=True, exist_ok=True)
        key = self.path.resolve()
        with _guard:
            if key in _held:
                fd, depth = _held[key]
                _held[key] = (fd, depth + 1)
                self._key = key
                return self
            fd = os.open(key, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                os.close(fd)
                raise RunDirLockedError(
                    f"{self.out_dir}: another afford run ({_holder(key)}) is writing to this run "
                    "directory; wait for it to finish or choose another --out"
                ) from None
            except BaseException:
                os.close(fd)
                raise
            previous = os.pread(fd, 64, 0).decode(errors="replace").strip()
            if previous:
                log.info("%s: taking over the lock left by pid %s", self.out_dir, previous)
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
            _held[key] = (fd, 1)
            self._key = key
        return self

    def release(self) -> None:
        if self._key is None:
            return
        with _guard:
            fd, depth = _held[self._key]
            if depth > 1:
                _held[self._key] = (fd, depth - 1)
            else:
                del _held[self._key]
                os.ftruncate(fd, 0)  # the pid no longer names a holder
                if self._created and [p.name for p in self.out_dir.iterdir()] == [LOCK_FILE]:
                    self.path.unlink()  # nothing was written: leave no directory behind
                    self.out_dir.rmdir()
                fcntl.flock(fd, fcntl.LOCK_UN)
                os.close(fd)
        self._key = None

    def __enter__(self) -> RunDirLock:
        return self.acquire()

    def __exit__(self, *exc: object) -> None:
        self.release()


__all__ = ["LOCK_FILE", "RunDirLock", "RunDirLockedError"]
