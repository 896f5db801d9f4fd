"""The protocol's cases: geometry, read-only fresh arrays, probes, open and periodic strips."""
import math

import numpy as np
import pytest

from sphverify.errors import InputError
from sphverify.verification.operator_case import OperatorCase, _strip, operator_case


@pytest.mark.parametrize("kernel, R", [("wendland-c2", 4), ("gaussian", 12)])
@pytest.mark.parametrize("periodic", [False, True])
def test_geometry_follows_the_protocol(kernel, R, periodic):
    h, r = 0.05, 0.5
    c = operator_case("quadratic", kernel=kernel, h=h, dx_over_h=r, Uw=0.3, rho0=2.0, periodic=periodic)
    dx = r * h
    assert isinstance(c, OperatorCase)
    assert c.dx == pytest.approx(dx) and c.radius == pytest.approx(R * dx) and c.wall_y == 0.0
    i = np.rint(c.fluid.x / dx)
    j = c.fluid.y / dx - 0.5
    assert np.allclose(i * dx, c.fluid.x, rtol=0, atol=1e-15) and np.allclose(j, np.rint(j), atol=1e-12)
    assert j.min() == pytest.approx(0.0)
    # fluid moves with Uw + f(y), at rest in y; volumes, masses, densities
    assert np.allclose(c.fluid.u, 0.3 + 0.5 * c.fluid.y**2, rtol=0, atol=1e-15)
    assert not c.fluid.v.any()
    assert np.all(c.fluid.volume == dx * dx) and np.all(c.fluid.mass == 2.0 * dx * dx) and np.all(c.fluid.rho == 2.0)
    # wall particles: k = 0 .. ceil(radius/dx) - 1 below the wall, at the wall velocity
    k = -c.wall.y / dx - 0.5
    assert sorted(set(np.rint(k).astype(int))) == list(range(R))
    assert np.all(c.wall.u == 0.3) and not c.wall.v.any()
    assert set(np.rint(c.wall.x / dx).astype(int)) == set(np.rint(c.fluid.x / dx).astype(int))
    # probes: the column x = 0, from dx/2 up to at least 3 radius, sorted by y
    yp = c.fluid.y[c.probe]
    assert np.all(c.fluid.x[c.probe] == 0.0) and yp[0] == pytest.approx(0.5 * dx)
    assert np.all(np.diff(yp) > 0) and yp[-1] >= 3 * c.radius - 1e-12
    assert np.allclose(np.diff(yp), dx)
    # the strip reaches margin * radius + dx beyond the highest probe in y
    assert c.fluid.y.max() >= yp[-1] + 2 * c.radius + dx - 1e-12
    if periodic:
        P = c.period
        assert P is not None and P >= 2 * 2.0 * c.radius - 1e-12
        assert math.isclose(P / dx, round(P / dx))
        assert c.fluid.x.min() == pytest.approx(-P / 2) and c.fluid.x.max() < P / 2
        assert c.fluid.x.max() == pytest.approx(P / 2 - dx)
    else:
        assert c.period is None
        assert c.fluid.x.max() >= 2 * c.radius + dx - 1e-12 and c.fluid.x.min() == -c.fluid.x.max()


def test_arrays_are_read_only_contiguous_and_fresh():
    a = operator_case("linear", kernel="wendland-c2", h=0.1)
    b = operator_case("linear", kernel="wendland-c2", h=0.1)
    for part in ("fluid", "wall"):
        for name in ("x", "y", "u", "v", "volume", "mass", "rho"):
            x, y = getattr(getattr(a, part), name), getattr(getattr(b, part), name)
            assert x.dtype == np.float64 and x.flags.c_contiguous and not x.flags.writeable
            assert not np.shares_memory(x, y) and np.array_equal(x, y)
    assert not a.probe.flags.writeable and a.probe.dtype == np.int64
    with pytest.raises(ValueError):
        a.fluid.u[0] = 1.0
    with pytest.raises(AttributeError):
        a.h = 0.2


def test_lattice_is_built_once_per_lattice():
    _strip.cache_clear()
    for h in (0.1, 0.05, 0.025):
        for f in ("linear", "sine"):
            operator_case(f, kernel="wendland-c2", h=h, dx_over_h=0.5)
    info = _strip.cache_info()
    assert info.misses == 1 and info.hits == 5


def test_slip_field_is_flagged():
    from sphverify.fields import Linear

    assert operator_case(Linear(offset=0.1), kernel="wendland-c2", h=0.1).slip
    assert not operator_case("linear", kernel="wendland-c2", h=0.1).slip


@pytest.mark.parametrize("kw, name", [
    (dict(h=-1.0), "h"), (dict(dx_over_h=1.5), "dx_over_h"), (dict(eta2=-0.1), "eta2"),
    (dict(rho0=0.0), "rho0"), (dict(margin=0.5), "margin"), (dict(periodic="yes"), "periodic"),
    (dict(kernel="nope"), "kernel"), (dict(perturbation=-0.1), "perturbation"), (dict(perturbation=1.5), "perturbation"),
    (dict(perturbation=math.nan), "perturbation"), (dict(seed=-1), "seed"), (dict(seed=1.5), "seed"),
    (dict(seed=True), "seed")])
def test_bad_arguments_are_named(kw, name):
    args = dict(kernel="wendland-c2", h=0.1) | kw
    with pytest.raises((InputError, TypeError), match=f"`{name}`"):
        operator_case("linear", **args)
