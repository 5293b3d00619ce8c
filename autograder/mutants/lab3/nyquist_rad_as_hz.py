"""Mutant: omega_max treated as a frequency in Hz, T = 1 / (2 omega_max)."""
MUTATES = "nyquist_period"


def nyquist_period(omega_max):
    return 1.0 / (2.0 * omega_max)
