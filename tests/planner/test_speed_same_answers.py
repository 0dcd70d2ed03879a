"""The planner's Python made cheaper (py8) answers as before: each rewritten path is compared with
the code it replaced (kept here as it was at 308ff1d) on the afford toy's solved tasks: the
evaluator's joins and checks (plain, relaxed, with a test oracle), ``Engine.triggered``,
``Focused.closure``, ``relaxed_reachable``, ``FactIndex`` copies and ``real_where``."""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Iterator
from itertools import islice

import pytest

from afford.benchmarks.toys.afford_toy import make_problem, make_scene
from afford.planner.algorithms import (
    Closure,
    Focused,
    OptNode,
    assume_tests,
    fails_predicate,
    real_where,
    relaxed_precondition,
    unchanged_predicate,
)
from afford.planner.backend import FastDownward
from afford.planner.engine import Engine
from afford.planner.evaluate import (
    TYPE_PREFIX,
    Binding,
    Evaluator,
    FactIndex,
    FactView,
    Support,
    _typed,
    _unify,
    normalize,
    typed_normal,
)
from afford.planner.logic import And, Atom, Fact, Not
from afford.planner.problem import compile_problem
from afford.planner.solution import Stats
from afford.planner.streams import StreamKind, from_test


class BeforeEvaluator(Evaluator):
    """The evaluator with its joins, checks and ground tests as they were."""

    def _and(self, parts, i: int, b: Binding, sup: Support) -> Iterator[tuple[Binding, Support]]:
        # the parts that are checks under the binding (ground atoms, negated ground atoms,
        # types: most of a join's later parts) are checked by _checks, a plain function, so a
        # join over n rows makes one generator, not one per row: the same checks, oracle calls
        # and solutions, in the same order
        ran = self._checks(parts, i, b, sup)
        if ran is None:
            return
        i, sup = ran
        n = len(parts)
        if i == n:
            yield b, sup
            return
        part = parts[i]
        for b2, s2 in self._atom(part, b) if type(part) is Atom else self._solve(part, b):
            ran = self._checks(parts, i + 1, b2, sup + s2)
            if ran is None:
                continue
            j, s3 = ran
            if j == n:
                yield b2, s3
            else:  # another part to enumerate (_checks stops at it again, having checked nothing)
                yield from self._and(parts, j, b2, s3)

    def _checks(self, parts, i: int, b: Binding, sup: Support) -> tuple[int, Support] | None:
        """Check ``parts[i:]`` while they are checks under ``b`` (a ground atom, a negated
        ground non-derived atom, a type atom); None if one fails, else the index of the first
        part left to enumerate (or len(parts)) and the support so far."""
        n = len(parts)
        while i < n:
            part = parts[i]
            if type(part) is Not and type(part.body) is Atom:
                # a negated ground non-derived atom (a plan check's ``(not (CFreeTrajPose ...))``,
                # once per object): what _solve's Not would find, without its generators
                body = part.body
                pred = body.predicate
                if pred in self.domain.axioms or pred.startswith(TYPE_PREFIX):
                    break
                args = tuple([b.get(a, a) for a in body.args])
                if any([a.startswith("?") for a in args]):
                    break
                if not self.relaxed and self._ground(pred, args) is not None:
                    return None
                i += 1
                continue
            if type(part) is not Atom:
                break
            pred = part.predicate
            if pred.startswith(TYPE_PREFIX):  # one argument (type_atom); never an axiom's
                (var,) = part.args
                obj = b.get(var, var)
                if obj.startswith("?"):
                    break
                if not self._is_of(obj, pred[len(TYPE_PREFIX) :]):
                    return None
                i += 1
                continue
            if pred in self.domain.axioms:
                break
            args = tuple([b.get(a, a) for a in part.args])
            if any([a.startswith("?") for a in args]):
                break
            found = self._ground(pred, args)
            if found is None:
                return None
            sup = sup + found
            i += 1
        return i, sup

    def _ground(self, pred: str, args: tuple[str, ...]) -> Support | None:
        """The support of a ground non-derived atom, or None if it is false (the oracle is asked
        about it first when it may certify it)."""
        fact = Fact(pred, args)
        for layer in self.layers:
            if fact in layer:
                return (fact,)
        if pred in self.optimistic and (
            self.relaxed
            or (self.optimistic_args is not None and any(map(self.optimistic_args, args)))
        ):
            return ()
        if self.oracle is not None and pred in self.oracle_predicates and fact not in self._asked:
            self._asked.add(fact)
            self.oracle(fact)
            for layer in self.layers:  # self.contains, without a generator (once per test)
                if fact in layer:
                    return (fact,)
        return None


