"""The kinetic-energy deviation study of the solver issue on the full h-ladder, every wall and operator.

Row-reduced solver (equal to the particle solver to 1e-14, tests/solver/test_rows.py), from the
exact steady state, E_k read at nu t / B^2 in {0.1, 1, 3}; h in {0.1, 0.05, 0.04, 0.025, 0.02,
0.01} at dx/h = 0.5 and dx/h in {0.5, 0.25} at h = 0.05 and 0.025. CI runs h in {0.1, 0.05,
0.025}; the whole ladder is ``slow``. As a script it prints the table::

    python tests/solver/test_energy_ladder.py [full]

Orders asserted (derivations in test_ladder.py's docstring), as apparent orders of consecutive
triples (Celik et al. 2008, ``sphverify.verification.convergence.richardson``), which need no knowledge of the
h-independent limit at fixed dx/h (the operator's bulk bias; for MCGVT it also depends on the
lattice's shear, so subtracting the unsheared -2 beta does not work there): Poiseuille GP-U0M
order 1, GP-ASM and Takeda order 2; Couette GP-U0M order 1 at nu t / B^2 = 0.1; Couette ASM /
Takeda at the level of the kernel cut (gaussian3) or MCGVT's sheared-row error, not of the wall.
"""
import math
import sys

import numpy as np
import pytest

from sphverify import simulate
from sphverify.verification.convergence import richardson
from sphverify.scenes import CouetteScene, PoiseuilleScene

QUICK = (0.1, 0.05, 0.025)
FULL = (0.1, 0.05, 0.04, 0.025, 0.02, 0.01)
TAUS = (0.1, 1.0, 3.0)
WALLS = ("gp-asm", "gp-u0m", "ffp", "takeda")
OPERATORS = ("mvt", "mcgvt")
SCENES = {"couette": CouetteScene(), "poiseuille": PoiseuilleScene()}


def run(scene, wall, operator, h, dx_over_h=0.5):
    """Deviations (E_k / E_lattice - 1) at TAUS, the bulk bias and the final profile error."""
    sc = SCENES[scene]
    r = simulate(scene, wall, operator, h=h, dx_over_h=dx_over_h, t_end=TAUS[-1] * sc.B**2 / sc.nu)
    dev = {tau: r.energy_at(tau * sc.B**2 / sc.nu) / r.kinetic_energy_exact_lattice - 1.0 for tau in TAUS}
    scale = getattr(sc, "U0", 1.0)
    return dict(dev=dev, bias=r.bulk_bias, err=r.profile_error_linf / scale, solver=r.solver)


def orders(hs, values):
    return [math.log(abs(values[i] / values[i + 1])) / math.log(hs[i] / hs[i + 1]) for i in range(len(hs) - 1)]


def table(hs):
    return {(s, w, o, h): run(s, w, o, h) for s in SCENES for w in WALLS for o in OPERATORS for h in hs}


@pytest.fixture(scope="module")
def quick():
    return table(QUICK)


@pytest.fixture(scope="module")
def full():
    return table(FULL)


def apparent_orders(hs, values):
    """Orders of consecutive triples without knowing the limit (the operator's bias at fixed dx/h)."""
    return [richardson(hs[i:i + 3], values[i:i + 3]).order for i in range(len(hs) - 2)]


