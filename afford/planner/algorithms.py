"""The two algorithms: incremental (Algorithm 1) and focused (optimistic, adaptive)."""

from __future__ import annotations

import logging
import weakref
from collections import deque
from dataclasses import dataclass, replace

from afford.planner.backend import SearchStatus
from afford.planner.engine import BudgetSpent, Check, Engine, GroundPlan, TimeUp
from afford.planner.evaluate import ByIdentity, Evaluator, FactIndex, _typed, normalize
from afford.planner.guards import fails_predicate, guard_initial_state, unchanged_predicate
from afford.planner.logic import And, Atom, Exists, Fact, Forall, Formula, Not, Or
from afford.planner.solution import Status
from afford.planner.streams import StreamInstance, StreamSpec

log = logging.getLogger("afford.planner")


@dataclass(frozen=True)
class Outcome:
    status: Status
    plan: GroundPlan | None = None
    check: Check | None = None
    message: str = ""
    # stream instances (name, inputs) that failed a plan during the search, for the optimal
    # search that follows (afford.planner.optimize), which need not offer them again
    failed: frozenset[tuple[str, tuple[str, ...]]] = frozenset()


class IterationLimit(Exception):
    pass


def _tick(engine: Engine, max_iterations: int | None) -> None:
    engine.check_time()
    if max_iterations is not None and engine.stats.iterations >= max_iterations:
        raise IterationLimit
    engine.stats.iterations += 1


# -- incremental ----------------------------------------------------------------------------
def incremental(engine: Engine, *, max_iterations: int | None = None) -> Outcome:
    """Call every stream instance up to a complexity level, search over all facts, raise the level."""
    level = 1
    known: dict[tuple, StreamInstance] = {}
    cursor = 0
    while True:
        _tick(engine, max_iterations)
        engine.stats.complexity = level
        cursor, more = _expand(engine, known, cursor, level)
        result = engine.search(engine.real)
        if result.status is SearchStatus.OUT_OF_MEMORY:
            return Outcome(Status.OUT_OF_MEMORY, message="the search ran out of memory")
        if result.status is SearchStatus.SOLVED:
            plan = list(result.plan or ())
            check = engine.check_plan(plan, engine.real, lazy_tests=True)
            if check.ok and fluent_tests_hold(engine, plan):
                return Outcome(Status.SOLVED, plan, check)
            log.warning("search returned a plan that fails on the real facts at step %s", check.failed_step)
        elif not more:
            return Outcome(Status.UNSOLVABLE, message="no plan, and every stream is exhausted")
        level += 1


def _expand(engine: Engine, known: dict, cursor: int, level: int) -> tuple[int, bool]:
    """Call instances (repeatedly) while their complexity <= level; True if more remain."""
    for spec in engine.sources:  # streams with no inputs
        known.setdefault((spec.name, ()), engine.instance(spec, ()))
    while True:
        while cursor < len(engine.log):
            fact = engine.log[cursor]
            cursor += 1
            for spec, inputs in list(engine.triggered(engine.real, fact)):
                if (spec.name, inputs) not in known:
                    known[(spec.name, inputs)] = engine.instance(spec, inputs)
        called = False
        for inst in list(known.values()):
            while not inst.exhausted and inst.next_complexity <= level:
                engine.call(inst)
                called = True
        if not called and cursor == len(engine.log):
            return cursor, any(not i.exhausted for i in known.values())


# -- focused --------------------------------------------------------------------------------
@dataclass(frozen=True)
class OptNode:
    """An optimistic stream result: a stream applied to (possibly placeholder) inputs."""

    spec: StreamSpec
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    domain: tuple[Fact, ...]
    call_index: int | None  # for real inputs: which call of the real instance this stands for


@dataclass
class Closure:
    facts: FactIndex
    producer: dict[Fact, OptNode]
    capped: bool
    placeholders: int


