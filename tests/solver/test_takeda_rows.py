"""Takeda's kappa(d) at the lattice rows of a Channel (``solver.takeda_rows``).

Independent values: ``takeda_coefficient`` at the row heights, and the row-reduced discrete
operator (the k_x = 0 block of the stability matrix) on the linear field u = y.
"""
import numpy as np
import pytest

from sphverify.operators.takeda_kappa import takeda_coefficient
from sphverify.solver.discrete import Channel
from sphverify.solver.takeda_rows import takeda_row_coefficients

OPS = ["mvt", "mcgvt"]


def test_row_coefficients():
    ch = Channel("takeda", "mcgvt", "gaussian3", 0.1, 0.5, L=1.0, B=1.0)
    bottom, top = takeda_row_coefficients(ch)
    y = ch.lattice.y_rows
    assert bottom.shape == top.shape == (ch.lattice.ny,)
    assert np.array_equal(bottom, takeda_coefficient("mcgvt", "gaussian3", 0.1, y))
    assert np.allclose(top, takeda_coefficient("mcgvt", "gaussian3", 0.1, 1.0 - y), rtol=1e-14, atol=0)
    assert np.count_nonzero(bottom) == np.count_nonzero(y < 0.3)
    with pytest.raises(TypeError, match="Channel"):
        takeda_row_coefficients("mvt")


@pytest.mark.parametrize("op", OPS)
def test_integral_option_on_a_linear_field_of_the_lattice(op):
    # What the continuous coefficient does to the row-reduced discrete operator (k_x = 0 block):
    # the discrete Takeda is exact on u = y (the images continue the lattice), the integral
    # option leaves d (kappa - kappa_disc) per row: h L is independent of h at fixed dx/h
    # (a 1/h singularity, as for U0M but far smaller) and falls with dx/h (like (dx/h)^2
    # asymptotically: test_image_sum_converges_to_kappa_at_second_order)
    from sphverify.solver.stability import _table_blocks

    worst = {}
    for r in (0.5, 0.25):
        for h in (0.1, 0.05):
            ch = Channel("takeda", op, "gaussian3", h, r, L=1.0, B=1.0)
            mat = next(iter(_table_blocks(ch)))[1]
            y = ch.lattice.y_rows
            near = y < ch.lattice.reach          # the top wall's images do not reach these rows
            disc = mat.sum(axis=1)
            bottom, _ = takeda_row_coefficients(ch)
            exact = (mat @ y)[near]
            integral = (mat @ y - disc * y + bottom * y)[near]
            assert np.max(np.abs(exact)) < 1e-12 / h
            # (integral = y (kappa - kappa_disc) follows from exact = 0 by construction: not asserted.
            # kappa is checked against mpmath with its own kernel formulas in test_takeda_kappa.py,
            # kappa_disc -> kappa there too; the README's h·L = 0.020 below, at its digits)
            worst[r, h] = np.max(np.abs(h * integral))
    for r in (0.5, 0.25):
        assert abs(worst[r, 0.05] / worst[r, 0.1] - 1) < 1e-6
    assert worst[0.25, 0.1] < 0.7 * worst[0.5, 0.1]
    assert 1e-3 < worst[0.5, 0.1] < 0.05      # the printed value: test_readme_integral_option_first_row_value


def test_readme_integral_option_first_row_value():
    """The README: h·L at the first row (MVT, dx/h = 0.5) and the Couette drift it causes."""
    import _readme
    from sphverify import simulate
    from sphverify.scenes import CouetteScene
    from sphverify.solver.stability import _table_blocks

    text = _readme.sentence("takeda=\"integral\"", "README.md")
    (first_row,) = _readme.after("h·L = ", text)
    for h in (0.1, 0.05):
        ch = Channel("takeda", "mvt", "gaussian3", h, 0.5, L=1.0, B=1.0)
        mat = next(iter(_table_blocks(ch)))[1]
        y = ch.lattice.y_rows
        bottom, _ = takeda_row_coefficients(ch)
        hL = h * (mat @ y - mat.sum(axis=1) * y + bottom * y)[0]
        _readme.assert_as_printed(abs(hL), first_row, f"integral option, h·L at the first row, h = {h:g}")
    drift = _readme.after("Couette drifts by ", text, 2)
    nu = CouetteScene().nu
    for h, figure in zip((0.1, 0.05), drift):
        r = simulate("couette", "takeda", "mvt", h=h, t_end=0.3 / nu, takeda="integral")
        _readme.assert_as_printed(float(np.abs(r.deviation).max()), figure, f"Couette drift, h = {h:g}")
