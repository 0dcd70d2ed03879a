"""One episode: generate the scene, perceive, plan, execute in physics, judge from physics."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from afford.affordances.registry import make_sampler
from afford.config import load_catalogue
from afford.domain.execution import Execution, StepRecord, describe, execute_plan
from afford.domain.problem import build_problem
from afford.domain.tasks import TaskInstance, load_task, task_config_path
from afford.experiments.types import EpisodeResult, EpisodeSpec
from afford.seeding import Stream, rng
from afford.tasks import generate, judge, task_of


@dataclass(frozen=True)
class EpisodeTrace:
    """Everything `afford plan` shows about one episode, beyond the EpisodeResult."""

    result: EpisodeResult
    instance: TaskInstance
    plan: tuple | None
    execution: Execution | None


def episode_rngs(spec: EpisodeSpec) -> tuple[np.random.Generator, np.random.Generator]:
    """(world, sampler) generators from the scene seed alone, so both methods meet the same
    release noise in the same scene: the comparison is paired."""
    return rng(Stream.WORLD, spec.seed, spec.task), rng(Stream.SAMPLER, spec.seed, spec.task)


def run_episode(spec: EpisodeSpec) -> EpisodeResult:
    return play_episode(spec).result


def play_episode(
    spec: EpisodeSpec,
    *,
    config_path: Path | None = None,
    on_step: Callable[[StepRecord], None] | None = None,
    frames: list | None = None,
    algorithm: str | None = None,
) -> EpisodeTrace:
    """Run one episode. With `frames` a list, an RGB frame is appended before the first and after
    every step (for storyboards)."""
    from afford.planner import solve
    from afford.sim import World

    t0 = time.perf_counter()
    catalogue = load_catalogue()
    config = load_task(config_path or task_config_path(spec.task), catalogue)
    config = config.model_copy(update={"distractors": spec.distractors})
    instance = generate(config, catalogue, seed=spec.seed)
    world_rng, sampler_rng = episode_rngs(spec)
    sampler = make_sampler(spec.method, world=config.world, models_dir=spec.models_dir)
    with World(instance.scene, catalogue, config.world, rng=world_rng) as world:
        obs = world.perceive()
        scene_time = time.perf_counter() - t0
        if frames is not None:
            _draw_goal(world, instance, obs)
            frames.append(("start", world.frame()))
        problem = build_problem(instance, obs, sampler, config.world, rng=sampler_rng)
        t1 = time.perf_counter()
        solution = solve(
            problem, algorithm=algorithm or config.algorithm, max_time=spec.max_planning_time
        )
        planning_time = time.perf_counter() - t1
        stats = _stats(solution)
        if solution.plan is None:
            result = EpisodeResult.from_spec(
                spec,
                success=False,
                failed_action="plan",
                reason=f"no plan found ({_status(solution)})",
                planning_time_s=planning_time,
                execution_time_s=0.0,
                scene_time_s=scene_time,
                **stats,
            )
            return EpisodeTrace(result, instance, None, None)

        def step_hook(record: StepRecord) -> None:
            if frames is not None:
                frames.append((record.title, world.frame()))
            if on_step is not None:
                on_step(record)

        t2 = time.perf_counter()
        execution = execute_plan(world, solution.plan, on_step=step_hook)
        verdict = judge(world, instance)
        execution_time = time.perf_counter() - t2
    failed_step, failed_action, reason = _failure(execution, verdict)
    result = EpisodeResult.from_spec(
        spec,
        success=verdict.success,
        failed_step=failed_step,
        failed_action=failed_action,
        reason=reason,
        plan=tuple(describe(a) for a in solution.plan),
        planning_time_s=planning_time,
        execution_time_s=execution_time,
        scene_time_s=scene_time,
        **stats,
    )
    return EpisodeTrace(result, instance, tuple(solution.plan), execution)


def _draw_goal(world, instance: TaskInstance, obs) -> None:
    """Translucent markers for renders, as the task draws its goal."""
    for marker in task_of(instance).markers(instance, obs):
        world.add_marker(marker.pose, marker.half_extents, marker.rgba)


def _failure(execution: Execution, verdict) -> tuple[int | None, str | None, str]:
    """Which step failed and why: the action the world refused, else the first drop that came to
    rest away from its planned pose, else the goal check itself."""
    if verdict.success:
        return None, None, verdict.reason
    refused = execution.failed
    if refused is not None:
        return refused.index, refused.action, refused.reason
    for step in execution.steps:
        if step.missed:
            return step.index, step.action, f"{step.miss}; {verdict.reason}"
    last = execution.steps[-1] if execution.steps else None
    return (last.index if last else None), (last.action if last else None), verdict.reason


def _status(solution) -> str:
    return solution.stats.status.value.lower()


def _stats(solution) -> dict:
    stats = solution.stats
    return {"search_calls": stats.search_calls, "stream_calls": stats.stream_calls,
            "iterations": stats.iterations}
