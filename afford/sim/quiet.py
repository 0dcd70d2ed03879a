"""Keep pybullet quiet: its import banner goes to stderr and C-level b3 warnings to stdout, below
Python's sys.stdout/sys.stderr, so only a file-descriptor redirect silences them."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def silenced_fds() -> Iterator[None]:
    """Point fds 1 and 2 at /dev/null for the duration (C code included), then restore them."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (AttributeError, ValueError):
            pass
    saved: list[tuple[int, int]] = []
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        for fd in (1, 2):
            try:
                saved.append((fd, os.dup(fd)))
            except OSError:  # fd not open (e.g. a daemon): nothing to silence
                continue
            os.dup2(devnull, fd)
        yield
    finally:
        for fd, copy in saved:
            os.dup2(copy, fd)
            os.close(copy)
        os.close(devnull)


with silenced_fds():
    import pybullet  # noqa: E402

__all__ = ["pybullet", "silenced_fds"]
