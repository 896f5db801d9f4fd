"""A small SPH viscous term with three no-slip walls, written the way an SPH user writes it.

It shares nothing with sphverify: its own kernel, its own loops. sphverify only hands it
particles (``case``) and reads back the Laplacian of the x-velocity at every fluid
particle (see test_my_walls.py).

Viscous term (Morris, Fox & Zhu 1997, eq. 8, constant viscosity and density), per unit ν:

    (∇²u)_a = Σ_b (m_b/ρ_b) · 2 (u_a − u_b) · (1/r_ab) ∂W/∂r(r_ab) · r_ab² / (r_ab² + η²),

with η² = eta2 h².

Kernel: Wendland C2 in 2-D, W = 7/(4π h²) (1 − q/2)⁴ (2q + 1), q = r/h < 2.

Walls (wall plane y = wall_y, fluid above it):

- ``asm``: ghost particles at the mirror image of every fluid particle near the wall,
  with the antisymmetric velocity 2 U_w − u_b;
- ``morris``: the fixed wall particles, each given, for fluid particle a, the velocity
  u_B = U_w − (d_B/d_a)(u_a − U_w), i.e. u_a − u_B = β (u_a − U_w) with
  β = min(β_max, 1 + d_B/d_a), β_max = 1.5 (Morris, Fox & Zhu 1997, sec. 3.2);
- ``adami``: the fixed wall particles carry 2 U_w − ũ_w, ũ_w the Shepard average of the
  fluid velocity around them (Adami, Hu & Adams 2012, eq. 22-23).
"""
import math

import numpy as np
from numba import njit

SUPPORT = 2.0          # Wendland C2: W = 0 for r >= 2h
BETA_MAX = 1.5         # Morris et al. 1997


@njit
def wendland_c2(r, h):
    q = r / h
    if q >= SUPPORT:
        return 0.0
    return 7.0 / (4.0 * math.pi * h * h) * (1.0 - 0.5 * q) ** 4 * (2.0 * q + 1.0)


@njit
def wendland_c2_dwdr_over_r(r, h):
    """(1/r) dW/dr; dW/dr = 7/(4π h³) · (−5 q (1 − q/2)³)."""
    q = r / h
    if q >= SUPPORT:
        return 0.0
    return 7.0 / (4.0 * math.pi * h ** 4) * (-5.0) * (1.0 - 0.5 * q) ** 3


@njit
def _dx(xa, xb, period):
    d = xa - xb
    if period > 0.0:
        d -= period * np.round(d / period)
    return d


@njit
def _pair(xa, ya, xb, yb, h, eta2, period):
    """2 (1/r) dW/dr r²/(r² + η²) of one pair (0 beyond the support or for r = 0)."""
    dx = _dx(xa, xb, period)
    dy = ya - yb
    r2 = dx * dx + dy * dy
    if r2 == 0.0:
        return 0.0
    r = math.sqrt(r2)
    if r >= SUPPORT * h:
        return 0.0
    return 2.0 * wendland_c2_dwdr_over_r(r, h) * r2 / (r2 + eta2 * h * h)


@njit
def viscous_fluid(x, y, u, vol, h, eta2, period, out):
    """The fluid-fluid part of the Morris term, at every fluid particle."""
    n = x.size
    for a in range(n):
        s = 0.0
        for b in range(n):
            if b != a:
                s += vol[b] * (u[a] - u[b]) * _pair(x[a], y[a], x[b], y[b], h, eta2, period)
        out[a] = s


@njit
def wall_asm(x, y, u, vol, h, eta2, period, wall_y, Uw, out):
    """Adds the ASM ghosts' contribution: ghost of b at (x_b, 2 wall_y - y_b) with 2 Uw - u_b."""
    n = x.size
    for a in range(n):
        s = 0.0
        for b in range(n):
            if y[b] - wall_y < SUPPORT * h:
                yg = 2.0 * wall_y - y[b]
                s += vol[b] * (u[a] - (2.0 * Uw - u[b])) * _pair(x[a], y[a], x[b], yg, h, eta2, period)
        out[a] += s


@njit
def wall_morris(x, y, u, wx, wy, wvol, h, eta2, period, wall_y, Uw, beta_max, out):
    """Adds the Morris 1997 wall particles: u_a - u_B = beta (u_a - Uw), beta = min(beta_max, 1 + d_B/d_a)."""
    for a in range(x.size):
        da = y[a] - wall_y
        s = 0.0
        for B in range(wx.size):
            dB = wall_y - wy[B]
            beta = min(beta_max, 1.0 + dB / da)
            s += wvol[B] * beta * (u[a] - Uw) * _pair(x[a], y[a], wx[B], wy[B], h, eta2, period)
        out[a] += s


@njit
def wall_adami(x, y, u, wx, wy, wvol, h, eta2, period, Uw, out):
    """Adds the Adami 2012 wall particles: Shepard-extrapolated ũ_w, ghost value 2 Uw - ũ_w."""
    nw = wx.size
    uw = np.empty(nw)
    for B in range(nw):
        num = 0.0
        den = 0.0
        for b in range(x.size):
            W = wendland_c2(math.hypot(_dx(wx[B], x[b], period), wy[B] - y[b]), h)
            num += u[b] * W
            den += W
        uw[B] = 2.0 * Uw - (num / den if den > 0.0 else Uw)
    for a in range(x.size):
        s = 0.0
        for B in range(nw):
            s += wvol[B] * (u[a] - uw[B]) * _pair(x[a], y[a], wx[B], wy[B], h, eta2, period)
        out[a] += s


def laplacian(case, wall, beta_max=BETA_MAX):
    """∇²u at every fluid particle of `case` with the wall model `wall` (``asm``, ``morris``, ``adami``)."""
    f, w = case.fluid, case.wall
    period = 0.0 if case.period is None else case.period
    vol = f.mass / f.rho
    out = np.empty(f.x.size)
    viscous_fluid(f.x, f.y, f.u, vol, case.h, case.eta2, period, out)
    if wall == "asm":
        wall_asm(f.x, f.y, f.u, vol, case.h, case.eta2, period, case.wall_y, case.Uw, out)
    elif wall == "morris":
        wall_morris(f.x, f.y, f.u, w.x, w.y, w.mass / w.rho, case.h, case.eta2, period, case.wall_y, case.Uw,
                    beta_max, out)
    elif wall == "adami":
        wall_adami(f.x, f.y, f.u, w.x, w.y, w.mass / w.rho, case.h, case.eta2, period, case.Uw, out)
    else:
        raise ValueError(f"unknown wall {wall!r}")
    return out
