"""Mutant: Newton is started only from the two roots of s^2 + a s + K, so other roots are never found."""
MUTATES = "rightmost_delay_roots"

import numpy as np


def rightmost_delay_roots(a, K, t0, n=4):
    f = lambda s: s**2 + a * s + K * np.exp(-s * t0)
    df = lambda s: 2 * s + a - K * t0 * np.exp(-s * t0)
    roots = []
    for s in np.roots([1.0, a, K]).astype(complex):
        for _ in range(100):
            s = s - f(s) / df(s)
        roots.append(s)
    roots.sort(key=lambda z: (-z.real, -z.imag))
    while len(roots) < n:
        roots.append(roots[-1])
    return np.array(roots[:n])
