"""Mutant: the load is reflected with 1/eta^2 (the reduction n = 1/eta used where eta belongs)."""
MUTATES = "load_acceleration"


def load_acceleration(tau_motor, J_motor, J_load, eta):
    return eta * tau_motor / (J_motor + J_load / eta**2)
