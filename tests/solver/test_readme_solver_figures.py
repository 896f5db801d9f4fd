"""The figures of the README's "What the solver shows" list, recomputed at the digits it prints.

Each test reads its bullet from README.md (``tests/_readme.py``), reruns what the bullet states
(row solver: every run here is cheap) and compares at the last printed digit. The physics
behind each figure (orders, derivations) is checked against independent values elsewhere
(``test_ladder.py``, ``test_simulate.py``, ``test_discrete.py``); these tests keep the
printed numbers true.
"""
import math

import numpy as np
import pytest

import _readme
from test_ladder import poiseuille_ladder as poiseuille  # noqa: F401  (the fixture: dev, bias, profile error)
from sphverify import simulate
from sphverify.scenes import CouetteScene
from sphverify.solver.discrete import Channel
from sphverify.solver.stability import bulk_laplacian_of_quadratic

LADDER = (0.1, 0.05, 0.025)
C = CouetteScene()


def _bullet(title):
    return _readme.sentence(f"**{title}**")


def _orders(values):
    return [math.log(values[i] / values[i + 1]) / math.log(LADDER[i] / LADDER[i + 1])
            for i in range(len(values) - 1)]


def test_bulk_bias_figures():
    text = _bullet("Bulk bias")
    mvt = _readme.after("MVT ", text)[0]
    mcgvt = _readme.after("MCGVT ", text)[0]
    eta = _readme.after("η² = 0.01h² ", text)[0]
    for (op, eta2_h2), figure, scale in ((("mvt", 0.0), mvt, 1.0), (("mcgvt", 0.0), mcgvt, 100.0),
                                         (("mvt", 0.01), eta, 100.0)):
        for h in (0.1, 0.05):
            bias = bulk_laplacian_of_quadratic(Channel("gp-asm", op, "gaussian3", h, 0.5,
                                                       eta2=eta2_h2)) - 1.0
            _readme.assert_as_printed(scale * bias, figure, f"bulk bias {op}, eta2 = {eta2_h2}h²")


def test_couette_asm_takeda_figures():
    text = _bullet("Couette, ASM and Takeda")
    exact = float(_readme.after("untruncated Gaussian (to ", text)[0])
    drift = _readme.after("a drift of ", text, 3)
    for wall in ("gp-asm", "takeda"):
        r = simulate("couette", wall, "mvt", kernel="gaussian", h=0.1, t_end=0.3 / C.nu)
        assert np.abs(r.deviation).max() < exact
    for h, figure in zip(LADDER, drift):
        worst = max(abs(simulate("couette", wall, "mvt", h=h, t_end=0.3 / C.nu).deviation[-1])
                    for wall in ("gp-asm", "takeda"))
        _readme.assert_as_printed(worst, figure, f"gaussian3 Couette drift at h = {h:g}")
    mcgvt = _readme.after("untruncated Gaussian (", text.split("MCGVT loses")[1])[0]
    worst = max(np.abs(simulate("couette", wall, "mcgvt", kernel="gaussian", h=0.1,
                                t_end=50 * 0.125 * 0.01 / C.nu).deviation).max()
                for wall in ("gp-asm", "takeda"))
    _readme.assert_as_printed(worst, mcgvt, "MCGVT Couette loss after 50 steps")


def test_couette_u0m_slope_figures():
    text = _bullet("Couette, U0M")
    figures = _readme.after("the solver gives ", text, 3)
    slope0 = -3.0 * C.nu / C.B**2          # derived (test_simulate.py)
    for h, figure in zip(LADDER, figures):
        r = simulate("couette", "gp-u0m", "mvt", h=h, t_end=0.125 * h * h / C.nu)
        ratio = (r.kinetic_energy[1] - r.kinetic_energy[0]) / r.dt / r.kinetic_energy[0] / slope0
        _readme.assert_as_printed(ratio, figure, f"U0M initial slope / (-3ν/B²) at h = {h:g}")


def test_poiseuille_figures(poiseuille):
    text = _bullet("Poiseuille")
    asm = _readme.after("ASM ", text, 3)
    u0m = _readme.after("U0M ", text, 3)
    for wall, figures in (("gp-asm", asm), ("gp-u0m", u0m)):
        for h, figure in zip(LADDER, figures):
            _readme.assert_as_printed(poiseuille[wall, h][0], figure, f"Poiseuille {wall} h = {h:g}")
    # ASM: order 2 of the wall part, once the h-independent part -2 beta (the operator's bulk bias
    # at fixed dx/h, test_ladder.py's derivation) is taken off; U0M: order 1 as it is
    (asm_order,) = _readme.after("(order ≈ ", text)
    bias2 = [-2 * poiseuille["gp-asm", h][1] for h in LADDER]
    _readme.assert_as_printed(max(bias2), _readme.after("2|β| = ", text)[0], "2|β|")
    asm_orders = _orders([poiseuille["gp-asm", h][0] - b for h, b in zip(LADDER, bias2)])
    for p, figure in zip(asm_orders, _readme.after("is taken off: ", text, 2), strict=True):
        _readme.assert_as_printed(p, figure, "order of the ASM wall part")
        _readme.assert_as_printed(p, asm_order, "order of the ASM wall part")
    (u0m_order,) = _readme.after("(order ≈ ", text.split("U0M ", 1)[1])
    for p in _orders([poiseuille["gp-u0m", h][0] for h in LADDER]):
        _readme.assert_as_printed(p, u0m_order, "order of U0M")
    ratios = _readme.after("The U0M/ASM ratio is ", text, 3)
    for h, figure in zip(LADDER, ratios):
        _readme.assert_as_printed(poiseuille["gp-u0m", h][0] / poiseuille["gp-asm", h][0], figure,
                                  f"U0M/ASM ratio at h = {h:g}")


def test_takeda_on_poiseuille_figures(poiseuille):
    text = _bullet("Takeda on Poiseuille")
    within = float(_readme.after("within ", text)[0]) / 100
    energy = _readme.after("energy deviations ", text, 3)
    profile = _readme.after("profile errors ", text, 3)
    for i, h in enumerate(LADDER):
        t, a = poiseuille["takeda", h][0], poiseuille["gp-asm", h][0]
        assert abs(t / a - 1) <= within and abs(t) <= abs(a), (h, t, a)   # "and slightly better"
        _readme.assert_as_printed(t, energy[i], f"Takeda energy deviation h = {h:g}")
        _readme.assert_as_printed(poiseuille["takeda", h][2], profile[i], f"Takeda profile h = {h:g}")