class Focused:
    """Optimistic planning: plan with placeholders, evaluate only the streams the plan needs.

    ``widen_back`` (default True): when the focus is widened because the search failed within
    it, the level goes back down by the levels raised while it failed. Those levels were raised
    for the narrower focus; kept, the wider focus starts with every stream chain they allow
    over every value (the afford-toy mid-air problem, 0 extra objects: 9813 facts and 4858
    placeholders at level 4, 20 s in one search; at level 3 it solves in a fraction of that).
    ``Focused.widen_back = False`` keeps the level, as before (docs/planner_speed.md).

    ``retries`` (default 3): a stream that gives nothing on a value that an upstream stream call
    of the same refinement has just made has that value sampled again, up to this many times,
    before the plan is given up (:meth:`_resample`): Task 2's drop position for a blocker's pose
    that no position suits cost one search per pose (30 seeds, learned: 8 searches median, 4
    with retries). ``Focused.retries = 0`` is the behaviour before (docs/planner_speed.md).

    ``resample_real`` (default True): the same when the value was made by a stream call of an
    earlier refinement (the blocker's pose a failed plan sampled, proposed again by a later
    search): that call's instance is called again and the value mapped to the new one in the
    plan (:meth:`_earlier_maker`). ``False`` is the behaviour before (2026-12-20).

    ``blame_unseen`` (default True): a bound step that fails because of a value outside the
    focus (Task 2: the first plan walks through the blocker, which the search did not see)
    disables the makers of every value of the step, not only of the blamed ones: they were all
    chosen blind to it, and the target's next pick position lies behind the blocker as well
    (one search a seed: Task 2, 20 extra objects, 5 -> 4 searches median). ``False`` is the
    behaviour before (2026-12-20); disabling every value's maker on any failed step made the
    afford toy's blocked holding problem worse (seed 1: 7 -> 11 searches), so it is kept to
    values the search could not see.

    ``state_disabling`` (default True): a ``:fluents`` stream instance that fails in the
    initial state (it gives nothing there, or its value fails the plan step that runs there
    because of one of the stream's fluent facts) is disabled as any other, but when the
    disabled instances are re-enabled it stays disabled in the initial state
    (:mod:`afford.planner.guards`: the search may use its placeholder once a step has changed
    the stream's fluent facts); only when no plan is left with the rest re-enabled is it lifted
    too. (Guarded at once instead of disabled, the search domain carried the guard in most
    Task 2 solves, which never re-enable: 4% more CPU on hand's, for the same searches; kept as
    ``guard_at_once = True``, measured in docs/planner_speed.md.) Task 2 learned seed 44: the walk from the start to each pick position of the
    target (behind the blocker) came back after every re-enabling, 18 of 24 optimistic plans.
    ``False`` is the behaviour before (2026-12-20).

    ``state_family`` (default True, with ``state_disabling``): when a fluent value fails a step
    in the initial state because of one of the stream's fluent facts (Task 2: the blocker's
    pose), the same stream on the same inputs but one, that one made by the same (not fluent)
    instance, is disabled in the initial state too (:meth:`_fail_at_init`): the walk from the
    start to the target's *next* pick position lies behind the blocker as well. ``False``: only
    the instance that failed.

    ``results_in_state`` (default True): a bound plan is a solution only if each step that
    needs a ``:fluents`` stream's certified fact uses one that stream made in that step's state
    (:func:`fluent_results_hold`): the fluent example's ``Feasible b1`` made after b2 was
    picked is not a pick of b1 while b2 is on the table (the optimal search after the plan
    found that one-step "plan"). ``False``: as before (2026-12-20)."""

    widen_back: bool = True
    retries: int = 3
    blame_unseen: bool = True
    resample_real: bool = True
    state_disabling: bool = True
    guard_at_once: bool = False
    state_family: bool = True
    results_in_state: bool = True

    def __init__(self, engine: Engine, *, max_iterations: int | None = None, max_level: int = 64):
        self.engine = engine
        self.max_iterations = max_iterations
        self.max_level = max_level
        self.disabled: set[tuple[str, tuple[str, ...]]] = set()
        self.failed: set[tuple[str, tuple[str, ...]]] = set()  # disabled once, re-enabled since
        self.fails_at_init: set[tuple[str, tuple[str, ...]]] = set()  # fluent: disabled in the initial state only
        self._init_fluents: dict[str, tuple[Fact, ...]] = {}
        self._families: set[tuple] = set()  # state_family: (stream, input index, other inputs, maker)
        self._pending: set[tuple] = set()  # families of instances still disabled (to _families when re-enabled)
        self._at_init_failed: set[tuple[str, tuple[str, ...]]] = set()  # disabled, to fails_at_init when re-enabled
        self._ph_maker: dict[str, tuple[str, tuple[str, ...]]] = {}  # placeholder -> its instance key
        self._ph: dict[tuple, tuple[str, ...]] = {}
        self.focus: set[str] | None = seed_focus(engine)  # None: every value
        self.focus_failures = 0
        self._groups = value_groups(engine)
        self._widen_step = 1

    def widen(self) -> None:
        """Add the next groups of values left out (1, 2, 4, ... groups, in init order)."""
        assert self.focus is not None
        groups = [g for g in self._groups if not g <= self.focus]
        take = groups[: self._widen_step]
        self._widen_step *= 2
        if len(take) == len(groups):
            log.debug("focused: widening the focus to every value")
            self.focus = None
            return
        for g in take:
            self.focus |= g
        log.debug("focused: widening the focus by %d group(s) of values", len(take))

    # facts handed to the search: real facts whose values are all in focus
    def in_focus(self, name: str) -> bool:
        if self.focus is None:
            return True
        return self.engine.roots.get(name, frozenset()) <= self.focus

    def real_view(self) -> FactIndex:
        if self.focus is None:
            return FactIndex(self.engine.real)
        return real_within(self.engine, self.focus)

    def run(self) -> Outcome:
        engine = self.engine
        level = 1
        raised_with_disabled = 0  # levels raised while instances are disabled (at most 2)
        while True:
            _tick(engine, self.max_iterations)
            closure = self.closure(level)
            while not self.relaxed_reachable(closure.facts):
                if closure.capped and level < self.max_level:
                    level += 1
                elif self.focus is not None:
                    self.widen()
                elif closure.placeholders == 0:
                    return Outcome(Status.UNSOLVABLE, message="the goal is unreachable with the facts streams can produce")
                else:
                    break
                closure = self.closure(level)
            engine.stats.complexity = level
            log.debug("focused: level %d, %d facts, %d placeholders", level, len(closure.facts),
                      closure.placeholders)  # fmt: skip
            engine.stats.focus_values = -1 if self.focus is None else len(self.focus)
            result = engine.search(closure.facts)
            if result.status is SearchStatus.OUT_OF_MEMORY:
                return Outcome(Status.OUT_OF_MEMORY, message="the search ran out of memory")
            if result.status is not SearchStatus.SOLVED:
                held = self.disabled or self.fails_at_init
                if held and closure.capped and raised_with_disabled < 2 and level < self.max_level:
                    log.debug("focused: no optimistic plan; one level up before re-enabling instances")
                    raised_with_disabled += 1
                    level += 1
                elif self.disabled:
                    log.debug("focused: no optimistic plan; re-enabling %d instance(s)", len(self.disabled))
                    self.failed |= self.disabled
                    if self.disabled & self._at_init_failed and self._guard_domain():
                        self.fails_at_init |= self.disabled & self._at_init_failed  # re-enabled but at init
                        self._families |= self._pending
                    self._at_init_failed -= self.disabled
                    self._pending.clear()
                    self.disabled.clear()
                    raised_with_disabled = 0
                elif self.fails_at_init:
                    log.debug("focused: no optimistic plan; re-enabling %d instance(s) in the initial state",
                              len(self.fails_at_init))  # fmt: skip
                    self.failed |= self.fails_at_init
                    self.fails_at_init.clear()
                    self._families.clear()
                    raised_with_disabled = 0
                elif self.focus is not None and self.focus_failures >= 1:
                    self.widen()
                    if self.widen_back:  # the levels raised for the narrower focus
                        level = max(1, level - self.focus_failures)
                    self.focus_failures = 0
                elif not closure.capped and closure.placeholders == 0:
                    return Outcome(Status.UNSOLVABLE, message="no plan, and every stream is exhausted")
                else:
                    self.focus_failures += 1
                    level += 1
                continue
            plan = list(result.plan or ())
            outcome = self.refine(plan, closure)
            if outcome is not None:
                return outcome

    def refine(self, plan: GroundPlan, closure: Closure) -> Outcome | None:
        """Evaluate the streams an optimistic plan needs; return an outcome if the plan is real."""
        engine = self.engine
        opt_check = engine.check_plan(plan, closure.facts, lazy_tests=False, optimistic=True)
        if not opt_check.ok:
            log.warning("focused: search plan fails our own check at step %s", opt_check.failed_step)
            return None
        # with the facts that make the plan's placeholders: one a test alone mentions (counting's
        # achieve ?x, whose optimistic Large ?x has no support) is still made
        made = {o: f for f, node in closure.producer.items() for o in node.outputs}
        wanted = [made[a] for _, args in plan for a in args if a in made]
        order = self.stream_plan((*opt_check.support, *wanted), closure.producer)
        states = self.fluent_states(plan, order)
        order = _fluent_last(order, states)
        mapping: dict[str, str] = {}
        failed = False
        if order:
            log.debug("focused: evaluating %d stream result(s)", len(order))
            failed = not self.evaluate(order, mapping, states)
            if failed:
                log.debug("focused: a stream of the plan failed; %d instance(s) disabled", len(self.disabled))
                return None
        bound = [(name, tuple(mapping.get(a, a) for a in args)) for name, args in plan]
        check = engine.check_plan(bound, engine.real, lazy_tests=True)
        if check.ok and fluent_tests_hold(engine, bound) and (not self.results_in_state or fluent_results_hold(engine, bound)):
            return Outcome(Status.SOLVED, bound, check)
        if check.ok:
            return None
        log.debug("focused: bound plan fails at step %s (%s); culprits %s", check.failed_step,
                  bound[check.failed_step][0] if check.failed_step < len(bound) else "goal",
                  [f.pddl() for f in check.culprits])  # fmt: skip
        culprits = {r for f in check.culprits for a in f.args for r in engine.roots.get(a, frozenset())}
        unseen = self.focus is not None and not culprits <= self.focus
        if unseen:
            # with each culprit, the values it shares init facts with (its pose, its regions)
            added = culprits.union(*(g for g in self._groups if g & culprits)) - self.focus
            log.debug("focused: plan blocked by values outside the focus; adding %d", len(added))
            self.focus |= added
        if check.failed_step is not None and check.failed_step < len(bound):
            args = bound[check.failed_step][1]
            blamed = {a for f in check.culprits for a in f.args}
            state = states_before(engine.task, bound)[check.failed_step] if self.state_disabling else None
            if unseen and self.blame_unseen:  # every value of the step was chosen blind to them
                self.disable_makers(args, state, check.culprits)
            else:
                self.disable_makers(tuple(a for a in args if a in blamed) or args, state, check.culprits)
        return None

    def disable_makers(
        self, args: tuple[str, ...], state: tuple[Fact, ...] | None = None, culprits: tuple[Fact, ...] = ()
    ) -> None:
        """A bound step failed: stop offering further calls of the instances that made its
        values as placeholders, until no optimistic plan is left (then every instance is
        re-enabled). Without this the search proposes the same step again with the next sample
        of each instance: in a boxed-in start, one more walk through the blocker per search.
        With the step's ``state``: a ``:fluents`` instance whose call in the initial state made
        the value, failing in the initial state because of a fact of its fluent predicates (one
        of the ``culprits``: the blocker's ``AtPose``, not Task 4's open door, which the motion
        stream does not see), is disabled there only (:attr:`state_disabling`)."""
        keys = {self.engine.made_by[a] for a in args if a in self.engine.made_by}
        at_init = {k for k in keys if state is not None and self._made_at_init(k, args, state, culprits)}
        if at_init - self._at_init_failed:
            log.debug("focused: %d fluent instance(s) of the failed step failed in the initial state",
                      len(at_init - self._at_init_failed))  # fmt: skip
        for key in at_init:
            self._fail_at_init(key, family=True)
        new = keys - at_init - self.disabled
        if new:
            log.debug("focused: the failed step's values came from %d instance(s); disabling them", len(new))
            self.disabled |= new

    def _fail_at_init(self, key: tuple[str, tuple[str, ...]], *, family: bool = False) -> None:
        """Disable fluent instance ``key`` in the initial state; with ``family`` (its value failed a
        step because of a fluent fact, such as the blocker's pose, not a call that gave nothing)
        and :attr:`state_family`, also its family: the same stream on the same inputs but one,
        in place of which any other value of the (non-fluent) instance that made that input.
        (From calls that gave nothing as well, Task 4 changed 6 of 20 plans, hand seed 0: 16 ->
        22 searches: the motion to one open position of the door gave nothing, the next ones
        did not.)"""
        if self.guard_at_once and self._guard_domain():
            self.fails_at_init.add(key)
        else:
            self.disabled.add(key)  # everywhere until the next re-enabling, then at init only (run)
            self._at_init_failed.add(key)
        if not (family and self.state_family):
            return
        name, inputs = key
        for i, x in enumerate(inputs):
            maker = self.engine.made_by.get(x)
            if maker is not None and not self.engine.task.streams[maker[0]].fluents:
                (self._families if key in self.fails_at_init else self._pending).add((name, i, inputs[:i] + inputs[i + 1 :], maker))

    def _guarded(self, spec: StreamSpec, inputs: tuple[str, ...]) -> bool:
        """Whether the fluent node ``spec`` on ``inputs`` is disabled in the initial state."""
        if (spec.name, inputs) in self.fails_at_init:
            return True
        if not self._families:
            return False
        made_by = self.engine.made_by
        for i, x in enumerate(inputs):
            maker = made_by.get(x) or self._ph_maker.get(x)
            if maker is not None and (spec.name, i, inputs[:i] + inputs[i + 1 :], maker) in self._families:
                return True
        return False

    def _guard_domain(self) -> bool:
        """Give the task's domain the guards of :mod:`afford.planner.guards` (once a solve, when
        the first is needed: rewritten for every solve, the larger domain cost Tasks 2 and 3
        about 3% of their CPU in the Python checks, for nothing in most solves); False where
        the search domain is printed once for the whole solve (skeletons), so cannot change."""
        engine = self.engine
        task = engine.task
        if any(p.startswith(unchanged_predicate("")) for p in task.domain.predicates):
            return True
        if getattr(engine.compiler, "skeletons", None) is not None:
            return False
        guarded = guard_initial_state(task)
        task.domain, task.predicates = guarded.domain, guarded.predicates
        engine.fluents = task.domain.fluents  # the flags are fluents (the plan checks' state)
        return True

    def _initial_fluents(self, spec: StreamSpec) -> tuple[Fact, ...]:
        """The initial state's facts of ``spec``'s fluent predicates, as the engine keys its
        instances by them."""
        out = self._init_fluents.get(spec.name)
        if out is None:
            out = self._init_fluents[spec.name] = _fluent_key(spec, self.engine.task.init)
        return out

    def _at_init(self, spec: StreamSpec, state) -> bool:
        """Whether ``state`` holds ``spec``'s fluent facts as the initial state does (and
        ``spec`` is a fluent stream the search domain can guard, :mod:`afford.planner.guards`)."""
        if not (self.state_disabling and spec.fluents and not spec.is_test):
            return False
        return _fluent_key(spec, state) == self._initial_fluents(spec)

    def _made_at_init(self, key: tuple[str, tuple[str, ...]], args: tuple[str, ...], state, culprits) -> bool:
        """Whether instance ``key`` is a fluent stream's whose call in the initial state made one
        of ``args``, ``state`` (the failed step's) is the initial one for it, and a culprit of
        the failure is one of its fluent facts."""
        spec = self.engine.task.streams[key[0]]
        if not self._at_init(spec, state) or not any(f.predicate in spec.fluents for f in culprits):
            return False
        inst = self.engine.instances.get((*key, self._initial_fluents(spec)))
        return inst is not None and any(set(r) & set(args) for r in inst.results)

    def stream_plan(self, support: tuple[Fact, ...], producer: dict[Fact, OptNode]) -> list[OptNode]:
        order: list[OptNode] = []
        seen: set[int] = set()

        def visit(fact: Fact) -> None:
            node = producer.get(fact)
            if node is None or id(node) in seen:
                return
            seen.add(id(node))
            for dep in node.domain:
                visit(dep)
            order.append(node)

        for fact in support:
            visit(fact)
        return order

    def fluent_states(self, plan: GroundPlan, order: list[OptNode]) -> dict[int, tuple[Fact, ...]]:
        """For each ``:fluents`` node (by id), the state before the first plan step that uses
        one of its outputs (the initial state if none does): every initial fact of its fluent
        predicates, in focus or not (the stream sees the whole state the step would run in),
        changed by the plan's effects."""
        nodes = [n for n in order if n.spec.fluents]
        if not nodes:
            return {}
        before = states_before(self.engine.task, plan)
        out: dict[int, tuple[Fact, ...]] = {}
        for node in nodes:
            step = next((i for i, step in enumerate(plan) if self._uses(step, node)), None)
            facts = before[step if step is not None else 0]
            out[id(node)] = tuple(f for f in facts if f.predicate in node.spec.fluents)
        return out

    def _uses(self, step: tuple[str, tuple[str, ...]], node: OptNode) -> bool:
        """Whether a plan step takes one of ``node``'s outputs, or (a test, which has none)
        names one of its certified facts in its precondition."""
        name, args = step
        if node.outputs:
            return bool(set(args) & set(node.outputs))
        schema = self.engine.task.domain.actions[name]
        binding = schema.bind(args)
        inputs = dict(zip(node.spec.inputs, node.inputs, strict=True))
        certified = {Fact(a.predicate, tuple(inputs.get(x, x) for x in a.args)) for a in node.spec.certified}
        return any(Fact(a.predicate, tuple(binding.get(x, x) for x in a.args)) in certified
                   for a in atoms_of(schema.precondition))  # fmt: skip

    def evaluate(
        self, order: list[OptNode], mapping: dict[str, str], states: dict[int, tuple[Fact, ...]] | None = None
    ) -> bool:
        engine = self.engine
        table = engine.task.table
        states = states or {}
        ok = True
        made: dict[str, int] = {}  # placeholder -> index in order of the node whose call made it
        for i, node in enumerate(order):
            inputs = tuple(mapping.get(x, x) for x in node.inputs)
            if any(table.is_placeholder(x) for x in inputs):
                ok = False
                continue
            at_init = False
            if node.spec.fluents:
                state = tuple(Fact(f.predicate, tuple(mapping.get(a, a) for a in f.args))
                              for f in states.get(id(node), ()))  # fmt: skip
                if any(table.is_placeholder(a) for f in state for a in f.args):
                    ok = False
                    continue
                inst = engine.instance(node.spec, inputs, state)
                at_init = self._at_init(node.spec, state)  # what fails here is disabled here only
            else:
                inst = engine.instance(node.spec, inputs)
            off = self._fail_at_init if at_init else self.disabled.add
            dom = [Fact(f.predicate, tuple(mapping.get(x, x) for x in f.args)) for f in node.domain]
            if not all(f in engine.real for f in dom):
                ok = False
                continue
            if node.spec.is_test:
                if inst.calls == 0:
                    engine.call(inst)
                if not inst.results:
                    self.disabled.add(inst.key)
                    ok = False
                continue
            if node.call_index is not None and node.call_index < len(inst.results):
                outs = inst.results[node.call_index]
            elif inst.exhausted:
                if not inst.results:
                    off(inst.key)
                    ok = False
                    continue
                outs = inst.results[0]
            else:
                new = engine.call(inst)
                if not new:
                    log.debug("focused: stream %s%s gave nothing", node.spec.name,
                              tuple(f"{engine.task.table.value_of(x)!r:.40}" for x in inputs))  # fmt: skip
                    off(inst.key)
                    new = self._resample(i, order, mapping, made) if self.retries else []
                    if not new:
                        ok = False
                        continue
                made.update((x, i) for x in node.outputs)
                outs = new[0]
            mapping.update(zip(node.outputs, outs, strict=True))
        return ok

    def _resample(self, i: int, order: list[OptNode], mapping: dict[str, str], made: dict[str, int]) -> list:
        """``order[i]`` gave nothing on inputs that one upstream stream call of this evaluation
        made (a drop position for a pose just sampled): call that upstream instance again and
        ``order[i]`` on its new outputs, at most :attr:`retries` times; the new outputs, or []."""
        engine = self.engine
        node = order[i]
        if node.spec.fluents:
            return []
        ups = {made[x] for x in node.inputs if x in made}
        if len(ups) == 1:
            j = ups.pop()
            up = order[j]
            if up.spec.fluents or any(set(up.outputs) & set(n.inputs) for n in order[j + 1 : i]):
                return []  # the upstream values already feed another node: they stay
            up_inst = engine.instance(up.spec, tuple(mapping.get(x, x) for x in up.inputs))
            outputs = up.outputs
        elif not ups and self.resample_real:
            found = self._earlier_maker(i, order, mapping)
            if found is None:
                return []
            up_inst, outputs = found
        else:
            return []
        for _ in range(self.retries):
            if up_inst.exhausted:
                return []
            new_up = engine.call(up_inst)
            if not new_up:
                return []
            mapping.update(zip(outputs, new_up[0], strict=True))
            inputs = tuple(mapping.get(x, x) for x in node.inputs)
            dom = [Fact(f.predicate, tuple(mapping.get(x, x) for x in f.args)) for f in node.domain]
            if not all(f in engine.real for f in dom):
                return []
            inst = engine.instance(node.spec, inputs)
            new = engine.call(inst)
            if new:
                log.debug("focused: %s gave values after %s was sampled again", node.spec.name, up_inst.spec.name)
                return new
            self.disabled.add(inst.key)
        return []

    def _earlier_maker(self, i: int, order: list[OptNode], mapping: dict[str, str]):
        """For :meth:`_resample`, when ``order[i]``'s inputs are all real and none was made in
        this evaluation: the instance (not ``:fluents``) of an earlier refinement that made one
        of them, with the names of that call's outputs (mapped to the new ones); None if no
        input was made by a stream, if more than one stream instance made them, or if a node
        evaluated before ``order[i]`` already takes them (the bound plan is checked on the real
        facts afterwards, as always). Task 2: the optimistic plan drops the blocker at a pose an
        earlier refinement sampled and that no drop position suited; each such plan cost one
        search (learned, seed 22 of 20 extra objects: 29 searches on main, 12 with this and
        :attr:`blame_unseen`)."""
        engine = self.engine
        node = order[i]
        inputs = [mapping.get(x, x) for x in node.inputs]
        keys = {engine.made_by[x] for x in inputs if x in engine.made_by}
        if len(keys) != 1:
            return None
        name, up_inputs = keys.pop()
        spec = engine.task.streams[name]
        if spec.fluents:
            return None
        inst = engine.instance(spec, up_inputs)
        call = next((r for r in inst.results if set(r) & set(inputs)), None)
        if call is None or any(set(call) & {mapping.get(x, x) for x in n.inputs} for n in order[:i]):
            return None
        return inst, call

    def closure(self, level: int) -> Closure:
        """Real facts in focus, eager test results, and optimistic results up to ``level``."""
        engine = self.engine
        # the table's placeholder names, read as a set (``isdisjoint``: no placeholder among
        # the arguments, ``table.is_placeholder`` without a call per argument); the closure's
        # loop is written for few Python calls, as it runs once per fact and trigger
        placeholder_names = engine.task.table.placeholders
        complexity = engine.complexity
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
                is_real = placeholder_names.isdisjoint(fact.args)
                if is_real:
                    real_db.add(fact)
                fc = comp.get(fact)
                if fc is None:
                    fc = complexity.get(fact, 0)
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
                dom = tuple([Fact(a.predicate, tuple([binding.get(x, x) for x in a.args])) for a in spec.domain])
                real_inputs = placeholder_names.isdisjoint(inputs)
                call_index = None
                guarded = False
                if real_inputs and spec.fluents:
                    # its result depends on the state it is used in: one placeholder per input
                    # tuple, evaluated in the plan's state when the plan is refined
                    if key in self.disabled:
                        continue
                    guarded = self._guarded(spec, inputs)
                    c = 1 + _max_complexity(dom, comp, complexity)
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
                    c = 1 + _max_complexity(dom, comp, complexity)
                    guarded = bool(spec.fluents) and self._guarded(spec, inputs)
                if c > level:
                    capped = True
                    continue
                outputs = self.placeholders_for(spec, inputs, call_index)
                placeholders += len(outputs)
                node = OptNode(spec, inputs, outputs, dom, call_index)
                binding.update(zip(spec.outputs, outputs, strict=True))
                for atom in spec.certified:
                    args = tuple([binding.get(x, x) for x in atom.args])
                    new = engine.task.add_fact(atom.predicate, args, f"stream {spec.name}")
                    if db.add(new):
                        comp[new] = c
                        producer[new] = node
                        queue.append(new)
                    if guarded:  # not in the initial state
                        db.add(engine.task.add_fact(fails_predicate(atom.predicate), args, "a failure at init"))
                        db.add(engine.task.add_fact(unchanged_predicate(spec.name), (), "the initial state"))
        return Closure(db, producer, capped, placeholders)

    def placeholders_for(self, spec: StreamSpec, inputs: tuple[str, ...], call_index: int | None) -> tuple[str, ...]:
        """The placeholder outputs standing for call ``call_index`` of ``spec`` on ``inputs``
        (made once), each with the roots of the inputs."""
        ph_key = ((spec.name, inputs), call_index)
        outputs = self._ph.get(ph_key)
        if outputs is None:
            engine = self.engine
            outputs = tuple(engine.task.table.placeholder(spec.name) for _ in spec.outputs)
            self._ph[ph_key] = outputs
            self._ph_maker.update((o, (spec.name, inputs)) for o in outputs)
            in_roots = frozenset().union(*(engine.roots.get(n, frozenset()) for n in inputs))
            for o in outputs:
                engine.roots[o] = in_roots
        return outputs

    def _add_real(self, db: FactIndex, spec: StreamSpec, inputs, outputs) -> list[Fact]:
        binding = dict(zip(spec.inputs, inputs, strict=True))
        binding.update(zip(spec.outputs, outputs, strict=True))
        added = []
        for atom in spec.certified:
            fact = Fact(atom.predicate, tuple(binding.get(x, x) for x in atom.args))
            if db.add(fact):
                added.append(fact)
        return added

    def relaxed_reachable(self, facts: FactIndex) -> bool:
        """Delete-relaxed reachability of the goal (negations assumed true), in Python.

        Facts an action adds are visible at once to the actions evaluated after it (the fixpoint
        is the same as layer by layer, in fewer rounds); a round's evaluator may have memoized a
        derived fact as false before its support arrived, so the answer is "unreachable" only
        after a round with a fresh evaluator adds nothing."""
        engine = self.engine
        domain = engine.task.domain
        db = facts  # read only here (the evaluator may index it by argument, as a copy would be)
        fluent = FactIndex()
        goal = normalize(engine.task.goal)
        schemas = [(schema, relaxed_precondition(schema, engine.test_predicates)) for schema in domain.actions.values()]
        while True:
            engine.check_time()
            ev = Evaluator(domain, [db, fluent], engine.task.object_types, relaxed=True,
                           optimistic_args=engine.task.table.is_placeholder,
                           optimistic=engine.test_predicates)  # fmt: skip
            if next(ev.normal_solutions(goal), None) is not None:
                return True
            added = 0
            for schema, pre in schemas:
                for b, _ in ev.normal_solutions(pre):
                    for a in schema.add:
                        f = Fact(a.predicate, tuple(b.get(x, x) for x in a.args))
                        if f not in db and fluent.add(f):
                            added += 1
            if not added:
                return False


