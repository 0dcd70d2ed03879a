"""A sweep: every cell (task x distractors x method) times `runs`, resumable, in parallel.

    run_sweep(config, out_dir)  ->  out_dir/ episodes.jsonl  config.yaml  run.json  workers.log
                                             table.csv  table.md  failures.csv  timing.csv
                                             success.png  planning_time.png

Episodes already in `episodes.jsonl` are skipped, so rerunning an interrupted sweep finishes it,
and rerunning with more runs or other tasks extends or filters it (tables cover the episodes of
the current config only). A run directory recorded with a different seed or planning budget is
refused: its episodes would not be the ones this config asks for. A run directory has one writer
at a time (:class:`afford.experiments.lock.RunDirLock`). Episodes run on the local process pool or
on Ray (`executor="ray"`), behind one executor interface, with the same records either way.
"""

from __future__ import annotations

import importlib.metadata
import json
import logging
import platform
import subprocess
import time
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import yaml
from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)

from afford.config import REPO_ROOT, ConfigError
from afford.experiments.config import EPISODE_FIELDS, ExperimentConfig
from afford.experiments.executor import EpisodeFn, ExecutorKind, make_executor
from afford.experiments.lock import RunDirLock
from afford.experiments.seeds import episode_seed
from afford.experiments.store import (
    EPISODES_FILE,
    EpisodeStore,
    atomic_write_json,
    atomic_write_text,
)
from afford.experiments.types import EpisodeError, EpisodeKey, EpisodeResult, EpisodeSpec

log = logging.getLogger(__name__)

RUN_FILE = "run.json"
CONFIG_FILE = "config.yaml"
WORKER_LOG = "workers.log"
VERSIONED_PACKAGES = ("afford", "numpy", "scipy", "pybullet", "pandas")


class RunDirError(ConfigError):
    """The output directory cannot hold (or resume) this sweep."""


class SweepError(RuntimeError):
    """The sweep could not run at all (e.g. the episode function cannot be imported)."""


@dataclass(frozen=True)
class SweepSummary:
    out_dir: Path
    planned: int  # episodes of this config
    skipped: int  # of which already recorded
    ran: int  # of which run now
    successes: int  # over all planned episodes
    harness_failures: int  # episodes run now that raised, timed out or crashed
    files: dict[str, Path] = field(default_factory=dict)
    table_md: str = ""

    @property
    def success_rate(self) -> float:
        return self.successes / self.planned if self.planned else 0.0


def default_episode_fn() -> EpisodeFn:
    """The real episode (pybullet scene, planning, execution), imported on first use."""
    try:
        from afford.experiments.episode import run_episode
    except ImportError as exc:
        raise SweepError(f"cannot import the episode function: {exc}") from None
    return run_episode


def plan_episodes(
    config: ExperimentConfig, models_dir: Path | str | None = None
) -> list[EpisodeSpec]:
    """Every episode of the config, in run order: for each cell and run, the methods side by
    side (so paired results arrive together). Seeds depend on (task, distractors, run) only."""
    models = str(models_dir) if models_dir is not None else None
    return [
        EpisodeSpec(
            task=task,
            distractors=distractors,
            method=method,
            run=run,
            seed=episode_seed(config.seed, task, distractors, run),
            models_dir=models,
            max_planning_time=config.max_planning_time,
            replan=config.replan,
        )
        for task in config.tasks
        for distractors in config.distractors
        for run in range(config.runs)
        for method in config.methods
    ]


def check_run_dir(config: ExperimentConfig, out_dir: Path | str) -> None:
    """Raise RunDirError unless `out_dir` is absent, or a directory this config may resume."""
    out_dir = Path(out_dir)
    if not out_dir.exists():
        if out_dir.parent.exists() and not out_dir.parent.is_dir():
            raise RunDirError(f"{out_dir}: its parent {out_dir.parent} is a file")
        return
    if not out_dir.is_dir():
        raise RunDirError(f"{out_dir}: exists and is not a directory")
    if (out_dir / EPISODES_FILE).exists() and not (out_dir / EPISODES_FILE).is_file():
        raise RunDirError(f"{out_dir / EPISODES_FILE}: not a file")
    run_file = out_dir / RUN_FILE
    if not run_file.exists():
        return
    try:
        recorded = json.loads(run_file.read_text())["config"]
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise RunDirError(f"{run_file}: unreadable run record ({exc})") from None
    differences = [
        f"{name}={recorded.get(name, ExperimentConfig.model_fields[name].default)!r} there, "
        f"{getattr(config, name)!r} here"
        for name in EPISODE_FIELDS
        if recorded.get(name, ExperimentConfig.model_fields[name].default) != getattr(config, name)
    ]
    if differences:
        raise RunDirError(
            f"{out_dir}: recorded with a different setting ({'; '.join(differences)}); its "
            "episodes would differ — choose another --out or remove that directory"
        )


def _check_recorded(
    recorded: dict[EpisodeKey, EpisodeResult], plan: list[EpisodeSpec], where: Path
) -> None:
    for spec in plan:
        old = recorded.get(spec.key)
        if old is None:
            continue
        for name in ("seed", "max_planning_time"):
            if getattr(old, name) != getattr(spec, name):
                raise RunDirError(
                    f"{where}: episode {spec.key} was recorded with {name}={getattr(old, name)!r}, "
                    f"this sweep needs {getattr(spec, name)!r} — choose another --out"
                )


def package_versions() -> dict[str, str]:
    versions = {"python": platform.python_version()}
    for name in VERSIONED_PACKAGES:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def git_commit(root: Path = REPO_ROOT) -> str:
    """The checkout's HEAD commit, or "unknown" outside a git checkout."""
    try:
        done = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True, text=True, timeout=10, check=False,
        )  # fmt: skip
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    commit = done.stdout.strip()
    return commit if done.returncode == 0 and commit else "unknown"


