"""The levels of ``sphverify stress`` (``sphverify.experiments.stress_run``): the plan is checked before any run."""
import pytest

from sphverify.errors import InputError
from sphverify.experiments.stress_run import STRESS_LEVELS, StressRun, plan_stress, run_stress
from sphverify.kernels import KERNELS


def test_plan_refuses_unknown_levels_and_solvers_by_name():
    with pytest.raises(InputError, match="`level`; valid: tiny, quick, full"):
        plan_stress("medium")
    with pytest.raises(InputError, match="unknown solver 'grid' for `solvers`"):
        plan_stress("tiny", solvers=("rows", "grid"))


def test_plan_grids_name_every_kernel_where_the_level_says_all():
    plan = plan_stress("full")
    assert plan.solvers == ("rows", "particles") and plan.disorder
    for solver in plan.solvers:
        assert STRESS_LEVELS["full"]["maps"][solver]["kernels"] is None
        assert plan.grid(solver)["kernels"] == tuple(KERNELS.ids())


def test_run_without_studies_writes_nothing_and_lays_out_stress_json():
    # one tiny rows map, in memory only (no directory), no disorder studies
    run = run_stress(plan_stress("tiny", solvers=("particles",), disorder=False))
    assert isinstance(run, StressRun) and run.disorder is None and run.few_neighbours is None
    data = run.as_dict()
    assert list(data) == ["level", "seconds", "stability"] and list(data["stability"]) == ["particles"]
    assert data["stability"]["particles"] == run.stability["particles"].as_dict()