_RELAXED = ByIdentity(1024)


def relaxed_precondition(schema, tests: frozenset[str]) -> Formula:
    """``normalize(_typed(schema.parameters, assume_tests(schema.precondition, tests)))``, kept
    per precondition object (:class:`ByIdentity`): relaxed_reachable asked for it once per
    action and round, and normalize's cache hashed the whole new formula each time."""
    return _RELAXED.get((id(schema.precondition), schema.parameters, tests), (schema.precondition,),
                        _relaxed, schema, tests)  # fmt: skip


def _relaxed(schema, tests: frozenset[str]) -> Formula:
    return normalize(_typed(schema.parameters, assume_tests(schema.precondition, tests)))


def _max_complexity(dom, comp: dict[Fact, int], complexity: dict[Fact, int]) -> int:
    """``max((comp.get(f, complexity.get(f, 0)) for f in dom), default=0)`` (a closure's
    optimistic facts first, then the real ones'; complexities are never negative), in one loop
    rather than a generator."""
    best = 0
    for f in dom:
        c = comp.get(f)
        if c is None:
            c = complexity.get(f, 0)
        if c > best:
            best = c
    return best


def atoms_of(formula: Formula) -> list[Atom]:
    """The atoms ``formula`` needs true (not those under a negation)."""
    if isinstance(formula, Atom):
        return [formula]
    if isinstance(formula, Exists | Forall):
        return atoms_of(formula.body)
    if isinstance(formula, And | Or):
        return [a for p in formula.parts for a in atoms_of(p)]
    return []


