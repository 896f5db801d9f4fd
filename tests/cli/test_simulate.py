"""The ``simulate`` sub-command, on a parser built here (the main CLI wires it in separately)."""
import argparse
import json

import pytest

from sphverify.cli.simulate import add_parser as add_simulate_parser


def _parser():
    p = argparse.ArgumentParser(prog="sphverify")
    add_simulate_parser(p.add_subparsers(dest="command", required=True))
    return p


def test_simulate_command_prints_json_summary(capsys):
    args = _parser().parse_args(["simulate", "couette", "--h", "0.1", "--t-end", "0.4",
                                 "--kernel", "gaussian", "--json"])
    assert args.run(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["steps"] == 10 and abs(out["deviation"]) < 1e-13
    assert out["kinetic_energy_exact"] == pytest.approx(1.0 / 3.0)


def test_simulate_command_prints_text_summary(capsys):
    args = _parser().parse_args(["simulate", "couette", "--wall", "gp-u0m", "--h", "0.1", "--t-end", "4.0"])
    assert args.run(args) == 0
    text = capsys.readouterr().out
    assert "bulk bias" in text and "E_k(nu t/B^2 = 0.1)" in text


def test_simulate_command_refuses_wall_none():
    with pytest.raises(SystemExit):
        _parser().parse_args(["simulate", "couette", "--wall", "none"])


@pytest.mark.parametrize("solver", ["particles", "rows"])
def test_simulate_command_runs_the_chosen_solver(capsys, solver):
    args = _parser().parse_args(["simulate", "poiseuille", "--h", "0.1", "--t-end", "0.5", "--json",
                                 "--solver", solver])
    assert args.run(args) == 0
    assert json.loads(capsys.readouterr().out)["solver"] == solver


def test_simulate_command_takeda_integral(capsys):
    args = _parser().parse_args(["simulate", "couette", "--wall", "takeda", "--takeda", "integral",
                                 "--h", "0.1", "--t-end", "0.5", "--json"])
    assert args.run(args) == 0
    out = json.loads(capsys.readouterr().out)
    # the boundary integral is not exact on the linear profile at dx/h = 0.5 (the image sum is)
    assert out["solver"] == "rows" and 1e-6 < abs(out["deviation"]) < 1e-2
