"""Mutant: a complex pair is listed lower member first (the lab asks for positive imaginary part first)."""
MUTATES = "rightmost_delay_roots"
import control
import numpy as np

def rightmost_delay_roots(a, K, t0, n=4):
    """Return the n rightmost roots of s^2 + a s + K exp(-s t0), rightmost first (upper member of a pair first)."""
    f = lambda s: s**2 + a * s + K * np.exp(-s * t0)
    df = lambda s: 2 * s + a - K * t0 * np.exp(-s * t0)
    if t0 == 0:
        seeds = np.roots([1.0, a, K]).astype(complex)
    else:
        order = 2 * n + 6
        num, den = control.pade(t0, order)
        seeds = np.roots(np.polyadd(np.polymul([1.0, a, 0.0], den), K * np.asarray(num))).astype(complex)
    roots = []
    for s in seeds:
        with np.errstate(all="ignore"):   # a seed that runs away may overflow exp; it is dropped below
            for _ in range(100):
                step = f(s) / df(s)
                s = s - step
                if not abs(step) > 1e-14 * (1 + abs(s)):
                    break
            converged = abs(f(s)) <= 1e-9 * (1 + abs(s) ** 2)
        if not converged:
            continue                      # Newton did not converge from this seed
        if abs(s.imag) < 1e-10 * (1 + abs(s)):
            s = complex(s.real, 0.0)
        if all(abs(s - r) > 1e-8 * (1 + abs(r)) for r in roots):
            roots.append(s)
    roots.sort(key=lambda z: (-z.real, z.imag))
    return np.array(roots[:n])
