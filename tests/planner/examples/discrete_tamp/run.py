"""The shape of PDDLStream's discrete_tamp/run.py, written for afford: only the imports name
afford (``from afford.planner import ...`` where PDDLStream's run.py imports ``pddlstream.*``)."""

from __future__ import annotations

import math
from collections import namedtuple
from pathlib import Path

import numpy as np

from afford.planner import (
    TOTAL_COST,
    And,
    Equal,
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
GRASP = np.array([0, 0])

State = namedtuple("State", ["conf", "holding", "block_poses"])
Problem = namedtuple("Problem", ["initial", "poses", "goal_poses"])


def collision(p1, p2) -> bool:
    return bool(np.linalg.norm(np.array(p2) - p1, ord=1) < 1e-3)


def distance(q1, q2) -> int:
    return int(math.ceil(np.linalg.norm(np.array(q2) - q1, ord=1)))


def shift_one_problem(n_blocks: int = 2, n_poses: int = 9) -> Problem:
    """Block 0 must go where block 1 stands; the free cells are the ones after the blocks."""
    blocks = [f"b{i}" for i in range(n_blocks)]
    poses = [np.array([x, 0]) for x in range(n_poses)]
    initial = State(np.array([0, -5]), None, dict(zip(blocks, poses, strict=False)))
    return Problem(initial, poses[n_blocks:], {blocks[0]: poses[1]})


def pddlstream_from_tamp(tamp: Problem) -> PDDLProblem:
    initial = tamp.initial
    known = list(initial.block_poses.values()) + list(tamp.goal_poses.values())
    init = [("Conf", initial.conf), ("AtConf", initial.conf), ("HandEmpty",), Equal((TOTAL_COST,), 0)]
    init += [("Block", b) for b in initial.block_poses]
    init += [("Pose", p) for p in known]
    init += [("AtPose", b, p) for b, p in initial.block_poses.items()]
    goal = And(*[("AtPose", b, p) for b, p in tamp.goal_poses.items()])
    stream_map = {
        "sample-pose": from_gen_fn(lambda: ((p,) for p in tamp.poses)),
        "inverse-kinematics": from_fn(lambda p: (p + GRASP,)),
        "test-cfree": from_test(lambda *args: not collision(*args)),
        "distance": distance,
    }
    return PDDLProblem((HERE / "domain.pddl").read_text(), {}, (HERE / "stream.pddl").read_text(),
                       stream_map, init, goal)  # fmt: skip


def main(argv: list[str] | None = None):
    parser = create_parser()
    parser.add_argument("-t", "--max_time", default=math.inf, type=float)
    args = parser.parse_args(argv)
    tamp = shift_one_problem()
    problem = pddlstream_from_tamp(tamp)
    stream_info = {"test-cfree": StreamInfo(negate=True)}
    solution = solve(problem, algorithm=args.algorithm, unit_costs=args.unit, stream_info=stream_info,
                     max_time=args.max_time)  # fmt: skip
    print_solution(solution)
    plan, cost, evaluations = solution
    return tamp, problem, plan, cost
