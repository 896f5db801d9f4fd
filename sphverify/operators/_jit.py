"""Compiled pieces of the viscous operators, shared by the continuous and discrete forms.

For a tangential field u = (f, 0) both operators read

.. math:: L f(\\mathbf r) = c \\int (f(\\mathbf r) - \\tilde f(\\mathbf r'))\\,
          g(\\mathbf e)\\, \\frac{1}{s}\\frac{dW}{ds}\\, dV', \\qquad
          \\mathbf e = (\\mathbf r - \\mathbf r')/s,

MVT: c = 2, g = 1; MCGVT (x-component of the radial form): c = 2(d + 2), g = e_x^2.
"""
from .._jit import njit

MVT, MCGVT = 0, 1


@njit(error_model="numpy")
def prefactor(operator_code, dim):
    """c of the operator in `dim` dimensions: 2 (MVT), 2 (dim + 2) (MCGVT)."""
    return 2.0 if operator_code == MVT else 2.0 * (dim + 2)


@njit(error_model="numpy")
def direction_weight(operator_code, ex):
    """g(e) for the x-component; ``ex`` is the x-component of the unit separation."""
    return 1.0 if operator_code == MVT else ex * ex
