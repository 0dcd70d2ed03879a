"""The PDDL domain object model and its parser (validating: names, arities, variables)."""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from afford.planner.errors import PDDLSyntaxError
from afford.planner.logic import TRUE, And, Atom, Equals, Exists, Fact, Forall, Formula, Not, Or
from afford.planner.sexpr import SList, Sym, parse_sexpr

Param = tuple[str, str]  # (variable or object name, type)


@dataclass(frozen=True)
class Predicate:
    name: str
    params: tuple[Param, ...]
    display: str  # the spelling in the domain file

    @property
    def arity(self) -> int:
        return len(self.params)


TOTAL_COST = "total-cost"


@dataclass(frozen=True)
class Cost:
    """An action's ``(increase (total-cost) X)``: a constant, or a function term such as
    ``(Distance ?q1 ?q2)`` whose value comes from ``=`` facts or a ``(:function ...)`` stream."""

    constant: float | None = None
    function: Atom | None = None


@dataclass(frozen=True)
class ActionSchema:
    name: str
    display: str
    parameters: tuple[Param, ...]
    precondition: Formula
    add: tuple[Atom, ...]
    delete: tuple[Atom, ...]
    cost: Cost | None = None  # None: no cost effect (cost 0 where the domain has costs)

    def bind(self, args: tuple[str, ...]) -> dict[str, str]:
        """The parameters bound to a plan step's arguments."""
        return {p: a for (p, _), a in zip(self.parameters, args, strict=True)}

    def effects(self, binding: dict[str, str]) -> tuple[list[Fact], list[Fact]]:
        """(deleted, added) facts of the step with ``binding``; PDDL applies the deletes first,
        so a fact both deleted and added stays."""
        def ground(atoms):
            return [Fact(a.predicate, tuple(binding.get(x, x) for x in a.args)) for a in atoms]

        return ground(self.delete), ground(self.add)


@dataclass(frozen=True)
class Axiom:
    predicate: str
    parameters: tuple[Param, ...]
    body: Formula


@dataclass
class Domain:
    name: str
    source: str
    text: str
    requirements: tuple[str, ...] = ()
    types: dict[str, str | None] = field(default_factory=lambda: {"object": None})
    constants: dict[str, str] = field(default_factory=dict)
    constant_display: dict[str, str] = field(default_factory=dict)
    predicates: dict[str, Predicate] = field(default_factory=dict)
    actions: dict[str, ActionSchema] = field(default_factory=dict)
    axioms: dict[str, list[Axiom]] = field(default_factory=dict)
    functions: dict[str, Predicate] = field(default_factory=dict)  # (:functions ...) but total-cost

    @property
    def has_costs(self) -> bool:
        return any(a.cost is not None for a in self.actions.values())

    @property
    def typed(self) -> bool:
        return len(self.types) > 1

    @property
    def fluents(self) -> frozenset[str]:
        return frozenset(a.predicate for act in self.actions.values() for a in (*act.add, *act.delete))

    def is_subtype(self, sub: str, sup: str) -> bool:
        t: str | None = sub
        while t is not None:
            if t == sup:
                return True
            t = self.types.get(t)
        return sup == "object"

    def check_recursion(self) -> None:
        """Derived predicates may not depend on themselves (the evaluator is top-down)."""
        deps = {
            p: {a.predicate for ax in axs for a, _ in _atoms(ax.body) if a.predicate in self.axioms}
            for p, axs in self.axioms.items()
        }
        state: dict[str, int] = {}

        def visit(p: str) -> None:
            state[p] = 1
            for q in sorted(deps[p]):
                if state.get(q) == 1:
                    raise PDDLSyntaxError(
                        f"derived predicate {q!r} is recursive; recursive axioms are not supported",
                        source=self.source,
                    )
                if q not in state:
                    visit(q)
            state[p] = 2

        for p in sorted(deps):
            if p not in state:
                visit(p)


def _atoms(formula: Formula):
    from afford.planner.logic import atoms_of

    return atoms_of(formula)


class _Ctx:
    def __init__(self, source: str, predicates: dict[str, Predicate], constants: dict[str, str]):
        self.source = source
        self.predicates = predicates
        self.constants = constants

    def error(self, msg: str, node) -> PDDLSyntaxError:
        return PDDLSyntaxError(msg, source=self.source, line=getattr(node, "line", None))


