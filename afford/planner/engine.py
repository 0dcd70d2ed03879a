"""State shared by the algorithms: real facts, stream instances, calling streams, searching,
and checking plans against the real facts (the planner never trusts the search)."""

from __future__ import annotations

import logging
import re
import time
from collections.abc import Iterable
from dataclasses import dataclass
from operator import itemgetter
from typing import Any

from afford.planner.analysis import relevant_domain
from afford.planner.backend import FastDownward, SearchBackend, SearchResult, SearchStatus
from afford.planner.bounded import plan_within
from afford.planner.evaluate import Evaluator, FactIndex, FactView, _unify, normalize, typed_normal
from afford.planner.logic import And, Atom, Fact, Formula, to_pddl
from afford.planner.problem import Task
from afford.planner.solution import Stats, StreamStats
from afford.planner.streams import StreamInstance, StreamKind, StreamSpec
from afford.planner.writer import PLACEHOLDER, REAL, domain_text, search_domain

log = logging.getLogger("afford.planner")

GroundPlan = list[tuple[str, tuple[str, ...]]]


@dataclass(frozen=True)
class Check:
    """The outcome of replaying a plan on facts."""

    ok: bool
    failed_step: int | None
    support: tuple[Fact, ...]  # positive facts the plan relies on (when ok)
    culprits: tuple[Fact, ...]  # facts that made a precondition false (when not ok)


class TimeUp(Exception):
    """Raised inside the engine when the deadline passes (the hard safety limit)."""


class BudgetSpent(Exception):
    """Raised inside the engine when the planning budget (counted in work) is spent."""

    def __init__(self, what: str):
        super().__init__(what)
        self.what = what


@dataclass(frozen=True)
class Budget:
    """How much planner work one solve may do; ``None`` means unbounded.

    Counted in work, not seconds, so the same problem and seed stop at the same point on a quiet
    or a loaded machine. ``max_search_calls`` bounds the Fast Downward calls (each one a
    translation plus a search: where planning time goes); ``max_stream_calls`` bounds the calls
    of the user's stream functions, summed over every stream (sampling work). A call that
    would exceed either is not made.
    """

    max_search_calls: int | None = None
    max_stream_calls: int | None = None


_TEST = StreamKind.TEST


def _picker(sources: list[int | str]):
    """A function of an argument tuple giving ``sources``' tuple: each an index into it or a
    constant. A C-level ``itemgetter`` when every source is an index (a slice when they run
    in order: what a test's inputs and domain facts mostly are), so no Python call a use."""
    if all(type(x) is int for x in sources):
        lo = sources[0] if sources else 0
        if sources == list(range(lo, lo + len(sources))):
            return itemgetter(slice(lo, lo + len(sources)))
        return itemgetter(*sources)  # two or more, out of order
    return lambda args: tuple([args[x] if type(x) is int else x for x in sources])