def _check_poiseuille(data, hs, operator, floor_from=None):
    u0m = [data["poiseuille", "gp-u0m", operator, h]["dev"][3.0] for h in hs]
    # U0M transmits half the wall shear (continuous level): less drag, more energy, O(h)
    assert all(d > 0 for d in u0m)
    p = apparent_orders(hs, u0m)
    assert all(0.75 < q < 1.3 for q in p), (u0m, p)
    for wall in ("gp-asm", "takeda"):
        dev = [data["poiseuille", wall, operator, h]["dev"][3.0] for h in hs]
        if floor_from is None:
            p = apparent_orders(hs, dev)
            assert all(1.6 < q < 2.4 for q in p), (wall, dev, p)
        else:
            # MCGVT: order 2 on the coarse triple, then a floor set by its own lattice error, which
            # depends on the rows' relative offsets (measured 1.72e-2 ... 2.04e-2 for h <= 0.04,
            # +-5e-4 from h to h): the wall part is below the operator's error there
            p = apparent_orders(hs[:3], dev[:3])
            assert all(1.6 < q < 2.4 for q in p), (wall, dev, p)
            fine = [d for d, h in zip(dev, hs) if h <= floor_from]
            assert max(fine) / min(fine) < 1.25, (wall, fine)
    # the paper's ratio: the U0M wall part over the ASM wall part grows like 1/h ("about ten" holds
    # at one h only). Wall parts as differences between successive h (the h-independent bias drops out)
    asm = [data["poiseuille", "gp-asm", operator, h]["dev"][3.0] for h in hs]
    n = len(hs) if floor_from is None else 3
    walls = [(u0m[i] - u0m[i + 1]) / (asm[i] - asm[i + 1]) for i in range(n - 1)]
    assert all(a < b for a, b in zip(walls, walls[1:])), walls
    if operator == "mvt":
        # the raw ratio grows while the ASM deviation is wall-dominated (h >= 0.025), then falls as
        # ASM reaches its fixed-dx/h limit (measured 19, 31, 35, 42, 42, 33 on the full ladder)
        ratio = [u / a for u, a, h in zip(u0m, asm, hs) if h >= 0.025]
        assert all(a < b for a, b in zip(ratio, ratio[1:])), ratio


@pytest.mark.parametrize("operator", OPERATORS)
def test_poiseuille_orders_quick(quick, operator):
    _check_poiseuille(quick, QUICK, operator)


@pytest.mark.slow
@pytest.mark.parametrize("operator", OPERATORS)
def test_poiseuille_orders_full_ladder(full, operator):
    _check_poiseuille(full, FULL, operator, floor_from=0.04 if operator == "mcgvt" else None)


@pytest.mark.parametrize("operator", OPERATORS)
def test_couette_u0m_loses_energy_at_first_order_and_asm_takeda_do_not(quick, operator):
    u0m = [quick["couette", "gp-u0m", operator, h]["dev"][0.1] for h in QUICK]
    p = orders(QUICK, u0m)
    assert all(d < 0 for d in u0m) and all(0.7 < q < 1.3 for q in p), (u0m, p)
    for wall in ("gp-asm", "takeda"):
        for h in QUICK:
            dev = quick["couette", wall, operator, h]["dev"][3.0]
            # gaussian3's cut at q = 3 (MVT) / MCGVT's sheared ghost rows: far below U0M's loss
            assert abs(dev) < 2e-3 * abs(quick["couette", "gp-u0m", operator, h]["dev"][3.0]) or abs(dev) < 1e-4


@pytest.mark.slow
@pytest.mark.parametrize("h", [0.05, 0.025])
@pytest.mark.parametrize("wall", WALLS)
def test_finer_spacing_at_fixed_h_shrinks_the_operator_bias_not_the_u0m_wall_loss(wall, h):
    coarse, fine = run("poiseuille", wall, "mvt", h, 0.5), run("poiseuille", wall, "mvt", h, 0.25)
    assert abs(fine["bias"]) < abs(coarse["bias"])
    if wall == "gp-u0m":       # the O(h) wall defect is a continuous-level effect: dx/h does not cure it
        assert fine["dev"][3.0] == pytest.approx(coarse["dev"][3.0], rel=0.2)


# --- the README's table "The energy-deviation ladder", at the digits it prints ---------------

README_HS = FULL                        # the table's columns
README_TAU = {"Poiseuille": 3.0, "Couette": 0.1}


def _readme_ladder_rows():
    import _readme
    rows = []
    for scene in README_TAU:
        for wall in WALLS:
            for op in OPERATORS:
                try:
                    cells = _readme.row((scene, wall, op))
                except AssertionError:
                    continue
                rows.append((scene, wall, op, cells[3:3 + len(README_HS)], cells[-1]))
    return rows