def _sym(node, ctx: _Ctx, what: str) -> Sym:
    if not isinstance(node, Sym):
        raise ctx.error(f"expected {what}, found a list", node)
    return node


def parse_typed_list(items, ctx: _Ctx, *, variables: bool | None = None) -> list[Param]:
    """``a b - t c`` -> [(a, t), (b, t), (c, object)]."""
    out: list[Param] = []
    pending: list[Sym] = []
    i = 0
    items = list(items)
    while i < len(items):
        tok = _sym(items[i], ctx, "a name")
        if tok == "-":
            if i + 1 >= len(items) or not pending:
                raise ctx.error("'-' must sit between names and a type", tok)
            typ = items[i + 1]
            if isinstance(typ, SList):
                raise ctx.error("(either ...) types are not supported", typ)
            out.extend((str(p), str(typ)) for p in pending)
            pending = []
            i += 2
            continue
        if variables is True and not tok.startswith("?"):
            raise ctx.error(f"expected a variable (?x), found {tok!r}", tok)
        if variables is False and tok.startswith("?"):
            raise ctx.error(f"expected a name, found variable {tok!r}", tok)
        pending.append(tok)
        i += 1
    out.extend((str(p), "object") for p in pending)
    return out


def parse_term(tok, scope: dict[str, str], ctx: _Ctx) -> str:
    tok = _sym(tok, ctx, "a term")
    if tok.startswith("?"):
        if tok not in scope:
            raise ctx.error(f"variable {tok} is not a parameter or quantified variable here", tok)
    elif tok not in ctx.constants:
        raise ctx.error(f"unknown constant {tok!r} (declare it in :constants)", tok)
    return str(tok)


def parse_atom(node: SList, scope: dict[str, str], ctx: _Ctx) -> Atom:
    if not node or not isinstance(node[0], Sym):
        raise ctx.error("expected an atom (predicate args...)", node)
    name = node[0]
    pred = ctx.predicates.get(name)
    if pred is None:
        raise ctx.error(f"undeclared predicate {name!r}", node)
    args = tuple(parse_term(t, scope, ctx) for t in node[1:])
    if len(args) != pred.arity:
        raise ctx.error(
            f"predicate {pred.display} takes {pred.arity} argument(s), given {len(args)}", node
        )
    return Atom(str(name), args)


def parse_formula(node, scope: dict[str, str], ctx: _Ctx) -> Formula:
    if not isinstance(node, SList):
        raise ctx.error(f"expected a formula in parentheses, found {node!r}", node)
    if not node:
        return TRUE
    head = node[0]
    if isinstance(head, SList):
        raise ctx.error("expected a predicate or connective", node)
    if head == "and":
        return And(tuple(parse_formula(p, scope, ctx) for p in node[1:]))
    if head == "or":
        return Or(tuple(parse_formula(p, scope, ctx) for p in node[1:]))
    if head == "not":
        if len(node) != 2:
            raise ctx.error("(not ...) takes exactly one formula", node)
        return Not(parse_formula(node[1], scope, ctx))
    if head == "imply":
        if len(node) != 3:
            raise ctx.error("(imply A B) takes two formulas", node)
        return Or((Not(parse_formula(node[1], scope, ctx)), parse_formula(node[2], scope, ctx)))
    if head in ("exists", "forall"):
        if len(node) != 3 or not isinstance(node[1], SList):
            raise ctx.error(f"({head} (?vars) formula) expected", node)
        variables = tuple(parse_typed_list(node[1], ctx, variables=True))
        inner = dict(scope)
        inner.update(variables)
        body = parse_formula(node[2], inner, ctx)
        return Exists(variables, body) if head == "exists" else Forall(variables, body)
    if head == "=":
        if len(node) != 3:
            raise ctx.error("(= a b) takes two terms", node)
        return Equals(parse_term(node[1], scope, ctx), parse_term(node[2], scope, ctx))
    if head in ("when", "increase", "decrease", "either"):
        raise ctx.error(f"{head!r} is not supported in formulas", node)
    return parse_atom(node, scope, ctx)


