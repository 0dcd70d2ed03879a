"""Streams: the stream.pddl language, the Python adapters, and stream instances."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace
from enum import Enum
from typing import Any

from afford.planner.domain import Domain, Predicate, _Ctx, parse_atom, parse_typed_list
from afford.planner.errors import StreamDefinitionError, StreamOutputError
from afford.planner.logic import Atom
from afford.planner.sexpr import SList, Sym, parse_sexpr


class StreamKind(Enum):
    GENERATOR = "gen_fn"
    FUNCTION = "fn"
    LIST_FUNCTION = "list_fn"
    TEST = "test"
    SAMPLER = "sampler"


@dataclass(frozen=True)
class StreamFn:
    """A Python function bound to a stream by one of the ``from_*`` adapters."""

    kind: StreamKind
    fn: Callable[..., Any]

    def calls(self, inputs: tuple, fluents: list[tuple] | None = None) -> Iterator[list]:
        """Yield one batch (a list of raw output tuples) per call; stop when exhausted.

        ``fluents`` (for a stream declared with ``:fluents``) is passed as the keyword
        ``fluents``: the state's facts of those predicates, as PDDLStream passes them (its
        examples compare ``fact[0] == 'ontable'``)."""
        if fluents is not None:
            fn = self.fn

            def call(*args):
                return fn(*args, fluents=fluents)
        else:
            call = self.fn
        if self.kind is StreamKind.GENERATOR:
            for item in call(*inputs):
                if item is None:
                    yield []
                elif isinstance(item, list):
                    yield item
                else:
                    yield [item]
        elif self.kind is StreamKind.FUNCTION:
            out = call(*inputs)
            yield [] if out is None else [out]
        elif self.kind is StreamKind.LIST_FUNCTION:
            out = call(*inputs)
            yield [] if out is None else list(out)
        elif self.kind is StreamKind.TEST:
            yield [()] if call(*inputs) else []
        else:
            while True:
                out = call(*inputs)
                yield [] if out is None else [out]


def from_gen_fn(gen_fn: Callable[..., Any]) -> StreamFn:
    """A generator function: each ``next`` yields an output tuple, a list of them, or None."""
    return StreamFn(StreamKind.GENERATOR, gen_fn)


def from_fn(fn: Callable[..., Any]) -> StreamFn:
    """A function called once: returns an output tuple or None."""
    return StreamFn(StreamKind.FUNCTION, fn)


def from_list_fn(list_fn: Callable[..., Any]) -> StreamFn:
    """A function called once: returns a list of output tuples."""
    return StreamFn(StreamKind.LIST_FUNCTION, list_fn)


def from_test(test: Callable[..., Any]) -> StreamFn:
    """A boolean test, for a stream with no outputs."""
    return StreamFn(StreamKind.TEST, test)


def from_sampler(sampler: Callable[..., Any]) -> StreamFn:
    """A sampler called again on every request: returns an output tuple or None."""
    return StreamFn(StreamKind.SAMPLER, sampler)


@dataclass(frozen=True)
class StreamSpec:
    """One ``(:stream ...)`` declaration."""

    name: str
    inputs: tuple[str, ...]
    domain: tuple[Atom, ...]
    outputs: tuple[str, ...]
    certified: tuple[Atom, ...]
    input_types: tuple[str, ...] = ()
    output_types: tuple[str, ...] = ()
    fluents: tuple[str, ...] = ()  # predicates whose facts in the current state the stream sees
    rule: bool = False  # a (:rule ...): its certified facts hold wherever its domain does

    @property
    def is_test(self) -> bool:
        return not self.outputs


@dataclass(eq=False)
class StreamInstance:
    """A stream applied to concrete (PDDL-named) inputs, with its call history."""

    spec: StreamSpec
    inputs: tuple[str, ...]
    values: tuple
    fn: StreamFn
    base_complexity: int
    fluent_values: tuple[tuple, ...] | None = None  # the state's fluent facts, for :fluents streams
    calls: int = 0
    exhausted: bool = False
    results: list[tuple[str, ...]] = field(default_factory=list)
    _iterator: Iterator[list] | None = None

    @property
    def key(self) -> tuple[str, tuple[str, ...]]:
        return (self.spec.name, self.inputs)

    @property
    def next_complexity(self) -> int:
        return self.base_complexity + 1 + self.calls

    def call(self) -> list[tuple]:
        """Call the Python function once; return the raw output tuples (validated in shape)."""
        if self.exhausted:
            return []
        if self._iterator is None and self.fn.kind is StreamKind.TEST and self.fluent_values is None and not self.spec.outputs:
            # what ``StreamFn.calls`` yields for a test, without a generator per call (a plan
            # check calls one test per object for each move it checks); an exhausted iterator
            # stands in for the generator, should the test raise
            self._iterator = iter(())
            self.calls += 1
            holds = self.fn.fn(*self.values)
            self.exhausted = True
            return [()] if holds else []
        if self._iterator is None:
            # as PDDLStream passes them: the predicate's name in lower case, then the values
            fluents = None if self.fluent_values is None else [(str(f[0]).lower(), *f[1:]) for f in self.fluent_values]
            self._iterator = self.fn.calls(self.values, fluents)
        self.calls += 1
        try:
            batch = next(self._iterator)
        except StopIteration:
            self.exhausted = True
            return []
        if self.fn.kind in (StreamKind.FUNCTION, StreamKind.LIST_FUNCTION, StreamKind.TEST):
            self.exhausted = True
        outputs = []
        for out in batch:
            if not isinstance(out, tuple | list) or len(out) != len(self.spec.outputs):
                got = f"{len(out)} value(s)" if isinstance(out, tuple | list) else f"a {type(out).__name__}"
                raise StreamOutputError(
                    f"stream {self.spec.name!r} must produce tuples of {len(self.spec.outputs)} "
                    f"output(s) {self.spec.outputs}, but produced {got}: {out!r:.200}"
                )
            outputs.append(tuple(out))
        return outputs


@dataclass(frozen=True)
class FunctionSpec:
    """One ``(:function (Fn ?x ...) domain)`` declaration: a cost function evaluated in Python
    (bound in ``stream_map`` under ``Fn``) on the values that satisfy ``domain``."""

    name: str
    params: tuple[str, ...]
    domain: tuple[Atom, ...]


def parse_functions(text: str, source: str, domain: Domain) -> dict[str, FunctionSpec]:
    """The ``(:function ...)`` declarations of stream.pddl (the streams are :func:`parse_streams`)."""
    tree = parse_sexpr(text, source)
    predicates = dict(domain.predicates)
    ctx = _Ctx(source, predicates, domain.constants)
    out: dict[str, FunctionSpec] = {}
    for decl in tree[2:]:
        if not isinstance(decl, SList) or not decl or decl[0] != ":function":
            continue
        line = getattr(decl, "line", None)
        if len(decl) != 3 or not isinstance(decl[1], SList) or not decl[1] or not isinstance(decl[1][0], Sym):
            raise StreamDefinitionError("expected (:function (Fn ?x ...) domain)", source=source, line=line)
        name = str(decl[1][0])
        params = parse_typed_list(decl[1][1:], ctx, variables=True)
        scope = dict(params)

        def err(msg: str, node, line=line) -> StreamDefinitionError:
            return StreamDefinitionError(msg, source=source, line=line)

        conjuncts = _conjuncts(decl[2], err)
        for atom in conjuncts:
            if isinstance(atom, SList) and atom and str(atom[0]) not in predicates:
                arity = len(atom) - 1
                params_of = tuple((f"?x{i}", "object") for i in range(arity))
                predicates[str(atom[0])] = Predicate(str(atom[0]), params_of, str(atom[0]))
        dom = tuple(parse_atom(a, scope, ctx) for a in conjuncts)
        names = tuple(n for n, _ in params)
        uncovered = [v for v in names if v not in {a for atom in dom for a in atom.args}]
        if uncovered:
            raise StreamDefinitionError(
                f"function {name!r}: parameter(s) {' '.join(uncovered)} do not appear in its domain",
                source=source, line=line,
            )  # fmt: skip
        if name in out:
            raise StreamDefinitionError(f"function {name!r} is defined twice", source=source, line=line)
        out[name] = FunctionSpec(name, names, dom)
    return out


def parse_streams(text: str, source: str, domain: Domain) -> dict[str, StreamSpec]:
    """Parse stream.pddl in PDDLStream syntax, checking it against the domain (its
    ``(:function ...)`` declarations are read by :func:`parse_functions`)."""
    tree = parse_sexpr(text, source)
    ctx = _Ctx(source, dict(domain.predicates), domain.constants)

    def err(msg: str, node) -> StreamDefinitionError:
        return StreamDefinitionError(msg, source=source, line=getattr(node, "line", None))

    if len(tree) < 2 or tree[0] != "define" or not isinstance(tree[1], SList) or tree[1][:1] != ["stream"]:
        raise err("expected (define (stream NAME) (:stream ...) ...)", tree)
    decls = []
    rules = 0
    for d in tree[2:]:
        if isinstance(d, SList) and d and d[0] == ":function":
            continue
        if isinstance(d, SList) and d and d[0] == ":rule":
            # PDDLStream's rule: (:rule :inputs :domain :certified), a test that always holds
            rules += 1
            d = SList([Sym(":stream", d.line), Sym(f"rule-{rules}", d.line), *d[1:]], d.line)
            d.rule = True
        decls.append(d)
    # First pass: predicates certified by streams, or named in their :domain (facts the init
    # gives), but not in the domain are declared implicitly, as PDDLStream does.
    for decl in decls:
        if not isinstance(decl, SList) or not decl or decl[0] != ":stream":
            head = decl[0] if isinstance(decl, SList) and decl else decl
            raise err(f"expected (:stream ...), (:rule ...) or (:function ...), found {head!r} "
                      "(only those are supported)", decl)  # fmt: skip
        fields = _fields(decl, err)
        for key in (":domain", ":certified"):
            node = fields.get(key)
            for atom in _conjuncts(node, err) if node is not None else []:
                if isinstance(atom, SList) and atom and isinstance(atom[0], Sym):
                    name = str(atom[0])
                    if name not in ctx.predicates:
                        params = tuple((f"?x{i}", "object") for i in range(len(atom) - 1))
                        ctx.predicates[name] = Predicate(name, params, name)
    specs: dict[str, StreamSpec] = {}
    derived = set(domain.axioms)
    fluents = domain.fluents
    for decl in decls:
        if len(decl) < 2 or not isinstance(decl[1], Sym):
            raise err("expected (:stream NAME :inputs ... )", decl)
        name = str(decl[1])
        if name in specs:
            raise err(f"stream {name!r} is defined twice", decl)
        fields = _fields(decl, err)
        inputs = parse_typed_list(fields.get(":inputs", SList([], decl.line)), ctx, variables=True)
        outputs = parse_typed_list(fields.get(":outputs", SList([], decl.line)), ctx, variables=True)
        scope = dict(inputs)
        dom_atoms = tuple(parse_atom(a, scope, ctx) for a in _conjuncts(fields.get(":domain"), err))
        scope.update(outputs)
        cert_atoms = tuple(parse_atom(a, scope, ctx) for a in _conjuncts(fields.get(":certified"), err))
        in_names = tuple(n for n, _ in inputs)
        out_names = tuple(n for n, _ in outputs)
        if set(in_names) & set(out_names):
            raise err(f"stream {name!r}: a variable is both an input and an output", decl)
        mentioned = {a for atom in cert_atoms for a in atom.args}
        missing = [o for o in out_names if o not in mentioned]
        if missing:
            raise err(
                f"stream {name!r}: output(s) {' '.join(missing)} are not mentioned in :certified "
                "(every output needs a certified fact)",
                decl,
            )
        in_domain = {a for atom in dom_atoms for a in atom.args}
        uncovered = [i for i in in_names if i not in in_domain]
        if uncovered:
            raise err(
                f"stream {name!r}: input(s) {' '.join(uncovered)} do not appear in :domain, "
                "so the stream can never be instantiated",
                decl,
            )
        fluent_preds: list[str] = []
        if ":fluents" in fields:
            node = fields[":fluents"]
            if not isinstance(node, SList):
                raise err(f"stream {name!r}: :fluents takes a list of predicate names", decl)
            for item in node:
                pred = str(item) if isinstance(item, Sym) else None
                if pred is None or pred not in domain.predicates:
                    raise err(f"stream {name!r}: :fluents names {item!r}, not a predicate of the domain", decl)
                if pred not in fluents:
                    shown = domain.predicates[pred].display
                    raise err(f"stream {name!r}: :fluents names {shown}, which no action changes", decl)
                fluent_preds.append(pred)
        for atom in cert_atoms:
            if atom.predicate in derived:
                raise err(f"stream {name!r} certifies derived predicate {atom.predicate}", decl)
            if atom.predicate in fluents:
                raise err(
                    f"stream {name!r} certifies {atom.predicate}, which actions change (a fluent)", decl
                )
        specs[name] = StreamSpec(
            name,
            in_names,
            dom_atoms,
            out_names,
            cert_atoms,
            tuple(t for _, t in inputs),
            tuple(t for _, t in outputs),
            tuple(fluent_preds),
            bool(getattr(decl, "rule", False)),
        )
    return specs


def fold_rules(specs: dict[str, StreamSpec]) -> tuple[dict[str, StreamSpec], tuple[StreamSpec, ...]]:
    """PDDLStream's ``(:rule :inputs :domain :certified)``: wherever its domain fact holds, its
    certified facts hold too. afford folds each rule into every stream that certifies a fact
    matching its domain (that stream then certifies the rule's facts as well) and returns the
    rules, for :func:`rule_consequences` to apply to the init facts. A rule's domain must be one
    fact (a :class:`StreamDefinitionError` names a rule with more)."""
    rules = tuple(s for s in specs.values() if s.rule)
    for rule in rules:
        if len(rule.domain) != 1:
            raise StreamDefinitionError(f"(:rule ...) number {rule.name.split('-')[-1]}: a rule's :domain must be "
                                        "one fact in afford.planner (rules over several facts are not supported)")  # fmt: skip
    folded: dict[str, StreamSpec] = {}
    for name, spec in specs.items():
        if spec.rule:
            continue
        certified = list(spec.certified)
        for atom in certified:  # grows while it is read: rules chain
            for fact in rule_consequences(rules, atom.predicate, atom.args):
                new = Atom(fact[0], fact[1])
                if new not in certified:
                    certified.append(new)
        folded[name] = replace(spec, certified=tuple(certified))
    return folded, rules


def rule_consequences(rules: tuple[StreamSpec, ...], predicate: str, args: tuple[str, ...]) -> list[tuple]:
    """``(predicate, args)`` for each fact the rules certify from the fact ``predicate(args)``
    (args are names, or a stream's ``?variables``)."""
    out = []
    for rule in rules:
        (domain,) = rule.domain
        if domain.predicate != predicate or len(domain.args) != len(args):
            continue
        binding: dict[str, str] = {}
        if all(binding.setdefault(v, a) == a if v.startswith("?") else v == a
               for v, a in zip(domain.args, args, strict=True)):  # fmt: skip
            out.extend((c.predicate, tuple(binding.get(x, x) for x in c.args)) for c in rule.certified)
    return out


def _fields(decl: SList, err) -> dict:
    fields: dict = {}
    allowed = {":inputs", ":domain", ":outputs", ":certified", ":fluents"}
    i = 2
    while i < len(decl):
        key = decl[i]
        if not isinstance(key, Sym) or key not in allowed:
            raise err(f"stream {decl[1]}: unknown field {key!r} (expected {', '.join(sorted(allowed))})", key)
        if i + 1 >= len(decl):
            raise err(f"stream {decl[1]}: {key} has no value", key)
        fields[str(key)] = decl[i + 1]
        i += 2
    return fields


def _conjuncts(node, err) -> list:
    if node is None:
        return []
    if not isinstance(node, SList):
        raise err(f"expected a conjunction of facts, found {node!r}", node)
    if not node:
        return []
    if node[0] == "and":
        out = []
        for part in node[1:]:
            out.extend(_conjuncts(part, err))
        return out
    if node[0] in ("or", "not", "exists", "forall"):
        raise err(f"stream facts must be a conjunction of atoms, found ({node[0]} ...)", node)
    return [node]


__all__ = [
    "FunctionSpec",
    "StreamFn",
    "StreamInstance",
    "StreamKind",
    "StreamSpec",
    "from_fn",
    "from_gen_fn",
    "from_list_fn",
    "from_sampler",
    "from_test",
    "fold_rules",
    "parse_functions",
    "parse_streams",
    "rule_consequences",
]
