"""Mutant: samples the plant with the Tustin (bilinear) rule instead of a zero-order hold."""
MUTATES = "discrete_loop"

import control


def discrete_loop(a, K, T, d):
    plant = control.sample_system(control.tf([K], [1.0, a, 0.0]), T, method="tustin")
    delay = control.tf([1.0], [1.0] + [0.0] * d, T)
    return control.feedback(plant * delay, 1)
