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
    out = io.StringIO()
    fd_task(domain_pddl, problem_pddl).output(out)
    return out.getvalue()


def fd_task(domain_pddl: str, problem_pddl: str):
    """The SAS task Fast Downward's front end makes, as it is (before its output is written)."""
    from fast_downward.translate import main as fd_main
    from fast_downward.translate import normalize, options
    from fast_downward.translate.pddl_parser import lisp_parser, parsing_functions

    if options.options is None:
        options.set_options(["domain.pddl", "problem.pddl"])
    with contextlib.redirect_stdout(io.StringIO()):
        task = parsing_functions.parse_task(lisp_parser.parse_nested_list(domain_pddl.splitlines()),
                                            lisp_parser.parse_nested_list(problem_pddl.splitlines()))  # fmt: skip
        normalize.normalize(task)
        return fd_main.pddl_to_sas(task)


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


# every kind of rule body the translator grounds: action parameters bound by atoms, one bound
# only under a negation (?z: it keeps its type atom), an existential precondition, axioms (one
# with a quantifier), a constant, action costs (their function-definition atoms), a typed object
LEAN_DOMAIN = """(define (domain lean)
  (:requirements :strips :typing :negative-preconditions :derived-predicates :existential-preconditions
                 :action-costs :equality)
  (:types room key - object)
  (:constants hall - room)
  (:predicates (at ?x) (link ?x ?y) (holds ?k - key) (opens ?k - key ?r - room) (locked ?r)
               (seen ?x) (safe ?x) (reachable ?x) (mark ?x))
  (:functions (total-cost) (dist ?x ?y))
  (:derived (safe ?y) (exists (?x) (and (link ?x ?y) (not (locked ?y)))))
  (:derived (reachable ?x) (exists (?y) (and (link ?y ?x) (at ?y))))
  (:action walk :parameters (?x ?y)
    :precondition (and (at ?x) (link ?x ?y) (safe ?y) (not (= ?x ?y)))
    :effect (and (at ?y) (seen ?y) (not (at ?x)) (increase (total-cost) (dist ?x ?y))))
  (:action unlock :parameters (?r - room ?k - key)
    :precondition (and (holds ?k) (opens ?k ?r) (not (= ?r hall)) (exists (?x) (and (at ?x) (link ?x ?r))))
    :effect (and (not (locked ?r)) (increase (total-cost) 1)))
  (:action mark :parameters (?z)
    :precondition (not (mark ?z))
    :effect (and (mark ?z) (increase (total-cost) 1))))
"""


def lean_problem(n: int) -> str:
    rooms = [f"r{i}" for i in range(n)]
    links = " ".join(f"(link {a} {b}) (link {b} {a}) (= (dist {a} {b}) 2) (= (dist {b} {a}) 2)"
                     for a, b in zip(["hall", *rooms], rooms, strict=False))  # fmt: skip
    return (f"(define (problem lean{n}) (:domain lean) (:objects {' '.join(rooms)} - room k1 k2 - key)\n"
            f"  (:init (at hall) (holds k1) (opens k1 r{n - 1}) (opens k2 r0) (locked r{n - 1}) (= (total-cost) 0)\n"
            f"         {links})\n"
            f"  (:goal (and (seen r{n - 1}) (mark k2) (mark r0))) (:metric minimize (total-cost)))\n")  # fmt: skip


def _type_atoms_in_rules(domain_pddl: str, problem_pddl: str, lean: bool) -> int:
    """How many object-type atoms the translator's grounding program has."""
    from fast_downward.translate import normalize, pddl_to_prolog
    from fast_downward.translate.pddl_parser import lisp_parser

    translate(domain_pddl, problem_pddl)  # options set, domain parsed
    with contextlib.redirect_stdout(io.StringIO()):
        task = backend._parse_task(domain_pddl, lisp_parser.parse_nested_list(problem_pddl.splitlines()))
        normalize.normalize(task)
        with backend._lean_rules(lean):
            prog = pddl_to_prolog.translate(task)
    return sum(str(c.predicate) == "type@object" for rule in prog.rules for c in rule.conditions)


@pytest.mark.parametrize("domain_pddl, problem_of", [(DOMAIN, problem), (LEAN_DOMAIN, lean_problem)])
def test_the_lean_grounding_program_translates_as_fast_downwards_front_end(domain_pddl, problem_of):
    from fast_downward.translate import normalize

    original = normalize.condition_to_rule_body
    for n in (2, 3, 5):
        assert translate(domain_pddl, problem_of(n)) == fd_own(domain_pddl, problem_of(n))
        assert translate(domain_pddl, problem_of(n), lean_rules=False) == fd_own(domain_pddl, problem_of(n))
    assert normalize.condition_to_rule_body is original  # restored after each call
    # it did leave atoms out, and kept the one of the parameter only a negation mentions
    full = _type_atoms_in_rules(domain_pddl, problem_of(3), lean=False)
    lean = _type_atoms_in_rules(domain_pddl, problem_of(3), lean=True)
    assert lean < full
    if domain_pddl is LEAN_DOMAIN:
        assert lean >= 1
        sas = translate(domain_pddl, problem_of(3))
        assert "\nmark k2\n" in sas and "\nmark r0\n" in sas  # ?z still ranges over the objects


def test_a_fact_naming_an_undeclared_object_is_rejected_as_the_lean_program_assumes():
    """Without their type atoms, rules range over what the facts name: the translator's own
    parser makes sure that is a declared object."""
    with pytest.raises(BackendError, match="Undefined object"):
        translate(DOMAIN, problem(3).replace("(at r0)", "(at r0) (link r2 ghost)"))