def _check_readme_table(data, hs):
    import _readme
    rows = _readme_ladder_rows()
    assert len(rows) == 9, rows
    for scene, wall, op, figures, orders_cell in rows:
        for h, figure in zip(README_HS, figures):
            if h in hs:
                dev = data[scene.lower(), wall, op, h]["dev"][README_TAU[scene]]
                _readme.assert_as_printed(dev, figure, f"{scene} {wall} {op} h = {h:g}")
        if hs == FULL and scene == "Poiseuille" and "," in orders_cell:
            dev = [data[scene.lower(), wall, op, h]["dev"][3.0] for h in hs]
            for value, figure in zip(apparent_orders(hs, dev), _readme.printed(orders_cell)):
                _readme.assert_as_printed(value, figure, f"apparent order {scene} {wall} {op}")


def _check_readme_ratios(data, hs):
    import _readme
    text = _readme.sentence("The raw U0M/ASM ratio (MVT) is")
    figures = _readme.after("The raw U0M/ASM ratio (MVT) is ", text, len(README_HS))
    for h, figure in zip(README_HS, figures):
        if h in hs:
            ratio = data["poiseuille", "gp-u0m", "mvt", h]["dev"][3.0] / \
                data["poiseuille", "gp-asm", "mvt", h]["dev"][3.0]
            _readme.assert_as_printed(ratio, figure, f"U0M/ASM ratio at h = {h:g}")
    ffp = max(abs(data["poiseuille", "ffp", "mvt", h]["dev"][3.0]
                  / data["poiseuille", "gp-u0m", "mvt", h]["dev"][3.0] - 1) for h in hs)
    bound = float(_readme.after("FFP equals GP-U0M to ", _readme.sentence("FFP equals GP-U0M to"))[0])
    assert ffp <= bound, f"FFP vs GP-U0M on Poiseuille: {ffp:.2e} relative, README: {bound:g}"


def test_readme_ladder_table_at_the_ci_ladder(quick):
    """The README's columns h = 0.1, 0.05, 0.025 (CI); ``-m slow`` checks every column."""
    _check_readme_table(quick, QUICK)
    _check_readme_ratios(quick, QUICK)


@pytest.mark.slow
def test_readme_ladder_table_full(full):
    _check_readme_table(full, FULL)
    _check_readme_ratios(full, FULL)
    import _readme
    floor = float(_readme.after("stops converging at ≈ ",
                                _readme.sentence("stops converging at ≈"))[0])
    for wall in ("gp-asm", "takeda"):
        fine = [full["poiseuille", wall, "mcgvt", h]["dev"][3.0] for h in FULL if h <= 0.04]
        assert all(abs(d / floor - 1) < 0.15 for d in fine), (wall, fine)


def main(argv):
    hs = FULL if "full" in argv else QUICK
    print(f"{'scene':10s} {'wall':7s} {'op':6s} {'h':>6s} " + " ".join(f"dev@{t:<5g}" for t in TAUS)
          + "   bias      err")
    data = table(hs)
    for (s, w, o, h), r in data.items():
        print(f"{s:10s} {w:7s} {o:6s} {h:6g} " + " ".join(f"{r['dev'][t]:+.3e}" for t in TAUS)
              + f" {r['bias']:+.2e} {r['err']:.2e}")
    for s in SCENES:
        for w in WALLS:
            for o in OPERATORS:
                d = [data[s, w, o, h]["dev"][3.0] for h in hs]
                try:
                    print(s, w, o, "apparent orders at tau=3:", np.round(apparent_orders(hs, d), 2))
                except Exception as exc:      # e.g. ASM on Couette: no converging sequence
                    print(s, w, o, "apparent orders at tau=3: none,", exc)


if __name__ == "__main__":
    main(sys.argv[1:])