def states_before(task, plan: GroundPlan) -> list[tuple[Fact, ...]]:
    """The fluent facts before each step of ``plan`` from the initial state, and after its last."""
    domain = task.domain
    fluents = domain.fluents  # a property over every action's effects: once, not once a fact
    state: dict[Fact, None] = {f: None for f in task.init if f.predicate in fluents}
    out: list[tuple[Fact, ...]] = []
    for name, args in plan:
        out.append(tuple(state))
        schema = domain.actions[name]
        deleted, added = schema.effects(schema.bind(args))
        for f in deleted:
            state.pop(f, None)
        for f in added:
            state[f] = None
    out.append(tuple(state))
    return out


def fluent_tests_hold(engine: Engine, plan: GroundPlan) -> bool:
    """Whether every precondition fact that a ``:fluents`` test certifies passes that test in
    the state of each step that needs it (the test called once per state). The real facts hold
    no state: a fluent test that passed in one state is a real fact in all of them, so a plan
    checked on the real facts alone could use it where it fails."""
    domain = engine.task.domain
    tests = {a.predicate: (spec, a) for spec in engine.task.streams.values() if spec.is_test and spec.fluents
             for a in spec.certified}  # fmt: skip
    if not tests:
        return True
    for step, ((name, args), state) in enumerate(zip(plan, states_before(engine.task, plan), strict=False)):
        schema = domain.actions[name]
        binding = schema.bind(args)
        for atom in atoms_of(schema.precondition):
            if atom.predicate not in tests:
                continue
            spec, certified = tests[atom.predicate]
            ground = tuple(binding.get(x, x) for x in atom.args)
            inputs = dict(zip(certified.args, ground, strict=True))
            if any(i not in inputs or inputs[i].startswith("?") for i in spec.inputs):
                continue  # quantified: not tested per state
            inst = engine.instance(spec, tuple(inputs[i] for i in spec.inputs), state)
            if inst.calls == 0:
                engine.call(inst)
            if not inst.results:
                log.debug("step %d (%s): test %s fails in its state", step, name, spec.name)
                return False
    return True


