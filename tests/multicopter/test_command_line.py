"""The `multicopter` command line: the list of commands."""

import pytest

from multicopter.cli import main


def test_top_level_help_lists_every_command_with_its_own_line(capsys):
    """A help line with a literal % (simulate's "63 % rise time") is printed as written, not
    %-formatted by argparse into its action's dict."""
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert "63 % rise time" in out
    assert "option_strings" not in out
    for command in ("reproduce", "optimize", "simulate", "export", "audit", "explain"):
        assert command in out
