"""Compiled evaluation of f(y) = sum_k c_k y^k + sum_j a_j sin(k_j y + phi_j)."""
import math

from .._jit import njit


@njit(error_model="numpy")
def value(poly, amp, wav, phase, y):
    acc = 0.0
    for i in range(poly.size - 1, -1, -1):  # Horner
        acc = acc * y + poly[i]
    for j in range(amp.size):
        acc += amp[j] * math.sin(wav[j] * y + phase[j])
    return acc


@njit(error_model="numpy")
def derivative(poly, amp, wav, phase, y, order):
    """d^order f / dy^order for order in {1, 2, 4}."""
    acc = 0.0
    for i in range(poly.size - 1, order - 1, -1):
        c = poly[i]
        for m in range(order):
            c *= i - m
        acc = acc * y + c
    for j in range(amp.size):
        k = wav[j]
        arg = wav[j] * y + phase[j]
        if order == 1:
            acc += amp[j] * k * math.cos(arg)
        elif order == 2:
            acc -= amp[j] * k * k * math.sin(arg)
        else:
            acc += amp[j] * k**4 * math.sin(arg)
    return acc


@njit(error_model="numpy")
def secant(poly, amp, wav, phase, y):
    """(f(y) - f(0)) / y without cancellation; f'(0) at y = 0."""
    acc = 0.0
    for i in range(poly.size - 1, 0, -1):
        acc = acc * y + poly[i]
    for j in range(amp.size):
        k = wav[j]
        if y == 0.0:
            acc += amp[j] * k * math.cos(phase[j])
        else:  # sin(a) - sin(b) = 2 cos((a+b)/2) sin((a-b)/2)
            acc += 2.0 * amp[j] * math.cos(0.5 * k * y + phase[j]) * math.sin(0.5 * k * y) / y
    return acc


@njit(error_model="numpy")
def difference(poly, amp, wav, phase, a, b):
    """f(a) - f(b) without cancellation of the constant and of nearby values.

    a^k - b^k = a (a^{k-1} - b^{k-1}) + b^{k-1} (a - b); sin x - sin z = 2 cos((x+z)/2) sin((x-z)/2).
    """
    d = a - b
    acc = 0.0
    dk = d            # a^k - b^k for k = 1
    bk = 1.0          # b^{k-1}
    for k in range(1, poly.size):
        acc += poly[k] * dk
        bk *= b
        dk = a * dk + bk * d
    for j in range(amp.size):
        k = wav[j]
        acc += 2.0 * amp[j] * math.cos(0.5 * k * (a + b) + phase[j]) * math.sin(0.5 * k * d)
    return acc