def triggered_before(engine: Engine, index: FactIndex, fact: Fact, *, tests: bool | None = None):
    triggers: dict[str, list] = {}
    for spec in engine.task.streams.values():
        for i, atom in enumerate(spec.domain):
            rest = normalize(And(spec.domain[:i] + spec.domain[i + 1 :]))
            triggers.setdefault(atom.predicate, []).append((spec, i, rest))
    ev = Evaluator(engine.task.domain, [index], engine.task.object_types)
    for spec, i, rest in triggers.get(fact.predicate, ()):
        if tests is not None and spec.is_test != tests:
            continue
        b = _unify(spec.domain[i].args, fact.args, {})
        if b is None:
            continue
        for b2, _ in ev.normal_solutions(rest, b):
            yield spec, tuple(b2[x] for x in spec.inputs)


def closure_before(self, level: int) -> Closure:
    """Real facts in focus, eager test results, and optimistic results up to ``level``."""
    engine = self.engine
    table = engine.task.table
    db = self.real_view()
    comp: dict[Fact, int] = {}
    producer: dict[Fact, OptNode] = {}
    seen: set[tuple[str, tuple[str, ...]]] = set()
    capped = False
    placeholders = 0
    real_db = FactIndex(db)  # tests are grounded on real values only
    queue: deque[Fact | None] = deque([None, *db])  # None: the streams with no inputs
    pops = 0
    while queue:
        fact = queue.popleft()
        pops += 1
        if pops % 64 == 0:
            engine.check_time()
        if fact is None:
            found = [(spec, ()) for spec in engine.sources]
        else:
            is_real = not any(table.is_placeholder(a) for a in fact.args)
            if is_real:
                real_db.add(fact)
            fc = comp.get(fact, engine.complexity.get(fact, 0))
            if fc < level:
                found = list(engine.triggered(db, fact, tests=False))
            else:
                found = []
                capped = capped or fact.predicate in engine.stream_predicates
            if is_real:
                found += list(engine.triggered(real_db, fact, tests=True))
        for spec, inputs in found:
            key = (spec.name, inputs)
            if key in seen:
                continue
            seen.add(key)
            binding = dict(zip(spec.inputs, inputs, strict=True))
            dom = tuple(Fact(a.predicate, tuple(binding[x] if x in binding else x for x in a.args))
                        for a in spec.domain)  # fmt: skip
            real_inputs = not any(table.is_placeholder(x) for x in inputs)
            call_index = None
            guarded = False
            if real_inputs and spec.fluents:
                # its result depends on the state it is used in: one placeholder per input
                # tuple, evaluated in the plan's state when the plan is refined
                if key in self.disabled:
                    continue
                guarded = self._guarded(spec, inputs)
                c = 1 + max((comp.get(f, engine.complexity.get(f, 0)) for f in dom), default=0)
            elif real_inputs:
                inst = engine.instance(spec, inputs)
                if spec.is_test:
                    if inst.calls == 0:
                        engine.call(inst)
                        for out in inst.results:
                            queue.extend(self._add_real(db, spec, inputs, out))
                    continue
                if inst.exhausted or key in self.disabled:
                    continue
                c = inst.next_complexity
                call_index = inst.calls
            elif spec.is_test:
                continue  # optimistic: the search domain treats it as passing
            else:
                c = 1 + max((comp.get(f, engine.complexity.get(f, 0)) for f in dom), default=0)
                guarded = bool(spec.fluents) and self._guarded(spec, inputs)
            if c > level:
                capped = True
                continue
            outputs = self.placeholders_for(spec, inputs, call_index)
            placeholders += len(outputs)
            node = OptNode(spec, inputs, outputs, dom, call_index)
            binding.update(zip(spec.outputs, outputs, strict=True))
            for atom in spec.certified:
                args = tuple(binding.get(x, x) for x in atom.args)
                new = engine.task.add_fact(atom.predicate, args, f"stream {spec.name}")
                if db.add(new):
                    comp[new] = c
                    producer[new] = node
                    queue.append(new)
                if guarded:  # not in the initial state
                    db.add(
                        engine.task.add_fact(
                            fails_predicate(atom.predicate), args, "a failure at init"
                        )
                    )
                    db.add(
                        engine.task.add_fact(
                            unchanged_predicate(spec.name), (), "the initial state"
                        )
                    )
    return Closure(db, producer, capped, placeholders)