def fluent_results_hold(engine: Engine, plan: GroundPlan) -> bool:
    """Whether every precondition fact of ``plan`` that only a ``:fluents`` stream (with outputs)
    certifies was made by that stream's call in the state of the step that needs it, as
    PDDLStream reads such a stream: its result holds in the state it was computed for. (afford's
    motions are re-checked against the state by ``UnsafeTraj``; a domain without such a check,
    the fluent example's, has only this.)"""
    task = engine.task
    domain = task.domain
    other = {a.predicate for s in task.streams.values() if not s.fluents for a in s.certified}
    streams = {a.predicate: (spec, a) for spec in task.streams.values() if spec.fluents and not spec.is_test
               for a in spec.certified if a.predicate not in other}  # fmt: skip
    if not streams:
        return True
    init = set(task.init)
    for step, ((name, args), state) in enumerate(zip(plan, states_before(task, plan), strict=False)):
        schema = domain.actions[name]
        binding = schema.bind(args)
        pre = schema.precondition
        for atom in pre.parts if isinstance(pre, And) else (pre,):
            if not isinstance(atom, Atom) or atom.predicate not in streams:
                continue
            ground = tuple(binding.get(x, x) for x in atom.args)
            if Fact(atom.predicate, ground) in init:
                continue
            spec, certified = streams[atom.predicate]
            values = dict(zip(certified.args, ground, strict=True))
            if any(v not in values for v in (*spec.inputs, *spec.outputs)):
                continue  # the atom does not name the whole result: not checked
            key = (spec.name, tuple(values[i] for i in spec.inputs), _fluent_key(spec, state))
            inst = engine.instances.get(key)
            if inst is None or tuple(values[o] for o in spec.outputs) not in inst.results:
                log.debug("step %d (%s): %s was not made in its state", step, name, atom.predicate)
                return False
    return True


