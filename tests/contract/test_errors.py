"""A UsageError is the user's to fix: the command line ends with exit code 2 and its message,
never a traceback."""

import pytest

from agent.cli import main


def test_a_usage_error_exits_2_with_its_message_and_no_traceback(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["report", str(tmp_path)])  # no table.md there: the report command's UsageError
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err == f"freeway report: error: no table.md in {tmp_path}\n"
    assert "Traceback" not in err