def relaxed_reachable_before(self, facts: FactIndex) -> bool:
    """Delete-relaxed reachability of the goal (negations assumed true), in Python.

    Facts an action adds are visible at once to the actions evaluated after it (the fixpoint
    is the same as layer by layer, in fewer rounds); a round's evaluator may have memoized a
    derived fact as false before its support arrived, so the answer is "unreachable" only
    after a round with a fresh evaluator adds nothing."""
    engine = self.engine
    domain = engine.task.domain
    db = FactIndex(facts)
    fluent = FactIndex()
    while True:
        engine.check_time()
        ev = Evaluator(domain, [db, fluent], engine.task.object_types, relaxed=True,
                       optimistic_args=engine.task.table.is_placeholder,
                       optimistic=engine.test_predicates)  # fmt: skip
        if ev.holds(engine.task.goal):
            return True
        added = 0
        for schema in domain.actions.values():
            pre = _typed(
                schema.parameters, assume_tests(schema.precondition, engine.test_predicates)
            )
            for b, _ in ev.solutions(pre):
                for a in schema.add:
                    f = Fact(a.predicate, tuple(b.get(x, x) for x in a.args))
                    if f not in db and fluent.add(f):
                        added += 1
        if not added:
            return False


def _engine(n: int, seed: int, goal: str = "holding") -> Engine:
    task = compile_problem(make_problem(make_scene(n, seed=seed), goal, seed=seed))
    return Engine(task, FastDownward(), time.monotonic() + 120, Stats())


def _solved(n: int, seed: int, goal: str = "holding"):
    """An engine after a focused solve (its real facts hold every kind of stream result), and the plan."""
    from afford.planner.algorithms import run_algorithm

    engine = _engine(n, seed, goal)
    outcome = run_algorithm("focused", engine, max_iterations=None)
    assert outcome.plan
    return engine, outcome.plan


CASES = [(6, 0, "holding"), (10, 1, "holding"), (4, 2, "midair")]
MAX_SOLUTIONS = 3000


def _formulas(domain):
    """Every action's precondition and every axiom's body, typed (as plan checks and proofs
    evaluate them), with the variables each leaves free."""
    out = [typed_normal(s.parameters, s.precondition) for s in domain.actions.values()]
    out += [typed_normal(ax.parameters, ax.body) for axs in domain.axioms.values() for ax in axs]
    return out


@pytest.mark.parametrize("n,seed,goal", CASES)
def test_the_evaluator_finds_the_same_solutions_and_supports_as_before(n, seed, goal):
    engine, plan = _solved(n, seed, goal)
    task = engine.task
    state = FactIndex(f for f in engine.real if f.predicate in engine.fluents)
    static = FactView(engine.real, engine.fluents)
    for relaxed in (False, True):
        for layers in ([engine.real], [static, FactIndex(), state]):
            kw = dict(relaxed=relaxed, optimistic=engine.test_predicates if relaxed else frozenset(),
                      optimistic_args=task.table.is_placeholder)  # fmt: skip
            new, old = (
                Evaluator(task.domain, layers, task.object_types, **kw),
                BeforeEvaluator(task.domain, layers, task.object_types, **kw),
            )
            # unbound, every action and axiom (the mid-air task's joins without a binding take
            # minutes: its goal only)
            for formula in [
                *(_formulas(task.domain) if goal == "holding" else ()),
                normalize(task.goal),
            ]:
                first = islice(new.normal_solutions(formula), MAX_SOLUTIONS)  # some have very many
                assert list(first) == list(islice(old.normal_solutions(formula), MAX_SOLUTIONS))
            for name, args in plan:  # bound, as a plan check asks
                schema = task.domain.actions[name]
                pre = typed_normal(schema.parameters, schema.precondition)
                binding = schema.bind(args)
                assert list(new.normal_solutions(pre, binding)) == list(
                    old.normal_solutions(pre, binding)
                )


def record_tests(engine: Engine) -> list[tuple[str, tuple[str, ...]]]:
    """The (stream, input names) of each call of the engine's test functions, in order (each
    still a ``from_test`` function)."""
    calls: list = []
    name_of = engine.task.table.name_of
    for name, fn in list(engine.task.stream_fns.items()):
        if fn.kind is StreamKind.TEST:
            def test(*values, name=name, f=fn.fn):
                calls.append((name, tuple(map(name_of, values))))
                return f(*values)

            engine.task.stream_fns[name] = from_test(test)
    return calls


