"""The search subprocess is started cheaply (no preexec_fn) but still runs under its limits."""

from __future__ import annotations

import resource
import subprocess
import sys

from afford.planner.backend import _limit


def test_search_child_gets_cpu_and_memory_limits_after_it_starts():
    proc = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(5)"])
    try:
        _limit(proc.pid, 7, 3 * 2**30)
        assert resource.prlimit(proc.pid, resource.RLIMIT_CPU) == (7, 8)
        assert resource.prlimit(proc.pid, resource.RLIMIT_AS) == (3 * 2**30, 3 * 2**30)
    finally:
        proc.kill()
        proc.wait()


def test_limiting_a_child_that_already_exited_is_harmless():
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    _limit(proc.pid, 1, 2**30)  # reaped: no such process, nothing raised
