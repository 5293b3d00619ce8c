"""Mutant: returns the roots of a low-order Padé model without refining them on the true function."""
MUTATES = "rightmost_delay_roots"

import control
import numpy as np


def rightmost_delay_roots(a, K, t0, n=4):
    if t0 == 0:
        roots = np.roots([1.0, a, K]).astype(complex)
    else:
        num, den = control.pade(t0, max(n, 2))
        roots = np.roots(np.polyadd(np.polymul([1.0, a, 0.0], den), K * np.asarray(num))).astype(complex)
    roots = sorted(roots, key=lambda z: (-z.real, -z.imag))
    return np.array(roots[:n])
