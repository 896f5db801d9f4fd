"""Viscous operators (SPH Laplacians) as small named objects."""
from . import _jit

__all__ = ["Operator", "MVT", "MCGVT"]


class Operator:
    """A viscous operator; ``code`` selects its pair term in compiled loops."""

    id = ""
    label = ""
    code = -1

    def prefactor(self, dim: int = 2) -> float:
        return _jit.prefactor(self.code, dim)

    def __repr__(self):
        return f"{type(self).__name__}()"


class MVT(Operator):
    r"""Morris et al. (1997) / Español & Revenga (2003) viscous term.

    .. math:: \langle\nabla^2 u\rangle(\mathbf r) = 2\int (u(\mathbf r) - u(\mathbf r'))
              \frac{1}{s}\frac{dW}{ds}\,dV'.

    References
    ----------
    .. [1] J. P. Morris, P. J. Fox, Y. Zhu, J. Comput. Phys. 136 (1997) 214-226.
    .. [2] P. Español, M. Revenga, Phys. Rev. E 67 (2003) 026705.
    """

    id = "mvt"
    label = "MVT"
    code = _jit.MVT


class MCGVT(Operator):
    r"""Monaghan–Cleary–Gingold viscous term (radial form).

    .. math:: \langle\nabla^2 \mathbf u\rangle(\mathbf r) = 2(d+2)\int
              \frac{(\mathbf u(\mathbf r) - \mathbf u(\mathbf r'))\cdot(\mathbf r - \mathbf r')}{s^2}
              (\mathbf r - \mathbf r')\,\frac{1}{s}\frac{dW}{ds}\,dV'.

    References
    ----------
    .. [1] P. W. Cleary, J. J. Monaghan, J. Comput. Phys. 148 (1999) 227-264.
    .. [2] X. Y. Hu, N. A. Adams, J. Comput. Phys. 213 (2006) 844-861.
    """

    id = "mcgvt"
    label = "MCGVT"
    code = _jit.MCGVT
