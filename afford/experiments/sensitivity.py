"""How the answer depends on the world: one sweep per value of a world parameter.

    run_sensitivity(config, out_dir, parse_sweep("release_noise=0,0.05,0.1,0.2"))
      -> out_dir/release_noise=0/ ... (a whole run directory per value: episodes.jsonl, tables, plots)
         out_dir/sensitivity.csv   success per task, method and value (extra objects pooled)
         out_dir/sensitivity.png   success per method against the value, with Wilson intervals

Each value's sub-directory is an ordinary sweep of the config with ``world[parameter] = value``,
so it resumes like any run directory. Episodes are paired across methods within a value, and
across values too: run r of a cell has the same scene seed and target type for every value.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from afford.config import ConfigError, WorldConfig
from afford.experiments.config import ExperimentConfig
from afford.experiments.stats import wilson_interval
from afford.experiments.store import atomic_write_text
from afford.experiments.sweep import SweepSummary, run_sweep

SENSITIVITY_COLUMNS = ["parameter", "value", "task", "method", "n", "successes", "rate", "ci_low", "ci_high"]


@dataclass(frozen=True)
class SweepParameter:
    """A world parameter (a WorldConfig field) and the values to run it at."""

    name: str
    values: tuple[float, ...]

    def directory(self, value: float) -> str:
        return f"{self.name}={value:g}"


def parse_sweep(text: str) -> SweepParameter:
    """`NAME=V1,V2,...` -> SweepParameter; a ConfigError names what is wrong."""
    name, sep, rest = text.partition("=")
    name = name.strip()
    if not sep or not name or not rest.strip():
        raise ConfigError(f"--sweep: expected NAME=V1,V2,... (e.g. release_noise=0,0.05,0.1), got {text!r}")
    fields = WorldConfig.model_fields
    if name not in fields or fields[name].annotation is not float:
        numeric = ", ".join(n for n, f in fields.items() if f.annotation is float)
        raise ConfigError(f"--sweep: {name!r} is not a numeric world parameter (choose from: {numeric})")
    try:
        values = tuple(float(v) for v in rest.split(","))
    except ValueError:
        raise ConfigError(f"--sweep: values of {name} must be numbers, got {rest!r}") from None
    if len(set(values)) != len(values):
        raise ConfigError(f"--sweep: values of {name} must be distinct, got {rest!r}")
    return SweepParameter(name, values)


@dataclass(frozen=True)
class SensitivitySummary:
    out_dir: Path
    parameter: SweepParameter
    sweeps: tuple[SweepSummary, ...]
    table: pd.DataFrame = field(repr=False)
    files: dict[str, Path] = field(default_factory=dict)


def value_config(config: ExperimentConfig, parameter: SweepParameter, value: float) -> ExperimentConfig:
    """The config of one value: the parameter set in every episode's world (validated)."""
    return config.with_overrides(f"--sweep {parameter.name}={value:g}",
                                 world={**config.world, parameter.name: value})  # fmt: skip


def sensitivity_table(per_value: dict[float, pd.DataFrame], parameter: str) -> pd.DataFrame:
    """Success per (value, task, method) from each value's table.csv rows, extra objects pooled."""
    rows = []
    for value, table in per_value.items():
        for (task, method), cell in table.groupby(["task", "method"], sort=False):
            n, k = int(cell["n"].sum()), int(cell["successes"].sum())
            low, high = wilson_interval(k, n)
            rows.append((parameter, value, int(task), method, n, k, k / n, low, high))
    return pd.DataFrame(rows, columns=SENSITIVITY_COLUMNS).sort_values(
        ["task", "value"], kind="stable").reset_index(drop=True)


def run_sensitivity(config: ExperimentConfig, out_dir: Path | str, parameter: SweepParameter,
                    **sweep_options) -> SensitivitySummary:
    """One sweep per value into `out_dir/<name>=<value>/`, then sensitivity.csv and .png."""
    from afford.experiments import plots

    out_dir = Path(out_dir)
    configs = [value_config(config, parameter, v) for v in parameter.values]  # all valid first
    sweeps, per_value = [], {}
    for value, sub in zip(parameter.values, configs, strict=True):
        summary = run_sweep(sub, out_dir / parameter.directory(value), **sweep_options)
        sweeps.append(summary)
        per_value[value] = pd.read_csv(summary.files["table_csv"])
    table = sensitivity_table(per_value, parameter.name)
    files = {
        "sensitivity_csv": atomic_write_text(
            out_dir / "sensitivity.csv", table.to_csv(index=False, float_format="%.6g", lineterminator="\n")),
        "sensitivity_png": plots.plot_sensitivity(
            table, out_dir / "sensitivity.png", parameter=parameter.name, methods=config.methods,
            title=config.name),
    }  # fmt: skip
    return SensitivitySummary(out_dir, parameter, tuple(sweeps), table, files)
