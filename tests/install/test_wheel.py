"""A real install: build afford's wheel, install it into a fresh venv, run it from elsewhere.

The venv has `--system-site-packages` and the wheel goes in with `--no-deps`, so the heavy
dependencies are not downloaded again; the test checks that afford itself is imported from the
venv (the wheel), not from this checkout or an editable install. Marked `install` (about 40-60 s):
`python -m pytest` leaves it out, `.ci/run` runs it (`python -m pytest -m install`).
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.install

REPO = Path(__file__).resolve().parents[2]


def _run(cmd: list, cwd: Path, env: dict, timeout: float = 300) -> subprocess.CompletedProcess:
    done = subprocess.run([str(c) for c in cmd], cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=timeout)  # fmt: skip
    return done


@pytest.fixture(scope="module")
def venv(tmp_path_factory) -> Path:
    """A fresh venv holding afford from a wheel built from a copy of this checkout's sources."""
    tmp = tmp_path_factory.mktemp("wheel")
    source = tmp / "source"
    source.mkdir()
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.egg-info")
    shutil.copytree(REPO / "afford", source / "afford", ignore=ignore)
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(REPO / name, source / name)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    built = _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--quiet",
                  "--disable-pip-version-check", "-w", tmp / "dist", source], tmp, env)  # fmt: skip
    assert built.returncode == 0, built.stderr
    [wheel] = (tmp / "dist").glob("afford-*.whl")
    made = _run([sys.executable, "-m", "venv", "--system-site-packages", tmp / "venv"], tmp, env)
    assert made.returncode == 0, made.stderr
    python = tmp / "venv" / "bin" / "python"
    installed = _run([python, "-m", "pip", "install", "--no-deps", "--force-reinstall", "--quiet",
                      "--disable-pip-version-check", wheel], tmp, env)  # fmt: skip
    assert installed.returncode == 0, installed.stderr
    return tmp / "venv"


@pytest.fixture
def user(tmp_path) -> tuple[Path, dict]:
    """An unrelated working directory and an environment without this checkout on any path."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "AFFORD_MODELS")}
    env["XDG_CACHE_HOME"] = str(tmp_path / "cache")
    work = tmp_path / "elsewhere"
    work.mkdir()
    return work, env


def test_the_venv_imports_afford_from_the_wheel(venv, user):
    work, env = user
    done = _run([venv / "bin" / "python", "-c", "import afford; print(afford.__file__)"], work, env)
    assert done.returncode == 0, done.stderr
    where = Path(done.stdout.strip())
    assert where.is_relative_to(venv) and "site-packages" in where.parts
    assert not where.is_relative_to(REPO)


def test_installed_afford_plans_task_1_from_any_directory(venv, user):
    work, env = user
    afford = venv / "bin" / "afford"
    helped = _run([afford, "--help"], work, env)
    assert helped.returncode == 0 and "evaluate" in helped.stdout, helped.stderr
    done = _run([afford, "plan", "--task", "1", "--seed", "0"], work, env)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "SUCCESS" in done.stdout or "FAILURE" in done.stdout
    assert list(work.iterdir()) == []  # nothing written into the user's directory


def test_installed_afford_names_its_shipped_configs(venv, user):
    work, env = user
    done = _run([venv / "bin" / "afford", "evaluate", "--config", "nosuch"], work, env)
    assert done.returncode == 2
    assert "no config named 'nosuch'" in done.stderr
    assert "paper" in done.stderr and "smoke" in done.stderr


def test_installed_afford_learns_into_the_user_cache_not_site_packages(venv, user):
    work, env = user
    done = _run([venv / "bin" / "afford", "learn", "--objects", "cube", "--attempts", "30",
                 "--eval-trials", "0", "--select-trials", "5"], work, env)  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    models = Path(env["XDG_CACHE_HOME"]) / "afford" / "models"
    assert {p.name for p in models.iterdir()} >= {"cube.pickup.npz", "cube.drop.json"}
    assert not list(venv.rglob("cube.pickup.npz"))
