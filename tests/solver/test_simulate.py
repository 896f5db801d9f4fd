"""Time stepping: the paper's Couette and Poiseuille findings, start-up against the series, bad input."""
import numpy as np
import pytest

from sphverify.errors import DivergedError, InputError
from sphverify.scenes import CouetteScene, PoiseuilleScene
from sphverify.solver.discrete import Channel
from sphverify import simulate
from sphverify.solver.stability import stability_bound

COUETTE, POISEUILLE = CouetteScene(), PoiseuilleScene()
H = 0.1
DT_C = 0.125 * H * H / COUETTE.nu        # 0.04


@pytest.mark.parametrize("wall", ["gp-asm", "takeda"])
def test_gp_asm_and_takeda_keep_couette_steady_with_untruncated_gaussian(wall):
    # the paper (V.D): both accept the linear profile exactly; with the untruncated Gaussian and
    # MVT this survives the shearing lattice (50 steps: the top row moves 2 = L). Each row sum
    # of a Gaussian is independent of the row's x-shift up to e^{-pi^2 (h/dx)^2} (Poisson
    # summation), so the ghost rows need not continue the sheared lattice.
    r = simulate("couette", wall, "mvt", kernel="gaussian", h=H, t_end=50 * DT_C)
    assert r.steps == 50
    assert np.abs(r.deviation).max() < 1e-13
    assert r.profile_error_linf < 1e-13
    assert r.wall_shear == pytest.approx((COUETTE.nu, COUETTE.nu), rel=1e-11)


@pytest.mark.parametrize("wall", ["gp-asm", "takeda"])
def test_mcgvt_loses_couette_exactness_on_the_sheared_lattice_even_with_the_gaussian(wall):
    # MCGVT weighs pairs by e_x^2 = dx^2 / r^2, which has poles at dx = +-i dy: a row sum then
    # depends on the row's shift at order e^{-2 pi dy / dx} (2e-3 for the nearest rows), so the
    # ghost rows, which keep their fluid particle's x, break the cancellation. Measured: 1.4e-4
    # (takeda) and 1.5e-4 (gp-asm) after 50 steps at h = 0.1; exact at step 1 (unsheared).
    one = simulate("couette", wall, "mcgvt", kernel="gaussian", h=H, t_end=DT_C)
    assert abs(one.deviation[-1]) < 1e-14
    r = simulate("couette", wall, "mcgvt", kernel="gaussian", h=H, t_end=50 * DT_C)
    assert 1e-5 < np.abs(r.deviation).max() < 1e-3


@pytest.mark.parametrize("wall", ["gp-asm", "takeda"])
def test_couette_exactness_with_gaussian3_is_lost_only_once_the_lattice_shears(wall):
    # step 1 evaluates on the unsheared lattice: exact. Later steps see pairs crossing q = 3,
    # where the truncated Gaussian's derivative jumps: measured |dev| ~ 1e-7 after 10 steps.
    one = simulate("couette", wall, "mvt", h=H, t_end=DT_C)
    assert abs(one.deviation[-1]) < 1e-14
    ten = simulate("couette", wall, "mvt", h=H, t_end=10 * DT_C)
    assert 1e-7 < np.abs(ten.deviation).max() < 1e-5      # measured 3.5e-6
    assert ten.profile_error_linf < 1e-5


def test_gp_asm_couette_with_gaussian3_stays_within_measured_drift_to_tau_1():
    r = simulate("couette", "gp-asm", "mvt", h=H, t_end=1.0 / COUETTE.nu)
    assert np.abs(r.deviation).max() < 1e-5          # measured 6.5e-6 by tau = 3
    assert r.profile_error_linf < 1e-5


@pytest.mark.parametrize("wall", ["gp-u0m", "ffp"])
def test_gp_u0m_and_ffp_lose_couette_energy(wall):
    r = simulate("couette", wall, "mvt", h=H, t_end=0.1 / COUETTE.nu)
    assert np.all(np.diff(r.kinetic_energy) < 0)
    assert r.deviation[-1] < -1e-2


