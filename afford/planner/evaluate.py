"""Evaluating formulas over sets of facts: joins, derived predicates, relaxed mode.

This is the planner's own semantics, used to check plans (never trusting the search), to
extract the facts a plan relies on, and for the delete-relaxed reachability analysis.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from functools import lru_cache
from itertools import repeat

from afford.planner.domain import Domain, Param
from afford.planner.logic import And, Atom, Equals, Exists, Fact, Forall, Formula, Not, Or, is_var

TYPE_PREFIX = "__type:"
Binding = dict[str, str]
Support = tuple[Fact, ...]


class FactIndex:
    """An insertion-ordered set of facts indexed by predicate and by argument position.

    A predicate's position index is built when a join first asks it for a bound argument, and
    kept up to date after: most indexes (a plan check's or a proof's state per step) are only
    asked whether they hold a fact."""

    def __init__(self, facts: Iterable[Fact] = ()):
        # what ``add`` does for each fact (no position index exists yet), in one loop: indexes
        # are made for every closure, plan check, proof state and search view
        by_pred: dict[str, dict[tuple[str, ...], None]] = {}
        self._by_pred = by_pred
        self._by_pos: dict[str, dict[tuple[int, str], list[tuple[str, ...]]]] = {}
        if type(facts) is FactIndex:  # a copy: its rows as they are, without a Fact per row
            for pred, rows in facts._by_pred.items():
                if rows:  # as iterating it (a predicate whose facts were all discarded has none)
                    by_pred[pred] = dict(rows)
            return
        for fact in facts:
            rows = by_pred.get(fact.predicate)
            if rows is None:
                rows = by_pred[fact.predicate] = {}
            rows[fact.args] = None  # a repeated fact keeps its first place, as add leaves it

    @classmethod
    def of_rows(cls, rows: dict[str, dict[tuple[str, ...], None]]) -> FactIndex:
        """The index holding ``rows`` (predicate -> argument tuples -> None, each predicate's
        dict non-empty, in insertion order), which it takes as its own: what ``FactIndex`` of
        those facts would be, without a Fact per row."""
        index = cls()
        index._by_pred = rows
        return index

    def add(self, fact: Fact) -> bool:
        rows = self._by_pred.setdefault(fact.predicate, {})
        if fact.args in rows:
            return False
        rows[fact.args] = None
        index = self._by_pos.get(fact.predicate)
        if index is not None:
            for i, a in enumerate(fact.args):
                index.setdefault((i, a), []).append(fact.args)
        return True

    def discard(self, fact: Fact) -> None:
        """Remove ``fact`` if present (a later ``add`` puts it last, as in a dict)."""
        rows = self._by_pred.get(fact.predicate)
        if rows is None or fact.args not in rows:
            return
        del rows[fact.args]
        index = self._by_pos.get(fact.predicate)
        if index is not None:
            for i, a in enumerate(fact.args):
                index[(i, a)].remove(fact.args)

    def _positions(self, predicate: str) -> dict[tuple[int, str], list[tuple[str, ...]]]:
        index = self._by_pos.get(predicate)
        if index is None:
            index = self._by_pos[predicate] = {}
            for args in self._by_pred.get(predicate, ()):  # in insertion order, as add appends
                for i, a in enumerate(args):
                    index.setdefault((i, a), []).append(args)
        return index

    def __contains__(self, fact: Fact) -> bool:
        return fact.args in self._by_pred.get(fact.predicate, ())

    def has(self, predicate: str, args: tuple[str, ...]) -> bool:
        """``Fact(predicate, args) in self`` without making the fact (the evaluator's ground
        checks, most of which find nothing)."""
        return args in self._by_pred.get(predicate, ())

    def __iter__(self) -> Iterator[Fact]:
        for pred, rows in self._by_pred.items():
            for args in rows:
                yield Fact(pred, args)

    def __len__(self) -> int:
        return sum(len(r) for r in self._by_pred.values())

    def predicates(self) -> list[str]:
        """The predicates with facts, in the order they first appeared."""
        return list(self._by_pred)

    def rows(self, predicate: str) -> Iterable[tuple[str, ...]]:
        return self._by_pred.get(predicate, {}).keys()

    def match(self, predicate: str, pattern: tuple[str | None, ...]) -> Iterable[tuple[str, ...]]:
        bound = [(i, a) for i, a in enumerate(pattern) if a is not None]
        if not bound:
            return list(self._by_pred.get(predicate, {}))
        index = self._positions(predicate)
        best: list[tuple[str, ...]] | None = None
        for key in bound:
            cand = index.get(key, [])
            if best is None or len(cand) < len(best):
                best = cand
        if len(bound) == 1:  # every row of the position's list has that argument there
            return list(best)
        return [r for r in best if all(r[i] == a for i, a in bound)]


class FactView:
    """A read-only view of a FactIndex without the facts of some predicates (no copy): what the
    plan checks read as the static facts, since copying every real fact into a new index for
    each check grew with the number of irrelevant objects."""

    __slots__ = ("_index", "_hidden")

    def __init__(self, index: FactIndex, hidden: frozenset[str]):
        self._index = index
        self._hidden = hidden

    def __contains__(self, fact: Fact) -> bool:
        return fact.predicate not in self._hidden and fact in self._index

    def has(self, predicate: str, args: tuple[str, ...]) -> bool:
        return predicate not in self._hidden and args in self._index._by_pred.get(predicate, ())

    def __iter__(self) -> Iterator[Fact]:
        return (f for f in self._index if f.predicate not in self._hidden)

    def match(self, predicate: str, pattern: tuple[str | None, ...]) -> Iterable[tuple[str, ...]]:
        return [] if predicate in self._hidden else self._index.match(predicate, pattern)


def type_atom(var: str, typ: str) -> Atom:
    return Atom(TYPE_PREFIX + typ, (var,))


def _typed(params: tuple[Param, ...], body: Formula) -> Formula:
    return And((body, *(type_atom(n, t) for n, t in params)))


class ByIdentity:
    """Values computed from objects, kept per object identity: the planner's formulas are frozen
    dataclasses whose hash is not kept, so a cache keyed by the formula hashed its whole tree
    on every lookup. The caller's key holds the objects' ids; the objects are kept with their
    value (so their ids stay their own while the entry lives) and compared on a hit (by
    identity first, as tuples compare; an equal object has the same value). Cleared whole once
    `limit` entries are kept."""

    __slots__ = ("_entries", "_limit")

    def __init__(self, limit: int) -> None:
        self._entries: dict = {}
        self._limit = limit

    def get(self, key, owners: tuple, compute, *args):
        """The value kept for ``key`` and ``owners``, else ``compute(*args)``, kept."""
        hit = self._entries.get(key)
        if hit is not None and hit[0] == owners:
            return hit[1]
        value = compute(*args)
        if len(self._entries) >= self._limit:
            self._entries.clear()
        self._entries[key] = (owners, value)
        return value


_NORMAL = ByIdentity(4096)


def typed_normal(params: tuple[Param, ...], body: Formula) -> Formula:
    """``normalize(_typed(params, body))``, kept per ``body`` object (:class:`ByIdentity`). Why:
    a schema's precondition or an axiom's body is looked up once per plan step, state or derived
    atom, and normalize's cache hashed the whole new conjunction each time."""
    return _NORMAL.get((id(body), params), (body,), _typed_normal, params, body)


