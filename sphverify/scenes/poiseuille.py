"""Plane Poiseuille flow: the paper's section V.E scene and its start-up series."""
from __future__ import annotations

import math

import numpy as np

from .._validate import scale
from ..fields import Poiseuille
from ._base import Scene, sine_terms
from .physics import Physics

__all__ = ["PoiseuilleScene", "i2erfc4", "ierfc4"]


def i2erfc4(x):
    r""":math:`4\,i^2\mathrm{erfc}(x) = (1 + 2x^2)\,\mathrm{erfc}\,x - \tfrac{2}{\sqrt\pi}x e^{-x^2}`.

    The twice-integrated complementary error function (Abramowitz & Stegun
    7.2.5 / DLMF 7.18.6), times 4 so that it is 1 at x = 0.

    Parameters
    ----------
    x : array_like
        Arguments (any real).

    Returns
    -------
    ndarray
        Shape ``np.shape(x)``.
    """
    x = np.asarray(x, dtype=float)
    from scipy.special import erfc    # here, not at the top: importing scipy.special takes ~0.4 s
    return (1.0 + 2.0 * x * x) * erfc(x) - 2.0 / math.sqrt(math.pi) * x * np.exp(-x * x)


def ierfc4(x):
    r""":math:`4\,i\,\mathrm{erfc}(x) = 4(e^{-x^2}/\sqrt\pi - x\,\mathrm{erfc}\,x)`.

    Minus the derivative of :func:`i2erfc4` (DLMF 7.18.6 with n = 1).

    Parameters
    ----------
    x : array_like
        Arguments (any real).

    Returns
    -------
    ndarray
        Shape ``np.shape(x)``.
    """
    x = np.asarray(x, dtype=float)
    from scipy.special import erfc    # loaded on first use (as in i2erfc4)
    return 4.0 * (np.exp(-x * x) / math.sqrt(math.pi) - x * erfc(x))


