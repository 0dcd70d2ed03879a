"""The search child started before the translator runs (``FastDownward(early_start=True)``; off
by default, measured not faster): the same answers as a child started after it, its limits set
from the time left, and no child left behind when the translator fails, times out, or the guessed
configuration is wrong."""

from __future__ import annotations

import signal

import pytest

from afford.planner import BackendError, FastDownward, SearchStatus, backend
from tests.planner.test_quiet_search import CASES

# a derived predicate no action or goal uses: the text says "axioms", the SAS task has none
UNUSED_AXIOM = """(define (domain idle)
  (:requirements :strips :derived-predicates)
  (:predicates (p) (q) (r))
  (:derived (r) (and (p) (q)))
  (:action a :parameters () :precondition () :effect (p))
  (:action b :parameters () :precondition (p) :effect (q)))
"""
IDLE = "(define (problem i) (:domain idle) (:init) (:goal (q)))"


@pytest.fixture
def children(monkeypatch):
    """Every search child started, and every limit set, in order."""
    spawned, limits = [], []
    spawn, limit = FastDownward._spawn, backend._limit

    def spawning(cmd, d, lim=None, **popen):
        proc = spawn(cmd, d, lim, **popen)
        spawned.append((cmd, proc))
        return proc

    monkeypatch.setattr(FastDownward, "_spawn", staticmethod(spawning))
    monkeypatch.setattr(backend, "_limit", lambda pid, cpu, memory: (limits.append((pid, cpu)), limit(pid, cpu, memory)))
    return spawned, limits


@pytest.mark.parametrize("planner", ["lazy-greedy-ff-lm", "optimal", "astar-blind"])
def test_an_early_child_answers_as_a_child_started_after_the_translator(planner, children):
    spawned, _ = children
    for domain, task in [*CASES, (UNUSED_AXIOM, IDLE)]:
        answers = {}
        for early in (False, True):
            try:
                result = FastDownward(planner=planner, early_start=early).search(domain, task, time_limit=30)
                answers[early] = (result.status, result.plan)
            except BackendError as exc:
                answers[early] = ("error", str(exc).splitlines()[0])
        assert answers[True] == answers[False]
    assert all(proc.returncode is not None for _, proc in spawned)  # every child reaped


def test_the_early_child_reads_the_sas_text_from_a_pipe_and_gets_the_time_left_as_its_limit(children):
    spawned, limits = children
    result = FastDownward(early_start=True).search(CASES[0][0], CASES[0][1], time_limit=30)
    assert result.status is SearchStatus.SOLVED
    assert len(spawned) == 1 and spawned[0][1].returncode == 0
    pid = spawned[0][1].pid
    assert [cpu for p, cpu in limits if p == pid] == [30, 30]  # at the start, then from the time left


def test_a_wrong_guess_of_the_optimal_configuration_ends_the_early_child(children):
    spawned, _ = children
    result = FastDownward(planner="optimal", early_start=True).search(UNUSED_AXIOM, IDLE, time_limit=30)
    assert result.status is SearchStatus.SOLVED and result.plan == (("a", ()), ("b", ()))
    assert [("hmax" in cmd[2], "lmcut" in cmd[2]) for cmd, _ in spawned] == [(True, False), (False, True)]
    assert spawned[0][1].returncode == -signal.SIGKILL and spawned[1][1].returncode == 0


@pytest.mark.parametrize("failure", [backend.TranslateTimeout, MemoryError, BackendError])
def test_a_translator_failure_leaves_no_child_behind(failure, children, monkeypatch):
    spawned, _ = children

    def failing(*args, **kwargs):
        raise failure("translator")

    monkeypatch.setattr(backend, "translate", failing)
    search = FastDownward(early_start=True)
    if failure is BackendError:
        with pytest.raises(BackendError):
            search.search(CASES[0][0], CASES[0][1], time_limit=30)
    else:
        status = search.search(CASES[0][0], CASES[0][1], time_limit=30).status
        assert status is {backend.TranslateTimeout: SearchStatus.TIMEOUT, MemoryError: SearchStatus.OUT_OF_MEMORY}[failure]
    assert len(spawned) == 1 and spawned[0][1].returncode == -signal.SIGKILL


def test_a_sas_text_larger_than_the_pipe_goes_through_communicate(monkeypatch):
    written = []
    monkeypatch.setattr(backend, "PIPE_CAPACITY", 10)  # every SAS text is larger
    original = backend.subprocess.Popen.communicate

    def communicate(self, input=None, timeout=None):
        written.append(input)
        return original(self, input, timeout)

    monkeypatch.setattr(backend.subprocess.Popen, "communicate", communicate)
    through_communicate = FastDownward(early_start=True).search(CASES[0][0], CASES[0][1], time_limit=30)
    assert written[-1].startswith("begin_version")
    monkeypatch.setattr(backend, "PIPE_CAPACITY", 65536)
    written_at_once = FastDownward(early_start=True).search(CASES[0][0], CASES[0][1], time_limit=30)
    assert written[-1] is None  # written before communicate
    assert (through_communicate.status, through_communicate.plan) == (written_at_once.status, written_at_once.plan)
    assert written_at_once.status is SearchStatus.SOLVED
