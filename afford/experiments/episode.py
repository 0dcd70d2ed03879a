"""One episode: generate the scene, perceive, plan, execute in physics, judge from physics.

Execute, monitor, replan. After each executed step the runner may perceive again and plan anew
from the current state (the new Observation, including what is held), for two reasons:

- a step failed (the world refused it) or missed (e.g. a drop came to rest away from its planned
  pose), and fewer than ``spec.replan`` replans have been used;
- the method asked for it: the sampler's ``replan_after`` names actions after whose success it
  wants a fresh look (at most ``MAX_METHOD_REPLANS`` per episode).

The planning budget (``spec.max_search_calls`` and ``spec.max_stream_calls``, planner work; see
:mod:`afford.experiments.budget`) is the episode's, shared by every plan it makes;
``spec.max_planning_time`` is only a safety limit in seconds.
With ``replan=0`` and no ``replan_after`` (the defaults) an episode plans once and runs its plan
to the end (a missed drop does not stop it; a refused step does), as it always has.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from afford.affordances.base import replan_after
from afford.domain.execution import Execution, StepRecord, describe, execute_step
from afford.domain.problem import build_problem
from afford.experiments import resources
from afford.experiments.budget import remaining
from afford.experiments.types import EpisodeResult, EpisodeSpec
from afford.seeding import Stream, rng
from afford.tasks import generate, judge, task_of
from afford.tasks.config import TaskInstance, task_config_path

MAX_METHOD_REPLANS = 8  # replans a method may ask for in one episode (a bound, not a budget)


@dataclass(frozen=True)
class EpisodeTrace:
    """Everything `afford plan` shows about one episode, beyond the EpisodeResult."""

    result: EpisodeResult
    instance: TaskInstance
    plan: tuple | None  # every action planned: the executed prefix of each plan, then the last plan
    execution: Execution | None


def episode_rngs(spec: EpisodeSpec) -> tuple[np.random.Generator, np.random.Generator]:
    """(world, sampler) generators from the scene seed alone, so both methods meet the same
    release noise in the same scene: the comparison is paired."""
    return rng(Stream.WORLD, spec.seed, spec.task), rng(Stream.SAMPLER, spec.seed, spec.task)


def run_episode(spec: EpisodeSpec) -> EpisodeResult:
    return play_episode(spec).result


@dataclass
class _Run:
    """What an episode has done so far, across its plans."""

    actions: list = field(default_factory=list)  # executed actions, then the last plan's rest
    steps: list[StepRecord] = field(default_factory=list)
    segment: int = 0  # index in `steps` where the current plan's records begin
    planning_time: float = 0.0
    execution_time: float = 0.0
    search_calls: int = 0
    iterations: int = 0
    stream_calls: Counter = field(default_factory=Counter)
    plans: int = 0  # plans found
    replans: int = 0  # after a failed or missed step
    method_replans: int = 0  # asked for by the method
    no_plan: str | None = None  # the status of a plan search that found nothing
    trigger: StepRecord | None = None  # the step a replan that found nothing was made for

    def add_stats(self, solution, seconds: float) -> None:
        stats = solution.stats
        self.planning_time += seconds
        self.search_calls += stats.search_calls
        self.iterations += stats.iterations
        self.stream_calls.update(stats.stream_calls)

    def stats(self) -> dict:
        return {"search_calls": self.search_calls, "stream_calls": dict(self.stream_calls),
                "iterations": self.iterations, "replans": self.replans,
                "method_replans": self.method_replans}


class _Runner:
    """Plans, executes and replans one episode in a World."""

    def __init__(self, world, instance: TaskInstance, sampler, spec: EpisodeSpec, *, algorithm: str,
                 sampler_rng: np.random.Generator, on_step: Callable[[StepRecord], None]):
        self.world, self.instance, self.sampler, self.spec = world, instance, sampler, spec
        self.algorithm, self.rng, self.on_step = algorithm, sampler_rng, on_step
        self.replan_after = replan_after(sampler)
        self.observe_after = task_of(instance).observe_after  # the task looks again after these
        self.run = _Run()

    def play(self, obs) -> _Run:
        """Plan from `obs`, execute; replan while a trigger fires and the budgets allow."""
        while True:
            plan = self._plan(obs)
            if plan is None:
                return self.run
            self.run.segment = len(self.run.steps)
            if not self._execute(plan):
                return self.run
            obs = self.world.perceive()

    def _plan(self, obs):
        from afford.planner import solve

        seconds = self.spec.max_planning_time - self.run.planning_time
        searches = remaining(self.spec.max_search_calls, self.run.search_calls)
        streams = remaining(self.spec.max_stream_calls, sum(self.run.stream_calls.values()))
        if self.run.plans and (seconds <= 0 or searches == 0 or streams == 0):
            self.run.no_plan = "planning budget spent"
            return None
        config = self.instance.config
        problem = build_problem(self.instance, obs, self.sampler, config.world, rng=self.rng)
        t0 = time.perf_counter()
        solution = solve(problem, algorithm=self.algorithm, max_time=seconds,
                         max_search_calls=searches, max_stream_calls=streams)
        self.run.add_stats(solution, time.perf_counter() - t0)
        if solution.plan is None:
            self.run.no_plan = solution.stats.status.value.lower()
            return None
        self.run.plans += 1
        self.run.trigger = None
        return list(solution.plan)

    def _execute(self, plan: list) -> bool:
        """Run `plan`; True when a replan is due (the caller perceives and plans again)."""
        t0 = time.perf_counter()
        try:
            for i, action in enumerate(plan):
                record = execute_step(self.world, len(self.run.steps) + 1, action)
                self.run.steps.append(record)
                self.run.actions.append(action)
                self.on_step(record)
                rest = plan[i + 1:]
                if self._replan_due(record, bool(rest)):
                    return True
                if not record.ok:
                    self.run.actions.extend(rest)
                    return False
            return False
        finally:
            self.run.execution_time += time.perf_counter() - t0

    def _replan_due(self, record: StepRecord, more: bool) -> bool:
        if record.ok and record.action in self.observe_after:
            return True  # a partially observed task: look at what the action revealed, replan
        if not record.ok or record.missed:
            if self.run.replans < self.spec.replan:
                self.run.replans += 1
                self.run.trigger = record
                return True
            return False
        if more and record.action in self.replan_after and self.run.method_replans < MAX_METHOD_REPLANS:
            self.run.method_replans += 1
            return True
        return False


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
    from afford.sim import World

    t0 = time.perf_counter()
    catalogue = resources.catalogue()
    config = resources.task_config(config_path or task_config_path(spec.task))
    config = episode_config(config, spec)
    instance = generate(config, catalogue, seed=spec.seed)
    world_rng, sampler_rng = episode_rngs(spec)
    sampler = resources.sampler(spec.method, world=config.world, models_dir=spec.models_dir)
    with World(instance.scene, catalogue, config.world, rng=world_rng,
               client=resources.physics_client()) as world:
        obs = world.perceive()
        scene_time = time.perf_counter() - t0
        if frames is not None:
            _draw_goal(world, instance, obs)
            frames.append(("start", world.frame()))

        def step_hook(record: StepRecord) -> None:
            if frames is not None:
                frames.append((record.title, world.frame()))
            if on_step is not None:
                on_step(record)

        runner = _Runner(world, instance, sampler, spec, algorithm=algorithm or config.algorithm,
                         sampler_rng=sampler_rng, on_step=step_hook)
        run = runner.play(obs)
        verdict = None
        if run.no_plan is None:
            t1 = time.perf_counter()
            verdict = judge(world, instance)
            run.execution_time += time.perf_counter() - t1
    return _trace(spec, instance, run, verdict, scene_time)


def episode_config(config, spec: EpisodeSpec):
    """The task config of `spec`: its distractor count, its target type if it names one (a
    balanced sweep's), and its world overrides (a sensitivity sweep's), validated."""
    from afford.config import WorldConfig, validate

    update = {"distractors": spec.distractors}
    if spec.target_type is not None:
        update["targets"] = [spec.target_type]
    if spec.world:
        update["world"] = validate(WorldConfig, {**config.world.model_dump(), **spec.world},
                                   "episode world overrides")
    return config.model_copy(update=update)


def _trace(spec: EpisodeSpec, instance: TaskInstance, run: _Run, verdict, scene_time: float) -> EpisodeTrace:
    extra = {"planning_time_s": run.planning_time, "execution_time_s": run.execution_time,
             "scene_time_s": scene_time, "target": instance.scene.object(instance.target).type,
             "rules": verdict.rules if verdict is not None else {}}
    if not run.plans:  # the first search found no plan
        result = EpisodeResult.from_spec(spec, success=False, failed_action="plan",
                                         reason=f"no plan found ({run.no_plan})", **extra, **run.stats())
        return EpisodeTrace(result, instance, None, None)
    execution = Execution(tuple(run.steps))
    if verdict is None:  # a replan found no plan
        step = run.trigger
        where = f"{step.reason or step.miss}; " if step is not None else ""
        failed_step, failed_action = (step.index, step.action) if step is not None else (None, "plan")
        reason = f"{where}replanning found no plan ({run.no_plan})"
        success = False
    else:
        failed_step, failed_action, reason = _failure(Execution(tuple(run.steps[run.segment:])), verdict)
        success = verdict.success
    result = EpisodeResult.from_spec(
        spec, success=success, failed_step=failed_step, failed_action=failed_action, reason=reason,
        plan=tuple(describe(a) for a in run.actions), **extra, **run.stats(),
    )
    return EpisodeTrace(result, instance, tuple(run.actions), execution)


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
