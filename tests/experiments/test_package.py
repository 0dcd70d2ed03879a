import subprocess
import sys

import afford.experiments as experiments


def test_lazy_exports_resolve():
    assert callable(experiments.run_sweep)
    assert experiments.ExperimentConfig.__name__ == "ExperimentConfig"
    assert experiments.wilson_interval(7, 10)[0] > 0.39


def test_workers_import_no_pandas_or_matplotlib():
    code = (
        "import sys, afford.experiments.types, afford.experiments.executor;"
        "print(sorted({'pandas', 'matplotlib', 'pybullet'} & set(sys.modules)))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