def _typed_normal(params: tuple[Param, ...], body: Formula) -> Formula:
    return normalize(_typed(params, body))


@lru_cache(maxsize=4096)
def normalize(formula: Formula) -> Formula:
    """Make variable types explicit, turn forall into not-exists, order conjunctions for joins."""
    if isinstance(formula, Atom | Equals):
        return formula
    if isinstance(formula, Not):
        return Not(normalize(formula.body))
    if isinstance(formula, Or):
        return Or(tuple(normalize(p) for p in formula.parts))
    if isinstance(formula, Exists):
        return Exists(formula.variables, normalize(_typed(formula.variables, formula.body)))
    if isinstance(formula, Forall):
        inner = _typed(formula.variables, Not(formula.body))
        return Not(Exists(formula.variables, normalize(inner)))
    parts: list[Formula] = []
    for p in formula.parts:
        p = normalize(p)
        parts.extend(p.parts if isinstance(p, And) else (p,))

    def rank(p: Formula) -> int:
        if isinstance(p, Atom):
            return 2 if p.predicate.startswith(TYPE_PREFIX) else 0
        return 3 if isinstance(p, Equals) else 4

    return And(tuple(sorted(parts, key=rank)))


@lru_cache(maxsize=4096)
def free_vars(formula: Formula) -> frozenset[str]:
    if isinstance(formula, Atom):
        return frozenset(a for a in formula.args if is_var(a))
    if isinstance(formula, Equals):
        return frozenset(a for a in (formula.left, formula.right) if is_var(a))
    if isinstance(formula, Not):
        return free_vars(formula.body)
    if isinstance(formula, And | Or):
        return frozenset().union(*(free_vars(p) for p in formula.parts))
    return free_vars(formula.body) - {n for n, _ in formula.variables}


