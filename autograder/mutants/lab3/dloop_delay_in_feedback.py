"""Mutant: the delay z^-d put in the feedback path, G / (1 + z^-d G): same poles and DC gain, other response."""
MUTATES = "discrete_loop"
import control

def discrete_loop(a, K, T, d):
    """Return the closed loop of K/(s(s+a)) sampled with a zero-order hold (period T) and d samples of delay."""
    plant = control.sample_system(control.tf([K], [1.0, a, 0.0]), T, method="zoh")
    delay = control.tf([1.0], [1.0] + [0.0] * d, T)
    return control.feedback(plant, delay)
