"""The user-facing problem (PDDLStream-compatible tuples) and its compiled, checked form."""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from afford.lru import LRUCache
from afford.planner.domain import Domain, Predicate, parse_domain
from afford.planner.errors import (
    PlannerError,
    ProblemError,
    StreamBindingError,
    StreamDefinitionError,
)
from afford.planner.logic import TRUE, And, Atom, Equals, Exists, Fact, Forall, Formula, Not, Or
from afford.planner.streams import (
    FunctionSpec,
    StreamFn,
    StreamKind,
    StreamSpec,
    fold_rules,
    parse_functions,
    parse_streams,
    rule_consequences,
)
from afford.planner.values import ValueTable

log = logging.getLogger("afford.planner")


@dataclass(frozen=True, eq=False)
class PDDLProblem:
    """PDDLStream's problem tuple: ``PDDLProblem(domain_pddl, constant_map, stream_pddl,
    stream_map, init, goal)``. PDDL may be given as text or as a :class:`pathlib.Path`."""

    domain_pddl: str | Path
    constant_map: Mapping[str, Any]
    stream_pddl: str | Path | Sequence[str | Path] | None
    stream_map: Mapping[str, StreamFn]
    init: Sequence[tuple]
    goal: tuple

    def __iter__(self):
        """Unpacks like PDDLStream's namedtuple, in the constructor's order."""
        return iter((self.domain_pddl, self.constant_map, self.stream_pddl, self.stream_map, self.init, self.goal))


def _read(pddl: str | Path, default_name: str) -> tuple[str, str]:
    if isinstance(pddl, Path):
        try:
            return pddl.read_text(), str(pddl)
        except OSError as exc:
            raise PlannerError(f"cannot read {pddl}: {exc}") from exc
    if not isinstance(pddl, str):
        raise PlannerError(f"{default_name} must be PDDL text or a pathlib.Path, not {type(pddl).__name__}")
    return pddl, default_name


@dataclass
class Task:
    """A checked problem: domain, streams, named init facts and goal, object types."""

    domain: Domain
    streams: dict[str, StreamSpec]
    stream_fns: dict[str, StreamFn]
    predicates: dict[str, Predicate]
    table: ValueTable
    init: list[Fact]
    goal: Formula
    goal_names: set[str]
    object_types: dict[str, str] = field(default_factory=dict)
    functions: dict[str, FunctionSpec] = field(default_factory=dict)  # (:function ...) in stream.pddl
    function_fns: dict[str, Any] = field(default_factory=dict)  # name -> Python callable
    function_values: dict[tuple[str, tuple[str, ...]], float] = field(default_factory=dict)  # (= (Fn a) v)

    @property
    def test_predicates(self) -> frozenset[str]:
        """Predicates certified only by test streams (absent means the test failed)."""
        by_test = {a.predicate for s in self.streams.values() if s.is_test for a in s.certified}
        other = {a.predicate for s in self.streams.values() if not s.is_test for a in s.certified}
        return frozenset(by_test - other)

    def assign_type(self, name: str, typ: str, what: object) -> None:
        if not self.domain.typed:
            self.object_types.setdefault(name, "object")
            return
        cur = self.object_types.get(name)
        if cur is None or self.domain.is_subtype(typ, cur):
            self.object_types[name] = typ
        elif not self.domain.is_subtype(cur, typ):
            value = self.table.value_of(name)
            raise ProblemError(f"{what}: {value!r:.80} is used both as {cur!r} and as {typ!r}")

    def add_fact(self, predicate: str, names: tuple[str, ...], what: object) -> Fact:
        pred = self.predicates[predicate]
        if len(names) != len(pred.params):
            raise ValueError(f"{what}: {predicate} takes {len(pred.params)} arguments, not {len(names)}")
        if not self.domain.typed:  # every value an object (the planner's closures add thousands of facts)
            for name in names:
                self.object_types.setdefault(name, "object")
        else:
            types = self.object_types
            for name, (_, typ) in zip(names, pred.params, strict=True):
                if types.get(name) != typ:  # a type it has already needs no check
                    self.assign_type(name, typ, what)
        return Fact(predicate, names)

    def display(self, fact: Fact) -> tuple:
        pred = self.predicates[fact.predicate].display
        return (pred, *(self.table.value_of(a) for a in fact.args))


PARSES_CACHED = 32  # parsed domain and stream files kept, by their text (see _parsed)
_PARSED: LRUCache[Any] = LRUCache(PARSES_CACHED)