def _run_record(config: ExperimentConfig, models_dir: Path | str | None, **extra: Any) -> dict:
    return {
        "config": config.model_dump(mode="json"),
        "models_dir": str(models_dir) if models_dir is not None else None,
        "versions": package_versions(),
        "git_commit": git_commit(),
        **extra,
    }


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


def run_sweep(
    config: ExperimentConfig,
    out_dir: Path | str,
    *,
    episode_fn: EpisodeFn | None = None,
    workers: int | None = None,
    progress: bool = True,
    console: Console | None = None,
    models_dir: Path | str | None = None,
    executor: ExecutorKind | str = ExecutorKind.LOCAL,
    address: str | None = None,
) -> SweepSummary:
    """Run (or finish) every episode of `config` into `out_dir`, then write tables and plots.

    `episode_fn` must be a module-level function (workers import it); by default the real
    episode. `workers` overrides `config.workers`. `models_dir` reaches every EpisodeSpec.
    `executor` is "local" (worker processes) or "ray" (Ray actors; `address` names a cluster).
    The run directory is locked for the whole sweep (:class:`RunDirLock`): a second sweep on it
    fails with RunDirLockedError while this one runs.
    """
    out_dir = Path(out_dir)
    check_run_dir(config, out_dir)
    with RunDirLock(out_dir):
        return _run_locked(config, out_dir, episode_fn=episode_fn, workers=workers,
                           progress=progress, console=console, models_dir=models_dir,
                           executor=executor, address=address)  # fmt: skip


def _run_locked(
    config: ExperimentConfig,
    out_dir: Path,
    *,
    episode_fn: EpisodeFn | None,
    workers: int | None,
    progress: bool,
    console: Console | None,
    models_dir: Path | str | None,
    executor: ExecutorKind | str,
    address: str | None,
) -> SweepSummary:
    from afford.experiments import plots, tables  # pandas/matplotlib only when sweeping

    check_run_dir(config, out_dir)  # again: another run may have written it before we locked
    workers = workers if workers is not None else config.workers
    if workers < 1:
        raise ConfigError(f"workers must be a positive integer, got {workers}")
    plan = plan_episodes(config, models_dir)
    store = EpisodeStore(out_dir / EPISODES_FILE)
    recorded = store.load() if store.path.exists() else {}
    _check_recorded(recorded, plan, store.path)
    todo = [spec for spec in plan if spec.key not in recorded]
    fn = episode_fn if episode_fn is not None else (default_episode_fn() if todo else None)

    out_dir.mkdir(parents=True, exist_ok=True)
    started = _now()
    atomic_write_text(
        out_dir / CONFIG_FILE, yaml.safe_dump(config.model_dump(mode="json"), sort_keys=False)
    )
    atomic_write_json(out_dir / RUN_FILE, _run_record(config, models_dir, started=started))
    if store.dropped_tail:
        log.warning("%s: a half-written last line was dropped; that episode runs again", store.path)

    planned_keys = {spec.key for spec in plan}
    successes = sum(1 for key, r in recorded.items() if key in planned_keys and r.success)
    harness_failures = 0
    console = console or Console(stderr=True)
    bar = Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("episodes · [green]{task.fields[successes]} succeeded"),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        console=console,
        disable=not progress,
        transient=False,
    )
    log.info("%s: %d episodes planned, %d recorded, %d to run on %d workers",
             out_dir, len(plan), len(plan) - len(todo), len(todo), min(workers, max(1, len(todo))))  # fmt: skip
    start = time.monotonic()
    with bar:
        task_id = bar.add_task(config.name, total=len(plan), completed=len(plan) - len(todo),
                               successes=successes)  # fmt: skip
        if todo:
            assert fn is not None
            with make_executor(executor, fn, workers=min(workers, len(todo)),
                               timeout=config.episode_timeout, log_path=out_dir / WORKER_LOG,
                               address=address) as pool:  # fmt: skip
                for result in pool.run(todo):
                    store.append(result)
                    recorded[result.key] = result
                    successes += result.success
                    harness_failures += result.error is not EpisodeError.NONE
                    bar.update(task_id, advance=1, successes=successes)
    log.info("%s: %d episodes in %.1f s", out_dir, len(todo), time.monotonic() - start)

    results = [recorded[spec.key] for spec in plan]
    title = f"{config.name}: success rate by task, extra objects and method"
    files = tables.write_tables(
        results, out_dir, title=title, tasks=config.tasks, methods=config.methods
    )
    frame = tables.results_frame(results)
    table = tables.success_table(frame, config.methods)
    files["success_png"] = plots.plot_success(
        table, out_dir / "success.png", methods=config.methods, title=config.name
    )
    files["planning_time_png"] = plots.plot_planning_time(
        frame, out_dir / "planning_time.png", methods=config.methods, title=config.name
    )
    files["episodes"] = store.path
    files["run_json"] = atomic_write_json(
        out_dir / RUN_FILE,
        _run_record(config, models_dir, started=started, finished=_now(),
                    episodes={"planned": len(plan), "ran": len(todo), "successes": successes}),
    )  # fmt: skip
    files["config_yaml"] = out_dir / CONFIG_FILE
    return SweepSummary(
        out_dir=out_dir,
        planned=len(plan),
        skipped=len(plan) - len(todo),
        ran=len(todo),
        successes=successes,
        harness_failures=harness_failures,
        files=files,
        table_md=files["table_md"].read_text(),
    )
