"""Mutant: keeps only roots with a non-negative imaginary part, so each complex pair counts once."""
MUTATES = "rightmost_delay_roots"

import control
import numpy as np


def rightmost_delay_roots(a, K, t0, n=4):
    f = lambda s: s**2 + a * s + K * np.exp(-s * t0)
    df = lambda s: 2 * s + a - K * t0 * np.exp(-s * t0)
    if t0 == 0:
        seeds = np.roots([1.0, a, K]).astype(complex)
    else:
        num, den = control.pade(t0, 2 * n + 6)
        seeds = np.roots(np.polyadd(np.polymul([1.0, a, 0.0], den), K * np.asarray(num))).astype(complex)
    roots = []
    for s in seeds:
        for _ in range(100):
            s = s - f(s) / df(s)
        if abs(f(s)) > 1e-9 * (1 + abs(s) ** 2) or s.imag < -1e-10:
            continue
        if abs(s.imag) < 1e-10 * (1 + abs(s)):
            s = complex(s.real, 0.0)
        if all(abs(s - r) > 1e-8 * (1 + abs(r)) for r in roots):
            roots.append(s)
    roots.sort(key=lambda z: (-z.real, -z.imag))
    return np.array(roots[:n])