def assume_tests(formula: Formula, tests: frozenset[str]) -> Formula:
    """``formula`` with every atom of a test predicate replaced by true: the relaxed check
    assumes a test passes on any values, and an assumed atom must not keep its variables from
    being bound by the others (the evaluator joins atoms before the parameters' type atoms, so
    PDDLStream counting's ``achieve ?x``, which only ``(Large ?x)`` mentions, had no binding)."""
    if isinstance(formula, Atom):
        return And(()) if formula.predicate in tests else formula
    if isinstance(formula, Not):
        return Not(assume_tests(formula.body, tests))
    if isinstance(formula, And | Or):
        return type(formula)(tuple(assume_tests(p, tests) for p in formula.parts))
    if isinstance(formula, Exists | Forall):
        return type(formula)(formula.variables, assume_tests(formula.body, tests))
    return formula


def _fluent_last(order: list[OptNode], states: dict[int, tuple[Fact, ...]]) -> list[OptNode]:
    """Evaluation order: nodes that need no state first, then the ``:fluents`` nodes (whose
    state may hold values the others make) and the nodes that depend on them."""
    if not states:
        return order
    late: set[str] = set()
    first, last = [], []
    for node in order:
        if id(node) in states or late & set(node.inputs):
            late.update(node.outputs)
            last.append(node)
        else:
            first.append(node)
    return first + last