def _parse_cost(node, scope, ctx) -> Cost:
    """``(increase (total-cost) N)`` or ``(increase (total-cost) (Fn ?x ...))``."""
    if node[0] != "increase":
        raise ctx.error(f"({node[0]} ...) effects are not supported (only (increase (total-cost) ...))", node)
    if len(node) != 3 or not isinstance(node[1], SList) or list(node[1]) != [TOTAL_COST]:
        raise ctx.error("only (increase (total-cost) X) numeric effects are supported", node)
    amount = node[2]
    if isinstance(amount, Sym):
        try:
            value = float(amount)
        except ValueError:
            raise ctx.error(f"cost {amount!r} is not a number or a function term", amount) from None
        if value < 0:
            raise ctx.error(f"negative action cost {amount} (Fast Downward needs costs >= 0)", amount)
        return Cost(constant=value)
    if not amount or not isinstance(amount[0], Sym) or amount[0] in ("+", "-", "*", "/"):
        raise ctx.error("a cost must be a number or one function term (Fn ?x ...); arithmetic is not supported",
                        amount)  # fmt: skip
    args = tuple(parse_term(t, scope, ctx) for t in amount[1:])
    return Cost(function=Atom(str(amount[0]), args))


def _parse_effect(node, scope, ctx, add: list, delete: list, costs: list | None = None) -> None:
    if not isinstance(node, SList):
        raise ctx.error("expected an effect in parentheses", node)
    if not node:
        return
    head = node[0]
    if head == "and":
        for part in node[1:]:
            _parse_effect(part, scope, ctx, add, delete, costs)
    elif head == "not":
        delete.append(parse_atom(node[1], scope, ctx))
    elif head in ("increase", "decrease", "assign", "scale-up", "scale-down"):
        if costs is None:
            raise ctx.error(f"({head} ...) is only allowed in an action's effect", node)
        costs.append(_parse_cost(node, scope, ctx))
    elif head in ("forall", "when"):
        raise ctx.error(f"{head!r} effects are not supported", node)
    else:
        add.append(parse_atom(node, scope, ctx))


def _keyword_fields(node: SList, start: int, ctx: _Ctx, allowed: set[str]) -> dict[str, object]:
    fields: dict[str, object] = {}
    i = start
    while i < len(node):
        key = node[i]
        if not isinstance(key, Sym) or not key.startswith(":"):
            raise ctx.error(f"expected a keyword such as {sorted(allowed)[0]}, found {key!r}", key)
        if key not in allowed:
            raise ctx.error(f"unknown keyword {key} (expected one of {', '.join(sorted(allowed))})", key)
        if i + 1 >= len(node):
            raise ctx.error(f"{key} has no value", key)
        fields[str(key)] = node[i + 1]
        i += 2
    return fields


