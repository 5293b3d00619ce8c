"""Alternative: poles as eigenvalues of the companion matrix, returned as a Python list sorted with sorted()."""
ALTERNATIVE = "closed_loop_poles"
import numpy as np


def closed_loop_poles(num_G, den_G, num_H, den_H):
    c = np.polyadd(np.convolve(den_G, den_H), np.convolve(num_G, num_H))
    c = np.trim_zeros(np.asarray(c, dtype=float), "f")
    companion = np.diag(np.ones(c.size - 2), -1)
    companion[0, :] = -c[1:] / c[0]
    return sorted(np.linalg.eigvals(companion).astype(complex), key=lambda p: -p.real)
