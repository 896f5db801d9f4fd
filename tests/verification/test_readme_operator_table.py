"""The report table in README.md ("Verify your own SPH code") is what verify_operator prints today.

The README shows ``print(report)`` for the worked example's ASM ghosts
(``examples/my_sph_code``), between the markers below. The table is regenerated with

    SPHVERIFY_UPDATE_README=1 python -m pytest tests/verification/test_readme_operator_table.py

and this test fails when the README's table differs from the report: in any word, or in any
number beyond the rounding of its printed digits (numbers below 1e-12 in magnitude, round-off of
an exact operator, count as equal to each other, so the check does not depend on the platform's
last bits).
"""
import functools
import importlib.util
import math
import os
import re
from pathlib import Path

import pytest

from sphverify import verify_operator

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
BEGIN = "<!-- verify-operator-table:begin -->"
END = "<!-- verify-operator-table:end -->"
UPDATE = "SPHVERIFY_UPDATE_README"
_NUMBER = re.compile(r"([-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?|[-+]?inf)")


@functools.lru_cache(maxsize=1)
def _my_sph():
    spec = importlib.util.spec_from_file_location("my_sph", ROOT / "examples" / "my_sph_code" / "my_sph.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def my_operator(case):                          # the README's operator: the example's ASM ghosts
    return _my_sph().laplacian(case, "asm")


def _report_text() -> str:
    report = verify_operator(my_operator, kernel="wendland-c2", dx_over_h=0.5, h=(0.1, 0.05, 0.025))
    return str(report)


def _block(text: str) -> tuple:
    start, end = text.find(BEGIN), text.find(END)
    if start < 0 or end < start:
        pytest.fail(f"README.md lacks the markers {BEGIN} ... {END}")
    return start + len(BEGIN), end


def _tokens(text: str) -> list:
    parts = _NUMBER.split(text)
    out = []
    for k, p in enumerate(parts):
        if k % 2:
            out.append(float(p))
        else:
            words = "".join(p.split())
            if words:
                out.append(words)
    return out


def _same(a, b) -> bool:
    if a == b:
        return True
    if isinstance(a, float) and isinstance(b, float) and math.isfinite(a) and math.isfinite(b):
        if abs(a) < 1e-12 and abs(b) < 1e-12:
            return True
        return abs(a - b) <= 2e-2 * max(abs(a), abs(b))      # the last printed digit (3 significant digits)
    return a == b


def test_readme_table_is_the_report_of_the_worked_example():
    table = _report_text()
    text = README.read_text(encoding="utf-8")
    i, j = _block(text)
    if os.environ.get(UPDATE):
        README.write_text(text[:i] + f"\n```text\n{table}\n```\n" + text[j:], encoding="utf-8")
        text = README.read_text(encoding="utf-8")
        i, j = _block(text)
    shown = text[i:j]
    a, b = _tokens(shown.replace("```text", "").replace("```", "")), _tokens(table)
    where = next((k for k, (x, y) in enumerate(zip(a, b)) if not _same(x, y)), None)
    if where is None and len(a) == len(b):
        return
    k = min(len(a), len(b)) if where is None else where
    pytest.fail(f"README.md's report table differs from verify_operator's output at token {k}: README "
                f"{a[k:k + 6]!r}, report {b[k:k + 6]!r} (regenerate: {UPDATE}=1 python -m pytest {Path(__file__).name})")


def test_token_comparison_tells_a_changed_table():
    """The comparison itself: rounding of the last digit passes, a changed word or value fails."""
    assert all(map(_same, _tokens("dev 1.63e+00 ok 3.5e-15 order inf"), _tokens("dev   1.64e+00 ok 0 order inf")))
    assert not _same(float("inf"), 1e300)
    a, b = _tokens("gp-asm × mvt 0.109"), _tokens("gp-u0m × mvt 0.109")
    assert not all(map(_same, a, b))
    assert not all(map(_same, _tokens("shear 0.5"), _tokens("shear 0.25")))
