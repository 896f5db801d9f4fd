"""No-slip wall models for a flat wall at y = 0, fluid in y > 0."""
from __future__ import annotations

import numpy as np

from . import _jit

__all__ = ["Wall"]


class Wall:
    """Extends a tangential field f to y' < 0 for an evaluation point at height y.

    Subclasses set ``id``, ``label`` (display name) and the private ``code`` of the
    compiled extension (``walls/_jit.py`` holds every formula). ``per_point`` is True
    when the extension depends on the evaluation point (Takeda); ``discrete`` is False
    for a model with no particle form (``none``), which the solvers refuse.
    """

    id = ""
    label = ""
    code = -1
    per_point = False
    discrete = True

    def extension(self, field, y, yp, Uw=0.0):
        r"""Extended velocity :math:`\tilde u(y')` at heights `yp` < 0 seen from `y`.

        `y` and `yp` broadcast; the result has their broadcast shape.
        """
        y, yp = np.broadcast_arrays(np.asarray(y, dtype=float), np.asarray(yp, dtype=float))
        out = np.empty(yp.size)
        _jit.map_extend(self.code, *field.parts, np.ascontiguousarray(y.ravel()),
                        np.ascontiguousarray(yp.ravel()), float(Uw), out)
        return out.reshape(yp.shape)

    def extension_polynomial(self, field, y, Uw=0.0):
        """Coefficients b_j (increasing powers of y') of the extension of a polynomial field.

        Shape (n, y.size): column i holds the extension seen from ``y[i]``. The
        same model as :meth:`extension`, written as a polynomial for the
        closed-form integrals; a test checks that the two agree.
        """
        _no_polynomial(self)

    def check(self, field, y, Uw):
        """Refuse evaluation points where the model is undefined (default: none)."""

    def __repr__(self):
        return f"{type(self).__name__}()"


def _no_polynomial(wall):
    raise NotImplementedError(f"wall {wall.id!r} has no polynomial form of its extension")
