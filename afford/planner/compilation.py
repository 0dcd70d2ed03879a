"""What the search sees beyond facts and goal: action costs and skeleton constraints.

The engine asks its :class:`SearchCompiler` for the domain text, the extra init lines, the
extra goal and the metric of each Fast Downward call, and maps the returned plan back (skeleton
copies to their actions). Without costs or skeletons it prints exactly what the writer prints.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

from afford.planner.backend import SearchResult
from afford.planner.costs import CostModel
from afford.planner.domain import Domain
from afford.planner.logic import Fact
from afford.planner.skeleton import Skeletons, original_action
from afford.planner.values import ValueTable
from afford.planner.writer import domain_text


@dataclass
class SearchCompiler:
    costs: CostModel | None = None
    skeletons: Skeletons | None = None
    table: ValueTable | None = None
    _domain: str | None = field(default=None, repr=False)

    @property
    def uses_costs(self) -> bool:
        return self.costs is not None and self.costs.active

    def domain_text(self, domain: Domain, tests: frozenset[str]) -> str:
        if self._domain is None:
            if self.skeletons is not None:
                domain = self.skeletons.compile_domain(domain)
            self._domain = domain_text(domain, tests, costs=self.uses_costs)
        return self._domain

    def init_lines(self, facts: Iterable[Fact], objects: set[str]) -> list[str]:
        facts = list(facts)
        lines = self.costs.init_lines(facts, objects) if self.uses_costs else []
        if self.skeletons is not None:
            assert self.table is not None
            lines += [f.pddl() for f in self.skeletons.init_facts(self.table, objects)]
        return lines

    def goal(self, goal_pddl: str) -> str:
        if self.skeletons is None:
            return goal_pddl
        return f"(and {goal_pddl} {self.skeletons.goal_part()})"

    def metric(self) -> str | None:
        return "(:metric minimize (total-cost))" if self.uses_costs else None

    def map_result(self, result: SearchResult) -> SearchResult:
        if self.skeletons is None or result.plan is None:
            return result
        plan = tuple((original_action(name), args) for name, args in result.plan)
        return SearchResult(result.status, plan, result.time)
