"""The ``reproduce`` sub-command: exit codes, messages, parallel runs."""
import json

import pytest

from sphverify.reports import cases
from sphverify.cli import main

LADDER = ["0.1", "0.05"]  # the ladder of the `base_report` fixture (conftest.py)


@pytest.fixture
def no_computation(monkeypatch):
    """Fail the test if any case is computed (bad input must be refused before)."""
    def refuse(case):
        raise AssertionError(f"computed {case.label()} despite bad input")

    monkeypatch.setattr(cases, "compute_case", refuse)


def test_unknown_level_lists_the_valid_ones(capsys, tmp_path, no_computation):
    with pytest.raises(SystemExit) as exc:
        main(["reproduce", "--level", "medium", "--out", str(tmp_path / "r")])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "invalid choice: 'medium'" in err and "'quick'" in err and "'full'" in err
    assert not (tmp_path / "r").exists()


def test_unknown_level_from_python_lists_the_valid_ones(tmp_path, no_computation):
    from sphverify import InputError
    from sphverify.reports.reproduce import reproduce

    with pytest.raises(InputError, match="unknown level 'medium' for `--level`; valid: quick, full"):
        reproduce(tmp_path / "r", level="medium")


def test_output_under_a_regular_file_is_refused_before_computing(capsys, tmp_path, no_computation):
    blocker = tmp_path / "file.txt"
    blocker.write_text("not a directory")
    status = main(["reproduce", "--out", str(blocker / "report"), "--ladder", *LADDER])
    assert status == 2
    err = capsys.readouterr().err
    assert err.startswith("sphverify: error: output directory `--out`")
    assert "cannot be written" in err and str(blocker / "report") in err


@pytest.mark.parametrize("argv, message", [
    (["--jobs", "0"], "`--jobs` must be an integer >= 1, got 0"),
    (["--ladder", "0.1"], "`ladder` needs at least two distinct finite h > 0"),
    (["--ladder", "0.1", "-0.05"], "`ladder` needs at least two distinct finite h > 0"),
    (["--redraw", "--skip-solver"], "`--redraw`: 32 of the cases have no stored result"),
])
def test_bad_options_exit_2_with_a_message(argv, message, capsys, tmp_path, no_computation):
    argv = ["reproduce", "--out", str(tmp_path / "r")] + (
        argv if "--ladder" in argv else argv + ["--ladder", *LADDER])
    assert main(argv) == 2
    assert message in capsys.readouterr().err


def test_scheduler_without_dask_says_what_to_install(capsys, tmp_path, monkeypatch,
                                                     no_computation):
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    status = main(["reproduce", "--out", str(tmp_path / "r"), "--ladder", *LADDER,
                   "--scheduler", "tcp://127.0.0.1:1"])
    assert status == 2
    assert "pip install 'sphverify[dask]'" in capsys.readouterr().err


def test_interrupt_exits_130_and_says_how_to_continue(capsys, tmp_path, monkeypatch):
    real, done = cases.compute_case, []

    def interrupted(case):
        if len(done) == 3:
            raise KeyboardInterrupt
        done.append(case)
        return real(case)

    monkeypatch.setattr(cases, "compute_case", interrupted)
    status = main(["reproduce", "--out", str(tmp_path / "r"), "--ladder", *LADDER, "--skip-solver"])
    assert status == 130
    assert "interrupted; 3 finished case(s) are kept" in capsys.readouterr().err


def test_cached_run_prints_a_verdict_per_claim(base_report, report_copy, capsys):
    _, result = base_report
    assert main(["reproduce", "--out", str(report_copy), "--ladder", *LADDER, "--skip-solver"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[-1].startswith("# cases: 0 computed, 32 cached, 0 failed")
    verdicts = dict(line.split(None, 1) for line in lines[:-1])
    assert verdicts == {k: o.status for k, o in result.outcomes.items()}


def test_jobs_2_runs_on_a_spawned_pool_and_matches_the_serial_run(base_report, tmp_path, capsys):
    out_serial, _ = base_report
    out = tmp_path / "r"
    assert main(["reproduce", "--out", str(out), "--ladder", *LADDER, "--jobs", "2",
                 "--skip-solver"]) == 0
    assert "# cases: 32 computed, 0 cached" in capsys.readouterr().out
    for path in (out / "results").glob("*.json"):
        mine = json.loads(path.read_text())
        serial = json.loads((out_serial / "results" / path.name).read_text())
        assert mine["case"] == serial["case"]
        assert mine["result"]["value"] == pytest.approx(serial["result"]["value"], rel=1e-12,
                                                         abs=1e-12)


def test_laplacian_subcommand_is_unchanged(capsys):
    assert main(["laplacian", "--field", "quadratic", "--wall", "gp-u0m", "--kernel", "gaussian",
                 "--h", "0.05", "--points", "3"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "# mvt / gp-u0m / gaussian, field quadratic, h = 0.05, Uw = 0"
    assert lines[1].split() == ["y/h", "computed", "exact", "error"]
    assert lines[2].split()[:3] == ["0.0000", "0.5", "1"]  # the paper's U0M wall value
