"""The run directory's durable state: `episodes.jsonl`, and atomic writes for everything else.

Each finished episode is one JSON line, appended, flushed and fsynced before the next one is
recorded, so a sweep killed at any moment loses at most the line being written. On load, a
half-written last line (no newline, or not JSON) is dropped and the file truncated back to the
last whole line; that episode is then simply run again. A bad line anywhere else is corruption
and raises :class:`StoreError` rather than being guessed at.
"""

from __future__ import annotations

import json
import logging
import os
import tempfile
from pathlib import Path

from afford.config import ConfigError
from afford.experiments.types import EpisodeKey, EpisodeResult

log = logging.getLogger(__name__)

EPISODES_FILE = "episodes.jsonl"


class StoreError(ConfigError):
    """`episodes.jsonl` holds something other than whole episode lines."""


class EpisodeStore:
    """Append-only episode records keyed by (task, distractors, method, run)."""

    def __init__(self, path: Path | str):
        self.path = Path(path)
        self.dropped_tail = False  # set by load() when a half-written last line was removed

    def load(self) -> dict[EpisodeKey, EpisodeResult]:
        """Every recorded episode; repairs a half-written last line (see the module doc)."""
        if not self.path.exists():
            return {}
        if not self.path.is_file():
            raise StoreError(f"{self.path}: not a file")
        data = self.path.read_bytes()
        records: dict[EpisodeKey, EpisodeResult] = {}
        offset = 0
        line_no = 0
        while offset < len(data):
            end = data.find(b"\n", offset)
            line_no += 1
            whole = end != -1
            raw = data[offset:end] if whole else data[offset:]
            next_offset = end + 1 if whole else len(data)
            is_last = next_offset >= len(data)
            if not raw.strip():
                offset = next_offset
                continue
            try:
                if not whole:
                    raise ValueError("no newline")
                result = EpisodeResult.from_json(raw.decode())
            except (ValueError, TypeError, UnicodeDecodeError) as exc:
                if is_last:
                    log.warning("%s: dropping half-written line %d (%s)", self.path, line_no, exc)
                    self._truncate(offset)
                    self.dropped_tail = True
                    break
                raise StoreError(
                    f"{self.path}: line {line_no} is not an episode record: {exc}"
                ) from None
            if result.key in records:
                log.warning(
                    "%s: line %d repeats episode %s; keeping the first",
                    self.path,
                    line_no,
                    result.key,
                )
            else:
                records[result.key] = result
            offset = next_offset
        return records

    def _truncate(self, size: int) -> None:
        with open(self.path, "r+b") as f:
            f.truncate(size)
            f.flush()
            os.fsync(f.fileno())

    def append(self, result: EpisodeResult) -> None:
        """Record one episode durably (one write of one whole line, then fsync)."""
        line = (result.to_json() + "\n").encode()
        fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        try:
            written = os.write(fd, line)
            while written < len(line):  # regular files write everything; be safe anyway
                written += os.write(fd, line[written:])
            os.fsync(fd)
        finally:
            os.close(fd)


def _file_mode() -> int:
    umask = os.umask(0o022)
    os.umask(umask)
    return 0o666 & ~umask


_FILE_MODE = _file_mode()


def atomic_write_bytes(path: Path | str, data: bytes) -> Path:
    """Write `data` to `path` via a temporary file in the same directory and os.replace, so a
    reader (or a crash) sees either the old file or the new one, never half of one."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.chmod(tmp, _FILE_MODE)
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def atomic_write_text(path: Path | str, text: str) -> Path:
    return atomic_write_bytes(path, text.encode())


def atomic_write_json(path: Path | str, value: object) -> Path:
    return atomic_write_text(path, json.dumps(value, indent=2, sort_keys=True) + "\n")
