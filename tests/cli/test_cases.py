"""`sphverify cases export` / `cases check`: a code that is not Python, verified through files."""
import importlib
import json
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from sphverify import verify_operator
from sphverify.cli import main

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "my_sph_code"
EXPORT = ["cases", "export", "--kernel", "wendland-c2", "--dx-over-h", "0.5", "--h", "0.1", "0.05", "0.025"]


@pytest.fixture(scope="module")
def my_sph():
    sys.path.insert(0, str(EXAMPLE))
    try:
        return importlib.import_module("my_sph")
    finally:
        sys.path.remove(str(EXAMPLE))


def _particles(path):
    a = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return SimpleNamespace(**{c: a[:, k].copy() for k, c in enumerate(path.read_text().split("\n", 1)[0].split(","))})


def _code_through_csv(cases, results, wall, my_sph):
    """A C++ code would do this: read each case's CSV files (no sphverify), write L u, one value per line."""
    manifest = json.loads((cases / "manifest.json").read_text())
    for entry in manifest["cases"]:
        s = dict(line.split(",") for line in (cases / entry["csv"]["scalars"]).read_text().split()[1:])
        s = {k: float(v) for k, v in s.items()}
        case = SimpleNamespace(fluid=_particles(cases / entry["csv"]["fluid"]),
                               wall=_particles(cases / entry["csv"]["wall"]), h=s["h"], eta2=s["eta2"],
                               Uw=s["Uw"], wall_y=s["wall_plane"], period=s["period"] or None)
        L = my_sph.laplacian(case, wall)
        (results / entry["result"]).write_text("".join(f"{v:.17g}\n" for v in L))


def test_round_trip_prints_the_verdicts_of_the_python_operator(tmp_path, my_sph, capsys):
    cases, results = tmp_path / "cases", tmp_path / "results"
    assert main([*EXPORT, "--out", str(cases)]) == 0
    out = capsys.readouterr().out
    assert "wrote 9 cases" in out and "linear_h0.05.txt" in out and "in the order of fluid.csv" in out
    results.mkdir()
    _code_through_csv(cases, results, "asm", my_sph)
    assert main(["cases", "check", str(cases), str(results)]) == 0
    printed = capsys.readouterr().out
    direct = str(verify_operator(lambda case: my_sph.laplacian(case, "asm"), kernel="wendland-c2",
                                 h=(0.1, 0.05, 0.025)))
    assert "behaves like gp-asm × mvt" in printed.splitlines()[0]
    assert printed.splitlines()[0].split(":", 1)[1] == direct.splitlines()[0].split(":", 1)[1]
    assert printed.splitlines()[1:] == direct.splitlines()[1:]          # every table row and verdict the same
    assert "converges at order inf" in printed
    assert main(["cases", "check", str(cases), str(results), "--behaves-like", "gp-asm", "--operator", "mvt"]) == 0
    capsys.readouterr()
    assert main(["cases", "check", str(cases), str(results), "--behaves-like", "gp-u0m"]) == 1
    assert "does not behave like gp-u0m" in capsys.readouterr().out
    assert main(["cases", "check", str(cases), str(results), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["behaves_like"]["wall"] == "gp-asm" and data["name"] == f"results in {results}"
    assert main(["cases", "check", str(cases), str(results), "--format", "markdown"]) == 0
    assert "gp-asm × mvt" in capsys.readouterr().out


def test_results_in_the_export_directory(tmp_path, my_sph, capsys):
    cases = tmp_path / "cases"
    assert main(["cases", "export", "--kernel", "wendland-c2", "--h", "0.1", "0.05", "--fields", "linear",
                 "--periodic", "--Uw", "0.25", "--out", str(cases)]) == 0
    _code_through_csv(cases, cases, "morris", my_sph)
    capsys.readouterr()
    assert main(["cases", "check", str(cases)]) == 0          # RESULTS defaults to DIR
    printed = capsys.readouterr().out
    assert "periodic strip" in printed and "Uw = 0.25" in printed


@pytest.mark.parametrize("argv, message", [
    (["--h", "0.1", "-0.05"], "`h` must be > 0"),
    (["--h", "0.1"], "`h` must have at least 2 points"),
    (["--dx-over-h", "2"], "`dx_over_h` must be in (0, 1]"),
    (["--margin", "0.5"], "`margin` must be >= 1"),
    (["--eta2", "-1"], "`eta2` must be >= 0"),
])
def test_bad_options_exit_2_before_any_file_is_written(tmp_path, argv, message, capsys):
    out = tmp_path / "cases"
    assert main(["cases", "export", "--kernel", "wendland-c2", *argv, "--out", str(out)]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_unknown_ids_and_missing_options_are_refused_by_argparse(tmp_path, capsys):
    for argv in (["--kernel", "gauss"], ["--kernel", "wendland-c2", "--fields", "cubic"], []):
        with pytest.raises(SystemExit) as exc:
            main(["cases", "export", *argv, "--out", str(tmp_path / "x")])
        assert exc.value.code == 2
    assert "wendland-c2" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_non_empty_directory_and_missing_results(tmp_path, capsys):
    (tmp_path / "mine.txt").write_text("x")
    assert main([*EXPORT, "--fields", "linear", "--out", str(tmp_path)]) == 2
    assert "not empty" in capsys.readouterr().err
    assert main([*EXPORT, "--fields", "linear", "--out", str(tmp_path), "--force"]) == 0
    capsys.readouterr()
    assert main(["cases", "check", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("sphverify: error: missing result of case linear_h0.1 (field 'linear', h = 0.1)")
    assert main(["cases", "check", str(tmp_path / "nowhere")]) == 2
    assert "is not a directory" in capsys.readouterr().err
    assert main(["cases", "check", str(tmp_path), "--operator", "mvt"]) == 2
    assert "`--operator` needs `--behaves-like`" in capsys.readouterr().err