def _fluent_key(spec: StreamSpec, facts) -> tuple[Fact, ...]:
    """The facts of ``spec``'s fluent predicates in ``facts``, sorted (Engine.instance's key)."""
    return tuple(sorted({f for f in facts if f.predicate in spec.fluents}, key=lambda f: (f.predicate, f.args)))


def seed_focus(engine: Engine) -> set[str]:
    """Initial focus: goal values, their neighbours in init facts, and values that stand alone
    (in facts with no other value, such as an initial configuration or a region).

    Everything else (typically distractor objects and their poses) is left out of the search
    until a plan is blocked by it (then it is added) or nothing can be planned without it.
    Made once per engine (:func:`_per_engine`) and copied for each caller, which may widen it."""
    return set(_per_engine(engine, "seed_focus", _seed_focus))


def _seed_focus(engine: Engine) -> frozenset[str]:
    """The goal's values, every value that shares an init fact with one, and every value that
    shares none with another (what a value-to-neighbours map would give, without one: the
    facts of 100 extra objects name about 500 values)."""
    goal = engine.task.goal_names
    focus = set(goal)
    alone: set[str] = set()  # values of facts with no other value (those in ``linked`` are not alone)
    linked: set[str] = set()  # the values that share a fact with another value
    for fact in engine.task.init:
        args = fact.args
        if len(args) == 1:
            alone.add(args[0])
        elif len(args) == 2 and args[0] == args[1]:
            alone.add(args[0])
        elif len(args) == 2 or len(set(args)) > 1:
            linked.update(args)
            if not goal.isdisjoint(args):
                focus.update(args)
        else:
            alone.update(args)
    focus |= alone - linked
    roots = engine.roots
    return frozenset({r for v in focus for r in roots.get(v, frozenset((v,)))})


def value_groups(engine: Engine) -> list[frozenset[str]]:
    """Connected groups of init values (linked by sharing a fact), in order of appearance (made
    once per engine, :func:`_per_engine`)."""
    return list(_per_engine(engine, "value_groups", _value_groups))


def _value_groups(engine: Engine) -> tuple[frozenset[str], ...]:
    """The init values but constants, grouped by sharing a fact, the groups in the order of
    their first value's first appearance. Each value maps to its group's list of members (the
    smaller of two groups a fact links is moved into the larger), with no call per fact: a
    union-find's calls were most of this with 100 extra objects."""
    constants = engine.task.table.constants
    group: dict[str, list[str]] = {}  # value -> its group's members (one list per group), in first-appearance order
    for fact in engine.task.init:
        g = None
        for a in fact.args:
            if a in constants:
                continue
            h = group.get(a)
            if h is None:
                if g is None:
                    g = [a]
                else:
                    g.append(a)
                group[a] = g
            elif g is None:
                g = h
            elif h is not g:
                if len(h) > len(g):
                    g, h = h, g
                for v in h:
                    group[v] = g
                g.extend(h)
    groups: dict[int, frozenset[str]] = {}
    for g in group.values():
        if id(g) not in groups:
            groups[id(g)] = frozenset(g)
    return tuple(groups.values())


_PER_ENGINE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _per_engine(engine: Engine, what: str, make):
    """``make(engine)`` for what depends only on the engine's task: its initial facts, goal and
    constants, and the roots of their values (set when the engine is made; streams and
    placeholders only add roots for new values). A focused run and the optimal search after it
    each start a ``Focused`` and ask for the seed focus again: with 100 extra objects each of
    these walks over 400 initial facts."""
    memo = _PER_ENGINE.get(engine)
    if memo is None or memo[0] is not engine.task:
        memo = _PER_ENGINE[engine] = (engine.task, {})
    value = memo[1].get(what)
    if value is None:
        value = memo[1][what] = make(engine)
    return value