class PoiseuilleScene(Scene):
    r"""Plane Poiseuille flow driven by the body force :math:`G = -(dP/dx)/\rho`, both walls at rest.

    Steady: :math:`u = G\,y(B - y)/(2\nu)`, maximum :math:`U_0 = GB^2/(8\nu)`. With
    :math:`Re = U_0B/\nu` given, :math:`\nu = \sqrt{GB^3/(8Re)}` (the paper: G = 1,
    B = 1, Re = 10, so :math:`\nu = 1/\sqrt{80}`, :math:`U_0 = \sqrt{80}/8`).
    Start-up from rest (Morris, Fox & Zhu [1]_, eq. 23), :math:`\eta = y/B`,
    :math:`\tau = \nu t/B^2`:

    .. math:: u = \frac{GB^2}{\nu}\Bigl[\frac{\eta(1-\eta)}{2} - \sum_{n\ \mathrm{odd}}
              \frac{4}{n^3\pi^3}\sin(n\pi\eta)\,e^{-n^2\pi^2\tau}\Bigr],

    and the image series for small :math:`\tau` (:math:`u = Gt` away from the
    walls, corrected by the wall layers :math:`4\tau\,i^2\mathrm{erfc}(z/2\sqrt\tau)`
    and their images)

    .. math:: u = \frac{GB^2}{\nu}\,\tau\Bigl[1 - \sum_{m\ge0}(-1)^m
              \Bigl(4i^2\mathrm{erfc}\frac{m+\eta}{2\sqrt\tau}
              + 4i^2\mathrm{erfc}\frac{m+1-\eta}{2\sqrt\tau}\Bigr)\Bigr].

    Parameters
    ----------
    G : float
        Body force per unit mass in +x, in [1e-50, 1e50] (the paper: 1).
    B : float
        Channel width, in [1e-50, 1e50] (1).
    L : float
        Periodic length, in [1e-50, 1e50] (2).
    Re : float
        Reynolds number :math:`U_0 B/\nu`, in [1e-50, 1e50] (10).

    All parameters are keyword-only.

    References
    ----------
    .. [1] J. P. Morris, P. J. Fox, Y. Zhu, J. Comput. Phys. 136 (1997) 214-226, eq. (23).
    .. [2] A. Souto-Iglesias et al., the seed paper, section V.E, eq. (17).
    .. [3] H. S. Carslaw, J. C. Jaeger, Conduction of Heat in Solids, 2nd ed. (1959), sec. 2.9 and 3.
    """

    id = "poiseuille"
    label = "Poiseuille"
    tol_stop = 1e-6

    def __init__(self, *, G=1.0, B=1.0, L=2.0, Re=10.0):
        # magnitudes within SCALE_RANGE: nu, U0 and E0 ~ U0^2 L B then stay normal doubles
        self.G = scale("G", G)
        self.B, self.L, self.Re = scale("B", B), scale("L", L), scale("Re", Re)
        self.nu = math.sqrt(self.G * self.B**3 / (8.0 * self.Re))
        self.U_top = 0.0

    @property
    def physics(self) -> Physics:
        """The body force G > 0 drives the particles; both walls at rest."""
        return Physics(body_force=True, moving_walls=False, particles_move=True)

    @property
    def U0(self) -> float:
        """Maximum steady velocity G B^2 / (8 nu)."""
        return self.G * self.B**2 / (8.0 * self.nu)

    @property
    def steady_field(self):
        return Poiseuille(G=self.G, nu=self.nu, B=self.B)

    def kinetic_energy_exact(self) -> float:
        r""":math:`E_0 = \tfrac12 L\,(G/2\nu)^2 B^5/30 = \tfrac{4}{15}L U_0^2 B`.

        2/3 for the paper's scene.
        """
        return 0.5 * self.L * (self.G / (2.0 * self.nu)) ** 2 * self.B**5 / 30.0

    def _sine(self, eta, tau, tol):
        scale = self.G * self.B**2 / self.nu
        decay = math.pi**2 * tau
        n_max = sine_terms(decay, tol / scale, lambda n: 4.0 / (n * math.pi) ** 3, step=2)
        n = np.arange(1, n_max + 1, 2, dtype=float)
        coef = 4.0 / (n * math.pi) ** 3 * np.exp(-decay * n * n)
        s = np.sin(np.multiply.outer(eta, n) * math.pi) @ coef
        return scale * (0.5 * eta * (1.0 - eta) - s)

    def _erfc(self, eta, tau, tol):
        scale = self.G * self.B**2 / self.nu
        root = 2.0 * math.sqrt(tau)
        m_max = int(math.ceil(root * (math.sqrt(max(-math.log(tol), 1.0)) + 1.0))) + 2
        acc = np.zeros_like(eta)
        for m in range(m_max + 1):   # a handful of terms: m_max ~ 12 sqrt(tau)
            acc += (-1.0) ** m * (i2erfc4((m + eta) / root) + i2erfc4((m + 1.0 - eta) / root))
        return scale * tau * (1.0 - acc)

    def _sine_deta(self, eta, tau, tol):
        scale = self.G * self.B**2 / self.nu
        decay = math.pi**2 * tau
        n_max = sine_terms(decay, tol / scale, lambda n: 4.0 / (n * math.pi) ** 2, step=2)
        n = np.arange(1, n_max + 1, 2, dtype=float)
        coef = 4.0 / (n * math.pi) ** 2 * np.exp(-decay * n * n)
        return scale * (0.5 - eta - np.cos(np.multiply.outer(eta, n) * math.pi) @ coef)

    def _erfc_deta(self, eta, tau, tol):
        scale = self.G * self.B**2 / self.nu
        root = 2.0 * math.sqrt(tau)
        m_max = int(math.ceil(root * (math.sqrt(max(-math.log(tol), 1.0)) + 1.0))) + 2
        acc = np.zeros_like(eta)
        for m in range(m_max + 1):
            acc += (-1.0) ** m * (-ierfc4((m + eta) / root) + ierfc4((m + 1.0 - eta) / root))
        return -scale * tau * acc / root
