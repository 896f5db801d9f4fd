"""Lattice geometry, cell-linked lists with the periodic wrap, compiled vs pure-Python loop."""
import numpy as np
import pytest

from sphverify.errors import InputError
from sphverify.fields import Couette, Quadratic
from sphverify.kernels import KERNELS
from sphverify.solver._neighbours_jit import sort_into_cells
from sphverify.solver._viscous_jit import laplacian_sources
from sphverify.solver._walls_jit import build_sources
from sphverify.solver.discrete import Channel, discrete_laplacian
from sphverify.solver.lattice import Lattice


def test_fluid_particles_sit_at_half_integer_lattice_points():
    lat = Lattice(h=0.1, dx=0.05, support=3.0)
    x, y, row = lat.fluid()
    assert (lat.nx, lat.ny, x.size) == (40, 20, 800)
    assert lat.volume == pytest.approx(0.0025, rel=1e-15)
    np.testing.assert_allclose(np.unique(y), (np.arange(20) + 0.5) * 0.05, rtol=0, atol=1e-15)
    np.testing.assert_allclose(np.unique(x), -1.0 + (np.arange(40) + 0.5) * 0.05, rtol=0, atol=1e-15)
    assert np.all(y == lat.y_rows[row])


def test_ffp_rows_fill_the_support_beyond_each_wall():
    lat = Lattice(h=0.1, dx=0.05, support=3.0)
    x, y, kind = lat.ffp_rows()
    bottom, top = np.unique(y[kind == 1]), np.unique(y[kind == 2])
    np.testing.assert_allclose(bottom, -(np.arange(6)[::-1] + 0.5) * 0.05, atol=1e-15)   # 6 rows: 5.5 dx < 3h
    np.testing.assert_allclose(top, 1.0 + (np.arange(6) + 0.5) * 0.05, atol=1e-15)
    assert x.size == 2 * 6 * 40


def test_cells_are_at_least_one_interaction_radius_wide():
    for h, support in ((0.1, 3.0), (0.05, 2.0), (0.1, np.inf)):
        lat = Lattice(h=h, dx=0.5 * h, support=support)
        xmin, ymin, wx, wy, ncx, ncy = lat.grid()
        assert wx >= lat.reach and wy >= lat.reach and ncx >= 3
        assert ymin < -lat.reach and ymin + ncy * wy > lat.B + lat.reach


def test_counting_sort_groups_sources_by_cell():
    rng = np.random.default_rng(1)
    sx, sy = rng.uniform(-1, 1, 500), rng.uniform(-0.3, 1.3, 500)
    order, start = sort_into_cells(sx, sy, -1.0, -0.35, 2.0 / 6, 0.3, 6, 6)
    assert sorted(order) == list(range(500))
    cx = np.minimum(((sx - -1.0) / (2.0 / 6)).astype(int), 5)
    cy = np.minimum(((sy + 0.35) / 0.3).astype(int), 5)
    cell = cy * 6 + cx
    for c in range(36):
        assert set(order[start[c]:start[c + 1]]) == set(np.flatnonzero(cell == c))


def brute_force(field, wall, op, kernel_id, h, ratio, shift):
    """O(N^2) numpy evaluation with the minimum-image convention in x (independent of the cell lists)."""
    k = KERNELS.resolve(kernel_id)
    lat = Lattice(h=h, dx=ratio * h, support=k.support)
    x, y, row = lat.fluid()
    x = x + shift[row]
    u = field.value(y)
    near_b, near_t = y < lat.reach, lat.B - y < lat.reach
    gx = np.concatenate([x[near_b], x[near_t]])
    gy = np.concatenate([-y[near_b], 2 * lat.B - y[near_t]])
    gd = np.concatenate([y[near_b], lat.B - y[near_t]])
    gu = np.concatenate([u[near_b], u[near_t]])
    guw = np.concatenate([np.zeros(near_b.sum()), np.full(near_t.sum(), field.value(lat.B))])
    gbottom = np.concatenate([np.ones(near_b.sum(), bool), np.zeros(near_t.sum(), bool)])
    sx, sy = np.concatenate([x, gx]), np.concatenate([y, gy])
    dxm = x[:, None] - sx[None, :]
    dxm -= lat.L * np.round(dxm / lat.L)
    dym = y[:, None] - sy[None, :]
    r = np.hypot(dxm, dym)
    keep = (r > 0) & (r * r < lat.r2_open)
    rr = np.where(keep, r, h)
    w = np.where(keep, k.dwds_over_s(rr, h) * (1.0 if op == "mvt" else dxm**2 / rr**2), 0.0)
    ua = u[:, None]
    da = np.where(gbottom[None, :], y[:, None], lat.B - y[:, None])
    if wall == "gp-asm":
        ut = np.broadcast_to(2 * guw - gu, (y.size, gu.size))
    elif wall == "takeda":
        ut = guw[None, :] - gd[None, :] / da * (ua - guw[None, :])
    else:
        ut = np.broadcast_to(guw, (y.size, gu.size))
    diff = np.concatenate([np.broadcast_to(ua, (y.size, y.size)) - u[None, :], ua - ut], axis=1)
    c = 2.0 if op == "mvt" else 8.0
    return c * lat.volume * np.sum(w * diff, axis=1).reshape(lat.ny, lat.nx)


@pytest.mark.parametrize("wall", ["gp-asm", "gp-u0m", "takeda"])
@pytest.mark.parametrize("op", ["mvt", "mcgvt"])
def test_cell_lists_match_brute_force_on_a_randomly_sheared_lattice(wall, op):
    rng = np.random.default_rng(7)
    shift = rng.uniform(-1.0, 1.0, 20)
    field = Quadratic() + Couette()
    _, v = discrete_laplacian(field, wall, op, "gaussian3", 0.1, 0.5, row_shift=shift)
    ref = brute_force(field, wall, op, "gaussian3", 0.1, 0.5, shift)
    np.testing.assert_allclose(v, ref, rtol=0, atol=1e-11 * np.abs(ref).max())


def test_compiled_pair_loop_matches_its_python_function():
    ch = Channel("takeda", "mcgvt", "wendland-c2", 0.25, 0.5, L=3.0, B=1.0)
    lat = ch.lattice
    x, y, _ = lat.fluid()
    x = x + 0.37 * y          # sheared
    u = Quadratic().value(y)
    sx, sy, su, sd, kind = build_sources(ch.wall.code, x, y, u, lat.B, lat.reach, *ch.ffp, 0.0, 0.2)
    xmin, ymin, wx, wy, ncx, ncy = lat.grid()
    order, start = sort_into_cells(sx, sy, xmin, ymin, wx, wy, ncx, ncy)
    outs = []
    for fn in (laplacian_sources, laplacian_sources.py_func):
        out, flux = np.empty(x.size), np.zeros(2)
        fn(x.size, sx[order], sy[order], su[order], sd[order], kind[order], order, start, ch.geometry, ch.pair,
           ch.walls(0.0, 0.2), out, flux)
        outs.append((out, flux))
    np.testing.assert_allclose(outs[0][0], outs[1][0], rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(outs[0][1], outs[1][1], rtol=1e-13, atol=1e-12)


@pytest.mark.parametrize("kwargs", [dict(dx=0.03), dict(dx=0.05, L=2.01), dict(h=0.0), dict(dx=-1.0)])
def test_lattice_rejects_bad_geometry(kwargs):
    args = dict(h=0.1, dx=0.05, support=3.0)
    args.update(kwargs)
    with pytest.raises(InputError):
        Lattice(**args)
