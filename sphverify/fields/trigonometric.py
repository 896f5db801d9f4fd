"""Sine manufactured fields."""
from __future__ import annotations

import math

from .._validate import finite
from ._base import Field

__all__ = ["Sine", "SineSum"]


class Sine(Field):
    r""":math:`f = c + A \sin(k y + \varphi)`; defaults A = 1, k = pi, phi = 0, c = 0."""

    id = "sine"
    label = "u = sin(πy)"

    def __init__(self, amplitude=1.0, wavenumber=math.pi, phase=0.0, offset=0.0):
        super().__init__((finite("offset", offset),),
                         [(finite("amplitude", amplitude), finite("wavenumber", wavenumber),
                           finite("phase", phase))])


class SineSum(Field):
    r""":math:`f = c + \sum_j A_j \sin(k_j y + \varphi_j)` from (A, k, phi) triples."""

    id = "sine-sum"
    label = "sine series"

    def __init__(self, terms, offset=0.0):
        super().__init__((finite("offset", offset),), terms)