def _parsed(key: tuple, parse):
    """``parse()``, remembered by ``key`` (the file's text and name, and for stream files the
    domain's): an episode compiles the same domain.pddl and stream.pddl on every solve, and
    parsing them was about 4% of a Task 3 solve. A parse that raises is not remembered."""
    return _PARSED.get(key, parse)


def _domain_copy(domain: Domain) -> Domain:
    """A copy whose tables are the caller's own (their entries are frozen), so that nothing a
    solve does to its domain reaches the next solve's."""
    return dataclasses.replace(
        domain, types=dict(domain.types), constants=dict(domain.constants),
        constant_display=dict(domain.constant_display), predicates=dict(domain.predicates),
        actions=dict(domain.actions), axioms={k: list(v) for k, v in domain.axioms.items()},
        functions=dict(domain.functions),
    )  # fmt: skip


def compile_problem(problem: PDDLProblem) -> Task:
    """Parse and check everything; raise a :class:`PlannerError` naming what is wrong."""
    text, source = _read(problem.domain_pddl, "domain.pddl")
    domain = _domain_copy(_parsed(("domain", text, source), lambda: parse_domain(text, source)))
    streams: dict[str, StreamSpec] = {}
    functions: dict[str, FunctionSpec] = {}
    predicates = dict(domain.predicates)
    # PDDLStream also takes a list of stream files (its examples' ``external_pddl``)
    texts = problem.stream_pddl if isinstance(problem.stream_pddl, list | tuple) else [problem.stream_pddl]
    for pddl in (t for t in texts if t is not None):
        stext, ssource = _read(pddl, "stream.pddl")
        key = (stext, ssource, text, source)
        parsed = _parsed(("streams", *key), lambda: parse_streams(stext, ssource, domain))  # noqa: B023
        for name, spec in parsed.items():
            if name in streams:
                raise StreamDefinitionError(f"stream {name!r} is defined in two stream files")
            streams[name] = spec
        functions.update(_parsed(("functions", *key), lambda: parse_functions(stext, ssource, domain)))  # noqa: B023
        for spec in streams.values():
            for atom in (*spec.domain, *spec.certified):
                if atom.predicate not in predicates:
                    params = tuple((f"?x{i}", "object") for i in range(len(atom.args)))
                    predicates[atom.predicate] = Predicate(atom.predicate, params, atom.predicate)
    streams, rules = fold_rules(streams)
    stream_map = {str(k).lower(): v for k, v in dict(problem.stream_map or {}).items()}
    function_fns = _function_fns(domain, functions, stream_map)
    unbound = [n for n in streams if n not in stream_map]
    if unbound:
        raise StreamBindingError(
            f"stream(s) {', '.join(unbound)} in stream.pddl have no entry in stream_map "
            "(bind each with from_gen_fn / from_fn / from_list_fn / from_test / from_sampler)"
        )
    # a plain callable that no stream names is the caller's helper (PDDLStream's examples keep
    # some in stream_map): logged; a wrapped stream that no stream names is a misspelling
    for name in [n for n in stream_map if n not in streams and not isinstance(stream_map[n], StreamFn)]:
        log.info("stream_map[%r] matches no (:stream ...) or (:function ...) in stream.pddl: unused", name)
        del stream_map[name]
    extra = [n for n in stream_map if n not in streams]
    if extra:
        raise StreamBindingError(
            f"stream_map entr{'y' if len(extra) == 1 else 'ies'} {', '.join(extra)} "
            "match no (:stream ...) in stream.pddl"
        )
    for name, fn in stream_map.items():
        if not isinstance(fn, StreamFn):
            raise StreamBindingError(
                f"stream_map[{name!r}] must be wrapped by from_gen_fn / from_fn / from_list_fn / "
                f"from_test / from_sampler, not a bare {type(fn).__name__}"
            )
    table = ValueTable(domain.constants, dict(problem.constant_map or {}))
    task = Task(domain, streams, stream_map, predicates, table, [], TRUE, set())
    task.functions = functions
    task.function_fns = function_fns
    for name, typ in domain.constants.items():
        task.object_types[name] = typ if domain.typed else "object"
    _read_init(task, problem.init)
    seen = set(task.init) if rules else set()
    for fact in task.init if rules else ():  # grows while it is read: (:rule ...) consequences
        for pred, names in rule_consequences(rules, fact.predicate, fact.args):
            new = task.add_fact(pred, names, f"a (:rule ...) consequence of init fact {fact.pddl()}")
            if new not in seen:
                seen.add(new)
                task.init.append(new)
    task.goal = _goal(task, problem.goal, {})
    return task


