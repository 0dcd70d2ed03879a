"""One exception family for everything a caller of the planner can act on."""

from __future__ import annotations


class PlannerError(Exception):
    """Base class of every error raised by :mod:`afford.planner`."""


class PDDLSyntaxError(PlannerError):
    """Malformed or inconsistent domain / stream PDDL; the message names the file and line."""

    def __init__(self, message: str, *, source: str = "<string>", line: int | None = None):
        where = source if line is None else f"{source}:{line}"
        super().__init__(f"{where}: {message}")
        self.source = source
        self.line = line


class StreamBindingError(PlannerError):
    """stream.pddl and ``stream_map`` disagree (a stream without Python, or Python without a stream)."""


class StreamDefinitionError(PDDLSyntaxError):
    """A stream declaration is inconsistent (e.g. an output that no certified fact mentions)."""


class StreamOutputError(PlannerError):
    """A stream's Python function returned something of the wrong shape."""


class ProblemError(PlannerError):
    """The init or goal is inconsistent with the domain (unknown predicate, arity, type)."""


class BackendError(PlannerError):
    """The discrete search backend failed in a way that is not 'no plan' (bad config, crash)."""
