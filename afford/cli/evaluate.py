"""`afford evaluate`: run the paper's table (or any experiment config) into a run directory."""

from __future__ import annotations

import logging
from pathlib import Path

import typer
from rich.markdown import Markdown

from afford.cli.app import app
from afford.cli.output import console, err_console, fail
from afford.config import ConfigError, resolve_config
from afford.tasks import TASKS, choices_text, task_ids

TASK_CHOICES = {**{str(i): [i] for i in TASKS}, "all": list(task_ids())}


def _positive(flag: str, value: float | None) -> None:
    if value is not None and value <= 0:
        raise fail(f"{flag} must be positive, got {value:g}")


@app.command()
def evaluate(
    config: str | None = typer.Option(None, "--config", "-c", help="A shipped experiment config by name (paper, precise, smoke) or a YAML file's path (default: paper)."),
    task: str | None = typer.Option(None, "--task", "-t", help=f"{choices_text(TASK_CHOICES)} (default: the config's tasks)."),
    runs: int | None = typer.Option(None, "--runs", "-n", help="Runs per cell (default: the config's)."),
    workers: int | None = typer.Option(None, "--workers", "-w", help="Worker processes (default: the config's)."),
    models: Path | None = typer.Option(None, "--models", help="Affordance models directory for the learned method (default: models/, learned on first use)."),
    out: Path | None = typer.Option(None, "--out", "-o", help="Run directory (default: runs/<config name>). Rerunning with the same directory resumes."),
    max_planning_time: float | None = typer.Option(None, "--max-planning-time", help="Planner time budget per episode, in seconds."),
    replan: int | None = typer.Option(None, "--replan", help="Replans allowed per episode after a failed or missed step (default: the config's)."),
    executor: str = typer.Option("local", "--executor", "-e", help="Where episodes run: local (worker processes) or ray (Ray actors; pip install 'afford[ray]')."),
    address: str | None = typer.Option(None, "--address", help="Ray cluster to join (e.g. ray://head:10001 or auto); default: a private local Ray instance. Only with --executor ray."),
    verbose: bool = typer.Option(False, "--verbose", "-v", help="Log the sweep's progress."),
) -> None:
    """Run every cell (task x extra objects x method) x runs, then write the results table.

    Run r of a cell uses the same scene seed for both methods, so the comparison is paired. Flags override the config's values.

    Writes to the run directory: episodes.jsonl (one line per finished episode), table.csv, table.md, failures.csv, timing.csv, success.png, planning_time.png, config.yaml and run.json. Rerunning with the same --out skips recorded episodes.

    Exit code 0 when the sweep finishes (whatever the success rates); 2 for bad input.
    """
    from afford.experiments.config import DEFAULT_CONFIG, load_experiment_config
    from afford.experiments.executor import ExecutorError, ExecutorKind
    from afford.experiments.lock import RunDirLock
    from afford.experiments.sweep import SweepError, check_run_dir, run_sweep

    if verbose:
        logging.basicConfig(level=logging.INFO, format="%(name)s: %(message)s")
    if task is not None and task.strip().lower() not in TASK_CHOICES:
        raise fail(f"--task must be {choices_text(TASK_CHOICES)}, not {task!r}")
    if executor not in {k.value for k in ExecutorKind}:
        raise fail(f"--executor must be local or ray, not {executor!r}")
    if address is not None and executor != ExecutorKind.RAY:
        raise fail("--address is for --executor ray only")
    _positive("--runs", runs)
    _positive("--workers", workers)
    _positive("--max-planning-time", max_planning_time)
    if replan is not None and replan < 0:
        raise fail(f"--replan must be 0 or more, got {replan}")
    try:
        path = resolve_config(config, "experiments") if config is not None else DEFAULT_CONFIG
        experiment = load_experiment_config(path)
        if max_planning_time is not None and max_planning_time >= experiment.episode_timeout:
            raise fail(
                f"--max-planning-time ({max_planning_time:g} s) must be below the config's "
                f"episode_timeout ({experiment.episode_timeout:g} s)"
            )
        experiment = experiment.with_overrides(
            "command line",
            tasks=TASK_CHOICES[task.strip().lower()] if task is not None else None,
            runs=runs,
            workers=workers,
            max_planning_time=max_planning_time,
            replan=replan,
        )
        out_dir = out if out is not None else Path("runs") / experiment.name
        check_run_dir(experiment, out_dir)  # before learning models: refuse early
        with RunDirLock(out_dir):  # one writer per run directory, from here to the end
            models_dir: Path | None = models
            if "learned" in experiment.methods:
                from afford.affordances.models import ensure_models

                models_dir = ensure_models(models, console=err_console)
            summary = run_sweep(
                experiment,
                out_dir,
                progress=True,
                console=err_console,
                models_dir=models_dir.resolve() if models_dir is not None else None,
                executor=executor,
                address=address,
            )
    except ConfigError as exc:
        raise fail(str(exc)) from None
    except (SweepError, ExecutorError) as exc:
        raise fail(str(exc), code=1) from None
    except KeyboardInterrupt:
        raise fail("interrupted; rerun the same command to resume", code=130) from None

    console.print(Markdown(summary.table_md))
    console.print(
        f"\n{summary.planned} episodes ({summary.skipped} already recorded, {summary.ran} run now), "
        f"{summary.successes} succeeded"
        + (f"; {summary.harness_failures} raised, timed out or crashed" if summary.harness_failures else ""),
        highlight=False,
    )
    console.print(f"run directory: {summary.out_dir}", highlight=False, soft_wrap=True)
    for name in ("table_md", "table_csv", "failures_csv", "timing_csv", "success_png",
                 "planning_time_png", "episodes", "run_json"):  # fmt: skip
        console.print(f"  {summary.files[name]}", highlight=False, soft_wrap=True)
