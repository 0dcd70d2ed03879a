from typer.testing import CliRunner

from afford import __version__
from afford.cli import app

runner = CliRunner()


def test_version_flag_prints_the_package_version():
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0
    assert result.output.strip() == f"afford {__version__}"


def test_help_lists_what_the_tool_is_for():
    result = runner.invoke(app, ["--help"])
    assert result.exit_code == 0
    assert "affordance" in result.output.lower()
