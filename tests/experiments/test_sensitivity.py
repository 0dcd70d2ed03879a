import pandas as pd
import pytest

from afford.config import ConfigError
from afford.experiments.config import ExperimentConfig
from afford.experiments.sensitivity import parse_sweep, run_sensitivity
from afford.experiments.store import EpisodeStore

from . import fakes


def test_parse_sweep_reads_a_world_parameter_and_its_values():
    p = parse_sweep("release_noise=0,0.05,0.1,0.2")
    assert p.name == "release_noise" and p.values == (0.0, 0.05, 0.1, 0.2)
    assert p.directory(0.05) == "release_noise=0.05"


@pytest.mark.parametrize("text,match", [
    ("release_noise", "NAME=V1"), ("colour=1,2", "not a numeric world parameter"),
    ("release_noise=a,b", "must be numbers"), ("release_noise=0,0", "distinct"),
])  # fmt: skip
def test_parse_sweep_names_what_is_wrong(text, match):
    with pytest.raises(ConfigError, match=match):
        parse_sweep(text)


def test_a_value_the_world_refuses_fails_before_any_episode_runs(tmp_path):
    config = ExperimentConfig(name="s", tasks=[1], distractors=[0], methods=["hand"], runs=2)
    with pytest.raises(ConfigError, match="release_noise"):
        run_sensitivity(config, tmp_path, parse_sweep("release_noise=0,-1"), episode_fn=fakes.noisy,
                        workers=1, progress=False)
    assert not any(tmp_path.iterdir())


def test_sensitivity_runs_each_value_into_its_directory_and_plots_success_against_it(tmp_path):
    config = ExperimentConfig(name="s", tasks=[1, 2], distractors=[0, 20],
                              methods=["hand", "careful"], runs=3)
    summary = run_sensitivity(config, tmp_path, parse_sweep("release_noise=0,0.2"),
                              episode_fn=fakes.noisy, workers=1, progress=False)
    for value in ("0", "0.2"):
        episodes = EpisodeStore(tmp_path / f"release_noise={value}" / "episodes.jsonl").load()
        assert len(episodes) == 2 * 2 * 2 * 3
        assert {r.world["release_noise"] for r in episodes.values()} == {float(value)}
    table = pd.read_csv(summary.files["sensitivity_csv"])
    hand = table[(table.method == "hand") & (table.task == 1)].set_index("value")
    assert hand.loc[0.0, "rate"] == 1.0 and hand.loc[0.2, "rate"] == 0.0
    assert hand.loc[0.0, "n"] == 6  # both extra-object counts pooled
    assert set(table[table.method == "careful"].rate) == {1.0}
    assert summary.files["sensitivity_png"].read_bytes()[:4] == b"\x89PNG"


def test_a_sweep_balances_target_types_over_a_cells_runs_the_same_for_every_method(tmp_path):
    from afford.experiments.sweep import plan_episodes

    config = ExperimentConfig(name="b", tasks=[3], distractors=[0], methods=["hand", "careful"], runs=18)
    specs = plan_episodes(config)
    hand = [s.target_type for s in specs if s.method == "hand"]
    careful = [s.target_type for s in specs if s.method == "careful"]
    assert hand == careful
    counts = pd.Series(hand).value_counts()
    assert len(counts) == 9 and set(counts) == {2}  # task 3's 9 types, twice each
    assert hand[:9] == hand[9:]  # run r gets type r mod K
    other = plan_episodes(ExperimentConfig(name="b", tasks=[3], distractors=[0], methods=["hand"],
                                           runs=9, seed=1))
    assert [s.target_type for s in other] != hand[:9]  # the order is the experiment seed's


def test_an_episode_takes_its_target_type_and_world_from_its_spec():
    from afford.config import load_catalogue
    from afford.experiments.episode import episode_config
    from afford.experiments.types import EpisodeSpec
    from afford.tasks import generate
    from afford.tasks.config import load_task, task_config_path

    catalogue = load_catalogue()
    base = load_task(task_config_path(1), catalogue)
    spec = EpisodeSpec(task=1, distractors=3, method="hand", run=0, seed=5, target_type="mug",
                       world={"release_noise": 0.2})
    config = episode_config(base, spec)
    assert config.world.release_noise == 0.2 and config.distractors == 3
    instance = generate(config, catalogue, seed=spec.seed)
    assert instance.scene.object(instance.target).type == "mug"