class Evaluator:
    """Finds the bindings satisfying a formula over layered fact indexes.

    ``relaxed``: negations count as true and ``optimistic`` predicates hold for any bound
    arguments (delete relaxation, with tests assumed to pass). ``oracle(fact)`` is asked about
    absent ground facts of its ``oracle_predicates`` (lazy test evaluation); it may add facts,
    and may return whether a layer holds ``fact`` after (None: the layers are looked in).
    """

    def __init__(
        self,
        domain: Domain,
        layers: list[FactIndex],
        object_types: dict[str, str],
        *,
        relaxed: bool = False,
        optimistic: frozenset[str] = frozenset(),
        oracle: Callable[[Fact], bool | None] | None = None,
        oracle_predicates: frozenset[str] = frozenset(),
        optimistic_args: Callable[[str], bool] | None = None,
    ):
        self.optimistic_args = optimistic_args
        self.domain = domain
        self.layers = layers
        self.object_types = object_types
        self.relaxed = relaxed
        self.optimistic = optimistic
        self.oracle = oracle
        self.oracle_predicates = oracle_predicates
        self._memo: dict[tuple[str, tuple[str, ...]], Support | None] = {}  # derived atoms
        self._asked: set[tuple[str, tuple[str, ...]]] = set()  # (predicate, args) asked of the oracle

    # -- public -----------------------------------------------------------------------------
    def solutions(self, formula: Formula, binding: Binding | None = None) -> Iterator[tuple[Binding, Support]]:
        return self._solve(normalize(formula), dict(binding or {}))

    def first(self, formula: Formula, binding: Binding | None = None) -> tuple[Binding, Support] | None:
        return next(self.solutions(formula, binding), None)

    def normal_solutions(self, formula: Formula, binding: Binding | None = None) -> Iterator[tuple[Binding, Support]]:
        """:meth:`solutions` of a formula already in normal form (:func:`normalize`,
        :func:`typed_normal`), without looking it up again."""
        return self._solve(formula, dict(binding or {}))

    def holds(self, formula: Formula, binding: Binding | None = None) -> bool:
        return self.first(formula, binding) is not None

    def contains(self, fact: Fact) -> bool:
        return any(fact in layer for layer in self.layers)

    # -- internals --------------------------------------------------------------------------
    def _solve(self, f: Formula, b: Binding) -> Iterator[tuple[Binding, Support]]:
        if isinstance(f, Atom):
            yield from self._atom(f, b)
        elif isinstance(f, And):
            yield from self._and(f.parts, 0, b, ())
        elif isinstance(f, Not):
            if self.relaxed:
                yield b, ()
                return
            if next(self._solve(f.body, dict(b)), None) is None:
                yield b, ()
        elif isinstance(f, Or):
            seen: set = set()
            for part in f.parts:
                for b2, sup in self._solve(part, dict(b)):
                    key = tuple(sorted(b2.items()))
                    if key not in seen:
                        seen.add(key)
                        yield b2, sup
        elif isinstance(f, Equals):
            left, right = b.get(f.left, f.left), b.get(f.right, f.right)
            lv, rv = is_var(left), is_var(right)
            if not lv and not rv:
                if left == right:
                    yield b, ()
            elif lv and not rv:
                yield {**b, left: right}, ()
            elif rv and not lv:
                yield {**b, right: left}, ()
            else:
                for obj in self.object_types:
                    yield {**b, left: obj, right: obj}, ()
        elif isinstance(f, Exists):
            names, free = _exists_parts(f)
            inner = {k: v for k, v in b.items() if k not in names}
            seen2: set = set()
            closed = free <= b.keys()
            for b2, sup in self._solve(f.body, inner):
                out = {k: v for k, v in b2.items() if k not in names}
                for n in names:
                    if n in b:
                        out[n] = b[n]
                key = tuple(sorted(out.items()))
                if key not in seen2:
                    seen2.add(key)
                    yield out, sup
                    if closed:
                        return
        else:  # pragma: no cover - normalize removes Forall
            raise TypeError(f"unexpected formula {f!r}")

    def _and(self, parts, i: int, b: Binding, sup: Support) -> Iterator[tuple[Binding, Support]]:
        # the parts that are checks under the binding (ground atoms, negated ground atoms,
        # types: most of a join's later parts) are checked by _checks, a plain function, so a
        # join over n rows makes one generator, not one per row: the same checks, oracle calls
        # and solutions, in the same order
        kinds = _check_kinds(parts, self.domain.axioms)  # once per join, not once per row
        ran = self._checks(kinds, i, b, sup)
        if ran is None:
            return
        i, sup = ran
        n = len(parts)
        if i == n:
            yield b, sup
            return
        part = parts[i]
        for b2, s2 in self._atom(part, b) if type(part) is Atom else self._solve(part, b):
            ran = self._checks(kinds, i + 1, b2, sup + s2)
            if ran is None:
                continue
            j, s3 = ran
            if j == n:
                yield b2, s3
            else:  # another part to enumerate (_checks stops at it again, having checked nothing)
                yield from self._and(parts, j, b2, s3)

    def _checks(self, kinds, i: int, b: Binding, sup: Support) -> tuple[int, Support] | None:
        """Check a conjunction's parts from ``i`` on (``kinds``: :func:`_check_kinds` of them)
        while they are checks under ``b`` (a ground atom, a negated ground non-derived atom, a
        type atom); None if one fails, else the index of the first part left to enumerate (or
        the number of parts) and the support so far."""
        n = len(kinds)
        get = b.get
        while i < n:
            kind, pred, args = kinds[i]
            if kind is _TYPE:  # ``args``: its one variable or object; ``pred``: the type
                obj = get(args, args)
                if obj.startswith("?"):
                    break
                t = self.object_types.get(obj)  # not self._is_of(obj, pred), inline (once per row)
                if t is None or (pred != "object" and not self.domain.is_subtype(t, pred)):
                    return None
            elif kind is _STOP:
                break
            else:
                ground = tuple(map(get, args, args))  # b.get(a, a) for each argument
                if any(map(str.startswith, ground, _VAR_MARKS)):
                    break
                if kind is _NEGATED:
                    # a negated ground non-derived atom (a plan check's ``(not (CFreeTrajPose
                    # ...))``, once per object): what _solve's Not would find, without generators;
                    # ``self._ground(pred, ground) is not None``, without a Fact for a layer's
                    if not self.relaxed:
                        for layer in self.layers:
                            if layer.has(pred, ground):
                                return None
                        if self._absent(pred, ground) is not None:
                            return None
                else:
                    found = self._ground(pred, ground)
                    if found is None:
                        return None
                    sup = sup + found
            i += 1
        return i, sup

    def _is_of(self, obj: str, typ: str) -> bool:
        """Whether the object `obj` is of type `typ` (a type atom's test, ground)."""
        t = self.object_types.get(obj)
        return t is not None and (typ == "object" or self.domain.is_subtype(t, typ))

    def _ground(self, pred: str, args: tuple[str, ...]) -> Support | None:
        """The support of a ground non-derived atom, or None if it is false (the oracle is asked
        about it first when it may certify it)."""
        for layer in self.layers:
            if layer.has(pred, args):
                return (Fact(pred, args),)
        return self._absent(pred, args)

    def _absent(self, pred: str, args: tuple[str, ...]) -> Support | None:
        """:meth:`_ground` of an atom that no layer holds: ``()`` if it is optimistic, its
        fact if the oracle certifies it (asked once), else None."""
        if pred in self.optimistic and (
            self.relaxed or (self.optimistic_args is not None and any(map(self.optimistic_args, args)))
        ):
            return ()
        if self.oracle is not None and pred in self.oracle_predicates:
            asked, key = self._asked, (pred, args)  # not a Fact: a tuple hashes in C
            if key in asked:
                return None
            asked.add(key)
            fact = Fact(pred, args)
            held = self.oracle(fact)
            if held is not None:  # the oracle says whether a layer holds the fact now
                return (fact,) if held else None
            for layer in self.layers:  # self.contains, without a generator (once per test)
                if layer.has(pred, args):
                    return (fact,)
        return None

    def _atom(self, atom: Atom, b: Binding) -> Iterator[tuple[Binding, Support]]:
        # the hottest function of a solve's plan checks, closures and proofs: plain loops and
        # str.startswith inline instead of generator expressions and is_var calls (same order)
        args = tuple([b.get(a, a) for a in atom.args])
        pred = atom.predicate
        if pred.startswith(TYPE_PREFIX):
            typ = pred[len(TYPE_PREFIX) :]
            (arg,) = args
            if not arg.startswith("?"):
                if self._is_of(arg, typ):
                    yield b, ()
            elif typ == "object":
                for obj in self.object_types:
                    yield {**b, arg: obj}, ()
            else:
                for obj, t in self.object_types.items():
                    if self.domain.is_subtype(t, typ):
                        yield {**b, arg: obj}, ()
            return
        if pred in self.domain.axioms:
            yield from self._derived(atom, args, tuple([None if a.startswith("?") else a for a in args]), b)
            return
        ground = True
        for a in args:
            if a.startswith("?"):
                ground = False
                break
        if ground:
            found = self._ground(pred, args)
            if found is not None:
                yield b, found
            return
        pattern = tuple([None if a.startswith("?") else a for a in args])
        layers = self.layers
        if len(layers) == 1:  # no duplicates to skip
            rows = layers[0].match(pred, pattern)
            # each row agrees with the pattern's objects (``match``): with distinct free
            # variables, _unify's binding without its tests, in its order (worth working out
            # for more than one row: a proof's joins mostly find one)
            free = _free_positions(args, b) if len(rows) > 1 else None
            if free is not None:
                for row in rows:
                    b2 = dict(b)
                    for name, i in free:
                        b2[name] = row[i]
                    yield b2, (Fact(pred, row),)
                return
            for row in rows:
                b2 = _unify(args, row, b)
                if b2 is not None:
                    yield b2, (Fact(pred, row),)
            return
        seen: set = set()
        free = _UNSET  # worked out at the first row (most joins of a plan check find none)
        for layer in layers:
            for row in layer.match(pred, pattern):
                if row in seen:
                    continue
                seen.add(row)
                if free is _UNSET:
                    free = _free_positions(args, b)
                if free is not None:  # as above: _unify's binding, without its tests
                    b2 = dict(b)
                    for name, i in free:
                        b2[name] = row[i]
                    yield b2, (Fact(pred, row),)
                    continue
                b2 = _unify(args, row, b)
                if b2 is not None:
                    yield b2, (Fact(pred, row),)

    def _derived(self, atom: Atom, args, pattern, b: Binding) -> Iterator[tuple[Binding, Support]]:
        if None not in pattern:
            # memo keyed by (predicate, arguments): a tuple's hash is C code, a Fact's the
            # dataclass's Python __hash__ (a plan check asks each step's UnsafeTraj here)
            key = (atom.predicate, args)
            memo = self._memo
            if key in memo:
                sup = memo[key]
            else:
                memo[key] = sup = None
                for ax in self.domain.axioms[atom.predicate]:
                    b0 = {n: v for (n, _), v in zip(ax.parameters, args, strict=True)}
                    sol = next(self._solve(typed_normal(ax.parameters, ax.body), b0), None)
                    if sol is not None:
                        memo[key] = sup = sol[1]
                        break
            if sup is not None:
                yield b, sup
            return
        for ax in self.domain.axioms[atom.predicate]:
            b0 = {n: v for (n, _), v in zip(ax.parameters, args, strict=True) if not is_var(v)}
            for b2, sup in self._solve(typed_normal(ax.parameters, ax.body), b0):
                row = tuple(b2[n] for n, _ in ax.parameters)
                b3 = _unify(args, row, b)
                if b3 is not None:
                    yield b3, sup