def test_gp_u0m_initial_energy_slope_tends_to_minus_three_nu_over_b2():
    # continuum derivation: with U0M the top ghosts lack the ASM excess -a s (a = -Uw/B); their
    # deficit integrates over the wall layer to a/2 per unit area (the second-moment
    # normalisation of the operator), so dE/dt -> rho nu L Uw a / 2 and
    # d(E/E0)/dt -> -3 nu / B^2, independent of h, with an O(h) correction from both layers.
    slope0 = -3.0 * COUETTE.nu / COUETTE.B**2
    ratios = []
    for h in (0.1, 0.05, 0.025):
        r = simulate("couette", "gp-u0m", "mvt", h=h, t_end=0.125 * h * h / COUETTE.nu)
        ratios.append((r.kinetic_energy[1] - r.kinetic_energy[0]) / r.dt / r.kinetic_energy[0] / slope0)
    assert all(0.85 < q < 1.0 for q in ratios)
    assert ratios[0] < ratios[1] < ratios[2]
    extrapolated = 2 * ratios[2] - ratios[1]          # linear in h
    assert extrapolated == pytest.approx(1.0, abs=2e-3)


def test_stopping_criterion_is_the_papers_eq16():
    r = simulate("couette", "gp-u0m", "mvt", h=H)
    assert r.stopped_by == "criterion"
    e, e0, nc = r.kinetic_energy, r.kinetic_energy_exact, 10
    change = np.abs(e[nc:] - e[:-nc]) / e0
    assert change[-1] < 1e-5 and np.all(change[:-1] >= 1e-5)


def test_gp_asm_couette_stops_after_nc_steps():
    r = simulate("couette", "gp-asm", "mvt", kernel="gaussian", h=H)
    assert r.stopped_by == "criterion" and r.steps == 10


@pytest.mark.parametrize("wall, bound_tau01, bound_tau03", [
    ("gp-asm", 0.02, 0.02),       # measured 1.37 %, 1.41 % of U0
    ("takeda", 0.012, 0.013),     # measured 0.92 %, 1.05 %
    ("gp-u0m", 0.14, 0.20),       # measured 12.2 %, 18.6 %
])
def test_poiseuille_from_rest_matches_the_start_up_series(wall, bound_tau01, bound_tau03):
    s = POISEUILLE
    r = simulate("poiseuille", wall, "mvt", h=H, start="rest", t_end=0.3 / s.nu, save_times=[0.1 / s.nu])
    assert r.snapshot_times[0] == pytest.approx(0.1 / s.nu, abs=r.dt)
    e1 = np.abs(r.snapshots[0] - s.velocity(r.y, r.snapshot_times[0])).max() / s.U0
    e3 = r.profile_error_linf / s.U0
    np.testing.assert_allclose(r.u_exact, s.velocity(r.y, r.times[-1]), rtol=0, atol=1e-14)
    assert e1 < bound_tau01 and e3 < bound_tau03
    assert r.u_row_spread < 1e-12


def test_poiseuille_steady_asm_deviation_is_much_smaller_than_u0m():
    # the paper (V.E): ASM about ten times smaller than U0M; here at h = 0.1, tau = 0.1
    s = POISEUILLE
    asm = simulate("poiseuille", "gp-asm", "mvt", h=H, t_end=0.1 / s.nu).deviation[-1]
    u0m = simulate("poiseuille", "gp-u0m", "mvt", h=H, t_end=0.1 / s.nu).deviation[-1]
    assert 0 < asm < 0.025 and 0 < u0m          # both gain energy (ghosts faster than ASM's)
    assert 10 < u0m / asm < 25                  # measured 16.3 at h = 0.1


def test_poiseuille_wall_shear_from_the_ghost_force():
    # on the exact profile the ASM ghosts (odd continuation: curvature of the wrong sign) pull
    # with tau_w = 0.474 at h = 0.1 instead of G B / 2 (an O(h) deficit, measured); once the
    # discrete flow is steady, momentum balance (fluid-fluid pair forces cancel) forces
    # tau_bottom - tau_top = G B exactly, whatever the wall model.
    s = POISEUILLE
    r0 = simulate("poiseuille", "gp-asm", "mvt", h=H, t_end=0.125 * H * H / s.nu)
    assert r0.wall_shear_exact == pytest.approx((0.5, -0.5), rel=1e-14)
    assert 0.46 < r0.wall_shear[0] < 0.49
    r = simulate("poiseuille", "gp-asm", "mvt", h=H, t_end=1.0 / s.nu)
    assert r.wall_shear[0] == pytest.approx(-r.wall_shear[1], rel=1e-12)
    assert r.wall_shear[0] - r.wall_shear[1] == pytest.approx(s.G * s.B, abs=1e-4)   # e^{-pi^2} residue


