"""The in-process translator parses a domain text once, and translates as Fast Downward's own
front end does."""

from __future__ import annotations

import contextlib
import io

import pytest

from afford.lru import LRUCache
from afford.planner import backend
from afford.planner.backend import translate
from afford.planner.errors import BackendError

DOMAIN = """(define (domain rooms)
  (:requirements :strips :negative-preconditions :derived-predicates)
  (:predicates (at ?x) (link ?x ?y) (jammed ?x) (blocked ?x) (visited ?x))
  (:derived (blocked ?x) (and (jammed ?x) (at ?x)))
  (:action walk :parameters (?x ?y)
    :precondition (and (at ?x) (link ?x ?y) (not (blocked ?x)))
    :effect (and (at ?y) (visited ?y) (not (at ?x)))))
"""


def problem(n: int) -> str:
    rooms = [f"r{i}" for i in range(n)]
    links = " ".join(f"(link {a} {b})" for a, b in zip(rooms, rooms[1:], strict=False))
    return (f"(define (problem p{n}) (:domain rooms) (:objects {' '.join(rooms)})\n"
            f"  (:init (at r0) (jammed r{n - 1}) {links})\n  (:goal (visited r{n - 1})))\n")  # fmt: skip


def fd_own(domain_pddl: str, problem_pddl: str) -> str:
    """Fast Downward's front end as it is (parse_task on both files)."""
    from fast_downward.translate import main as fd_main
    from fast_downward.translate import normalize, options
    from fast_downward.translate.pddl_parser import lisp_parser, parsing_functions

    if options.options is None:
        options.set_options(["domain.pddl", "problem.pddl"])
    with contextlib.redirect_stdout(io.StringIO()):
        task = parsing_functions.parse_task(lisp_parser.parse_nested_list(domain_pddl.splitlines()),
                                            lisp_parser.parse_nested_list(problem_pddl.splitlines()))  # fmt: skip
        normalize.normalize(task)
        out = io.StringIO()
        fd_main.pddl_to_sas(task).output(out)
    return out.getvalue()


def test_each_problem_translates_as_fast_downwards_front_end_with_the_domain_parsed_once(monkeypatch):
    from fast_downward.translate.pddl_parser import parsing_functions

    monkeypatch.setattr(backend, "_DOMAINS", LRUCache(backend.DOMAINS_CACHED))
    parsed = []
    original = parsing_functions.parse_domain_pddl

    def counting(*args):
        parsed.append(1)
        return original(*args)

    monkeypatch.setattr(parsing_functions, "parse_domain_pddl", counting)
    outputs = [translate(DOMAIN, problem(n)) for n in (3, 4, 3)]
    assert len(parsed) == 1  # the normalisation of the first task did not leak into the others
    monkeypatch.setattr(parsing_functions, "parse_domain_pddl", original)
    assert outputs == [fd_own(DOMAIN, problem(n)) for n in (3, 4, 3)]


def test_a_problem_for_another_domain_is_still_rejected():
    translate(DOMAIN, problem(3))
    with pytest.raises(BackendError, match="does not match"):
        translate(DOMAIN, problem(3).replace("(:domain rooms)", "(:domain halls)"))


@pytest.mark.parametrize("enabled", [True, False])
def test_the_translator_runs_with_the_collector_paused_and_leaves_it_as_it_was(monkeypatch, enabled):
    """The same SAS text as Fast Downward's front end with the collector running; the collector
    paused while it works (its young objects were walked again and again), then as before, also
    when the translator fails."""
    import gc

    from fast_downward.translate import main as fd_main

    want = fd_own(DOMAIN, problem(4))
    seen = []
    real = fd_main.pddl_to_sas

    def spy(task):
        seen.append(gc.isenabled())
        return real(task)

    monkeypatch.setattr(fd_main, "pddl_to_sas", spy)
    was = gc.isenabled()
    try:
        (gc.enable if enabled else gc.disable)()
        assert translate(DOMAIN, problem(4)) == want
        assert seen == [False] and gc.isenabled() is enabled
        with pytest.raises(BackendError):
            translate(DOMAIN, "(define (problem bad) (:domain rooms) (:init (nowhere r0)))")
        assert gc.isenabled() is enabled
    finally:
        (gc.enable if was else gc.disable)()