_STOP, _TYPE, _NEGATED, _ATOM = "stop", "type", "negated", "atom"
_UNSET: list = []  # a join's free positions, not worked out yet
_VAR_MARKS = repeat("?")  # str.startswith's second argument, for map()
_KINDS = ByIdentity(4096)


def _check_kinds(parts: tuple[Formula, ...], axioms: object) -> tuple[tuple[str, str, object], ...]:
    """What :meth:`Evaluator._checks` needs of each part of a conjunction, decided once per
    ``parts`` object and set of axioms (:class:`ByIdentity`):
    (``_TYPE``, type, variable) for a type atom; (``_ATOM`` or ``_NEGATED``, predicate, arguments)
    for a non-derived atom or its negation; (``_STOP``, "", None) for any other part (a derived
    atom, a negated derived or type atom, an equality, a quantifier, a disjunction). Why: the
    type and axiom tests were made again for each part of each join row (about 2,700 calls of
    ``_checks`` a Task 3 solve)."""
    return _KINDS.get((id(parts), id(axioms)), (parts, axioms), _part_kinds, parts, axioms)


def _part_kinds(parts: tuple[Formula, ...], axioms: object) -> tuple[tuple[str, str, object], ...]:
    kinds = []
    for part in parts:
        negated = type(part) is Not and type(part.body) is Atom
        atom = part.body if negated else part
        if type(atom) is not Atom or atom.predicate in axioms:
            kinds.append((_STOP, "", None))
        elif atom.predicate.startswith(TYPE_PREFIX):  # one argument (type_atom); never an axiom's
            kinds.append((_STOP, "", None) if negated else (_TYPE, atom.predicate[len(TYPE_PREFIX) :], atom.args[0]))
        else:
            kinds.append((_NEGATED if negated else _ATOM, atom.predicate, atom.args))
    return tuple(kinds)


