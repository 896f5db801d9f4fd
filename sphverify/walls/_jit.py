"""Compiled wall extensions: the velocity a wall model assigns beyond y = 0.

Each function returns the extended tangential velocity at a source height
``yp < 0`` as seen from an evaluation point at height ``y >= 0``.
"""
from .._jit import njit
from ..fields import _jit as fj

#: Private codes of the wall models (``Wall.code``), the ``wall_code`` of the compiled functions.
NONE, GP_ASM, GP_U0M, FFP, TAKEDA = 0, 1, 2, 3, 4


@njit(error_model="numpy")
def takeda_slope(poly, amp, wav, phase, y, Uw):
    """m = (f(y) - Uw) / y, so that the imaginary field is Uw + m * yp (yp < 0).

    Written as secant + slip / y; at y = 0 the slip term is dropped (the
    caller refuses y = 0 with slip) and m = f'(0).
    """
    m = fj.secant(poly, amp, wav, phase, y)
    if y > 0.0:
        m += (fj.value(poly, amp, wav, phase, 0.0) - Uw) / y
    return m


@njit(error_model="numpy")
def mirror_rule(wall_code, u_mirror, d, Uw, m):
    """The velocity a wall model gives a point at distance ``d`` beyond the wall.

    ``u_mirror`` is the fluid velocity at the mirror point (distance d inside),
    ``m`` the Takeda slope (u(y) - Uw) / y of the evaluation point. The one home
    of the mirror rules, used by the continuous integrals and the particle solver.
    """
    if wall_code == GP_ASM:       # ghost at -d carries 2 Uw - u(d)
        return 2.0 * Uw - u_mirror
    if wall_code == TAKEDA:       # Uw - (|yp| / y) (u(y) - Uw)
        return Uw - d * m
    return Uw                # GP-U0M and FFP: the wall velocity


@njit(error_model="numpy")
def offset_extension(wall_code, poly, amp, wav, phase, yp, Uw, m):
    """u~(yp) - f(0) at yp < 0, the one home of each wall model's formula.

    Written relative to f(0) so that a large constant in the field (or a large
    wall velocity) does not swamp the differences the operators integrate.
    ``m`` is the Takeda slope of the evaluation point (unused otherwise).
    """
    if wall_code == NONE:         # the field's own formula
        return fj.difference(poly, amp, wav, phase, yp, 0.0)
    # the mirror rule is affine in (velocities, Uw), so it applies to offsets from f(0) as is
    slip = Uw - fj.value(poly, amp, wav, phase, 0.0)
    u_mirror = fj.difference(poly, amp, wav, phase, -yp, 0.0) if wall_code == GP_ASM else 0.0
    return mirror_rule(wall_code, u_mirror, -yp, slip, m)


@njit(error_model="numpy")
def extend(wall_code, poly, amp, wav, phase, yp, Uw, m):
    """Extended velocity u~(yp) at yp < 0."""
    return fj.value(poly, amp, wav, phase, 0.0) + offset_extension(wall_code, poly, amp, wav, phase, yp, Uw, m)


@njit(error_model="numpy")
def deficit(wall_code, poly, amp, wav, phase, y, yp, Uw, m):
    """f(y) - u~(yp) for a source at yp < 0 seen from y, without cancellation."""
    return (fj.difference(poly, amp, wav, phase, y, 0.0)
            - offset_extension(wall_code, poly, amp, wav, phase, yp, Uw, m))


@njit(error_model="numpy")
def map_extend(wall_code, poly, amp, wav, phase, y, yp, Uw, out):
    for i in range(yp.size):
        m = takeda_slope(poly, amp, wav, phase, y[i], Uw) if wall_code == TAKEDA else 0.0
        out[i] = extend(wall_code, poly, amp, wav, phase, yp[i], Uw, m)


@njit(error_model="numpy")
def map_takeda_slope(poly, amp, wav, phase, y, Uw, out):
    for i in range(y.size):
        out[i] = takeda_slope(poly, amp, wav, phase, y[i], Uw)
