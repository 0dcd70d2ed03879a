"""A PDDLStream-style task-and-motion planner on Fast Downward (pure: no pybullet/typer/yaml).

Usage mirrors PDDLStream::

    problem = PDDLProblem(domain_pddl, constant_map, stream_pddl, stream_map, init, goal)
    solution = solve(problem, algorithm="focused", max_time=30)
    if solution.plan is not None:
        for action in solution.plan:   # Action(name, args) with the real Python values
            ...
"""

from afford.planner.backend import (
    SEARCH_CONFIGS,
    FastDownward,
    SearchBackend,
    SearchResult,
    SearchStatus,
)
from afford.planner.compat import (
    INF,
    TOTAL_COST,
    WILD,
    And,
    Equal,
    Exists,
    ForAll,
    FunctionInfo,
    Imply,
    Not,
    Or,
    Output,
    PlanConstraints,
    StreamInfo,
    create_parser,
    defer_shared,
    defer_unique,
    empty_test,
    from_constant,
    get_cost_scale,
    get_defer_all_unbound,
    get_defer_any_unbound,
    never_defer,
    print_solution,
    solve_adaptive,
    solve_binding,
    solve_focused,
    solve_from_pddl,
    solve_incremental,
    universe_test,
)
from afford.planner.engine import Budget
from afford.planner.errors import (
    BackendError,
    PDDLSyntaxError,
    PlannerError,
    ProblemError,
    StreamBindingError,
    StreamDefinitionError,
    StreamOutputError,
)
from afford.planner.problem import PDDLProblem
from afford.planner.solution import Action, Solution, Stats, Status, StreamStats
from afford.planner.solve import ALGORITHMS, solve
from afford.planner.streams import (
    StreamFn,
    from_fn,
    from_gen_fn,
    from_list_fn,
    from_sampler,
    from_test,
)

__all__ = [
    "ALGORITHMS",
    "INF",
    "TOTAL_COST",
    "WILD",
    "And",
    "Equal",
    "Exists",
    "ForAll",
    "FunctionInfo",
    "Imply",
    "Not",
    "Or",
    "Output",
    "PlanConstraints",
    "StreamInfo",
    "create_parser",
    "defer_shared",
    "defer_unique",
    "empty_test",
    "from_constant",
    "get_cost_scale",
    "get_defer_all_unbound",
    "get_defer_any_unbound",
    "never_defer",
    "print_solution",
    "solve_adaptive",
    "solve_binding",
    "solve_focused",
    "solve_from_pddl",
    "solve_incremental",
    "universe_test",
    "SEARCH_CONFIGS",
    "Action",
    "BackendError",
    "Budget",
    "FastDownward",
    "PDDLProblem",
    "PDDLSyntaxError",
    "PlannerError",
    "ProblemError",
    "SearchBackend",
    "SearchResult",
    "SearchStatus",
    "Solution",
    "Stats",
    "Status",
    "StreamBindingError",
    "StreamDefinitionError",
    "StreamFn",
    "StreamOutputError",
    "StreamStats",
    "from_fn",
    "from_gen_fn",
    "from_list_fn",
    "from_sampler",
    "from_test",
    "solve",
]