_EXISTS = ByIdentity(4096)


def _exists_parts(f: Exists) -> tuple[tuple[str, ...], frozenset[str]]:
    """The names an ``Exists`` binds and its free variables, kept per formula object (by
    identity: :class:`ByIdentity`). Why: free_vars's lru
    cache hashed the whole formula (a frozen dataclass's hash is not kept) each time a plan
    check or proof evaluated a derived atom (``UnsafeTraj``, once per step and object)."""
    return _EXISTS.get(id(f), (f,), _names_and_free, f)


def _names_and_free(f: Exists) -> tuple[tuple[str, ...], frozenset[str]]:
    return tuple([n for n, _ in f.variables]), free_vars(f)  # names in order: a solution's keys keep it


def _free_positions(args: tuple[str, ...], b: Binding) -> list[tuple[str, int]] | None:
    """The (variable, position) pairs of ``args``' variables in order, if they are distinct and
    none is bound in ``b`` (then :func:`_unify` of a row that ``match`` returned for the pattern
    binds each to the row's value there and fails nothing); None otherwise."""
    free = [(a, i) for i, a in enumerate(args) if a.startswith("?")]
    names = {a for a, _ in free}
    if len(names) != len(free) or any(a in b for a in names):
        return None
    return free


def _unify(args: tuple[str, ...], row: tuple[str, ...], b: Binding) -> Binding | None:
    out = b
    for a, v in zip(args, row, strict=True):
        if a.startswith("?"):
            cur = out.get(a)
            if cur is None:
                if out is b:
                    out = dict(b)
                out[a] = v
            elif cur != v:
                return None
        elif a != v:
            return None
    return out
