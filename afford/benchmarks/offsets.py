"""An upper bound for drop samplers: careful's release moved by fixed offsets, measured.

`python -m afford.benchmarks.offsets [--types a,b] [--trials 300] [--grid-trials 100]` asks, per
type, whether any pose sampler could drop strictly better than careful with the drop's parameters
(agent x, y, yaw and hand height). Why this is enough: in the empty room the floor is flat and
the release noise is an isotropic world-frame Gaussian (afford.sim.world), so a landing depends on
the release only through where the object is released relative to where it should rest, and how
high. Shifting the agent by (dx, dy) in its own frame (x forward, y left: the held object's frame,
as the hold is canonical) shifts the landing by the same vector; turning the agent about the
release point turns the whole fall, which the isotropic noise and the on-target rule (5 cm x-y,
any orientation) cannot tell apart. So the offsets (dx, dy, dh) relative to careful's release span
every sampler's choice, and the best constant offset bounds what a sampler that chooses one per
type can reach (a sampler that varies its offset per trial sees nothing the trial's noise depends
on).

Three measurements per type, none on the "evaluate" stream except the last:
1. careful's landings (stream "probe", counted): the landing error in the agent's frame of each
   of `--trials` drops, and from them the counterfactual success of every offset on a 5 mm grid (+-15 cm)
   (translation invariance: offset d succeeds on trial i iff |e_i + d| <= 5 cm);
2. a real grid (stream "grid", `--grid-trials` each, counted): offsets around 0 and around the
   counterfactual best, and hand heights above careful's, executed in physics;
3. the best real cell and careful on the same held-out "evaluate" trials (paired), n = `--trials`,
   95% Wilson intervals. Choosing the best of many cells on the grid's trials overestimates it,
   so only the held-out rate is the bound.
"""

from __future__ import annotations

import argparse
import logging
import math
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from afford.actions.drop import DropLearning
from afford.affordances.careful import CarefulSampler
from afford.benchmarks.learning import run_per_type
from afford.config import WorldConfig, load_catalogue
from afford.experiments.stats import wilson_interval
from afford.geometry.landing import LANDING_TOLERANCE
from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectState, Observation

DYNAMIC_LEVEL = ("soccerball", "lego", "random_000", "tallbox", "rubberblock", "duck")
"""The dynamics types (behaviour tags) where learned is only level with careful (docs/learning.md)."""
FIELDS = ("object_type", "stage", "dx", "dy", "dh", "successes", "trials", "rate", "low", "high")


@dataclass
class OffsetSampler:
    """Careful's drop, with the agent moved by (dx, dy) in its own frame and the hand raised by
    dh. It records each proposal's agent pose (`proposed`) so the landing can be read against
    it."""

    world: WorldConfig
    dx: float = 0.0
    dy: float = 0.0
    dh: float = 0.0
    name: str = "offset"
    proposed: list[AgentPose] = field(default_factory=list)

    def can(self, obj: ObjectState, action: str) -> bool:
        return action == "drop" and obj.pickupable

    def drop_positions(self, obj: ObjectState, target: Pose, obs: Observation, *,
                       rng: np.random.Generator) -> Iterator[tuple[AgentPose, float]]:
        for agent, height in CarefulSampler(self.world).drop_positions(obj, target, obs, rng=rng):
            c, s = math.cos(agent.yaw), math.sin(agent.yaw)
            moved = AgentPose(agent.x + c * self.dx - s * self.dy, agent.y + s * self.dx + c * self.dy,
                              agent.yaw)
            h = min(height + self.dh, self.world.max_hand_height)
            self.proposed.append(moved)
            yield moved, h


@dataclass
class RecordingDrop:
    """The drop's learning part, recording each trial's landing error in the proposing agent's
    frame (forward, left): e = R(yaw)^T (rest - target)."""

    sampler: OffsetSampler
    inner: DropLearning = field(default_factory=DropLearning)
    errors: list[tuple[float, float]] = field(default_factory=list)

    def trial(self, room, sampler, obj, pose, obs, *, rng) -> bool:
        before = len(self.sampler.proposed)
        ok = self.inner.trial(room, sampler, obj, pose, obs, rng=rng)
        if len(self.sampler.proposed) > before and room.w.last_settle_steps < room.world.max_settle_steps:
            yaw = self.sampler.proposed[-1].yaw
            rest = room.w.object_pose(room.name)
            d = np.array((rest.x - pose.x, rest.y - pose.y))
            c, s = math.cos(yaw), math.sin(yaw)
            self.errors.append((c * d[0] + s * d[1], -s * d[0] + c * d[1]))
        else:
            self.errors.append((math.nan, math.nan))  # refused or never settled: a miss for any offset
        return ok


