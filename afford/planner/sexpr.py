"""A tiny s-expression reader that remembers line numbers, for PDDL error messages."""

from __future__ import annotations

from afford.planner.errors import PDDLSyntaxError


class Sym(str):
    """An atom of an s-expression, lower-cased, with the line it came from."""

    line: int

    def __new__(cls, text: str, line: int) -> Sym:
        obj = super().__new__(cls, text.lower())
        obj.line = line
        return obj


class SList(list):
    """A parenthesised list with the line of its opening parenthesis."""

    def __init__(self, items: list, line: int):
        super().__init__(items)
        self.line = line


def _tokens(text: str):
    line = 1
    i = 0
    n = len(text)
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
            i += 1
        elif c.isspace():
            i += 1
        elif c == ";":
            while i < n and text[i] != "\n":
                i += 1
        elif c in "()":
            yield c, line
            i += 1
        else:
            j = i
            while j < n and not text[j].isspace() and text[j] not in "();":
                j += 1
            yield text[i:j], line
            i = j


def parse_sexpr(text: str, source: str) -> SList:
    """Parse exactly one top-level s-expression; raise :class:`PDDLSyntaxError` naming the line."""
    stack: list[SList] = []
    result: SList | None = None
    last_line = 1
    for tok, line in _tokens(text):
        last_line = line
        if tok == "(":
            stack.append(SList([], line))
        elif tok == ")":
            if not stack:
                raise PDDLSyntaxError("unexpected ')'", source=source, line=line)
            done = stack.pop()
            if stack:
                stack[-1].append(done)
            elif result is None:
                result = done
            else:
                raise PDDLSyntaxError("text after the end of the definition", source=source, line=line)
        else:
            if not stack:
                raise PDDLSyntaxError(f"unexpected {tok!r} outside parentheses", source=source, line=line)
            stack[-1].append(Sym(tok, line))
    if stack:
        raise PDDLSyntaxError(
            f"missing ')': the '(' opened on line {stack[-1].line} is never closed",
            source=source,
            line=stack[-1].line,
        )
    if result is None:
        raise PDDLSyntaxError("empty file: expected (define ...)", source=source, line=last_line)
    return result
