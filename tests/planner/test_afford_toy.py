import numpy as np
import pytest

from afford.benchmarks.toys.afford_toy import check_plan, make_problem, make_scene
from afford.planner import Status, solve


@pytest.mark.parametrize("algorithm", ["incremental", "focused"])
@pytest.mark.parametrize("goal", ["holding", "in", "midair"])
def test_afford_toy_goal_is_solved_and_replays(algorithm, goal):
    scene = make_scene(0)
    problem = make_problem(scene, goal)
    solution = solve(problem, algorithm, max_time=60)
    assert solution.stats.status is Status.SOLVED, solution.stats.message
    check_plan(scene, problem, solution.plan)
    if goal == "midair":
        drops = [a.args[0] for a in solution.plan if a.name == "drop"]
        assert drops[-1] == "target" and "support" in drops


def test_focused_moves_the_blocker_out_of_the_goal_region():
    scene = make_scene(0, blocker=True)
    problem = make_problem(scene, "in")
    solution = solve(problem, "focused", max_time=60)
    assert solution.stats.status is Status.SOLVED
    assert "blocker" in [a.args[0] for a in solution.plan if a.name == "pick"]
    check_plan(scene, problem, solution.plan)


@pytest.mark.parametrize("goal", ["holding", "in", "midair"])
def test_focused_solves_with_many_irrelevant_objects(goal):
    scene = make_scene(60)
    problem = make_problem(scene, goal)
    solution = solve(problem, "focused", max_time=60)
    assert solution.stats.status is Status.SOLVED
    check_plan(scene, problem, solution.plan)


def test_incremental_solves_with_a_few_irrelevant_objects():
    scene = make_scene(4)
    problem = make_problem(scene, "holding")
    solution = solve(problem, "incremental", max_time=60)
    assert solution.stats.status is Status.SOLVED
    check_plan(scene, problem, solution.plan)


@pytest.mark.parametrize("algorithm", ["incremental", "focused"])
def test_motion_avoids_an_obstacle_through_the_derived_unsafe_traj(algorithm):
    scene = make_scene(0)
    scene.objects["obstacle"] = np.array([0.5, 0.0, 0.0])  # on the straight line q0 -> target
    problem = make_problem(scene, "holding")
    solution = solve(problem, algorithm, max_time=60)
    assert solution.stats.status is Status.SOLVED
    check_plan(scene, problem, solution.plan)  # fails if a trajectory crosses the obstacle


def test_certificate_holds_real_values_and_stats_count_streams():
    scene = make_scene(0)
    solution = solve(make_problem(scene, "holding"), "focused", max_time=60)
    assert ("HandEmpty",) in solution.certificate
    assert any(f[0] == "PickConf" and f[1] == "target" for f in solution.certificate)
    stats = solution.stats
    assert stats.search_calls >= 1 and stats.iterations >= 1
    assert stats.streams["sample-pickable-position"].calls >= 1
    assert stats.stream_calls["plan-motion"] >= 1


def test_same_seed_gives_same_plan_on_the_afford_toy():
    def run():
        scene = make_scene(10)
        sol = solve(make_problem(scene, "in", seed=3), "focused", max_time=60)
        return [(a.name, repr(a.args)) for a in sol.plan]

    assert run() == run()
