"""The shape of PDDLStream's continuous_tamp/run.py (its default 2-block problem), written for
afford with the geometry in numpy; only the imports name afford."""

from __future__ import annotations

import math
from collections import namedtuple
from pathlib import Path

import numpy as np

from afford.planner import (
    TOTAL_COST,
    And,
    Equal,
    FunctionInfo,
    PDDLProblem,
    StreamInfo,
    create_parser,
    from_fn,
    from_gen_fn,
    from_test,
    print_solution,
    solve,
)

HERE = Path(__file__).parent
BLOCK_WIDTH = 1.0
GRASP = np.array([0.0, 1.5])  # the gripper is above the block
Problem = namedtuple("Problem", ["initial_conf", "block_poses", "regions", "goal_regions"])


def two_block_problem() -> Problem:
    regions = {"grey": (-5.0, 5.0), "red": (6.0, 9.0)}
    poses = {"A": np.array([0.0, 0.0]), "B": np.array([1.5, 0.0])}
    return Problem(np.array([-3.0, 5.0]), poses, regions, {"A": "red", "B": "red"})


def contained(region, p) -> bool:
    lo, hi = region
    return lo <= p[0] - BLOCK_WIDTH / 2 and p[0] + BLOCK_WIDTH / 2 <= hi


def collision_free(b1, p1, b2, p2) -> bool:
    return b1 == b2 or abs(float(p1[0] - p2[0])) >= BLOCK_WIDTH - 1e-9


def distance(q1, q2) -> float:
    return float(np.linalg.norm(np.array(q2) - q1))


def pose_gen(regions, rng):
    def gen(b, r):
        lo, hi = regions[r]
        while True:
            yield (np.array([rng.uniform(lo + BLOCK_WIDTH / 2, hi - BLOCK_WIDTH / 2), 0.0]),)

    return gen


def pddlstream_from_tamp(tamp: Problem, *, seed: int = 0) -> PDDLProblem:
    rng = np.random.default_rng(seed)
    init = [("CanMove",), ("Conf", tamp.initial_conf), ("AtConf", tamp.initial_conf), ("HandEmpty",),
            Equal((TOTAL_COST,), 0)]  # fmt: skip
    for b, p in tamp.block_poses.items():
        init += [("Block", b), ("Pose", b, p), ("AtPose", b, p)]
    init += [("Region", r) for r in tamp.regions]
    goal = And(*[("In", b, r) for b, r in tamp.goal_regions.items()])
    stream_map = {
        "sample-pose": from_gen_fn(pose_gen(tamp.regions, rng)),
        "inverse-kinematics": from_fn(lambda b, p: (p + GRASP,)),
        "plan-motion": from_fn(lambda q1, q2: ((tuple(q1), tuple(q2)),)),
        "test-cfree": from_test(collision_free),
        "test-region": from_test(lambda b, p, r: contained(tamp.regions[r], p)),
        "distance": distance,
    }
    return PDDLProblem((HERE / "domain.pddl").read_text(), {}, (HERE / "stream.pddl").read_text(),
                       stream_map, init, goal)  # fmt: skip


def main(argv: list[str] | None = None, *, seed: int = 0):
    parser = create_parser()
    parser.add_argument("-t", "--max_time", default=math.inf, type=float)
    args = parser.parse_args(argv)
    tamp = two_block_problem()
    problem = pddlstream_from_tamp(tamp, seed=seed)
    stream_info = {"test-cfree": StreamInfo(negate=True), "distance": FunctionInfo(opt_fn=lambda q1, q2: 1.0)}
    solution = solve(problem, algorithm=args.algorithm, unit_costs=args.unit, stream_info=stream_info,
                     max_time=args.max_time)  # fmt: skip
    print_solution(solution)
    return tamp, problem, solution