@pytest.mark.parametrize("solver, where", [("particles", r"particle \d+"), ("rows", r"lattice row \d+")])
def test_non_finite_velocity_raises_naming_step_and_particle(solver, where):
    ch = Channel("gp-u0m", "mvt", "gaussian3", H, 0.5)
    c = 3.0 * stability_bound(ch).dt_factor_max
    with pytest.raises(DivergedError, match=r"step \d+ .*" + where):
        simulate("couette", "gp-u0m", "mvt", h=H, dt_factor=c, allow_unstable=True,
                 t_end=2000 * c * H * H * 32, solver=solver)


@pytest.mark.parametrize("kwargs, match", [
    pytest.param(dict(scene="cavity"), "unknown scene", id="unknown-scene"),
    pytest.param(dict(wall="none"), "none", id="wall-none"),
    pytest.param(dict(wall="gp"), "unknown wall", id="unknown-wall"),
    pytest.param(dict(operator="x"), "unknown operator", id="unknown-operator"),
    pytest.param(dict(kernel="x"), "unknown kernel", id="unknown-kernel"),
    pytest.param(dict(start="moving"), "unknown start", id="unknown-start"),
    pytest.param(dict(t_end=0.0), "`t_end`", id="t_end-zero"),
    pytest.param(dict(dt_factor=-0.1), "`dt_factor`", id="dt_factor-negative"),
    pytest.param(dict(dt_factor=0.6), "stability bound", id="dt_factor-unstable"),
    pytest.param(dict(dx_over_h=1.2), "dx_over_h", id="dx_over_h-above-1"),
    pytest.param(dict(dx_over_h=0.3), "B/dx", id="rows-not-integer"),
    pytest.param(dict(h=-0.1), "`h`", id="h-negative"),
    pytest.param(dict(eta2=-1.0), "eta2", id="eta2-negative"),
])
def test_simulate_bad_input_raises(kwargs, match):
    args = dict(scene="couette", wall="gp-asm", operator="mvt", h=H, t_end=DT_C)
    args.update(kwargs)
    with pytest.raises(InputError, match=match):
        simulate(**args)


def test_options_after_the_three_ids_are_keyword_only():
    # t_end and dt_factor swapped by position would run silently; they must be named
    with pytest.raises(TypeError, match="positional"):
        simulate("couette", "gp-asm", "mvt", "gaussian3", H, 0.5, "steady", 0.125, DT_C)
    with pytest.raises(TypeError, match="positional"):
        simulate("couette", "gp-asm", "mvt", "gaussian3")


def test_unstable_factor_is_accepted_with_allow_unstable():
    r = simulate("couette", "gp-asm", "mvt", h=H, t_end=0.6 * H * H * 32, dt_factor=0.6, allow_unstable=True)
    assert r.steps == 1


def test_run_from_rest_without_t_end_applies_the_criterion_after_tau_half():
    s = POISEUILLE
    r = simulate("poiseuille", "gp-asm", "mvt", h=H, start="rest")
    assert r.stopped_by == "criterion"
    assert r.times[-1] * s.nu / s.B**2 > 0.5
    # the exact profile of a rest start is the series at the final time
    np.testing.assert_allclose(r.u_exact, s.velocity(r.y, r.times[-1]), rtol=0, atol=1e-14)


def test_result_fields_and_summary():
    r = simulate("couette", "gp-u0m", "mvt", h=H, t_end=0.1 / COUETTE.nu, save_times=[0.0, 1.0])
    assert r.times.shape == r.kinetic_energy.shape == (r.steps + 1,)
    assert r.times[-1] == pytest.approx(0.1 / COUETTE.nu, rel=1e-12)
    assert r.kinetic_energy_exact == pytest.approx(1.0 / 3.0)
    assert r.kinetic_energy_exact_lattice == pytest.approx((1.0 / 3.0) * (1 - 1 / (4 * 20**2)), rel=1e-13)
    assert r.kinetic_energy[0] == pytest.approx(r.kinetic_energy_exact_lattice, rel=1e-14)
    assert r.y.shape == r.u.shape == r.u_exact.shape == (20,)
    assert r.snapshots.shape == (2, 20) and r.snapshot_times[0] == 0.0
    np.testing.assert_allclose(r.snapshots[0], r.y, rtol=0, atol=1e-15)   # t = 0: the steady profile
    assert r.energy_at(r.times[3]) == r.kinetic_energy[3]
    assert r.profile_error_linf == pytest.approx(np.abs(r.u - r.y).max(), rel=1e-14)
    assert "bulk bias" in r.summary() and r.wall_time > 0


