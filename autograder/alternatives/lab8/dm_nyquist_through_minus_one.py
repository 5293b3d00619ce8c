"""Alternative: the delay found as the root of the angle of -L(j wc) exp(-j wc t), without the PM formula."""
ALTERNATIVE = "delay_margin"
import numpy as np
from scipy import optimize


def delay_margin(num, den):
    _, wc = phase_margin(num, den)
    L = complex(freq_response(num, den, np.array([wc]))[0])
    # the angle of -L e^{-j wc t} falls from PM to 0 as t grows from 0 to the delay margin
    f = lambda t: np.angle(-L * np.exp(-1j * wc * t))
    hi = np.pi / wc * (1 - 1e-12)
    return optimize.brentq(f, 0.0, hi, xtol=1e-16, rtol=1e-14)