def _read_init(task: Task, init: Any) -> None:
    """Add the init facts to ``task.init``, each once, in order.

    Written for few Python calls per fact (a problem with 100 irrelevant objects has about 400
    init facts): a fact whose head was read before, with the right number of arguments, takes
    the checks its first fact passed as passed; each value object is named once (a pose is
    named by its ``Pose`` and its ``AtPose`` fact); a type that an object already has is not
    checked again; and a repeated fact is found by its arguments, before a Fact is made. Any
    other fact goes through :func:`_fact`, which raises the errors."""
    rows: dict[str, set[tuple[str, ...]]] = {}  # predicate -> the arguments of its facts so far
    heads: dict[str, Predicate] = {}  # a head as spelled -> its predicate, once one fact of it passed
    named: dict[int, str] = {}  # id of a value -> its name
    alive: list[Any] = []  # the values ``named`` knows, kept alive while their ids are keys
    name_of = task.table.name_of
    typed = task.domain.typed
    types = task.object_types
    out = task.init
    for item in init:
        kind = type(item)
        pred = heads.get(item[0]) if (kind is tuple or kind is list) and item and type(item[0]) is str else None
        if pred is None or len(item) - 1 != len(pred.params):
            if isinstance(item, tuple | list) and item and item[0] == "=":
                _function_value(task, item)
                continue
            fact = _fact(task, item, "init")
            heads[item[0]] = task.predicates[fact.predicate]
            predicate, args = fact.predicate, fact.args
        else:
            names = []
            for v in item[1:]:
                name = named.get(id(v))
                if name is None:
                    name = named[id(v)] = name_of(v)
                    alive.append(v)
                    if not typed:  # every value an object: typed once, when first named here
                        types.setdefault(name, "object")
                names.append(name)
            args = tuple(names)
            if typed:
                for name, (_, typ) in zip(args, pred.params, strict=True):
                    if types.get(name) != typ:
                        task.assign_type(name, typ, _Described("init", item))
            predicate = pred.name
            fact = None
        known = rows.get(predicate)
        if known is None:
            known = rows[predicate] = set()
        size = len(known)
        known.add(args)  # one hash of the arguments, not two
        if len(known) > size:
            out.append(Fact(predicate, args) if fact is None else fact)


def _function_fns(domain: Domain, functions: dict[str, FunctionSpec], stream_map: dict[str, Any]) -> dict:
    """Take the cost functions' entries out of ``stream_map`` (a bare callable or ``from_fn``),
    and check that every function an action's cost uses is declared somewhere."""
    out: dict[str, Any] = {}
    for name in functions:
        entry = stream_map.pop(name, None)
        if entry is None:
            raise StreamBindingError(f"function {name!r} in stream.pddl has no entry in stream_map "
                                     "(bind it to a Python function returning a number)")  # fmt: skip
        if isinstance(entry, StreamFn):
            if entry.kind is not StreamKind.FUNCTION:
                raise StreamBindingError(f"stream_map[{name!r}] is a (:function ...): bind it with from_fn "
                                         f"or a plain callable, not {entry.kind.value}")  # fmt: skip
            entry = entry.fn
        if not callable(entry):
            raise StreamBindingError(f"stream_map[{name!r}] must be callable, not {type(entry).__name__}")
        out[name] = entry
    for action in domain.actions.values():
        fn = action.cost.function if action.cost is not None else None
        if fn is not None and fn.predicate not in functions and fn.predicate not in domain.functions:
            raise ProblemError(f"action {action.display}: cost function {fn.predicate!r} is declared neither "
                               "in the domain's :functions nor as a (:function ...) in stream.pddl")  # fmt: skip
    return out


def _function_value(task: Task, item: Any) -> None:
    """An init fact ``('=', ('Fn', a, b), value)`` (PDDLStream's ``Equal``)."""
    if len(item) != 3 or not isinstance(item[1], tuple | list) or not item[1] or not isinstance(item[1][0], str):
        raise ProblemError(f"init: expected ('=', ('Function', args...), number), got {item!r:.80}")
    name = item[1][0].lower()
    value = item[2]
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ProblemError(f"init: {_show(item[1])} = {value!r:.40} is not a number")
    if name == "total-cost":
        if value != 0:
            raise ProblemError(f"init: total-cost must start at 0, not {value}")
        return
    declared = task.domain.functions.get(name)
    spec = task.functions.get(name)
    arity = len(declared.params) if declared is not None else len(spec.params) if spec is not None else None
    if arity is None:
        raise ProblemError(f"init: {_show(item[1])} uses undeclared function {item[1][0]!r}")
    if len(item[1]) - 1 != arity:
        raise ProblemError(f"init: {_show(item[1])} has {len(item[1]) - 1} argument(s); {name} takes {arity}")
    if value < 0:
        raise ProblemError(f"init: {_show(item[1])} = {value} is negative (costs must be >= 0)")
    args = tuple(task.table.name_of(v) for v in item[1][1:])
    task.function_values[(name, args)] = float(value)


