"""sphverify's own time for one verify_operator run (pytest --benchmark-only -p no:xdist).

Target (issue 12): <= 2 s per verification on the default ladder (3 h x 3 fields, the
fingerprints of every built-in wall x operator included) after numba warm-up, on top of the
user's operator calls. The operator timed here returns precomputed values (a dictionary look-up),
so the time is sphverify's: building the cases, checking the output, the references, the
identification, the verdicts and norms; ``with_tables`` adds printing the report, which
computes the continuous Laplacian of the nearest model.
"""
import numpy as np
import pytest

from sphverify.verification.operator_check import ReferenceOperator, verify_operator


class _Precomputed:
    """The values of a reference operator, computed once per (field, h) before timing."""

    def __init__(self, wall, operator):
        self.ref = ReferenceOperator(wall, operator)
        self.cache = {}

    def __call__(self, case):
        key = (case.field.id, round(case.h, 12), case.period)
        if key not in self.cache:
            self.cache[key] = self.ref(case)
        return self.cache[key]


@pytest.mark.parametrize("with_tables", [False, True])
@pytest.mark.parametrize("kernel", ["wendland-c2", "gaussian"])
def test_verify_operator(benchmark, kernel, with_tables):
    op = _Precomputed("gp-u0m", "mvt")

    def run():
        rep = verify_operator(op, kernel=kernel)
        if with_tables:
            str(rep)
        return rep

    run()   # numba warm-up and the precomputed values
    rep = benchmark.pedantic(run, rounds=5, iterations=1, warmup_rounds=1)
    benchmark.extra_info["deviation"] = rep.behaves_like.deviation
    assert rep.behaves_like.matched and benchmark.stats["max"] <= 2.0
    assert np.isfinite(rep.shear_defect("linear", 0.05))
