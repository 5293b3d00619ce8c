"""Alternative: the closed loop built from the sampled plant's polynomials, num / (z^d den + num), no feedback()."""
ALTERNATIVE = "discrete_loop"
import control
import numpy as np


def discrete_loop(a, K, T, d):
    plant = control.sample_system(control.tf([K], [1.0, a, 0.0]), T, method="zoh")
    num, den = np.ravel(plant.num[0][0]), np.ravel(plant.den[0][0])
    characteristic = np.polyadd(np.concatenate([den, np.zeros(d)]), num)
    return control.tf(num, characteristic, T)
