"""Fixtures of the report tests (tests/reports and tests/cli): one shared tiny report.

Imported by ``tests/reports/conftest.py`` and ``tests/cli/conftest.py``.
"""
import shutil

import pytest

from sphverify.reports.reproduce import reproduce

#: The tiny ladder of the report tests: two h are enough for every fit and figure.
LADDER = (0.1, 0.05)


@pytest.fixture(scope="session")
def base_report(tmp_path_factory):
    """One serial quick run on the tiny ladder, shared read-only by the tests."""
    out = tmp_path_factory.mktemp("report") / "rep"
    result = reproduce(out, ladder=LADDER, solver=False)
    return out, result


@pytest.fixture
def report_copy(base_report, tmp_path):
    """A private copy of the base report's directory (tests that edit or rerun it)."""
    out = tmp_path / "rep"
    shutil.copytree(base_report[0], out)
    return out


@pytest.fixture
def count_computed(monkeypatch):
    """Count the cases computed in this process (wraps ``cases.compute_case``)."""
    from sphverify.reports import cases

    calls = []
    real = cases.compute_case

    def counting(case):
        calls.append(case.key)
        return real(case)

    monkeypatch.setattr(cases, "compute_case", counting)
    return calls
