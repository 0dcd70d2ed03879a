from afford.experiments.config import ExperimentConfig
from afford.experiments.seeds import episode_seed
from afford.experiments.sweep import plan_episodes
from afford.tasks import TASKS


def test_seeds_are_stable_across_versions():
    # pinned: SeedSequence hashing is specified, so these never change (or every result would)
    assert episode_seed(0, 1, 0, 0) == 2333092236187763913
    assert episode_seed(0, 1, 0, 1) == 7974159131663836225
    assert episode_seed(1, 1, 0, 0) == 8114064281633089408


def test_every_run_of_every_cell_gets_its_own_seed():
    config = ExperimentConfig(name="t", runs=20)
    seeds = {(s.task, s.distractors, s.run): s.seed for s in plan_episodes(config)}
    assert len(set(seeds.values())) == len(seeds) == len(TASKS) * 2 * 20


def test_seeds_are_paired_across_methods():
    config = ExperimentConfig(name="t", runs=5)
    by_cell_run: dict = {}
    for spec in plan_episodes(config):
        by_cell_run.setdefault((spec.task, spec.distractors, spec.run), set()).add(spec.seed)
    assert all(len(seeds) == 1 for seeds in by_cell_run.values())


def test_seeds_do_not_depend_on_what_else_is_planned():
    few = {s.key: s.seed for s in plan_episodes(ExperimentConfig(name="t", tasks=[2], runs=3))}
    many = {s.key: s.seed for s in plan_episodes(ExperimentConfig(name="t", runs=10))}
    assert all(many[key] == seed for key, seed in few.items())


def test_plan_puts_paired_methods_side_by_side():
    plan = plan_episodes(ExperimentConfig(name="t", tasks=[1], distractors=[0], runs=2))
    assert [s.key for s in plan] == [
        (1, 0, "hand", 0), (1, 0, "learned", 0), (1, 0, "hand", 1), (1, 0, "learned", 1),
    ]  # fmt: skip
