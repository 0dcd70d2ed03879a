"""Facts and first-order formulas (the object model shared by parser, evaluator and printer).

Terms are strings: a variable starts with ``?``; anything else is a PDDL object name.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Fact:
    """A ground atom over PDDL object names (lower case)."""

    predicate: str
    args: tuple[str, ...]

    def pddl(self) -> str:
        return f"({' '.join((self.predicate, *self.args))})" if self.args else f"({self.predicate})"


@dataclass(frozen=True, slots=True)
class Atom:
    predicate: str
    args: tuple[str, ...]


@dataclass(frozen=True, slots=True)
class Equals:
    left: str
    right: str


@dataclass(frozen=True, slots=True)
class Not:
    body: Formula


@dataclass(frozen=True, slots=True)
class And:
    parts: tuple[Formula, ...]


@dataclass(frozen=True, slots=True)
class Or:
    parts: tuple[Formula, ...]


@dataclass(frozen=True, slots=True)
class Exists:
    variables: tuple[tuple[str, str], ...]  # (name, type)
    body: Formula


@dataclass(frozen=True, slots=True)
class Forall:
    variables: tuple[tuple[str, str], ...]
    body: Formula


Formula = Atom | Equals | Not | And | Or | Exists | Forall
TRUE = And(())


def is_var(term: str) -> bool:
    return term.startswith("?")


def atoms_of(formula: Formula, *, positive: bool = True):
    """Yield (atom, is_positive) for every atom in ``formula``."""
    if isinstance(formula, Atom):
        yield formula, positive
    elif isinstance(formula, Not):
        yield from atoms_of(formula.body, positive=not positive)
    elif isinstance(formula, And | Or):
        for part in formula.parts:
            yield from atoms_of(part, positive=positive)
    elif isinstance(formula, Exists | Forall):
        yield from atoms_of(formula.body, positive=positive)


def substitute(formula: Formula, mapping: dict[str, str]) -> Formula:
    """Replace free terms by ``mapping`` (quantified variables shadow it)."""
    if isinstance(formula, Atom):
        return Atom(formula.predicate, tuple(mapping.get(a, a) for a in formula.args))
    if isinstance(formula, Equals):
        return Equals(mapping.get(formula.left, formula.left), mapping.get(formula.right, formula.right))
    if isinstance(formula, Not):
        return Not(substitute(formula.body, mapping))
    if isinstance(formula, And):
        return And(tuple(substitute(p, mapping) for p in formula.parts))
    if isinstance(formula, Or):
        return Or(tuple(substitute(p, mapping) for p in formula.parts))
    inner = {k: v for k, v in mapping.items() if k not in {n for n, _ in formula.variables}}
    return type(formula)(formula.variables, substitute(formula.body, inner))


def to_pddl(formula: Formula) -> str:
    """Print a formula in PDDL syntax."""
    if isinstance(formula, Atom):
        return f"({' '.join((formula.predicate, *formula.args))})"
    if isinstance(formula, Equals):
        return f"(= {formula.left} {formula.right})"
    if isinstance(formula, Not):
        return f"(not {to_pddl(formula.body)})"
    if isinstance(formula, And | Or):
        word = "and" if isinstance(formula, And) else "or"
        return f"({word} {' '.join(to_pddl(p) for p in formula.parts)})"
    word = "exists" if isinstance(formula, Exists) else "forall"
    params = " ".join(n if t == "object" else f"{n} - {t}" for n, t in formula.variables)
    return f"({word} ({params}) {to_pddl(formula.body)})"
