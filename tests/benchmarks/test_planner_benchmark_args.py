"""The planner benchmark refuses a missing comparison file with a message, not a traceback."""

import pytest

from afford.benchmarks.planner import main


@pytest.mark.parametrize("flag", ["--baseline", "--report"])
def test_a_missing_csv_file_is_a_usage_error_naming_it(flag, tmp_path, capsys):
    missing = tmp_path / "nope.csv"
    with pytest.raises(SystemExit) as stop:
        main([flag, str(missing), "--skip-tasks", "--skip-toys"])
    assert stop.value.code == 2
    assert f"{flag} {missing}: no such file" in capsys.readouterr().err