def real_within(engine: Engine, focus: set[str] | frozenset[str]) -> FactIndex:
    """The real facts whose values all descend from values in ``focus`` (their roots), in the
    engine's order: what a focused search sees.

    Kept per engine and focus (:class:`_WithinView`) and brought up to date with the facts
    found since (``engine.log``): a focused run asks for the same focus at every level and
    iteration (the afford toy's mid-air problem: 12 times a solve), and walking every real fact
    each time grew with the number of irrelevant objects. Where the real facts are not exactly
    those of the log (nothing in the planner does that), every fact is walked as before."""
    real, facts = engine.real, engine.log
    if len(real) != len(facts):
        roots, none = engine.roots, frozenset()
        return real_where(engine, lambda a: roots.get(a, none) <= focus)
    views = _per_engine(engine, "real_within", lambda _: {})
    key = frozenset(focus)
    view = views.get(key)
    if view is None or view.facts is not facts or not view.current(engine.roots):
        view = views[key] = _WithinView(key, facts)
    view.update(engine.roots)
    rows = view.rows
    return FactIndex.of_rows({p: dict(rows[p]) for p in real.predicates() if p in rows})


class _WithinView:
    """The rows of ``facts[:done]`` whose values all descend from ``focus``, per predicate.

    A value's roots are set once (when it is made), so whether it is in focus is remembered;
    a value with no roots yet counts as in focus, as in :func:`real_within`, and is looked up
    again: if one gets roots later the view is made anew (:meth:`current`)."""

    __slots__ = ("focus", "facts", "done", "rows", "inside", "rootless")

    def __init__(self, focus: frozenset[str], facts: list[Fact]):
        self.focus, self.facts, self.done = focus, facts, 0
        self.rows: dict[str, dict[tuple[str, ...], None]] = {}
        self.inside: dict[str, bool] = {}
        self.rootless: set[str] = set()

    def current(self, roots: dict[str, frozenset[str]]) -> bool:
        return not self.rootless or all(v not in roots for v in self.rootless)

    def update(self, roots: dict[str, frozenset[str]]) -> None:
        facts, inside, rows, focus = self.facts, self.inside, self.rows, self.focus
        for i in range(self.done, len(facts)):
            fact = facts[i]
            args = fact.args
            for a in args:
                ok = inside.get(a)
                if ok is None:
                    r = roots.get(a)
                    if r is None:
                        self.rootless.add(a)
                        continue
                    ok = inside[a] = r <= focus
                if not ok:
                    break
            else:
                kept = rows.get(fact.predicate)
                if kept is None:
                    kept = rows[fact.predicate] = {}
                kept[args] = None
        self.done = len(facts)


def real_where(engine: Engine, keep) -> FactIndex:
    """The real facts all of whose values pass ``keep``, in the engine's order. Each value is
    tested once per call, not once per fact that names it (the real facts of 100 extra objects
    name about 500 values), with loops over the index's rows rather than a Fact and a generator
    per fact."""
    real = engine.real
    inside: dict[str, bool] = {}
    out: dict[str, dict[tuple[str, ...], None]] = {}
    for pred in real.predicates():  # the index's own order (as iterating it)
        kept = None
        for args in real.rows(pred):
            for a in args:
                ok = inside.get(a)
                if ok is None:
                    ok = inside[a] = keep(a)
                if not ok:
                    break
            else:
                if kept is None:
                    kept = out[pred] = {}
                kept[args] = None
    return FactIndex.of_rows(out)


def shorten(engine: Engine, outcome: Outcome, *, in_state: bool = False) -> Outcome:
    """Drop steps the plan does not need (each removal re-checked on the real facts; with
    ``in_state``, also :func:`fluent_results_hold`: a focused plan's fluent results hold in the
    states they were made for, and a removal must keep them so)."""
    if outcome.plan is None or outcome.check is None:
        return outcome
    plan, check = list(outcome.plan), outcome.check
    i = len(plan) - 1
    try:
        while i >= 0:
            candidate = plan[:i] + plan[i + 1 :]
            c = engine.check_plan(candidate, engine.real, lazy_tests=True)
            if c.ok and fluent_tests_hold(engine, candidate) and (not in_state or fluent_results_hold(engine, candidate)):
                plan, check = candidate, c
            i -= 1
    except TimeUp:
        log.debug("no time left to shorten the plan further")
    if len(plan) < len(outcome.plan):
        log.debug("removed %d unneeded step(s) from the plan", len(outcome.plan) - len(plan))
    return Outcome(outcome.status, plan, check, outcome.message)


def results_in_state(name: str) -> bool:
    """Whether algorithm ``name``'s plans must use fluent results in the states they were made
    for (:func:`fluent_results_hold`): ``Focused.results_in_state``, except for incremental,
    which calls fluent streams in the initial state only."""
    return name != "incremental" and Focused.results_in_state


def run_algorithm(
    name: str, engine: Engine, *, max_iterations: int | None, shorten_plan: bool = True
) -> Outcome:
    """Run the algorithm ``name``; its plan shortened by :func:`shorten` if ``shorten_plan`` (a
    caller that follows with an optimal search, :func:`afford.planner.optimize.optimize`, skips
    it: that search finds any shorter plan, and shortening an 8-step plan costs 8 plan checks)."""
    in_state = results_in_state(name)
    finish = (lambda o: shorten(engine, o, in_state=in_state)) if shorten_plan else (lambda o: o)
    try:
        if name == "incremental":
            return finish(incremental(engine, max_iterations=max_iterations))
        from afford.planner.variants import (
            FOCUSED_VARIANTS,  # adaptive, binding (they import Focused)
        )

        focused = FOCUSED_VARIANTS.get(name, Focused)
        algorithm = focused(engine, max_iterations=max_iterations)
        outcome = algorithm.run()
        return finish(replace(outcome, failed=frozenset(algorithm.failed | algorithm.disabled | algorithm.fails_at_init)))
    except TimeUp:
        return Outcome(Status.TIMEOUT, message="max_time reached (the wall-clock safety limit)")
    except BudgetSpent as spent:
        return Outcome(Status.BUDGET_EXHAUSTED, message=f"planning budget spent: {spent.what}")
    except IterationLimit:
        return Outcome(Status.ITERATION_LIMIT, message="max_iterations reached")
