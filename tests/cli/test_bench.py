"""`sphverify bench`: work-precision diagram and table from pytest-benchmark JSON."""
import json

import pytest

from sphverify.cli import main


def _fake_json(tmp_path):
    rows = []
    for method, pts in {"auto": [(1e-4, 0.002), (1e-10, 0.005)], "gauss": [(1e-6, 0.001), (1e-14, 0.004)]}.items():
        for i, (err, t) in enumerate(pts):
            rows.append({"name": f"test_wp[{method}-{i}]", "group": None, "stats": {"mean": t},
                         "extra_info": {"method": method, "kernel": "gaussian3", "error": err}})
    rows.append({"name": "test_no_error", "group": None, "stats": {"mean": 0.01}, "extra_info": {}})
    p = tmp_path / "bench.json"
    p.write_text(json.dumps({"benchmarks": rows}))
    return p


def test_bench_writes_diagram_and_table(tmp_path):
    out = tmp_path / "out"
    assert main(["bench", str(_fake_json(tmp_path)), "--out", str(out)]) == 0
    assert (out / "work_precision.png").stat().st_size > 1000
    md = (out / "work_precision.md").read_text()
    assert "| `test_wp[auto-1]` | gaussian3 | auto | 5.000 | 1.00e-10 |" in md
    assert "test_no_error" in md


@pytest.mark.parametrize("content, match", [(None, "does not exist"), ("{not json", "not JSON"),
                                            ('{"x": 1}', "not pytest-benchmark output")])
def test_bench_rejects_bad_json(tmp_path, capsys, content, match):
    p = tmp_path / "b.json"
    if content is not None:
        p.write_text(content)
    assert main(["bench", str(p), "--out", str(tmp_path / "o")]) == 2
    assert match in capsys.readouterr().err
