"""Figures of the pybullet World: build time, step cost, settling, drop reliability, attempt rates,
memory over build/close cycles. `python -m afford.benchmarks.sim [--quick]` prints medians."""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

import numpy as np

import afford.geometry  # noqa: F401  (import order: geometry before scene)
from afford.config import Catalogue, WorldConfig, load_catalogue
from afford.geometry.agent import agent_for_hand
from afford.geometry.poses import AgentPose, Pose
from afford.scene import FurnitureSpec, ObjectSpec, SceneSpec
from afford.sim import World
from afford.sim.quiet import pybullet as p

CLEARANCE = 0.03


def cluttered_scene(catalogue: Catalogue, n_objects: int = 25) -> SceneSpec:
    furniture = (
        FurnitureSpec("sofa", "sofa", Pose.from_xyz_yaw(0.0, 2.2, 0.4)),
        FurnitureSpec("table", "table", Pose.from_xyz_yaw(2.0, 0.0, 0.225, math.pi / 2)),
        FurnitureSpec("shelf", "shelf", Pose.from_xyz_yaw(-2.4, 2.6, 0.6)),
        FurnitureSpec("armchair", "armchair", Pose.from_xyz_yaw(-2.2, -2.2, 0.4, 0.6)),
    )
    types = list(catalogue.objects)
    objects = []
    for i in range(n_objects):
        t = types[i % len(types)]
        x, y = -1.8 + 0.55 * (i % 7), -1.6 + 0.7 * (i // 7)
        objects.append(ObjectSpec(f"{t}_{i}", t, Pose.from_xyz_yaw(x, y, catalogue.objects[t].size[2] / 2, 0.3 * i)))
    return SceneSpec(furniture, tuple(objects), AgentPose(0.5, 1.2, 0.0))


def lone_scene(catalogue: Catalogue, object_type: str) -> SceneSpec:
    hz = catalogue.objects[object_type].size[2] / 2
    return SceneSpec((), (ObjectSpec("o", object_type, Pose.from_xyz_yaw(1.0, 0.0, hz)),), AgentPose(0.0, 0.0, 0.0))


def _ms(seconds: float) -> str:
    return f"{seconds * 1e3:.1f} ms"


def build_time(cat: Catalogue, n: int) -> float:
    scene = cluttered_scene(cat)
    times = []
    for i in range(n):
        t = time.perf_counter()
        w = World(scene, cat, rng=np.random.default_rng(i))
        times.append(time.perf_counter() - t)
        w.close()
    return statistics.median(times)


def step_costs(cat: Catalogue, steps: int) -> tuple[float, float]:
    with World(cluttered_scene(cat), cat, rng=np.random.default_rng(0)) as w:
        t = time.perf_counter()
        w.step(steps)
        asleep = (time.perf_counter() - t) / steps
        for name in w.names():
            body = w.body(name)
            if body.movable:
                p.changeDynamics(body.body_id, -1, activationState=p.ACTIVATION_STATE_WAKE_UP, physicsClientId=w.client)
        t = time.perf_counter()
        w.step(steps)  # fewer than Bullet's 2 s sleep timeout at 240 Hz when steps <= 400
        awake = (time.perf_counter() - t) / steps
    return asleep, awake


def drop_trials(
    cat: Catalogue, object_type: str, trials: int, noise: float, *, true_grip: bool, seed: int,
    lift: float = 0.0,
):
    """Drop `object_type` over a target on the floor from the lowest release the hand allows (plus
    `lift`). The hand-designed rule puts the hand over the target (grip assumed at the centre); the
    oracle puts the object's centre over it (true grip). Returns (offsets, settle steps, toppled),
    the offset being from the target to where the box centre comes to rest."""
    kind = cat.objects[object_type]
    hz = kind.half_extents[2]
    config = WorldConfig(release_noise=noise)
    rng = np.random.default_rng(seed)
    offsets, steps, toppled = [], [], []
    with World(lone_scene(cat, object_type), cat, config, rng=np.random.default_rng(seed + 1)) as w:
        for _ in range(trials):
            target = rng.uniform(-1.5, 1.5, size=2)
            yaw = float(rng.uniform(-math.pi, math.pi))
            if true_grip:  # oracle: the object's centre over the target, its bottom CLEARANCE up
                c, s = math.cos(yaw), math.sin(yaw)
                gx, gy, gz = kind.grip
                hand_xy = target + np.array((c * gx - s * gy, s * gx + c * gy))
                height = hz + CLEARANCE + lift + gz
            else:  # hand-designed: the hand over the target, grip assumed at the centre
                hand_xy = target
                height = 2 * hz + CLEARANCE + lift
            height = min(max(height, config.min_hand_height + lift), config.max_hand_height)
            agent = agent_for_hand(hand_xy, yaw, config.hand_reach)
            w.set_object_pose("o", Pose.from_xyz_yaw(3.0 - 0.5, 3.0 - 0.5, hz))
            w.settle()
            w.set_agent(agent)
            w.hold("o", height)
            if not w.drop(height).ok:
                continue
            rest = w.object_pose("o")
            offsets.append(float(np.hypot(*(rest.xy - target))))
            toppled.append(rest.upright_cosine() < 0.9)
            steps.append(w.last_settle_steps)
    return offsets, steps, toppled


def drop_reliability(cat: Catalogue, trials: int, noise: float) -> list[str]:
    """One line per object type: landing offset and topple rate at the hand's lowest release."""
    lines = [f"{'object':<12} {'hand over target (centre grip assumed)':>44} {'object centre over target (true grip)':>44}"]
    for i, t in enumerate(cat.objects):
        cells = []
        for true_grip in (False, True):
            off, _, top = drop_trials(cat, t, trials, noise, true_grip=true_grip, seed=100 + i)
            if not off:
                cells.append("refused")
                continue
            cells.append(
                f"median {np.median(off) * 100:5.1f} cm  p90 {np.percentile(off, 90) * 100:5.1f} cm  topple {np.mean(top) * 100:3.0f}%"
            )
        lines.append(f"{t:<12} {cells[0]:>44} {cells[1]:>44}")
    return lines


def snapshot_costs(cat: Catalogue, n: int) -> tuple[float, float]:
    with World(cluttered_scene(cat), cat, rng=np.random.default_rng(0)) as w:
        t = time.perf_counter()
        snaps = [w.snapshot() for _ in range(n)]
        save = (time.perf_counter() - t) / n
        t = time.perf_counter()
        for snap in snaps:
            w.restore(snap)
        restore = (time.perf_counter() - t) / n
    return save, restore


def attempt_rates(cat: Catalogue, n: int) -> tuple[float, float]:
    with World(lone_scene(cat, "cube"), cat, rng=np.random.default_rng(0)) as w:
        snap = w.snapshot()
        t = time.perf_counter()
        for _ in range(n):
            w.restore(snap)
            assert w.pickup("o").ok
        pick = n / (time.perf_counter() - t)
        w.restore(snap)
        w.pickup("o")
        held = w.snapshot()
        t = time.perf_counter()
        for _ in range(n):
            w.restore(held)
            w.drop(w.config.min_hand_height)
        drop = n / (time.perf_counter() - t)
    return pick, drop


def rss_mb() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def memory_cycles(cat: Catalogue, cycles: int) -> tuple[float, float]:
    scene = cluttered_scene(cat)
    for i in range(10):  # warm up allocators
        World(scene, cat, rng=np.random.default_rng(i)).close()
    before = rss_mb()
    for i in range(cycles):
        with World(scene, cat, rng=np.random.default_rng(i)) as w:
            w.snapshot()
    return before, rss_mb()


def render_time(cat: Catalogue, width: int, height: int, n: int = 3) -> float:
    with World(cluttered_scene(cat), cat, rng=np.random.default_rng(0)) as w:
        times = []
        for _ in range(n):
            t = time.perf_counter()
            w.frame(width=width, height=height)
            times.append(time.perf_counter() - t)
    return statistics.median(times)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    parser.add_argument("--noise", type=float, default=0.05)
    args = parser.parse_args(argv)
    quick = args.quick
    cat = load_catalogue()
    print(f"scene build (4 furniture + 25 objects), median: {_ms(build_time(cat, 5 if quick else 20))}")
    asleep, awake = step_costs(cat, 200 if quick else 400)
    print(f"step, 25 objects asleep: {asleep * 1e6:.0f} us; awake: {awake * 1e6:.0f} us")
    trials = 15 if quick else 40
    cfg = WorldConfig(release_noise=args.noise)
    print(f"\ndrops over the floor from the hand's lowest release ({cfg.min_hand_height} m, or as low as the "
          f"object's bottom clears the floor), release noise {args.noise} m/s, spin {cfg.release_spin_noise} rad/s, "
          f"{trials} trials per cell")
    for line in drop_reliability(cat, trials, args.noise):
        print(line)
    all_steps = []
    for t in ("cube", "tallbox"):
        _, steps, _ = drop_trials(cat, t, trials, args.noise, true_grip=True, seed=5)
        all_steps += steps
    for lift in (0.3, 0.6):
        off, _, top = drop_trials(cat, "tallbox", trials, args.noise, true_grip=True, seed=7, lift=lift)
        print(f"tallbox released {lift:.1f} m above the lowest release (true grip): "
              f"median {np.median(off) * 100:.1f} cm, topple {np.mean(top) * 100:.0f}%")
    print(f"steps to settle after a drop (cube, tallbox): median {np.median(all_steps):.0f}, "
          f"p90 {np.percentile(all_steps, 90):.0f}, max {max(all_steps)}")
    save, restore = snapshot_costs(cat, 50)
    print(f"\nsnapshot {_ms(save)}, restore {restore * 1e6:.0f} us (25-object scene)")
    pick, drop = attempt_rates(cat, 300 if quick else 2000)
    print(f"attempts per second with snapshot/restore (cube, empty room): pickup {pick:.0f}/s, drop {drop:.0f}/s")
    before, after = memory_cycles(cat, 50 if quick else 200)
    print(f"RSS over {50 if quick else 200} build/close cycles: {before:.1f} MB -> {after:.1f} MB")
    print(f"render 640x480: {_ms(render_time(cat, 640, 480))}; 320x240: {_ms(render_time(cat, 320, 240))}")


if __name__ == "__main__":
    main()
