r"""A vectorisable float64 exponential for compiled loops (no formulas of kernels here).

numba compiles ``math.exp`` to a call of the C library's ``exp``; LLVM can turn
that call into a vector instruction only with Intel's SVML
(``numba.config.USING_SVML``), so a loop that calls it stays scalar. ``fast_exp``
is written from additions, multiplications and integer bit operations only, so
that LLVM's loop vectoriser can vectorise a loop that calls it:

.. math:: e^x = 2^n e^r, \qquad n = \mathrm{round}(x / \ln 2), \qquad
          r = x - n \ln 2 \in [-\tfrac12\ln 2, \tfrac12\ln 2],

with :math:`n \ln 2` split into a high and a low part (Cody and Waite),
:math:`e^r` a degree-11 polynomial (the Chebyshev interpolant of exp on
[-0.3466, 0.3466], truncation error 3.2e-18) in Horner form, n obtained by the
1.5 * 2^52 rounding trick (read off the bits, no float-to-int conversion) and
:math:`2^n` built by writing n + 1023 into the exponent bits. The steps are
fused multiply-adds (``llvm.fma``: one IEEE rounding each, the same result on
every machine; hardware FMA where the CPU has it), not fast-math contractions.

Accuracy: within 1 ulp of ``math.exp`` on [-708, 0] (tested on a dense grid
of [-40, 0] and at random points of [-708, 0]). Below -708 (and at -inf) it
returns 0 instead of exp's subnormal values (an absolute difference < 3e-308);
NaN gives NaN. Domain: x <= 0 (it is also accurate up to 709, which no caller uses;
there is no overflow handling).

References: W. J. Cody, W. Waite, Software Manual for the Elementary Functions
(Prentice-Hall, 1980), ch. 6; J.-M. Muller, Elementary Functions, 3rd ed.
(Birkhauser, 2016), sec. 11.3 (the rounding trick).
"""
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from .._jit import njit

__all__ = ["fast_exp", "FAST_EXP_MIN"]

#: Smallest argument of :func:`fast_exp` (2^n stays a normal number).
FAST_EXP_MIN = -708.0

_LOG2E = 1.4426950408889634
_LN2_HI = 6.93147180369123816490e-01     # 0x3FE62E42FEE00000: n * _LN2_HI exact for |n| < 2^11
_LN2_LO = 1.90821492927058770002e-10     # ln 2 - _LN2_HI
_ROUND = 6755399441055744.0              # 1.5 * 2^52: x + _ROUND rounds x to an integer
_ROUND_BITS = 0x4338000000000000         # the bits of _ROUND
# e^r ~ sum c_k r^k, k = 0..11: Chebyshev interpolant on [-0.34661, 0.34661] (mpmath.chebyfit, 40 digits)
_C2 = 0.5000000000000019
_C3 = 0.1666666666666668
_C4 = 0.04166666666648795
_C5 = 0.008333333333319589
_C6 = 0.0013888888952352863
_C7 = 0.00019841269890076403
_C8 = 2.4801485441561313e-05
_C9 = 2.755724088722987e-06
_C10 = 2.763265472252779e-07
_C11 = 2.5110049204818658e-08


@intrinsic
def _float_bits(typingctx, x):
    """The IEEE-754 bits of a float64, as an int64 (a no-op bit cast)."""
    if x != types.float64:
        return None

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))

    return types.int64(types.float64), codegen


@intrinsic
def _bits_float(typingctx, i):
    """The float64 with the given IEEE-754 bits (a no-op bit cast)."""
    if i != types.int64:
        return None

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return types.float64(types.int64), codegen


@intrinsic
def _fma(typingctx, a, b, c):
    """a * b + c rounded once (IEEE-754 fusedMultiplyAdd, ``llvm.fma``; not a fast-math contraction)."""
    if not (a == b == c == types.float64):
        return None

    def codegen(context, builder, signature, args):
        d = ir.DoubleType()
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(d, [d, d, d]), "llvm.fma.f64")
        return builder.call(fn, args)

    return types.float64(types.float64, types.float64, types.float64), codegen


@njit(error_model="numpy")
def fast_exp(x):
    """e^x for x <= 0: within 1 ulp of exp down to FAST_EXP_MIN, 0 below; vectorisable inside a loop."""
    y = _fma(x, _LOG2E, _ROUND)
    n = y - _ROUND                                    # round(x / ln 2), exactly an integer
    r = _fma(-n, _LN2_LO, _fma(-n, _LN2_HI, x))
    p = _fma(_C11, r, _C10)
    p = _fma(p, r, _C9)
    p = _fma(p, r, _C8)
    p = _fma(p, r, _C7)
    p = _fma(p, r, _C6)
    p = _fma(p, r, _C5)
    p = _fma(p, r, _C4)
    p = _fma(p, r, _C3)
    p = _fma(p, r, _C2)
    p = _fma(p, r, 1.0)
    p = _fma(p, r, 1.0)
    scale = _bits_float((_float_bits(y) - _ROUND_BITS + 1023) << 52)
    return 0.0 if x < FAST_EXP_MIN else p * scale

