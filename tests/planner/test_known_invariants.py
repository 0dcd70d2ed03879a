"""The translator's invariant synthesis is done once per domain and set of inequality
preconditions (``translate(known_invariants=True)``, the default), and the SAS text is Fast
Downward's own front end's."""

from __future__ import annotations

import pytest

from afford.lru import LRUCache
from afford.planner import backend
from afford.planner.backend import translate
from tests.planner.test_backend import PROBLEM
from tests.planner.test_plain_pddl import BLOCKS
from tests.planner.test_speed_translate import DOMAIN, fd_own, problem

# a shared-resource domain whose invariants (one holder per token) need the inequality of ?a, ?b
TOKENS = """(define (domain tokens)
  (:requirements :strips :typing)
  (:types agent token)
  (:predicates (has ?a - agent ?t - token) (free ?t - token) (near ?a - agent ?b - agent) (done ?a - agent))
  (:action grab :parameters (?a - agent ?t - token)
    :precondition (free ?t) :effect (and (has ?a ?t) (not (free ?t))))
  (:action pass :parameters (?a - agent ?b - agent ?t - token)
    :precondition (and (has ?a ?t) (near ?a ?b))
    :effect (and (has ?b ?t) (not (has ?a ?t))))
  (:action finish :parameters (?a - agent ?t - token)
    :precondition (has ?a ?t) :effect (done ?a)))
"""


def tokens(self_loop: bool) -> str:
    near = "(near a b) (near b c)" + (" (near b b)" if self_loop else "")
    return (f"(define (problem p) (:domain tokens) (:objects a b c - agent t u - token)\n"
            f"  (:init (free t) (free u) {near}) (:goal (and (done c) (has c u))))\n")  # fmt: skip


@pytest.fixture
def counted(monkeypatch):
    """A fresh cache, and how often the synthesis itself ran."""
    from fast_downward.translate import invariant_finder

    monkeypatch.setattr(backend, "_INVARIANTS", LRUCache(backend.INVARIANTS_CACHED))
    runs = []
    original = invariant_finder.find_invariants

    def counting(*args):
        runs.append(1)
        yield from original(*args)

    monkeypatch.setattr(invariant_finder, "find_invariants", counting)
    return runs


def test_known_invariants_give_fast_downwards_own_sas_text(counted):
    cases = [(DOMAIN, problem(n)) for n in (3, 5, 8)] + [(BLOCKS, PROBLEM)]
    cases += [(TOKENS, tokens(False)), (TOKENS, tokens(True)), (TOKENS, tokens(False))]
    for domain, task in cases + cases:
        expected = fd_own(domain, task)
        assert translate(domain, task) == expected
        assert translate(domain, task, known_invariants=False) == expected
    # fd_own and known_invariants=False run the synthesis every time (2 per case and round); the
    # cache adds one run per distinct key: rooms 1, blocks 1, tokens 2 (with and without b = b)
    assert len(counted) == 2 * 2 * len(cases) + 4
    assert len(backend._INVARIANTS) == 4


def test_the_key_tells_problems_whose_actions_may_bind_two_parameters_to_one_object():
    from fast_downward.translate import instantiate, normalize
    from fast_downward.translate.pddl_parser import lisp_parser

    keys = {}
    for self_loop in (False, True):
        with backend.contextlib.redirect_stdout(backend.io.StringIO()):
            task = backend._parse_task(TOKENS, lisp_parser.parse_nested_list(tokens(self_loop).splitlines()))
            normalize.normalize(task)
            reachable = instantiate.explore(task)[-1]
        keys[self_loop] = dict(zip((a.name for a in task.actions), backend._inequalities(task, reachable), strict=True))
    assert keys[False]["pass"] == ((0, 1), (0, 2), (1, 2))  # ?a != ?b in every reachable pass
    assert keys[True]["pass"] == ((0, 2), (1, 2))  # (near b b): pass b b t is reachable
    assert keys[False]["grab"] == keys[True]["grab"] == ((0, 1),)  # agents and tokens never equal
    assert backend._inequalities(task, None) is None


def test_the_patch_is_undone_after_each_call():
    from fast_downward.translate import invariant_finder

    original = invariant_finder.find_invariants
    translate(DOMAIN, problem(4))
    assert invariant_finder.find_invariants is original
    with pytest.raises(backend.BackendError):
        translate(DOMAIN, problem(4).replace("(:init", "(:bogus"))
    assert invariant_finder.find_invariants is original