def _predicate(task: Task, item: Any, where: str) -> Predicate:
    if not isinstance(item, tuple | list) or not item or not isinstance(item[0], str):
        raise ProblemError(f"{where}: expected a fact tuple like ('AtPose', 'box1', pose), got {item!r:.80}")
    pred = task.predicates.get(item[0].lower())
    if pred is None:
        raise ProblemError(f"{where}: fact {_show(item)} uses undeclared predicate {item[0]!r}")
    if len(item) - 1 != pred.arity:
        raise ProblemError(
            f"{where}: fact {_show(item)} has {len(item) - 1} argument(s); "
            f"{pred.display} takes {pred.arity}"
        )
    return pred


def _fact(task: Task, item: Any, where: str) -> Fact:
    pred = _predicate(task, item, where)
    if pred.name in task.domain.axioms:
        raise ProblemError(f"{where}: fact {_show(item)} sets derived predicate {pred.display}")
    name_of = task.table.name_of
    names = tuple([name_of(v) for v in item[1:]])
    return task.add_fact(pred.name, names, _Described(where, item))


class _Described:
    """``"<where> fact <the fact shown>"``, printed only when an error names it: showing every
    init fact's values up front (numpy arrays' reprs) was most of compiling a problem with 100
    irrelevant objects."""

    __slots__ = ("where", "item")

    def __init__(self, where: str, item: Any):
        self.where, self.item = where, item

    def __str__(self) -> str:
        return f"{self.where} fact {_show(self.item)}"


def _show(item: Any) -> str:
    parts = [str(item[0])] + [repr(v) if not isinstance(v, str) else v for v in item[1:]]
    text = "(" + " ".join(parts) + ")"
    return text if len(text) < 120 else text[:117] + "...)"


_CONNECTIVES = {"and", "or", "not", "imply", "exists", "forall", "="}


def _goal(task: Task, g: Any, scope: dict[str, str]) -> Formula:
    if not isinstance(g, tuple | list) or not g or not isinstance(g[0], str):
        raise ProblemError(f"goal: expected an s-expression tuple such as ('and', ...), got {g!r:.80}")
    head = g[0].lower()
    if head not in _CONNECTIVES:
        pred = _predicate(task, g, "goal")
        names = []
        for v in g[1:]:
            if isinstance(v, str) and v.startswith("?"):
                if v.lower() not in scope:
                    raise ProblemError(f"goal: variable {v} in {_show(g)} is not quantified")
                names.append(v.lower())
            else:
                name = task.table.name_of(v)
                task.goal_names.add(name)
                names.append(name)
        for name, (_, typ) in zip(names, pred.params, strict=True):
            if not name.startswith("?"):
                task.assign_type(name, typ, _Described("goal", g))
        return Atom(pred.name, tuple(names))
    args = g[1:]
    if head == "and":
        return And(tuple(_goal(task, a, scope) for a in args))
    if head == "or":
        return Or(tuple(_goal(task, a, scope) for a in args))
    if head == "not":
        if len(args) != 1:
            raise ProblemError("goal: ('not', formula) takes one formula")
        return Not(_goal(task, args[0], scope))
    if head == "imply":
        if len(args) != 2:
            raise ProblemError("goal: ('imply', A, B) takes two formulas")
        return Or((Not(_goal(task, args[0], scope)), _goal(task, args[1], scope)))
    if head == "=":
        if len(args) != 2:
            raise ProblemError("goal: ('=', a, b) takes two terms")
        terms = []
        for v in args:
            if isinstance(v, str) and v.lower() in scope:
                terms.append(v.lower())
            else:
                terms.append(task.table.name_of(v))
                task.goal_names.add(terms[-1])
        return Equals(terms[0], terms[1])
    if len(args) != 2:
        raise ProblemError(f"goal: ('{head}', ('?x', ...), formula) expected")
    raw = args[0]
    raw_vars = [raw] if isinstance(raw, str) else list(raw)
    if not raw_vars or not all(isinstance(v, str) and v.startswith("?") for v in raw_vars):
        raise ProblemError(f"goal: {head} needs variables like '?p', got {raw!r}")
    variables = tuple((v.lower(), "object") for v in raw_vars)
    inner = dict(scope)
    inner.update(variables)
    body = _goal(task, args[1], inner)
    return Exists(variables, body) if head == "exists" else Forall(variables, body)