def parse_domain(text: str, source: str = "<domain>") -> Domain:
    """Parse and check a PDDL domain; raise :class:`PDDLSyntaxError` with file and line."""
    tree = parse_sexpr(text, source)
    ctx = _Ctx(source, {}, {})
    if len(tree) < 2 or tree[0] != "define" or not isinstance(tree[1], SList) or tree[1][:1] != ["domain"]:
        raise ctx.error("expected (define (domain NAME) ...)", tree)
    domain = Domain(name=str(tree[1][1]) if len(tree[1]) > 1 else "domain", source=source, text=text)
    sections = [s for s in tree[2:]]
    for sec in sections:
        if not isinstance(sec, SList) or not sec or not isinstance(sec[0], Sym):
            raise ctx.error("expected a section such as (:predicates ...)", sec)
    by_key: dict[str, list[SList]] = {}
    known = {":requirements", ":types", ":constants", ":predicates", ":functions", ":action", ":derived"}
    for sec in sections:
        if sec[0] not in known:
            raise ctx.error(f"unknown section {sec[0]} (expected one of {', '.join(sorted(known))})", sec)
        by_key.setdefault(str(sec[0]), []).append(sec)
    for sec in by_key.get(":requirements", []):
        domain.requirements += tuple(str(r) for r in sec[1:])
    for sec in by_key.get(":types", []):
        for name, parent in parse_typed_list(sec[1:], ctx, variables=False):
            domain.types[name] = parent
            domain.types.setdefault(parent, "object" if parent != "object" else None)
    for sec in by_key.get(":constants", []):
        for item in sec[1:]:
            if isinstance(item, Sym) and item not in ("-",):
                domain.constant_display.setdefault(str(item), str(item))
        for name, typ in parse_typed_list(sec[1:], ctx, variables=False):
            if typ not in domain.types:
                raise ctx.error(f"constant {name} has undeclared type {typ!r}", sec)
            domain.constants[name] = typ
    ctx.constants = domain.constants
    original = {}  # predicate display names from the raw text
    for sec in by_key.get(":predicates", []):
        for decl in sec[1:]:
            if not isinstance(decl, SList) or not decl or not isinstance(decl[0], Sym):
                raise ctx.error("expected (Predicate ?x ...)", decl)
            params = tuple(parse_typed_list(decl[1:], ctx, variables=True))
            for _, typ in params:
                if typ not in domain.types:
                    raise ctx.error(f"predicate {decl[0]} uses undeclared type {typ!r}", decl)
            display = _display(text, decl[0])
            original[str(decl[0])] = display
            domain.predicates[str(decl[0])] = Predicate(str(decl[0]), params, display)
    ctx.predicates = domain.predicates
    for sec in by_key.get(":functions", []):
        items = list(sec[1:])
        i = 0
        while i < len(items):
            decl = items[i]
            if isinstance(decl, Sym) and decl == "-":  # "- number" after a declaration
                if i + 1 >= len(items) or items[i + 1] != "number":
                    raise ctx.error("only numeric functions (- number) are supported", sec)
                i += 2
                continue
            if not isinstance(decl, SList) or not decl or not isinstance(decl[0], Sym):
                raise ctx.error("expected (Function ?x ...) in :functions", decl)
            if str(decl[0]) != TOTAL_COST:
                params = tuple(parse_typed_list(decl[1:], ctx, variables=True))
                domain.functions[str(decl[0])] = Predicate(str(decl[0]), params, _display(text, decl[0]))
            i += 1
    for sec in by_key.get(":derived", []):
        if len(sec) != 3 or not isinstance(sec[1], SList) or not sec[1]:
            raise ctx.error("expected (:derived (Predicate ?x ...) formula)", sec)
        name = str(sec[1][0])
        if name not in domain.predicates:
            raise ctx.error(f"derived predicate {name!r} is not declared in :predicates", sec)
        params = tuple(parse_typed_list(sec[1][1:], ctx, variables=True))
        if len(params) != domain.predicates[name].arity:
            raise ctx.error(f"derived predicate {name} has the wrong number of parameters", sec)
        body = parse_formula(sec[2], dict(params), ctx)
        domain.axioms.setdefault(name, []).append(Axiom(name, params, body))
    for sec in by_key.get(":action", []):
        if len(sec) < 2 or not isinstance(sec[1], Sym):
            raise ctx.error("expected (:action NAME :parameters (...) ...)", sec)
        fields = _keyword_fields(sec, 2, ctx, {":parameters", ":precondition", ":effect"})
        params = tuple(parse_typed_list(fields.get(":parameters", SList([], sec.line)), ctx, variables=True))
        for _, typ in params:
            if typ not in domain.types:
                raise ctx.error(f"action {sec[1]} uses undeclared type {typ!r}", sec)
        scope = dict(params)
        pre = parse_formula(fields[":precondition"], scope, ctx) if ":precondition" in fields else TRUE
        add: list[Atom] = []
        delete: list[Atom] = []
        costs: list[Cost] = []
        if ":effect" in fields:
            _parse_effect(fields[":effect"], scope, ctx, add, delete, costs)
        if len(costs) > 1:
            raise ctx.error(f"action {sec[1]} increases total-cost more than once (not supported)", sec)
        for atom in (*add, *delete):
            if atom.predicate in domain.axioms:
                raise ctx.error(f"action {sec[1]} changes derived predicate {atom.predicate}", sec)
        name = str(sec[1])
        if name in domain.actions:
            raise ctx.error(f"action {name} is defined twice", sec)
        domain.actions[name] = ActionSchema(name, _display(text, sec[1]), params, pre, tuple(add), tuple(delete),
                                            costs[0] if costs else None)  # fmt: skip
    domain.check_recursion()
    return domain


def _display(text: str, sym: Sym) -> str:
    """Recover the original spelling of a symbol on its line (names are case-insensitive)."""
    lines = text.splitlines()
    if 0 < sym.line <= len(lines):
        line = lines[sym.line - 1]
        match = re.search(rf"(?<![\w?-]){re.escape(str(sym))}(?![\w-])", line, flags=re.I)
        if match:
            return match.group(0)
    return str(sym)
