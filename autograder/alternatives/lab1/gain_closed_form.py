"""Alternative: A = B^2 / (4 J zeta^2) in one line, zeta from the overshoot given as a fraction via log1p."""
ALTERNATIVE = "gain_for_overshoot"
import numpy as np


def gain_for_overshoot(J, B, overshoot):
    ln_mp = np.log1p(overshoot / 100.0 - 1.0)
    zeta_squared = ln_mp**2 / (np.pi**2 + ln_mp**2)
    return float(B**2 / (4.0 * J * zeta_squared))
