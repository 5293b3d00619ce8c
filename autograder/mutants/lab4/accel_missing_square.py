"""Mutant: the load inertia is reflected with eta instead of eta squared."""
MUTATES = "load_acceleration"


def load_acceleration(tau_motor, J_motor, J_load, eta):
    return eta * tau_motor / (J_motor + eta * J_load)
