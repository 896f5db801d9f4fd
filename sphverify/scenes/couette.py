"""Plane Couette flow: the paper's section V.D scene and its start-up series."""
from __future__ import annotations

import math

import numpy as np

from .._validate import magnitude, scale
from ..fields import Couette
from ._base import Scene, sine_terms
from .physics import Physics

__all__ = ["CouetteScene"]


class CouetteScene(Scene):
    r"""Plane Couette flow between a wall at rest (y = 0) and one moving at `Uw` (y = B).

    Steady: :math:`u = U_w\,y/B`. Start-up from rest (Morris, Fox & Zhu [1]_, eq. 22),
    with :math:`\eta = y/B`, :math:`\tau = \nu t/B^2`:

    .. math:: u = U_w\eta + \sum_{n\ge1}\frac{2U_w}{n\pi}(-1)^n\sin(n\pi\eta)\,e^{-n^2\pi^2\tau},

    and, for small :math:`\tau`, the equivalent image series (each term solves
    the heat equation; it converges at any :math:`\tau > 0` and has no Gibbs
    oscillation at the moving wall)

    .. math:: u = U_w\sum_{k\ge0}\Bigl[\mathrm{erfc}\frac{2k+1-\eta}{2\sqrt\tau}
              - \mathrm{erfc}\frac{2k+1+\eta}{2\sqrt\tau}\Bigr].

    Parameters
    ----------
    Uw : float
        Top-wall velocity, 0 or |Uw| in [1e-50, 1e50] (the paper: 1).
    B : float
        Channel width, in [1e-50, 1e50] (1).
    L : float
        Periodic length, in [1e-50, 1e50] (2).
    Re : float
        Reynolds number :math:`U_w B/\nu`, in [1e-50, 1e50] (32, as Monaghan's), so :math:`\nu = U_w B/Re`.

    All parameters are keyword-only.

    References
    ----------
    .. [1] J. P. Morris, P. J. Fox, Y. Zhu, J. Comput. Phys. 136 (1997) 214-226, eq. (22).
    .. [2] A. Souto-Iglesias et al., the seed paper, section V.D, eq. (15)-(16).
    """

    id = "couette"
    label = "Couette"
    tol_stop = 1e-5

    def __init__(self, *, Uw=1.0, B=1.0, L=2.0, Re=32.0):
        # magnitudes within SCALE_RANGE: nu = |Uw| B / Re and E0 ~ Uw^2 L B then stay normal doubles
        self.U_top = magnitude("Uw", Uw)
        self.B, self.L, self.Re = scale("B", B), scale("L", L), scale("Re", Re)
        self.nu = abs(self.U_top) * self.B / self.Re if self.U_top != 0 else self.B / self.Re
        self.G = 0.0

    @property
    def physics(self) -> Physics:
        """No body force; the top wall moves (and drives the particles) iff Uw != 0."""
        moving = self.U_top != 0.0
        return Physics(body_force=False, moving_walls=moving, particles_move=moving)

    @property
    def steady_field(self):
        return Couette(U_top=self.U_top, B=self.B)

    def kinetic_energy_exact(self) -> float:
        r""":math:`E_0 = \tfrac12 L U_w^2 B / 3` (1/3 for the paper's scene)."""
        return 0.5 * self.L * self.U_top**2 * self.B / 3.0

    def _sine(self, eta, tau, tol):
        scale = max(abs(self.U_top), 1e-300)
        decay = math.pi**2 * tau
        n_max = sine_terms(decay, tol / scale, lambda n: 2.0 / (n * math.pi))
        n = np.arange(1, n_max + 1, dtype=float)
        coef = 2.0 / (n * math.pi) * np.where(n % 2 == 0, 1.0, -1.0) * np.exp(-decay * n * n)
        s = np.sin(np.multiply.outer(eta, n) * math.pi) @ coef
        return self.U_top * (eta + s)

    def _erfc(self, eta, tau, tol):
        from scipy.special import erfc    # here, not at the top: importing scipy.special takes ~0.4 s
        root = 2.0 * math.sqrt(tau)
        k_max = int(math.ceil(0.5 * root * (math.sqrt(max(-math.log(tol), 1.0)) + 1.0))) + 2
        out = np.zeros_like(eta)
        for k in range(k_max + 1):   # a handful of terms: k_max ~ 3 sqrt(tau)
            out += erfc((2 * k + 1 - eta) / root) - erfc((2 * k + 1 + eta) / root)
        return self.U_top * out

    def _sine_deta(self, eta, tau, tol):
        # du/deta = Uw [1 + sum 2 (-1)^n cos(n pi eta) e^{-n^2 pi^2 tau}]
        decay = math.pi**2 * tau
        n_max = sine_terms(decay, tol / max(abs(self.U_top), 1e-300), lambda n: 2.0)
        n = np.arange(1, n_max + 1, dtype=float)
        coef = 2.0 * np.where(n % 2 == 0, 1.0, -1.0) * np.exp(-decay * n * n)
        return self.U_top * (1.0 + np.cos(np.multiply.outer(eta, n) * math.pi) @ coef)

    def _erfc_deta(self, eta, tau, tol):
        # d/deta erfc((a -+ eta)/(2 sqrt tau)) = +- exp(-(a -+ eta)^2 / (4 tau)) / sqrt(pi tau)
        root = 2.0 * math.sqrt(tau)
        k_max = int(math.ceil(0.5 * root * (math.sqrt(max(-math.log(tol), 1.0)) + 1.0))) + 2
        out = np.zeros_like(eta)
        for k in range(k_max + 1):
            out += np.exp(-((2 * k + 1 - eta) / root) ** 2) + np.exp(-((2 * k + 1 + eta) / root) ** 2)
        return self.U_top * out / math.sqrt(math.pi * tau)
