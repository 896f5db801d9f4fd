"""The report fixtures (a tiny quick report, a private copy of it, a count of computed cases)."""
from _report_fixtures import LADDER, base_report, count_computed, report_copy  # noqa: F401
