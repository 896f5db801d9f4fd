"""`sphverify laplacian`: the table, --json and bad input."""
import json
import math

import pytest
from scipy.special import erfc

from sphverify.cli import main


def test_table_of_the_readme_command(capsys):
    assert main(["laplacian", "--field", "quadratic", "--wall", "gp-u0m", "--operator", "mvt",
                 "--kernel", "gaussian", "--h", "0.05"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[1].split() == ["y/h", "computed", "exact", "error"]
    rows = [list(map(float, l.split())) for l in lines[2:]]
    assert len(rows) == 17 and rows[0][:3] == [0.0, 0.5, 1.0]
    for a, value, exact, err in rows:     # closed form of the MVT/U0M quadratic profile
        want = 1 + a * math.exp(-a * a) / math.sqrt(math.pi) - (0.5 + a * a) * erfc(a)
        # the error column is printed with 4 significant digits
        assert abs(value - want) < 1e-9 and exact == 1.0 and abs(err - (want - 1)) <= 5e-4 * abs(err) + 1e-12


def test_json_output(capsys):
    assert main(["laplacian", "--field", "linear", "--wall", "gp-asm", "--kernel", "wendland-c2",
                 "--h", "0.1", "--points", "5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["y"]) == 5 and max(abs(v) for v in out["value"]) < 1e-12


@pytest.mark.parametrize("argv, message", [
    (["--h", "-0.1"], "`h` must be finite and > 0"),
    (["--points", "0"], "`--points`"),
    (["--y-max", "nan"], "`--y-max`"),
    (["--wall", "takeda", "--Uw", "0.3"], "slip"),
])
def test_bad_input_exits_2_with_a_message(argv, message, capsys):
    assert main(["laplacian", *argv]) == 2
    assert message in capsys.readouterr().err


def test_unknown_id_lists_the_valid_ones(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["laplacian", "--kernel", "gauss"])
    assert exc.value.code == 2
    assert "cubic-spline" in capsys.readouterr().err
