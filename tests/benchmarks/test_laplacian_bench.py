"""Run time of a 256-point continuous Laplacian profile (pytest --benchmark-only).

Targets (issue 2): under 10 ms per profile for the Gaussian, under 200 ms for
compact kernels, after numba warm-up. Each benchmark stores the error of what it
timed against a different method (``polar``, which uses no closed form: for the Gaussian
``auto`` is the closed form) and, beyond the kernel's support, against the exact value.
"""
import numpy as np
import pytest

import sphverify

WALLS = ["gp-asm", "gp-u0m", "ffp", "takeda", "none"]
H = 0.05
Y = np.linspace(0.0, 4.0 * H, 256)


@pytest.mark.parametrize("method", ["auto", "gauss"])
@pytest.mark.parametrize("kernel", ["gaussian", "wendland-c2"])
@pytest.mark.parametrize("op", ["mvt", "mcgvt"])
@pytest.mark.parametrize("wall", WALLS)
def test_profile_256(benchmark, wall, op, kernel, method):
    run = lambda: sphverify.laplacian("quadratic", wall, op, kernel, H, Y, method=method)
    run()  # numba warm-up
    out = benchmark.pedantic(run, rounds=20, iterations=1, warmup_rounds=2)
    assert np.all(np.isfinite(out))
    # the error of what was timed, against a different method (polar quadrature about the point,
    # no closed form) and, beyond the support, against the exact f'' = 1
    ref = sphverify.laplacian("quadratic", wall, op, kernel, H, Y, method="polar", tol=1e-13)
    far = Y >= sphverify.KERNELS.resolve(kernel).support * H
    err = float(np.max(np.abs(out - ref)))
    benchmark.extra_info.update(method=method, kernel=kernel, error=err, error_vs="polar, tol 1e-13",
                                max_bulk_error=float(np.max(np.abs(out[far] - 1.0))) if far.any() else None)
    assert err < 1e-9


# ---------------------------------------------------------------- work-precision (issue 5)
_WP_FIELD = sphverify.fields.SineSum([(0.4, 12.0, 0.0), (0.25, 27.0, 0.3)])


@pytest.mark.parametrize("tol", [1e-4, 1e-8, 1e-12])
@pytest.mark.parametrize("method", ["auto", "adaptive", "gauss-6", "gauss-10", "gauss-16"])
@pytest.mark.parametrize("kernel", ["gaussian", "gaussian3", "wendland-c2"])
def test_work_precision(benchmark, kernel, method, tol):
    name, _, n = method.partition("-")
    if name == "gauss" and tol != 1e-8:
        pytest.skip("fixed orders do not depend on tol")
    kw = dict(method=name, tol=tol, order=int(n) if n else None)
    Uw = float(_WP_FIELD.value(0.0))
    run = lambda: sphverify.laplacian(_WP_FIELD, "takeda", "mcgvt", kernel, H, Y, Uw, **kw)
    run()
    out = benchmark.pedantic(run, rounds=10, iterations=1, warmup_rounds=1)
    ref = sphverify.laplacian(_WP_FIELD, "takeda", "mcgvt", kernel, H, Y, Uw, method="gauss",
                              order=48, tol=1e-15)
    scale = np.abs(ref) + abs(_WP_FIELD.d1(0.0)) / H + np.max(np.abs(_WP_FIELD.d2(Y)))
    benchmark.extra_info.update(method=name, order=int(n) if n else None, tol=tol, kernel=kernel,
                                error=float(np.max(np.abs(out - ref) / scale)))
