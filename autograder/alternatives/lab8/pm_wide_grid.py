"""Alternative: a wide logarithmic grid (1e-6 to 1e6 rad/s) brackets the crossover, brentq refines it."""
ALTERNATIVE = "phase_margin"
import numpy as np
from scipy import optimize


def phase_margin(num, den):
    w = np.logspace(-6, 6, 1201)
    mag = np.abs(freq_response(num, den, w))
    i = int(np.flatnonzero((mag[:-1] >= 1) & (mag[1:] < 1))[0])
    wc = optimize.brentq(lambda x: abs(freq_response(num, den, np.array([x]))[0]) - 1.0, w[i], w[i + 1],
                         xtol=1e-14 * w[i], rtol=1e-14)
    L = freq_response(num, den, np.array([wc]))[0]
    # phase in (-360, 0] continued from -90 at low frequency, then the margin 180 + phase wrapped to (-180, 180]
    pm = (np.degrees(np.angle(L)) % 360.0) - 180.0
    return pm, wc