def test_criterion_per_step_stops_finer_runs_earlier():
    # eq. (16) compares E over nc steps, and nc steps of a finer run span less time (dt ~ h^2):
    # the finer run stops earlier, further from its steady state (why E_k at fixed
    # nu t / B^2 is reported too)
    coarse = simulate("couette", "gp-u0m", "mvt", h=0.1)
    fine = simulate("couette", "gp-u0m", "mvt", h=0.05)
    assert coarse.stopped_by == fine.stopped_by == "criterion"
    assert fine.times[-1] < coarse.times[-1]


def test_eta2_bias_is_reported_next_to_the_energy():
    r = simulate("couette", "gp-asm", "mvt", h=H, t_end=DT_C, eta2=0.01)     # units of h^2: eta = 0.1 h
    assert -0.0100 < r.bulk_bias < -0.0090      # Morris's regularisation: ~1 % at every h
    assert r.eta2 == 0.01


@pytest.mark.parametrize("wall, bounds", [
    ("gp-asm", (0.03, 3e-3, 1e-3)),      # measured 2.25e-2, 2.13e-3, 6.87e-4 of Uw
    ("takeda", (0.025, 3e-3, 1e-3)),     # measured 1.92e-2, 2.10e-3, 6.84e-4
    ("gp-u0m", (0.3, 0.1, 0.06)),        # measured 2.57e-1, 8.40e-2, 4.97e-2
])
def test_couette_from_rest_matches_the_start_up_series(wall, bounds):
    # nu t / B^2 = 0.01 (a wall layer of ~2 h: the image series), 0.1 and 0.3
    s = COUETTE
    r = simulate("couette", wall, "mvt", h=H, start="rest", t_end=0.3 / s.nu,
                 save_times=[0.01 / s.nu, 0.1 / s.nu])
    errs = [np.abs(p - s.velocity(r.y, t)).max() for t, p in zip(r.snapshot_times, r.snapshots)]
    errs.append(r.profile_error_linf)
    assert all(e < b for e, b in zip(errs, bounds)), errs
    assert r.wall_shear_exact == pytest.approx(s.wall_shear(r.times[-1]), rel=1e-14)


def _start_up_series(scene, y, t, terms=400):
    """u(y, t) and (nu u_y(0), nu u_y(B)) from rest, as sine series written here (not the scene's).

    Couette (top wall at U, bottom at rest): u = U y/B + sum 2U (-1)^n/(n pi) sin(n pi y/B) e^(-n^2 pi^2 nu t/B^2).
    Poiseuille (body force G): u = G y (B - y)/(2 nu) - sum_{n odd} 4 G B^2/(nu pi^3 n^3) sin(n pi y/B) e^(...).
    """
    B, nu = scene.B, scene.nu
    n = np.arange(1, terms + 1)[:, None]
    decay = np.exp(-(n * np.pi / B) ** 2 * nu * t)
    k = n * np.pi / B
    if isinstance(scene, CouetteScene):
        U = scene.U_top
        a = 2 * U * (-1.0) ** n / (n * np.pi) * decay
        u = U * y / B + np.sum(a * np.sin(k * y), axis=0)
        slope = U / B + np.sum(a * k * np.cos(k * np.array([0.0, B])), axis=0)
    else:
        G = scene.G
        a = np.where(n % 2 == 1, -4 * G * B * B / (nu * np.pi**3 * n**3), 0.0) * decay
        u = G * y * (B - y) / (2 * nu) + np.sum(a * np.sin(k * y), axis=0)
        slope = G * (B - 2 * np.array([0.0, B])) / (2 * nu) + np.sum(a * k * np.cos(k * np.array([0.0, B])), axis=0)
    return u, tuple(nu * slope)


@pytest.mark.parametrize("scene", [COUETTE, POISEUILLE], ids=["couette", "poiseuille"])
@pytest.mark.parametrize("start, tau", [("rest", 0.05), ("rest", 0.3), ("steady", 0.1)])
def test_u_exact_and_wall_shear_exact_are_the_closed_forms(scene, start, tau):
    # independent of the scene's own velocity()/wall_shear(): series and steady profiles written above
    r = simulate(scene, "gp-asm", "mvt", h=H, start=start, t_end=tau * scene.B**2 / scene.nu)
    t = r.times[-1] if start == "rest" else np.inf
    u, shear = _start_up_series(scene, r.y, t)
    scale = max(np.abs(u).max(), 1e-300)
    np.testing.assert_allclose(r.u_exact, u, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(r.wall_shear_exact, shear, rtol=1e-10, atol=1e-12 * scene.nu * scale)
