"""The text of a translated task (Fast Downward's SAS format), written in one join.

Why: the translator's own ``SASTask.output`` makes one ``print`` call per number or line
(about 1,000 for one of Task 3's tasks, each through the text stream), which was 4% of the
in-process translator's time on Task 3's searches. :func:`sas_text` builds the same lines
as strings and joins them once. The text is byte for byte the translator's (tested against
``SASTask.output`` on every kind of section and on the planner's tasks, and checked on every
translator input of tasks 1-5, see docs/planner_speed.md).
"""

from __future__ import annotations


def sas_text(task) -> str:
    """``task`` (a ``fast_downward.translate.sas_tasks.SASTask``) as ``task.output`` writes it."""
    from fast_downward.translate.sas_tasks import SAS_FILE_VERSION

    lines = ["begin_version", str(SAS_FILE_VERSION), "end_version", "begin_metric", str(int(task.metric)),
             "end_metric"]  # fmt: skip
    variables = task.variables
    lines.append(str(len(variables.ranges)))
    for var, (rang, axiom_layer, values) in enumerate(
        zip(variables.ranges, variables.axiom_layers, variables.value_names, strict=True)
    ):
        if rang != len(values):
            raise ValueError(f"variable {var} has range {rang} but {len(values)} values")
        lines += ("begin_variable", f"var{var}", str(axiom_layer), str(rang))
        lines += map(str, values)
        lines.append("end_variable")
    lines.append(str(len(task.mutexes)))
    for mutex in task.mutexes:
        lines += ("begin_mutex_group", str(len(mutex.facts)))
        lines += (f"{var} {val}" for var, val in mutex.facts)
        lines.append("end_mutex_group")
    lines.append("begin_state")
    lines += map(str, task.init.values)
    lines += ("end_state", "begin_goal", str(len(task.goal.pairs)))
    lines += (f"{var} {val}" for var, val in task.goal.pairs)
    lines += ("end_goal", str(len(task.operators)))
    for op in task.operators:
        lines += ("begin_operator", op.name[1:-1], str(len(op.prevail)))
        lines += (f"{var} {val}" for var, val in op.prevail)
        lines.append(str(len(op.pre_post)))
        for var, pre, post, cond in op.pre_post:
            conditions = "".join(f"{cvar} {cval} " for cvar, cval in cond)
            lines.append(f"{len(cond)} {conditions}{var} {pre} {post}")
        lines += (str(op.cost), "end_operator")
    lines.append(str(len(task.axioms)))
    for axiom in task.axioms:
        lines += ("begin_rule", str(len(axiom.condition)))
        lines += (f"{var} {val}" for var, val in axiom.condition)
        var, val = axiom.effect
        lines += (f"{var} {1 - val} {val}", "end_rule")
    lines.append("")
    return "\n".join(lines)
