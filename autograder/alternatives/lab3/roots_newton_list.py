"""Alternative: Padé seeds refined by a vectorised Newton iteration, returned as a Python list of complex numbers."""
ALTERNATIVE = "rightmost_delay_roots"
import control
import numpy as np


def rightmost_delay_roots(a, K, t0, n=4):
    if t0 == 0:
        r = np.roots([1.0, a, K]).astype(complex)
        return sorted(r, key=lambda z: (-z.real, -z.imag))[:n]
    P, Q = control.pade(t0, 3 * n + 4)
    z = np.roots(np.polyadd(np.polymul([1.0, a, 0.0], Q), K * np.asarray(P))).astype(complex)
    with np.errstate(all="ignore"):
        for _ in range(80):
            z = z - (z**2 + a * z + K * np.exp(-z * t0)) / (2 * z + a - K * t0 * np.exp(-z * t0))
        ok = np.isfinite(z) & (np.abs(z**2 + a * z + K * np.exp(-z * t0)) < 1e-9 * (1 + np.abs(z) ** 2))
    found = []
    for r in z[ok]:
        r = complex(r.real, 0.0) if abs(r.imag) < 1e-10 * (1 + abs(r)) else complex(r)
        if not any(abs(r - q) < 1e-7 * (1 + abs(q)) for q in found):
            found.append(r)
    return sorted(found, key=lambda z: (-z.real, -z.imag))[:n]
