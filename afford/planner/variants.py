"""The focused algorithm's variants, by name (the dispatch of :func:`algorithms.run_algorithm`)."""

from afford.planner.adaptive import Adaptive
from afford.planner.binding import Binding

FOCUSED_VARIANTS = {"adaptive": Adaptive, "binding": Binding}
