"""The problem parser's cheaper Context.layer (backend._Layer) keeps the translator's error
messages and its own trace as Fast Downward's parser has them."""

from __future__ import annotations

import contextlib
import io

import pytest

from afford.planner import backend
from afford.planner.backend import translate
from afford.planner.errors import BackendError
from tests.planner.test_known_invariants import TOKENS, tokens

BROKEN = {
    "undeclared object": ("(free t)", "(free v)"),
    "wrong arity": ("(free t)", "(free t u)"),
    "unknown predicate": ("(free t)", "(loose t)"),
    "not a fact": ("(free t)", "free"),
    "bad negation": ("(free t)", "(not (free t) (free u))"),
    "contradicting facts": ("(free u)", "(free u) (not (free u))"),
}


def fd_error(domain: str, problem: str) -> str:
    from fast_downward.translate.pddl_parser import lisp_parser, parse_error, parsing_functions

    with contextlib.redirect_stdout(io.StringIO()), pytest.raises(parse_error.ParseError) as caught:
        parsing_functions.parse_task(lisp_parser.parse_nested_list(domain.splitlines()),
                                     lisp_parser.parse_nested_list(problem.splitlines()))  # fmt: skip
    return str(caught.value)


@pytest.mark.parametrize("name", BROKEN)
def test_a_broken_problem_is_rejected_with_fast_downwards_own_message(name):
    old, new = BROKEN[name]
    problem = tokens(False).replace(old, new, 1)
    assert problem != tokens(False)
    expected = fd_error(TOKENS, problem)
    with pytest.raises(BackendError) as caught:
        translate(TOKENS, problem)
    assert str(caught.value.__cause__) == expected
    assert "\t->" in expected  # the message names the layers it was raised in


def test_layers_push_and_pop_as_the_parsers_own():
    from fast_downward.translate.pddl_parser import parsing_functions as pf

    ours, theirs = backend._context_class()(), pf.Context()
    for context in (ours, theirs):
        with context.layer("outer"):
            with context.layer("inner"):
                assert context._traceback == ["outer", "inner"]
            assert context._traceback == ["outer"]
        with contextlib.suppress(ValueError), context.layer("raised"):
            raise ValueError
    assert ours._traceback == theirs._traceback == ["raised"]  # a raising block keeps its message
