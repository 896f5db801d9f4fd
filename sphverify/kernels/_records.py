"""The named record compiled code takes a kernel by: ``KernelRecord`` (module level, for numba).

Every compiled function that needs a kernel's w(q) or w'(q)/q takes this one record (never an
integer code alone): the built-in kernels carry their private ``code`` and empty tables, a
user kernel (``sphverify.kernels.custom``) the code ``TABULATED`` and its piecewise Chebyshev
tables. All records have the same numba type, so each compiled function is compiled once for
every kernel, built-in or not.
"""
from collections import namedtuple

import numpy as np

__all__ = ["KernelRecord", "TABULATED", "builtin_record"]

#: The private code of the tabulated kernels (the built-in kernels have 0..5).
TABULATED = 6

#: A kernel as compiled code sees it. ``code`` picks the formula (0..5 the built-in kernels,
#: ``TABULATED`` the tables). The tables (empty for the built-in kernels): w vanishes for
#: q >= ``support``; segment s covers ``edges[s] <= q < edges[s + 1]`` (the breakpoints and
#: the support), split into ``count[s]`` uniform panels of width ``1 / inv_width[s]``, numbered
#: from ``first[s]``; row ``first[s] + k`` of ``w``, ``dw`` and ``dw_over_q`` holds the Chebyshev
#: coefficients of w, w' and w'/q on panel k of segment s, in t in [-1, 1] across the panel.
KernelRecord = namedtuple("KernelRecord", ["code", "support", "edges", "first", "count", "inv_width",
                                           "w", "dw", "dw_over_q"])


def builtin_record(code: int) -> KernelRecord:
    """The :data:`KernelRecord` of the built-in kernel of private `code` (empty tables).

    Parameters
    ----------
    code : int
        The kernel's private ``code``, 0..5.
    """
    empty1 = np.zeros(0)
    empty2 = np.zeros((0, 0))
    return KernelRecord(int(code), np.inf, empty1, np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64),
                        empty1, empty2, empty2.copy(), empty2.copy())