def counterfactual(errors: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """Success of each offset (k, 2) on landings `errors` (n, 2): |e + d| <= tolerance."""
    e = np.asarray(errors, dtype=float)[None, :, :] + np.asarray(offsets, dtype=float)[:, None, :]
    hit = np.hypot(e[..., 0], e[..., 1]) <= LANDING_TOLERANCE
    return hit.mean(axis=1)


def _rate(object_type, stage, dx, dy, dh, successes, trials) -> dict:
    lo, hi = wilson_interval(successes, trials)
    return {"object_type": object_type, "stage": stage, "dx": f"{dx:.3f}", "dy": f"{dy:.3f}",
            "dh": f"{dh:.2f}", "successes": successes, "trials": trials,
            "rate": f"{successes / trials:.3f}", "low": f"{lo:.3f}", "high": f"{hi:.3f}"}


def measure_type(object_type: str, *, trials: int = 300, grid_trials: int = 100, seed: int = 0,
                 step: float = 0.01, heights=(0.1, 0.2)) -> list[dict]:
    from afford.affordances.evaluation import held_out_success

    catalogue, world = load_catalogue(), WorldConfig()

    def run(dx, dy, dh, n, purpose):
        sampler = OffsetSampler(world, dx, dy, dh)
        part = RecordingDrop(sampler)
        r = held_out_success(sampler, catalogue, object_type, "drop", trials=n, seed=seed, world=world,
                             purpose=purpose, part=part)
        return r.successes, np.array(part.errors, dtype=float)

    rows = []
    wins, errors = run(0.0, 0.0, 0.0, trials, "probe")
    rows.append(_rate(object_type, "probe careful", 0, 0, 0, wins, trials))
    settled = errors[np.isfinite(errors[:, 0])]
    mean = settled.mean(axis=0) if len(settled) else np.zeros(2)
    rows.append(_rate(object_type, "landing mean", *mean, 0, len(settled), trials))
    fine = np.arange(-0.15, 0.15 + 1e-9, 0.005)
    grid = np.array([(a, b) for a in fine for b in fine])
    cf = counterfactual(np.nan_to_num(errors, nan=1e3), grid)
    best = grid[int(np.lexsort((np.hypot(grid[:, 0], grid[:, 1]), -cf))[0])]  # ties: the nearest 0
    zero = int(round(counterfactual(np.nan_to_num(errors, nan=1e3), np.zeros((1, 2)))[0] * trials))
    rows.append(_rate(object_type, "counterfactual careful", 0, 0, 0, zero, trials))
    rows.append(_rate(object_type, "counterfactual best", *best, 0, int(round(cf.max() * trials)), trials))
    centres = {(0.0, 0.0), (round(float(best[0]), 3), round(float(best[1]), 3))}
    cells = sorted({(round(cx + i * step, 3), round(cy + j * step, 3), 0.0)
                    for cx, cy in centres for i in (-1, 0, 1) for j in (-1, 0, 1)}
                   | {(0.0, 0.0, float(h)) for h in heights})
    real = {}
    for dx, dy, dh in cells:
        w, _ = run(dx, dy, dh, grid_trials, "grid")
        real[(dx, dy, dh)] = w
        rows.append(_rate(object_type, "grid", dx, dy, dh, w, grid_trials))
    top = max(real, key=lambda k: (real[k], -abs(k[0]) - abs(k[1]) - k[2]))
    for name, cell in (("held-out careful", (0.0, 0.0, 0.0)), ("held-out best cell", top)):
        w, _ = run(*cell, trials, "evaluate")
        rows.append(_rate(object_type, name, *cell, w, trials))
    return rows


def summary(rows: list[dict]) -> str:
    """Per type: careful on the probe, the counterfactual best offset, the best real grid cell,
    and the held-out pair."""
    lines = ["| type | careful (probe) | counterfactual best (dx, dy) | best grid cell (dx, dy, dh) | "
             "held-out careful | held-out best cell |", "|---|---|---|---|---|---|"]
    for t in dict.fromkeys(r["object_type"] for r in rows):
        mine = [r for r in rows if r["object_type"] == t]

        def cell(r, where=False):
            pos = f" at ({r['dx']}, {r['dy']}" + (f", {r['dh']})" if where == 3 else ")") if where else ""
            return f"{float(r['rate']):.2f} [{float(r['low']):.2f}, {float(r['high']):.2f}] (n = {r['trials']}){pos}"

        by = {r["stage"]: r for r in mine}
        grid = max((r for r in mine if r["stage"] == "grid"), key=lambda r: int(r["successes"]))
        lines.append(f"| {t} | {cell(by['probe careful'])} | {cell(by['counterfactual best'], True)} | "
                     f"{cell(grid, 3)} | {cell(by['held-out careful'])} | "
                     f"{cell(by['held-out best cell'], 3)} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--types", default=",".join(DYNAMIC_LEVEL))
    ap.add_argument("--trials", type=int, default=300)
    ap.add_argument("--grid-trials", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--csv", type=Path, default=None)
    a = ap.parse_args(argv)
    logging.basicConfig(level=logging.ERROR)
    types = a.types.split(",")
    kwargs = dict(trials=a.trials, grid_trials=a.grid_trials, seed=a.seed)
    run_per_type(measure_type, types, kwargs, jobs=a.jobs, csv_path=a.csv, fields=FIELDS,
                 table=summary)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
