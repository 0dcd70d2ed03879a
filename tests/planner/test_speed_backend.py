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


def test_the_search_files_go_to_the_first_writable_memory_directory(tmp_path):
    from afford.planner.backend import scratch_dir

    missing = str(tmp_path / "no-such-dir")
    assert scratch_dir((missing, str(tmp_path))) == str(tmp_path)
    assert scratch_dir((missing,)) is None  # none: the system's temporary directory


def test_a_search_leaves_no_directory_behind_in_its_scratch_directory(tmp_path, monkeypatch):
    from afford.planner import backend

    monkeypatch.setattr(backend, "RAM_DIRS", (str(tmp_path),))
    domain = "(define (domain d) (:predicates (p)) (:action a :parameters () :precondition () :effect (p)))"
    problem = "(define (problem q) (:domain d) (:init) (:goal (p)))"
    result = backend.FastDownward().search(domain, problem, time_limit=30)
    assert result.status is backend.SearchStatus.SOLVED and result.plan == (("a", ()),)
    assert list(tmp_path.iterdir()) == []