class PlainTest:
    """A test stream's certified atom, prepared to answer :meth:`Engine.test_oracle` about one
    fact with few Python calls: a plan check asks once per object for each move it checks
    (``UnsafeTraj`` ranges over every ``AtPose`` fact), and the general path (match, domain
    facts, :meth:`Engine.instance`, :meth:`Engine.call`, ``StreamInstance.call``) cost about as
    much as the afford toy's test itself. Only for a test without fluents whose function is a
    ``from_test`` one (what ``StreamInstance.call`` calls directly); it makes the same instance,
    calls it under the same conditions, counts the same stats and adds the same facts, in the
    same order, as the general path (tests/planner/test_speed_plain_tests.py)."""

    __slots__ = ("spec", "atom", "arity", "consts", "repeats", "inputs", "domain", "certified", "what", "inline")

    @classmethod
    def of(cls, task: Task, spec: StreamSpec, atom: Atom) -> PlainTest | None:
        if spec.fluents or spec.outputs or task.stream_fns[spec.name].kind is not StreamKind.TEST:
            return None
        first: dict[str, int] = {}
        consts, repeats = [], []
        for i, var in enumerate(atom.args):
            if not var.startswith("?"):
                consts.append((i, var))
            elif var in first:
                repeats.append((i, first[var]))
            else:
                first[var] = i
        if not all(v in first for v in spec.inputs):
            return None  # an input the atom does not bind: never called from here (general path)
        row = cls()
        row.spec, row.atom, row.arity = spec, atom, len(atom.args)
        row.consts, row.repeats = tuple(consts), tuple(repeats)
        row.inputs = _picker([first[v] for v in spec.inputs])
        # binding.get(x, x) over the atom's binding (domain facts) and over the inputs' (what
        # Engine.call certifies: a later input of the same name wins, as in a dict)
        row.domain = tuple((a.predicate, _picker([first.get(x, x) for x in a.args])) for a in spec.domain)
        at = {v: i for i, v in enumerate(spec.inputs)}
        row.certified = tuple((a.predicate, _picker([at.get(x, x) for x in a.args])) for a in spec.certified)
        row.what = f"output of stream {spec.name}"
        # Task.add_fact inline when it only makes every argument an object (an untyped domain,
        # the arity right); else add_fact itself (its type checks and errors)
        row.inline = not task.domain.typed and all(
            len(a.args) == len(task.predicates[a.predicate].params) for a in spec.certified)  # fmt: skip
        return row

    def ask(self, engine: Engine, fact: Fact) -> bool:
        """Call this test on the inputs ``fact`` binds (once per instance) if its domain facts
        are real, the deadline has not passed and the stream budget is not spent; whether
        ``fact`` is real after."""
        args = fact.args
        if len(args) != self.arity:  # zip(strict=True)'s error, from the general path
            engine._test_instance(self.spec, self.atom, fact)
            return fact in engine.real
        real = engine.real
        if self.consts or self.repeats:
            for i, c in self.consts:
                if args[i] != c:
                    return fact in real
            for i, j in self.repeats:
                if args[i] != args[j]:
                    return fact in real
        for pred, pick in self.domain:
            if not real.has(pred, pick(args)):
                return fact in real
        spec = self.spec
        inputs = self.inputs(args)
        key = (spec.name, inputs)
        inst = engine.instances.get(key)
        if inst is None:  # Engine.instance's, from the domain facts
            fn = engine.task.stream_fns[spec.name]
            known = engine.real_complexities()
            base = None  # max([...], default=0), without a list and a keyword call
            for pred, pick in self.domain:
                key_d = (pred, pick(args))
                c = known.get(key_d)
                if c is None:
                    c = known[key_d] = engine.complexity.get(Fact(*key_d), 0)
                if base is None or c > base:
                    base = c
            if base is None:
                base = 0
            values = tuple(map(engine.task.table.value_of, inputs))
            inst = engine.instances[key] = StreamInstance(spec, inputs, values, fn, base, None)
        if inst.calls:
            return fact in real
        if inst.fn.kind is not _TEST:  # its function replaced since: the general call
            if engine.remaining() > 0 and engine.streams_left():
                engine.call(inst)
            return fact in real
        # Engine.call and StreamInstance.call's test path, inline: one clock for the deadline
        # and the call's time (the deadline was checked twice, microseconds apart)
        now = time.monotonic()
        limit = engine.budget.max_stream_calls  # Engine.streams_left, inline
        if engine.deadline - now <= 0 or (limit is not None and engine.stream_calls >= limit):
            return fact in real
        engine.stream_calls += 1
        stats = engine.stats
        st = stats.streams[spec.name]
        inst._iterator = iter(())  # as StreamInstance.call leaves it, should the test raise
        inst.calls += 1
        try:
            holds = inst.fn.fn(*inst.values)
        finally:
            dt = time.monotonic() - now
            st.calls += 1
            st.time += dt
            stats.sampling_time += dt
        inst.exhausted = True
        if not holds:
            return fact in real
        st.successes += 1
        inst.results.append(())
        level = inst.base_complexity + inst.calls
        complexity, log_, task = engine.complexity, engine.log, engine.task
        inputs = inst.inputs
        made = False  # whether ``fact`` is among the certified facts (then it is real now)
        for pred, pick in self.certified:
            names = pick(inputs)
            if not self.inline:
                f = task.add_fact(pred, names, self.what)
            else:
                types = task.object_types
                for name in names:
                    types.setdefault(name, "object")
                if names == args and pred == fact.predicate:  # most tests certify one fact:
                    f, made = fact, True  # the one asked about
                else:
                    f = Fact(pred, names)
            if real.add(f):
                complexity[f] = level
                log_.append(f)
        return made or fact in real