@pytest.mark.parametrize("n,seed,goal", CASES)
def test_a_plan_check_asks_the_same_tests_in_the_same_order_as_before(n, seed, goal, monkeypatch):
    """Two engines solved alike; the plan checked with lazy tests by each evaluator (each
    engine's tests after the solve are called on demand): the same check and test calls."""
    import afford.planner.engine as engine_module

    results = []
    for cls in (Evaluator, BeforeEvaluator):
        engine, plan = _solved(n, seed, goal)
        engine.instances = {
            k: v for k, v in engine.instances.items() if not v.spec.is_test
        }  # tests not called yet
        engine.real = FactIndex(f for f in engine.real if f.predicate not in engine.test_predicates)
        calls = record_tests(engine)  # at the user's test functions (a plain test is not
        # called through Engine.call)
        monkeypatch.setattr(engine_module, "Evaluator", cls)
        check = engine.check_plan(plan, engine.real, lazy_tests=True)
        results.append((check, calls, list(engine.real)))
    assert results[0] == results[1]
    assert results[0][1]  # tests were asked


@pytest.mark.parametrize("n,seed,goal", CASES)
def test_triggered_yields_the_same_instances_in_the_same_order_as_before(n, seed, goal):
    engine, _ = _solved(n, seed, goal)
    for fact in list(engine.real):
        for tests in (None, False, True):
            assert list(engine.triggered(engine.real, fact, tests=tests)) == list(
                triggered_before(engine, engine.real, fact, tests=tests)
            )


@pytest.mark.parametrize("n,seed,goal", CASES)
@pytest.mark.parametrize("level", [1, 2, 3])
def test_a_closure_and_its_reachability_are_those_made_before(n, seed, goal, level):
    """Two fresh engines (their placeholders named alike): the same facts in the same order,
    producers, caps, placeholders, stream calls, and relaxed reachability."""
    out = []
    for closure, relaxed in (
        (Focused.closure, Focused.relaxed_reachable),
        (closure_before, relaxed_reachable_before),
    ):
        engine = _engine(n, seed, goal)
        focused = Focused(engine)
        c = closure(focused, level)
        producer = [
            (f, (node.spec.name, node.inputs, node.outputs, node.domain, node.call_index))
            for f, node in c.producer.items()
        ]
        out.append(
            (
                list(c.facts),
                producer,
                c.capped,
                c.placeholders,
                engine.stream_calls,
                list(engine.real),
                relaxed(focused, c.facts),
            )
        )
    assert out[0] == out[1]


def test_the_relaxed_precondition_is_the_normalized_typed_one_and_is_kept():
    engine = _engine(3, 0)
    for schema in engine.task.domain.actions.values():
        pre = relaxed_precondition(schema, engine.test_predicates)
        assert pre == normalize(
            _typed(schema.parameters, assume_tests(schema.precondition, engine.test_predicates))
        )
        assert relaxed_precondition(schema, engine.test_predicates) is pre


def test_a_copied_or_filtered_index_is_the_one_built_fact_by_fact():
    facts = [Fact("at", (f"o{i}", f"p{i % 3}")) for i in range(6)] + [
        Fact("free", ("p1",)),
        Fact("hand", ()),
    ]
    index = FactIndex(facts + facts[:2])  # repeated facts keep their first place
    assert list(index) == facts
    index.match("at", (None, "p1"))
    index.discard(Fact("free", ("p1",)))  # a predicate left with no facts
    copy = FactIndex(index)
    assert list(copy) == list(FactIndex(list(index))) and copy.predicates() == ["at", "hand"]
    copy.add(Fact("at", ("o9", "p1")))
    assert Fact("at", ("o9", "p1")) not in index  # its own rows
    assert copy.match("at", (None, "p1")) == [("o1", "p1"), ("o4", "p1"), ("o9", "p1")]
    assert copy.has("at", ("o9", "p1")) and not copy.has("free", ("p1",))
    assert FactView(copy, frozenset({"at"})).has("hand", ()) and not FactView(
        copy, frozenset({"at"})
    ).has("at", ("o1", "p1"))
    engine, _ = _solved(6, 0)
    for keep in (lambda a: True, lambda a: not a.startswith("v"), lambda a: False):
        expected = [f for f in engine.real if all(keep(a) for a in f.args)]
        got = real_where(engine, keep)
        assert list(got) == expected and got.predicates() == list(
            dict.fromkeys(f.predicate for f in expected)
        )
