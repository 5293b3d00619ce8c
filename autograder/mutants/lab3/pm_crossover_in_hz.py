"""Mutant: the crossover frequency returned in Hz (w_c / 2 pi) while t_crit is right."""
MUTATES = "critical_delay_phase_margin"
import math

def critical_delay_phase_margin(a, K):
    """Return (t_crit, omega_c): the critical delay in s from the phase margin, and the crossover frequency in rad/s."""
    w_c = math.sqrt((math.sqrt(a**4 + 4 * K**2) - a**2) / 2)
    phase_margin = math.pi / 2 - math.atan(w_c / a)
    return phase_margin / w_c, w_c / (2 * math.pi)
