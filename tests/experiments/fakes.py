"""Fake episode functions: deterministic functions of the spec (mostly of its seed).

They live in an importable module so that worker processes (spawned, not forked) can import them.
"""

from __future__ import annotations

import os
import time

import numpy as np

from afford.experiments.types import EpisodeResult, EpisodeSpec

BASE_RATE = {"hand": 0.5, "learned": 0.8}


def seeded(spec: EpisodeSpec) -> EpisodeResult:
    """Success with a per-method probability, drawn from the scene seed; paired across methods
    through the shared seed (a learned success is more likely where hand succeeded)."""
    rng = np.random.default_rng(spec.seed)
    u = rng.random()
    planning = float(rng.uniform(0.1, 2.0) * spec.task * (1 + spec.distractors / 20))
    execution = float(rng.uniform(0.5, 1.5))
    success = u < BASE_RATE.get(spec.method, 0.5) - 0.1 * (spec.distractors > 0)
    if success:
        return EpisodeResult.from_spec(
            spec,
            success=True,
            reason="goal reached",
            plan=["move agent", "pickup obj", "drop obj"],
            planning_time_s=planning,
            execution_time_s=execution,
            scene_time_s=0.01,
            search_calls=int(rng.integers(1, 5)),
            stream_calls={"sample-drop": int(rng.integers(1, 30))},
            iterations=2,
        )
    step = int(rng.integers(0, 3))
    return EpisodeResult.from_spec(
        spec,
        success=False,
        failed_step=step,
        failed_action=["move", "pickup", "drop"][step],
        reason=["collision", "not visible", "object left the region"][step],
        plan=["move agent", "pickup obj", "drop obj"],
        planning_time_s=planning,
        execution_time_s=execution,
        scene_time_s=0.01,
        search_calls=1,
        stream_calls={"sample-drop": 3},
        iterations=1,
    )


def slow(spec: EpisodeSpec) -> EpisodeResult:
    """`seeded`, after a pause (for kill-and-resume)."""
    time.sleep(float(os.environ.get("AFFORD_FAKE_SLEEP", "0.15")))
    return seeded(spec)


def faulty(spec: EpisodeSpec) -> EpisodeResult:
    """Raises on run 1, hangs on run 2 of every hand cell, dies on run 3; otherwise `seeded`."""
    if spec.method == "hand" and spec.run == 1:
        raise RuntimeError(f"sampler exploded on seed {spec.seed}")
    if spec.method == "hand" and spec.run == 2:
        time.sleep(3600)
    if spec.method == "hand" and spec.run == 3:
        os._exit(3)
    return seeded(spec)


def wrong_type(spec: EpisodeSpec) -> EpisodeResult:
    return {"success": True}  # type: ignore[return-value]


def noisy(spec: EpisodeSpec) -> EpisodeResult:
    """Succeeds when the world's release noise is low: hand below 0.1 m/s, the others always
    (a known dependence on the swept parameter, to test the sensitivity sweep's bookkeeping)."""
    noise = spec.world.get("release_noise", 0.05)
    ok = spec.method != "hand" or noise < 0.1
    return EpisodeResult.from_spec(spec, success=ok, target=spec.target_type,
                                   failed_step=None if ok else 4, failed_action=None if ok else "drop")
