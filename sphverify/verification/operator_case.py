r"""The cases of the bring-your-own-operator protocol: a strip of particles next to a wall at y = 0.

A user's viscous operator is any callable ``operator(case) -> array`` that returns
:math:`(L u)_a`, the Laplacian of the x-velocity (not :math:`\nu L u`), at every fluid
particle of `case`, in the order of ``case.fluid``. :func:`operator_case` builds the
cases; ``sphverify.verification.operator_check.verify_operator`` runs a ladder of them.

Geometry (every length a multiple of dx, so that every pair offset is an exact lattice
offset):

- fluid at :math:`x = i\,dx` (i symmetric about 0), :math:`y = (j + \tfrac12)dx`, j >= 0,
  velocity :math:`u = U_w + f(y)`, v = 0, volume dx^2, mass rho0 dx^2, density rho0;
- fixed wall particles at :math:`x = i\,dx`, :math:`y = -(k + \tfrac12)dx`,
  :math:`k = 0 \dots \lceil \mathrm{radius}/dx\rceil - 1`, with the wall velocity
  :math:`(U_w, 0)`; codes that mirror (ghosts, Takeda) ignore them and use
  ``case.wall_y = 0``;
- probes: the fluid particles of the column x = 0 from y = dx/2 up to at least
  3 radius, sorted by y;
- the strip reaches ``margin * radius + dx`` beyond the probe column in x and beyond the
  highest probe in y; with ``periodic=True`` it is x-periodic instead,
  :math:`x \in [-P/2, P/2)`, P the smallest multiple of 2 dx with P >= 2 margin radius.

Perturbed strips (``perturbation`` = ε > 0, the redraw-not-clip arrangement of the stress
studies, ``scenes._lattice.perturb``): every fluid particle displaced uniformly in
[-ε dx/2, ε dx/2]^2 with ``numpy.random.default_rng(seed)``, in units of dx (every h of a
ladder sees the same arrangement, scaled: the strip stays self-similar); a draw reaching
y <= 0 is redrawn. Volumes, masses and densities keep their lattice values (equal-mass
particles). The wall particles are *not* perturbed: they stay on their lattice rows, as
wall particles of a production code are placed once and never move. The probes are the
particles of the lattice column i = 0, sorted by their displaced y (their x within ε dx/2
of 0).

Everything that depends only on the lattice (the integer offsets, the probe indices) is
built once per (radius/dx, margin, periodic) and cached; the arrays of a case are fresh,
float64, C-contiguous and read-only on every call.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .._validate import finite, flag, positive
from ..errors import InputError
from ..fields import FIELDS, Field
from ..kernels import KERNELS, Kernel
from ..scenes._lattice import perturb
from ..solver.lattice import UNBOUNDED_CUTOFF

__all__ = ["Particles", "OperatorCase", "operator_case", "strip_options", "StripOptions", "interaction_radius",
           "PROBE_REACH", "MAX_PERTURBATION"]

#: The probe column reaches at least this many interaction radii above the wall.
PROBE_REACH = 3.0

#: Largest disorder ε: displacements up to dx/2 keep every particle in its lattice cell (and above the wall).
MAX_PERTURBATION = 1.0

#: Largest number of fluid particles of one strip (a guard against dx/h -> 0).
MAX_STRIP_PARTICLES = 2_000_000


def _frozen(a) -> np.ndarray:
    out = np.array(a, dtype=np.float64, order="C", copy=True)
    out.setflags(write=False)
    return out


@dataclass(frozen=True, eq=False)
class Particles:
    """One set of particles of a case: float64, C-contiguous, read-only arrays of one length.

    Attributes
    ----------
    x, y : ndarray
        Positions (wall at y = 0, fluid at y > 0).
    u, v : ndarray
        Velocity components (fluid: u = Uw + f(y), v = 0; wall particles: the wall velocity).
    volume, mass, rho : ndarray
        dx^2, rho0 dx^2 and rho0 for every particle.
    """

    x: np.ndarray
    y: np.ndarray
    u: np.ndarray
    v: np.ndarray
    volume: np.ndarray
    mass: np.ndarray
    rho: np.ndarray

    def __len__(self) -> int:
        return self.x.size

    def __repr__(self):
        return f"Particles(n={len(self)})"


@dataclass(frozen=True, eq=False)
class OperatorCase:
    """One case of the protocol: what a user's ``operator(case)`` receives.

    Attributes
    ----------
    h : float
        Smoothing length.
    dx : float
        Particle spacing (``dx_over_h * h``).
    radius : float
        The kernel's interaction radius in length units: ``support * h``, or the solver's
        cut-off ``UNBOUNDED_CUTOFF * h`` for the untruncated Gaussian. A pair counts only
        when r < radius.
    kernel : Kernel
        The kernel object sphverify uses (``kernel.w(s, h)``, ``kernel.dwds(s, h)``, ...).
    Uw : float
        Wall velocity (x-component; the wall is at rest in y).
    field : Field
        The manufactured field f; the fluid velocity is ``Uw + f(y)``.
    eta2 : float
        Regularisation of the pair factor r^2 / (r^2 + eta2 h^2), in units of h^2.
    rho0 : float
        Density of every particle.
    fluid, wall : Particles
        Fluid particles and fixed wall particles (see the module docstring).
    probe : ndarray of int64
        Indices into `fluid` of the column x = 0, sorted by y (read-only); on a perturbed
        strip the particles of the lattice column i = 0, sorted by their displaced y.
    wall_y : float
        The wall plane, 0.
    period : float or None
        The x-period P of a periodic strip, None for an open one.
    margin : float
        The strip's reach beyond the probes, in interaction radii (plus dx).
    perturbation : float
        The disorder ε of the fluid positions (0: the lattice).
    seed : int
        The seed of the displacements.
    """

    h: float
    dx: float
    radius: float
    kernel: Kernel
    Uw: float
    field: Field
    eta2: float
    rho0: float
    fluid: Particles
    wall: Particles
    probe: np.ndarray
    wall_y: float = 0.0
    period: float | None = None
    margin: float = 2.0
    perturbation: float = 0.0
    seed: int = 0

    @property
    def slip(self) -> bool:
        """True when the field does not vanish at the wall (f(0) != 0): a slip test."""
        return float(self.field.value(0.0)) != 0.0

    def __repr__(self):
        kind = "open" if self.period is None else f"periodic P={self.period:g}"
        if self.perturbation:
            kind += f", perturbed ε={self.perturbation:g} seed={self.seed}"
        return (f"OperatorCase(field={self.field.id!r}, kernel={self.kernel.id!r}, h={self.h:g}, dx={self.dx:g}, "
                f"{len(self.fluid)} fluid, {len(self.wall)} wall, {self.probe.size} probes, {kind})")


def interaction_radius(kernel: Kernel) -> float:
    """The interaction radius in units of h: the support, or ``UNBOUNDED_CUTOFF`` if unbounded."""
    return kernel.support if math.isfinite(kernel.support) else UNBOUNDED_CUTOFF


@dataclass(frozen=True, eq=False)
class _Strip:
    """The lattice of a case in units of dx (integer offsets), shared by every h and field."""

    fi: np.ndarray       # fluid column i (x = i dx on the lattice)
    fj: np.ndarray       # fluid row j (y = (j + 1/2) dx on the lattice)
    wi: np.ndarray       # wall column
    wk: np.ndarray       # wall row k (y = -(k + 1/2) dx)
    probe: np.ndarray    # indices into the fluid of the column i = 0, sorted by y
    period: int | None   # the period in units of dx (None: open)
    fx: np.ndarray       # fluid x / dx (i, or i + a displacement on a perturbed strip)
    fy: np.ndarray       # fluid y / dx (j + 1/2, or displaced)


@lru_cache(maxsize=64)
def _strip(R: float, margin: float, periodic: bool) -> _Strip:
    """The strip for an interaction radius of R lattice spacings (cached: built once per lattice)."""
    reach = margin * R + 1.0                              # beyond the probes, in dx
    jp = max(int(math.ceil(PROBE_REACH * R - 0.5 - 1e-9)), 0)   # highest probe row: (jp + 1/2) >= 3 R
    ny = jp + int(math.ceil(reach - 1e-9)) + 1
    if periodic:
        n = max(int(math.ceil(margin * R - 1e-9)), 1)     # P = 2 n dx >= 2 margin R dx
        cols = np.arange(-n, n)
        period = 2 * n
    else:
        n = int(math.ceil(reach - 1e-9))
        cols = np.arange(-n, n + 1)
        period = None
    if cols.size * ny > MAX_STRIP_PARTICLES:
        raise InputError(f"the strip would hold {cols.size * ny} fluid particles (more than "
                         f"{MAX_STRIP_PARTICLES}): increase `dx_over_h` or decrease `margin`")
    nk = int(math.ceil(R - 1e-12))
    fj, fi = np.divmod(np.arange(ny * cols.size), cols.size)
    fi = cols[fi]
    wk, wi = np.divmod(np.arange(nk * cols.size), cols.size)
    wi = cols[wi]
    probe = np.flatnonzero((fi == 0) & (fj <= jp))
    probe = probe[np.argsort(fj[probe], kind="stable")]
    fx, fy = fi.astype(np.float64), fj + 0.5
    for a in (fi, fj, wi, wk, probe, fx, fy):
        a.setflags(write=False)
    return _Strip(fi=fi, fj=fj, wi=wi, wk=wk, probe=probe.astype(np.int64), period=period, fx=fx, fy=fy)


@lru_cache(maxsize=64)
def _perturbed_strip(R: float, margin: float, periodic: bool, eps: float, seed: int) -> _Strip:
    """The strip of :func:`_strip` with its fluid particles displaced (cached: one draw per lattice, eps, seed).

    Displacements uniform in [-eps dx/2, eps dx/2]^2 (``scenes._lattice.perturb``, drawn by
    ``numpy.random.default_rng(seed)`` in units of dx, so every h of a ladder sees the same
    arrangement scaled); a draw that would put a particle at or below the wall (y <= 0) is
    redrawn, never clipped; on a periodic strip x is wrapped into [-P/2, P/2). The wall
    particles stay on their lattice rows. The probes are the particles of the lattice column
    i = 0, sorted by their displaced y.
    """
    base = _strip(R, margin, periodic)
    rng = np.random.default_rng(seed)
    fx, fy = perturb(base.fi.astype(np.float64), base.fj + 0.5, eps, 1.0, rng, lambda idx, yn: yn > 0.0)
    if base.period is not None:
        fx = fx - base.period * np.floor((fx + 0.5 * base.period) / base.period)
    probe = base.probe[np.argsort(fy[base.probe], kind="stable")]
    for a in (fx, fy, probe):
        a.setflags(write=False)
    return _Strip(fi=base.fi, fj=base.fj, wi=base.wi, wk=base.wk, probe=probe, period=base.period, fx=fx, fy=fy)


def operator_case(field, *, kernel, h, dx_over_h=0.5, Uw=0.0, eta2=0.0, rho0=1.0, periodic=False, margin=2.0,
                  perturbation=0.0, seed=0) -> OperatorCase:
    r"""The :class:`OperatorCase` of one field, kernel and h.

    Parameters
    ----------
    field : str or Field
        The manufactured field f (``FIELDS`` id, e.g. ``"linear"``, or a Field); the fluid
        moves with u = Uw + f(y).
    kernel : str or Kernel
        A ``KERNELS`` id or object; its interaction radius sets the strip.
    h : float
        Smoothing length, > 0.
    dx_over_h : float
        Particle spacing over h, in (0, 1].
    Uw : float
        Wall velocity (x), finite.
    eta2 : float
        Pair regularisation, in units of h^2, >= 0 (passed on to the operator).
    rho0 : float
        Density, > 0.
    periodic : bool
        An x-periodic strip (``case.period`` set) instead of an open one.
    margin : float
        Reach of the strip beyond the probes, in interaction radii (plus dx), >= 1.
    perturbation : float
        Disorder ε in [0, 1]: every fluid particle displaced uniformly in
        [-ε dx/2, ε dx/2]^2 (redrawn, never clipped, where it would reach y <= 0; wrapped
        into the period on a periodic strip). The wall particles stay on the lattice. 0:
        the lattice.
    seed : int
        Seed of the displacements (``numpy.random.default_rng(seed)``, drawn in units of dx:
        every h sees the same arrangement, scaled), >= 0.

    Returns
    -------
    OperatorCase
        With fresh read-only arrays.

    Raises
    ------
    InputError
        A bad argument, named in backticks.
    """
    field = FIELDS.resolve(field, "field")
    h = positive("h", h)
    o = strip_options(kernel=kernel, dx_over_h=dx_over_h, Uw=Uw, eta2=eta2, rho0=rho0, periodic=periodic,
                      margin=margin, perturbation=perturbation, seed=seed)
    return _build_case(o.strip, field, o.kernel, h, o.dx_over_h * h, o.radius_over_h * h, o.Uw, o.eta2, o.rho0,
                       o.margin, o.perturbation, o.seed)


@dataclass(frozen=True)
class StripOptions:
    """The checked options of a ladder of cases, and the strip (lattice) they share."""

    kernel: Kernel
    dx_over_h: float
    Uw: float
    eta2: float
    rho0: float
    periodic: bool
    margin: float
    radius_over_h: float
    perturbation: float
    seed: int
    strip: _Strip


def strip_options(*, kernel, dx_over_h, Uw, eta2, rho0, periodic, margin, perturbation, seed=0) -> StripOptions:
    """Check the options of :func:`operator_case` other than field and h (the one home of these checks).

    Parameters are those of :func:`operator_case`.

    Raises
    ------
    InputError
        A bad argument, named in backticks.
    """
    kernel = KERNELS.resolve(kernel, "kernel")
    r = positive("dx_over_h", dx_over_h)
    if r > 1.0:
        raise InputError(f"`dx_over_h` must be in (0, 1], got {dx_over_h!r}")
    Uw = finite("Uw", Uw)
    eta2 = finite("eta2", eta2)
    if eta2 < 0.0:
        raise InputError(f"`eta2` must be >= 0 (in units of h^2), got {eta2!r}")
    rho0 = positive("rho0", rho0)
    periodic = flag("periodic", periodic)
    margin = finite("margin", margin)
    if margin < 1.0:
        raise InputError(f"`margin` must be >= 1 (interaction radii beyond the probes), got {margin!r}")
    eps = finite("perturbation", perturbation)
    if not 0.0 <= eps <= MAX_PERTURBATION:
        raise InputError(f"`perturbation` must be in [0, {MAX_PERTURBATION:g}] (displacements uniform in "
                         f"[-perturbation dx/2, perturbation dx/2]^2), got {perturbation!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(f"`seed` must be an int >= 0 (the seed of the perturbed strips), got {seed!r}")
    q = interaction_radius(kernel)
    return StripOptions(kernel=kernel, dx_over_h=r, Uw=Uw, eta2=eta2, rho0=rho0, periodic=periodic, margin=margin,
                        radius_over_h=q, perturbation=eps, seed=int(seed),
                        strip=_perturbed_strip(q / r, margin, periodic, eps, int(seed)) if eps > 0.0
                        else _strip(q / r, margin, periodic))


def _build_case(strip: _Strip, field, kernel, h, dx, radius, Uw, eta2, rho0, margin, perturbation=0.0,
                seed=0) -> OperatorCase:
    fy = strip.fy * dx
    nf, nw = strip.fi.size, strip.wi.size
    vol, mass = dx * dx, rho0 * dx * dx
    fluid = Particles(x=_frozen(strip.fx * dx), y=_frozen(fy), u=_frozen(Uw + field.value(fy)),
                      v=_frozen(np.zeros(nf)), volume=_frozen(np.full(nf, vol)), mass=_frozen(np.full(nf, mass)),
                      rho=_frozen(np.full(nf, rho0)))
    wall = Particles(x=_frozen(strip.wi * dx), y=_frozen(-(strip.wk + 0.5) * dx), u=_frozen(np.full(nw, Uw)),
                     v=_frozen(np.zeros(nw)), volume=_frozen(np.full(nw, vol)), mass=_frozen(np.full(nw, mass)),
                     rho=_frozen(np.full(nw, rho0)))
    probe = strip.probe.copy()
    probe.setflags(write=False)
    return OperatorCase(h=h, dx=dx, radius=radius, kernel=kernel, Uw=Uw, field=field, eta2=eta2, rho0=rho0,
                        fluid=fluid, wall=wall, probe=probe, wall_y=0.0,
                        period=None if strip.period is None else strip.period * dx, margin=margin,
                        perturbation=perturbation, seed=seed)