class Engine:
    # set by solve(): action costs and skeleton constraints (compilation.SearchCompiler)
    compiler = None
    # a bounded optimal search that provably finds nothing is answered without Fast Downward
    # (_proved_unsolvable); False: every search is made (the behaviour before)
    prove = True
    _oracle_rows: dict[str, list] | None = None  # test_oracle's rows per predicate, made on first use
    _complexity_memo: tuple[FactIndex, dict, dict] | None = None  # real_complexities'

    def __init__(
        self, task: Task, backend: SearchBackend, deadline: float, stats: Stats, budget: Budget = Budget()
    ):
        self.task = task
        self.budget = budget
        self.stream_calls = 0
        self.backend = backend
        self.deadline = deadline
        self.stats = stats
        self.real = FactIndex(task.init)
        self.complexity: dict[Fact, int] = {}  # a stream-made fact's level (an init fact's, 0, is left out)
        self.instances: dict[tuple[str, tuple[str, ...]], StreamInstance] = {}
        self.roots: dict[str, frozenset[str]] = {}
        roots, constants, none = self.roots, task.table.constants, frozenset()
        # a value's roots made once, not once per fact naming it, in the order values appear
        for a in dict.fromkeys([a for fact in task.init for a in fact.args]):
            roots[a] = none if a in constants else frozenset((a,))
        for a in task.goal_names:
            self.roots.setdefault(a, frozenset() if a in task.table.constants else frozenset((a,)))
        self.fluents = task.domain.fluents
        self.test_predicates = task.test_predicates
        self._tests_by_predicate: dict[str, list[tuple[StreamSpec, Atom]]] = {}
        for spec in task.streams.values():
            if spec.is_test:
                for atom in spec.certified:
                    self._tests_by_predicate.setdefault(atom.predicate, []).append((spec, atom))
        self._domain_texts: dict[tuple[frozenset[str], bool], str] = {}  # (predicates, placeholders?)
        self._domain_text: str | None = None  # with a compiler (skeletons)
        self._read: dict[str, frozenset[str]] = {}  # domain text -> the predicates it reads
        self._search_domains: dict[str, Any] = {}  # domain text -> what it means (bounded.py)
        # per kind asked (None: any, False: no tests, True: tests only) and predicate: (stream,
        # the arguments of its domain atom with that predicate, the rest of its domain in normal
        # form), made once here rather than per new fact; a closure asks about each fact twice
        self._triggers: dict[bool | None, dict[str, list[tuple[StreamSpec, tuple[str, ...], Formula]]]] = {
            kind: {} for kind in (None, False, True)}  # fmt: skip
        for spec in task.streams.values():
            for i, atom in enumerate(spec.domain):
                rest = normalize(And(spec.domain[:i] + spec.domain[i + 1 :]))
                for kind in (None, spec.is_test):
                    self._triggers[kind].setdefault(atom.predicate, []).append((spec, atom.args, rest))
        self.sources = [spec for spec in task.streams.values() if not spec.domain]  # no inputs
        self.stream_predicates = frozenset(
            a.predicate for spec in task.streams.values() if not spec.is_test for a in spec.domain
        )
        self.log: list[Fact] = list(task.init)  # every real fact, in the order it became known
        self.made_by: dict[str, tuple[str, tuple[str, ...]]] = {}  # value -> key of its first instance
        for spec in task.streams.values():
            stats.streams.setdefault(spec.name, StreamStats())

    # -- time -----------------------------------------------------------------------------
    def remaining(self) -> float:
        return self.deadline - time.monotonic()

    def check_time(self) -> None:
        if self.remaining() <= 0:
            raise TimeUp

    def streams_left(self) -> bool:
        limit = self.budget.max_stream_calls
        return limit is None or self.stream_calls < limit

    def real_complexities(self) -> dict[tuple[str, tuple[str, ...]], int]:
        """Remembered ``self.complexity.get(Fact(predicate, args), 0)`` of real facts, by
        (predicate, args): a real fact's complexity is written once, when it became real
        (``self.real`` only grows), so it holds while ``self.real`` and ``self.complexity`` are
        the same objects. A plan check's tests look up their domain facts' (a traj's, each
        pose's) once per object, and a Fact has a Python-level hash."""
        memo = self._complexity_memo
        if memo is None or memo[0] is not self.real or memo[1] is not self.complexity:
            memo = self._complexity_memo = (self.real, self.complexity, {})
        return memo[2]

    # -- streams ----------------------------------------------------------------------------
    def instance(
        self, spec: StreamSpec, inputs: tuple[str, ...], state: Iterable[Fact] | None = None,
        dom: list[Fact] | None = None,
    ) -> StreamInstance:
        """The instance of ``spec`` on ``inputs``; for a ``:fluents`` stream, the instance that
        sees the fluent facts of ``state`` (the initial state if None: the incremental algorithm
        plans in no particular state, and calls such streams as seen from the initial one).
        ``dom``: its domain facts on ``inputs``, when the caller has built them already."""
        fluent: tuple[Fact, ...] | None = None
        if spec.fluents:
            facts = self.task.init if state is None else state
            fluent = tuple(sorted({f for f in facts if f.predicate in spec.fluents},
                                  key=lambda f: (f.predicate, f.args)))  # fmt: skip
        key = (spec.name, inputs) if fluent is None else (spec.name, inputs, fluent)
        inst = self.instances.get(key)
        if inst is None:
            if dom is None:
                binding = dict(zip(spec.inputs, inputs, strict=True))
                dom = [Fact(a.predicate, tuple([binding.get(x, x) for x in a.args])) for a in spec.domain]
            base = max([self.complexity.get(f, 0) for f in dom], default=0)
            values = tuple(self.task.table.value_of(n) for n in inputs)
            fluent_values = None if fluent is None else tuple(self.task.display(f) for f in fluent)
            inst = StreamInstance(spec, inputs, values, self.task.stream_fns[spec.name], base, fluent_values)
            self.instances[key] = inst
        return inst

    def triggered(self, index: FactIndex, fact: Fact, *, tests: bool | None = None):
        """Yield (spec, inputs) for the stream instances over ``index`` that use ``fact``
        (only test streams if ``tests``, none if ``tests is False``)."""
        rows = self._triggers[tests].get(fact.predicate)
        if rows is None:  # most facts of a closure trigger no stream of the kind asked
            return
        ev = None  # made once a trigger matches (one evaluator a call, as before)
        for spec, pattern, rest in rows:
            b = _unify(pattern, fact.args, {})
            if b is None:
                continue
            if ev is None:
                ev = Evaluator(self.task.domain, [index], self.task.object_types)
            inputs = spec.inputs
            for b2, _ in ev.normal_solutions(rest, b):
                yield spec, tuple([b2[x] for x in inputs])

    def call(self, inst: StreamInstance) -> list[tuple[str, ...]]:
        """Call a stream instance once; add its certified facts to the real facts."""
        self.check_time()
        if not self.streams_left():
            raise BudgetSpent(f"max_stream_calls={self.budget.max_stream_calls} stream calls made")
        self.stream_calls += 1
        st = self.stats.streams[inst.spec.name]
        t0 = time.monotonic()
        try:
            raw = inst.call()
        finally:
            dt = time.monotonic() - t0
            st.calls += 1
            st.time += dt
            self.stats.sampling_time += dt
        if raw:
            st.successes += 1
        if not raw:
            return []
        level = inst.base_complexity + inst.calls
        spec = inst.spec
        # what the outputs descend from (tests have none: a plan check calls one per object)
        in_roots = frozenset().union(*[self.roots.get(n, frozenset()) for n in inst.inputs]) if spec.outputs else None
        table = self.task.table
        add_fact, real, what = self.task.add_fact, self.real, f"output of stream {spec.name}"
        out_names = []
        for values in raw:
            names = tuple([table.name_of(v) for v in values])
            for n in names:
                self.roots.setdefault(n, in_roots)
                self.made_by.setdefault(n, inst.key)
            out_names.append(names)
            inst.results.append(names)
            binding = dict(zip(spec.inputs, inst.inputs, strict=True))
            binding.update(zip(spec.outputs, names, strict=True))
            for atom in spec.certified:
                fact = add_fact(atom.predicate, tuple([binding.get(x, x) for x in atom.args]), what)
                if real.add(fact):
                    self.complexity[fact] = level
                    self.log.append(fact)
        return out_names

    def test_oracle(self, fact: Fact) -> bool:
        """Lazily evaluate the test instances that could certify ``fact`` (for plan checks);
        whether ``fact`` is real after.

        A plan check asks this once per object for each checked move (``UnsafeTraj`` ranges
        over every ``AtPose`` fact), so a plain test (a :class:`PlainTest`: no fluents, a
        ``from_test`` function) is matched, made and called by one prepared row per (stream,
        certified atom), made once per engine; any other test takes :meth:`_test_instance`'s
        general path. Both make the same instances and calls, in the same order."""
        rows = self._oracle_rows
        if rows is None:
            rows = self._oracle_rows = {}
        pred = fact.predicate
        specs = rows.get(pred)
        if specs is None:
            specs = rows[pred] = [PlainTest.of(self.task, spec, atom) or (spec, atom)
                                  for spec, atom in self._tests_by_predicate.get(pred, ())]  # fmt: skip
        real = self.real
        for row in specs:
            if type(row) is PlainTest:
                if row.ask(self, fact):
                    return True
            else:
                self._test_instance(*row, fact)
                if fact in real:
                    return True
        return False

    def _test_instance(self, spec: StreamSpec, atom: Atom, fact: Fact) -> None:
        """:meth:`test_oracle`'s general path for one test stream's certified ``atom``: call its
        instance on the inputs ``fact`` binds if its domain facts are real (once)."""
        real = self.real
        binding: dict[str, str] = {}
        ok = True
        for var, val in zip(atom.args, fact.args, strict=True):
            if var.startswith("?"):
                if binding.setdefault(var, val) != val:
                    ok = False
            elif var != val:
                ok = False
        if not ok:
            return
        inputs = tuple([binding.get(i) for i in spec.inputs])
        if None in inputs:
            return
        dom = [Fact(a.predicate, tuple([binding.get(x, x) for x in a.args])) for a in spec.domain]
        if not all([f in real for f in dom]):
            return
        inst = self.instance(spec, inputs, dom=dom)
        if inst.calls == 0 and self.remaining() > 0 and self.streams_left():
            self.call(inst)

    # -- checking plans ---------------------------------------------------------------------
    def check_plan(
        self, plan: GroundPlan, facts: FactIndex, *, lazy_tests: bool, optimistic: bool = False
    ) -> Check:
        """Replay ``plan`` from the fluent facts in ``facts``; derived predicates evaluated on
        ``facts`` only (with test streams called on demand when ``lazy_tests``)."""
        domain = self.task.domain
        if not isinstance(facts, FactIndex):
            facts = FactIndex(facts)
        static = FactView(facts, self.fluents)  # the facts as they are, without the fluents
        tested = FactIndex()  # test results the oracle found that ``facts`` lacks
        # the fluent facts, updated step by step (not re-indexed for each step's evaluator:
        # they include every object's AtPose); the evaluators only join and test membership
        state = FactIndex(Fact(p, args) for p in facts.predicates() if p in self.fluents for args in facts.rows(p))
        support: dict[Fact, None] = {}

        def oracle(fact: Fact) -> bool:
            # whether a layer holds ``fact`` now (the evaluator asks only about facts none
            # held; the oracle adds to the real facts, which ``static`` may show, and to tested)
            if not self.test_oracle(fact):
                return False
            if not static.has(fact.predicate, fact.args):
                tested.add(fact)
            return True

        def evaluator() -> Evaluator:
            return Evaluator(domain, [static, tested, state], self.task.object_types,
                             oracle=oracle if lazy_tests else None,
                             oracle_predicates=self.test_predicates,
                             optimistic=self.test_predicates if optimistic else frozenset(),
                             optimistic_args=self.task.table.is_placeholder)  # fmt: skip

        for step, (name, args) in enumerate(plan):
            schema = domain.actions.get(name)
            if schema is None or len(args) != len(schema.parameters):
                return Check(False, step, (), ())
            binding = schema.bind(args)
            ev = evaluator()
            sol = next(ev.normal_solutions(typed_normal(schema.parameters, schema.precondition), binding), None)
            if sol is None:
                return Check(False, step, (), self._culprits(ev, schema.precondition, binding))
            support.update((f, None) for f in sol[1])
            dels, adds = schema.effects(binding)
            for f in dels:
                state.discard(f)
            for f in adds:
                state.add(f)
        ev = evaluator()
        sol = ev.first(self.task.goal)
        if sol is None:
            return Check(False, len(plan), (), self._culprits(ev, self.task.goal, {}))
        support.update((f, None) for f in sol[1])
        return Check(True, None, tuple(support), ())

    def _culprits(self, ev: Evaluator, formula: Formula, binding: dict) -> tuple[Fact, ...]:
        """Facts that make a part of ``formula`` false (why a precondition fails): those that
        satisfy a negated part, or a counterexample of a ``forall`` (for ``(forall (?x) (imply
        A B))``, the facts of A where B fails)."""
        from afford.planner.logic import Exists, Forall, Not

        parts = formula.parts if isinstance(formula, And) else (formula,)
        out: list[Fact] = []
        for part in parts:
            if isinstance(part, Not) and not ev.holds(part, binding):
                sol = ev.first(part.body, binding)
            elif isinstance(part, Forall) and not ev.holds(part, binding):
                sol = ev.first(Exists(part.variables, negate(part.body)), binding)
            else:
                continue
            if sol is not None:
                out.extend(sol[1])
        return tuple(out)

    # -- search -----------------------------------------------------------------------------
    def search(self, facts: Iterable[Fact]) -> SearchResult:
        """One Fast Downward call. Its own timeout is the hard safety limit (never 'no plan')."""
        self.check_time()
        limit = self.budget.max_search_calls
        if limit is not None and self.stats.search_calls >= limit:
            raise BudgetSpent(f"max_search_calls={limit} searches made")
        facts = list(facts)
        domain = self.domain_text(facts)
        objects, init, extra = self.problem_facts(facts, real=f"(not ({REAL} " in domain, read=self._read_by(domain))
        self.stats.search_calls += 1
        if self._proved_unsolvable(domain, objects, init):
            log.debug("search %d: no plan within the bound (proved in Python)", self.stats.search_calls)
            return SearchResult(SearchStatus.UNSOLVABLE, None, 0.0)
        result = self.backend.search(domain, self._problem_text(objects, init, extra), time_limit=self.remaining())
        if self.compiler is not None:
            result = self.compiler.map_result(result)
        self.stats.search_time += result.time
        log.debug("search %d: %s (%.2f s)", self.stats.search_calls, result.status.value, result.time)
        if result.status is SearchStatus.TIMEOUT:
            raise TimeUp
        return result

    def domain_text(self, facts: list[Fact]) -> str:
        """The search domain for a problem over ``facts``: only the actions and axioms that can
        apply to them (``analysis.relevant_domain``), printed once per set of predicates."""
        compiler = self.compiler
        if compiler is not None and compiler.skeletons is not None:  # its whole domain, printed once
            if self._domain_text is None:
                self._domain_text = compiler.domain_text(self.task.domain, self.test_predicates)
            return self._domain_text
        # solve() always sets a compiler; without skeletons it only adds costs, which the pruned
        # domain keeps (taking its whole domain here lost the pruning: Task 3's translator
        # grounded the cabinet actions in rooms without cabinets)
        present = frozenset(f.predicate for f in facts)
        placeholders = any(self.task.table.is_placeholder(a) for f in facts for a in f.args)
        text = self._domain_texts.get((present, placeholders))
        if text is None:
            domain = relevant_domain(self.task.domain, present, self.test_predicates)
            costs = compiler is not None and compiler.uses_costs
            text = domain_text(domain, self.test_predicates, costs=costs, guard=placeholders)
            self._domain_texts[(present, placeholders)] = text
            self._search_domains[text] = (domain, placeholders)
        return text

    def _proved_unsolvable(self, text: str, objects: dict[str, None], init: list[Fact]) -> bool:
        """Whether a bounded optimal search over domain ``text`` and ``init`` is shown to find
        nothing without calling it: :func:`afford.planner.bounded.plan_within` over the same domain, init facts
        and objects finds no plan within the bound (plans must cost less than ``cost_bound``;
        unit costs, so at most bound - 1 steps). Only for Fast Downward's optimal searches with
        a bound and without costs or skeletons (what :func:`afford.planner.optimize.optimize`
        asks for when lengths count); any other search is made as before."""
        backend = self.backend
        bound = getattr(backend, "cost_bound", None)
        if not (isinstance(backend, FastDownward) and backend.optimal and bound is not None and self.prove):
            return False
        compiler = self.compiler
        if compiler is not None and (compiler.uses_costs or compiler.skeletons is not None):
            return False
        entry = self._search_domains[text]
        if isinstance(entry, tuple):  # rewritten once per printed domain
            entry = self._search_domains[text] = search_domain(entry[0], self.test_predicates, guard=entry[1])
        if bound <= 0:
            return True  # nothing costs less than 0
        universe = {**objects, **dict.fromkeys(self.task.domain.constants)}
        types = {o: self.task.object_types.get(o, "object") for o in universe}
        return plan_within(entry, init, self.task.goal, types, bound - 1, check=self.check_time) is False

    def _read_by(self, domain_text: str) -> frozenset[str]:
        """The predicates that ``domain_text`` or the goal names anywhere but in its
        ``(:predicates ...)`` section (what a condition, an effect or the goal can read)."""
        read = self._read.get(domain_text)
        if read is None:
            text = domain_text.split("(:predicates", 1)
            body = text[0] + (text[1].split("\n", 1)[1] if len(text) > 1 and "\n" in text[1] else "")
            goal = to_pddl(self.task.goal) if not _empty(self.task.goal) else ""
            read = self._read[domain_text] = frozenset(re.findall(r"\(\s*([^\s()]+)", body + goal))
        return read

    def problem_facts(
        self, facts: Iterable[Fact], *, real: bool = False, read: frozenset[str] | None = None
    ) -> tuple[dict[str, None], list[Fact], list[str]]:
        """The problem over ``facts`` (its objects, init facts and the compiler's extra init
        lines); with ``real``, the ``real-value`` fact of every value that
        is not a placeholder (a domain with tests under a negation needs them: see the writer).

        With ``read`` (the predicates the domain and goal name outside their declarations), the
        facts of other predicates are left out: no condition can read them, and Fast Downward's
        translator parsed and grounded them only to drop them (the 94 ``placeholder-value``
        facts of Task 3's first search, a third of its init, since the guard became
        ``real-value``). The objects stay those of every fact, so quantifiers range as before."""
        domain = self.task.domain
        init = [f for f in facts if f.predicate in domain.predicates]
        objects: dict[str, None] = {}
        table = self.task.table
        for f in init:
            for a in f.args:
                objects[a] = None
        for a in self.task.goal_names:
            objects[a] = None
        init += [Fact(PLACEHOLDER, (o,)) for o in objects if table.is_placeholder(o)]
        if real:
            init += [Fact(REAL, (o,)) for o in {**objects, **dict.fromkeys(domain.constants)}
                     if not table.is_placeholder(o)]  # fmt: skip
        # the compiler's lines (costs: the cost-defined facts of the values the init names) see
        # every fact, as before the filter
        extra = self.compiler.init_lines(init, set(objects)) if self.compiler else []
        if read is not None:
            init = [f for f in init if f.predicate in read]
        return objects, init, extra

    def _problem_text(self, objects: dict[str, None], init: list[Fact], extra: list[str]) -> str:
        domain = self.task.domain
        decls = []
        for o in objects:
            if o in domain.constants:
                continue
            typ = self.task.object_types.get(o, "object")
            decls.append(o if not domain.typed else f"{o} - {typ}")
        goal = to_pddl(self.task.goal) if not _empty(self.task.goal) else "(and)"
        goal = self.compiler.goal(goal) if self.compiler else goal
        metric = self.compiler.metric() if self.compiler else None
        lines = [
            "(define (problem afford-problem)",
            f"  (:domain {domain.name})",
            "  (:objects " + " ".join(decls) + ")",
            "  (:init",
            *(f"    {f.pddl()}" for f in init),
            *(f"    {line}" for line in extra),
            "  )",
            f"  (:goal {goal})",
            *((f"  {metric}",) if metric else ()),
            ")",
        ]
        return "\n".join(lines) + "\n"


def negate(formula: Formula) -> Formula:
    """The negation of ``formula`` with ``not`` pushed down to atoms (so that its solutions
    carry the facts that falsify ``formula``)."""
    from afford.planner.logic import Equals, Exists, Forall, Not, Or

    if isinstance(formula, Atom | Equals):
        return Not(formula)
    if isinstance(formula, Not):
        return formula.body
    if isinstance(formula, And):
        return Or(tuple(negate(p) for p in formula.parts))
    if isinstance(formula, Or):
        return And(tuple(negate(p) for p in formula.parts))
    if isinstance(formula, Exists):
        return Forall(formula.variables, negate(formula.body))
    return Exists(formula.variables, negate(formula.body))


def _empty(goal: Formula) -> bool:
    return isinstance(goal, And) and not goal.parts
