"""Mutant: returns the open loop z^-d G(z) instead of the closed loop."""
MUTATES = "discrete_loop"

import control


def discrete_loop(a, K, T, d):
    plant = control.sample_system(control.tf([K], [1.0, a, 0.0]), T, method="zoh")
    delay = control.tf([1.0], [1.0] + [0.0] * d, T)
    return plant * delay
