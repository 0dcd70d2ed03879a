"""`afford plan`: build one task scene, plan, execute every step in physics, report."""

from __future__ import annotations

import dataclasses
import json
import logging
from pathlib import Path

import typer
from rich.table import Table

from afford.cli.app import app
from afford.cli.output import console, err_console, fail
from afford.config import ConfigError
from afford.experiments.budget import DEFAULT_MAX_SEARCH_CALLS
from afford.tasks import TASKS, choices_text


@app.command()
def plan(
    task: int | None = typer.Option(None, "--task", "-t", help=f"Task {choices_text()} (shorthand for --config afford/configs/tasks/taskN.yaml)."),
    config: Path | None = typer.Option(None, "--config", "-c", help="A task config YAML file."),
    seed: int = typer.Option(0, "--seed", "-s", help="Scene seed: the same seed gives the same episode."),
    distractors: int | None = typer.Option(None, "--distractors", "-d", help="Extra objects scattered in the room (default: the config's)."),
    method: str = typer.Option("hand", "--method", "-m", help="Affordance samplers: hand, careful or learned."),
    models: Path | None = typer.Option(None, "--models", help="Models directory for --method learned (default: models/, learned on first use)."),
    algorithm: str | None = typer.Option(None, "--algorithm", help="Planner algorithm: focused or incremental (default: the config's)."),
    max_planning_time: float | None = typer.Option(None, "--max-planning-time", help="Planning safety limit in seconds (the budget is --max-search-calls)."),
    max_search_calls: int = typer.Option(DEFAULT_MAX_SEARCH_CALLS, "--max-search-calls", help="Planning budget: Fast Downward calls per episode (planner work, so results do not depend on the machine's load)."),
    replan: int = typer.Option(0, "--replan", help="After a failed or missed step, perceive and replan from the current state, up to N times."),
    render: Path | None = typer.Option(None, "--render", help="Write a storyboard PNG: the scene, then one panel per executed step."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object instead of tables."),
    verbose: bool = typer.Option(False, "--verbose", "-v", help="Log the planner's progress."),
) -> None:
    """Plan and execute one episode of a task, and say whether the goal holds in physics.

    Exit code 0 whether or not the episode succeeds; 2 for bad input.
    """
    from afford.tasks.config import task_config_path

    if verbose:
        logging.basicConfig(level=logging.INFO, format="%(name)s: %(message)s")
    _check_flags(task, config, method, algorithm, distractors, max_planning_time, replan)
    if max_search_calls < 1:
        raise fail("--max-search-calls must be positive")
    path = config or task_config_path(task)
    try:
        spec = _spec(path, seed, distractors, method, models, max_planning_time, replan)
        spec = dataclasses.replace(spec, max_search_calls=max_search_calls)
        trace = _play(spec, path, algorithm, render, as_json)
    except ConfigError as exc:
        raise fail(str(exc)) from None
    _report(trace.result, as_json, render)


def _check_flags(task, config, method, algorithm, distractors, max_planning_time, replan) -> None:
    from afford.affordances.registry import METHODS

    if (task is None) == (config is None):
        raise fail("give exactly one of --task N or --config FILE")
    if task is not None and task not in TASKS:
        raise fail(f"--task must be {choices_text()}, not {task}")
    if method not in METHODS:
        raise fail(f"--method must be one of {', '.join(METHODS)}, not {method!r}")
    if algorithm is not None and algorithm not in ("focused", "incremental"):
        raise fail(f"--algorithm must be focused or incremental, not {algorithm!r}")
    if distractors is not None and distractors < 0:
        raise fail("--distractors must be 0 or more")
    if max_planning_time is not None and max_planning_time <= 0:
        raise fail("--max-planning-time must be positive")
    if replan < 0:
        raise fail("--replan must be 0 or more")


def _spec(path: Path, seed, distractors, method, models, max_planning_time, replan):
    """The episode the flags ask for (ConfigError for a bad task config or models directory)."""
    from afford.config import load_catalogue
    from afford.experiments.types import EpisodeSpec
    from afford.tasks.config import load_task

    task_config = load_task(path, load_catalogue())
    models_dir = None
    if method == "learned":
        from afford.affordances.models import ensure_models

        models_dir = str(ensure_models(models, console=err_console))
    elif method == "learned-generic":  # made by `afford learn --generic`, never on first use
        from afford.affordances.models import default_models_dir

        models_dir = str(models or default_models_dir())
    return EpisodeSpec(
        task=task_config.task,
        distractors=task_config.distractors if distractors is None else distractors,
        method=method, run=0, seed=seed, models_dir=models_dir,
        max_planning_time=max_planning_time or task_config.max_planning_time, replan=replan,
    )


def _report(result, as_json: bool, render: Path | None) -> None:
    if as_json:
        typer.echo(json.dumps({
            "task": result.task, "seed": result.seed, "distractors": result.distractors,
            "method": result.method, "success": result.success, "plan": list(result.plan),
            "failed_step": result.failed_step, "failed_action": result.failed_action,
            "reason": result.reason, "planning_time_s": result.planning_time_s,
            "execution_time_s": result.execution_time_s, "replans": result.replans,
            "method_replans": result.method_replans,
        }))
        return
    verdict = "[bold green]SUCCESS[/]" if result.success else "[bold red]FAILURE[/]"
    console.print(f"{verdict}: {result.reason}", highlight=False)
    if result.failed_step is not None:
        console.print(f"failed at step {result.failed_step} ({result.failed_action})", highlight=False)
    console.print(
        f"planning {result.planning_time_s:.2f} s ({result.iterations} iterations, "
        f"{result.search_calls} searches), execution {result.execution_time_s:.2f} s",
        highlight=False,
    )
    if result.replans or result.method_replans:
        console.print(f"replanned {result.replans} time(s) after a failed or missed step "
                      f"(of {result.replan} allowed), {result.method_replans} at the method's request",
                      highlight=False)
    if render is not None:
        console.print(f"storyboard: {render}")


def _play(spec, path: Path, algorithm: str | None, render: Path | None, quiet: bool):
    from afford.experiments.episode import play_episode

    frames: list | None = [] if render is not None else None
    if not quiet:
        console.print(
            f"task {spec.task}, seed {spec.seed}, {spec.distractors} distractors, method {spec.method}: planning...",
            highlight=False,
        )
    table = Table("step", "action", "outcome", title="execution")

    def on_step(record) -> None:
        outcome = "[green]ok[/]" if record.ok else f"[red]failed[/]: {record.reason}"
        if record.detail:
            outcome += f" ({record.detail})"
        table.add_row(str(record.index), record.summary, outcome)

    trace = play_episode(spec, config_path=path, on_step=None if quiet else on_step,
                         frames=frames, algorithm=algorithm)
    if not quiet:
        if trace.plan is None:
            console.print("no plan found")
        else:
            console.print(table)
    if render is not None:
        from afford.sim.render import storyboard

        render.parent.mkdir(parents=True, exist_ok=True)
        storyboard([f for _, f in frames], [t for t, _ in frames], render)
    return trace
