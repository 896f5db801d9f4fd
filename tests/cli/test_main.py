"""`sphverify --help` and every sub-command's `--help`, from ``sphverify.cli``."""
import subprocess
import sys

import pytest

from sphverify.cli import COMMANDS, main

SUBCOMMANDS = ("laplacian", "reproduce", "simulate", "bench", "stress", "cases")


def test_every_subcommand_has_a_module_with_add_parser():
    assert [m.__name__.rsplit(".", 1)[1] for m in COMMANDS] == list(SUBCOMMANDS)
    assert all(callable(m.add_parser) for m in COMMANDS)


@pytest.mark.parametrize("argv", [[]] + [[c] for c in SUBCOMMANDS])
def test_help_exits_0(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        main([*argv, "--help"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.startswith("usage: sphverify")


def test_python_dash_m_runs_the_command_line():
    done = subprocess.run([sys.executable, "-m", "sphverify.cli", "--help"], capture_output=True,
                          text=True, check=False)
    assert done.returncode == 0
    for command in SUBCOMMANDS:
        assert command in done.stdout
