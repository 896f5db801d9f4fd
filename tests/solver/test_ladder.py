"""The h-ladder at dx/h = 0.5 (slow): orders in h of the energy deviation, derived, then measured.

Derivations (continuous level, wall layer of width ~h):

- GP-U0M on Poiseuille: beyond the wall the ghosts carry 0 instead of the continuation
  -a s (a = f'(0)); the missing drag integrates over the layer to a/2 per unit area (the
  second-moment normalisation of the operator), an O(1) momentum defect spread over O(h):
  an effective slip length ~h, so the steady energy deviation is O(h) (order 1).
- GP-ASM: the odd continuation -f(s) = -a s + b s^2 differs from the smooth one (-a s - b s^2)
  by 2 b s^2: a defect O(b h^2) per unit area, slip ~h^2, deviation O(h^2) (order 2), on top of
  the h-independent bulk bias beta of the operator at fixed dx/h, which scales the steady
  profile by 1/(1 + beta) and the energy by 1 - 2 beta (+8.1e-4 for MVT/gaussian3 at dx/h = 0.5).
- Takeda: the image continues the secant -s (a - b d_a): defect b s (d_a + s), also O(h^2).
- So U0M/ASM grows like 1/h: "about ten" holds at one h only.
"""
import math

import numpy as np
import pytest

from sphverify.scenes import CouetteScene, PoiseuilleScene
from sphverify import simulate

LADDER = (0.1, 0.05, 0.025)
P, C = PoiseuilleScene(), CouetteScene()


def _orders(values):
    return [math.log(values[i] / values[i + 1]) / math.log(LADDER[i] / LADDER[i + 1])
            for i in range(len(values) - 1)]


@pytest.fixture(scope="module")
def poiseuille_ladder():
    out = {}
    for wall in ("gp-asm", "gp-u0m", "takeda"):
        for h in LADDER:
            r = simulate("poiseuille", wall, "mvt", h=h, t_end=0.3 / P.nu)
            out[wall, h] = (r.deviation[-1], r.bulk_bias, r.profile_error_linf / P.U0)
    return out


@pytest.mark.slow
def test_poiseuille_u0m_deviation_is_first_order_in_h(poiseuille_ladder):
    dev = [poiseuille_ladder["gp-u0m", h][0] for h in LADDER]
    p = _orders(dev)
    assert all(0.8 < q < 1.3 for q in p), p


@pytest.mark.slow
@pytest.mark.parametrize("wall", ["gp-asm", "takeda"])
def test_poiseuille_asm_and_takeda_deviation_is_second_order_above_the_bulk_bias(poiseuille_ladder, wall):
    dev = [poiseuille_ladder[wall, h][0] + 2 * poiseuille_ladder[wall, h][1] for h in LADDER]
    p = _orders(dev)
    assert all(1.6 < q < 2.3 for q in p), p


@pytest.mark.slow
def test_poiseuille_u0m_over_asm_ratio_grows_like_one_over_h(poiseuille_ladder):
    ratio = [poiseuille_ladder["gp-u0m", h][0] / poiseuille_ladder["gp-asm", h][0] for h in LADDER]
    assert ratio[0] < ratio[1] < ratio[2]
    assert ratio[0] > 10


@pytest.mark.slow
def test_takeda_on_poiseuille_is_within_ten_percent_of_asm(poiseuille_ladder):
    # the paper's open question (V.E3): Takeda behaves like ASM, slightly better
    for h in LADDER:
        t, a = poiseuille_ladder["takeda", h][0], poiseuille_ladder["gp-asm", h][0]
        assert 0.9 * a < t <= a


@pytest.mark.slow
def test_asm_profile_error_at_h_0025_is_small(poiseuille_ladder):
    assert poiseuille_ladder["gp-asm", 0.025][2] < 2e-3     # of U0


@pytest.mark.slow
def test_couette_u0m_deviation_at_fixed_time_shrinks_first_order():
    dev = [simulate("couette", "gp-u0m", "mvt", h=h, t_end=0.1 / C.nu).deviation[-1] for h in LADDER]
    assert all(d < 0 for d in dev)
    p = _orders(np.abs(dev))
    assert all(0.7 < q < 1.3 for q in p), p


@pytest.mark.slow
@pytest.mark.parametrize("scene, wall, order", [("poiseuille", "gp-asm", 2), ("poiseuille", "takeda", 2),
                                                ("poiseuille", "gp-u0m", 1), ("couette", "gp-asm", 2)])
def test_start_up_profile_error_converges_at_the_wall_models_order(scene, wall, order):
    # from rest to nu t / B^2 = 0.1 against the series; measured (h = 0.1, 0.05, 0.025), of U0 or Uw:
    # Poiseuille ASM 1.37e-2, 3.50e-3, 8.88e-4; Takeda 9.16e-3, 2.53e-3, 6.63e-4; U0M 1.22e-1, 6.35e-2;
    # Couette ASM 2.13e-3, 6.28e-4, 2.57e-4
    sc = P if scene == "poiseuille" else C
    scale = P.U0 if scene == "poiseuille" else 1.0
    errs = []
    for h in (0.1, 0.05):
        r = simulate(scene, wall, "mvt", h=h, start="rest", t_end=0.1 / sc.nu)
        errs.append(r.profile_error_linf / scale)
    p = math.log(errs[0] / errs[1]) / math.log(2.0)
    assert order - 0.35 < p < order + 0.35, (errs, p)


@pytest.mark.slow
def test_fine_ladder_script_to_h_001():
    # tests/solver/ladder_fine.py (a script: time and memory of the runs to h = 0.01) is exercised
    # here: U0M loses/gains energy at first order down to h = 0.01, ASM stays at the kernel-cut
    # level on Couette and converges on Poiseuille
    import ladder_fine

    runs = {(s, w, h): ladder_fine.run_case(s, w, h) for s, w in ladder_fine.CASES for h in ladder_fine.LADDER}
    hs = ladder_fine.LADDER
    for scene in ("couette", "poiseuille"):
        u0m = [abs(runs[scene, "gp-u0m", h]["deviation"]) for h in hs]
        p = [math.log(u0m[i] / u0m[i + 1]) / math.log(hs[i] / hs[i + 1]) for i in range(len(hs) - 1)]
        assert all(0.75 < q < 1.3 for q in p), (scene, u0m, p)
    assert all(abs(runs["couette", "gp-asm", h]["deviation"]) < 1e-5 for h in hs)
    asm = [abs(runs["poiseuille", "gp-asm", h]["profile_error"]) for h in hs]
    assert asm[0] > asm[1] > asm[2], asm
