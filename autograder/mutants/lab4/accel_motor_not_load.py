"""Mutant: returns the motor's acceleration, forgetting that the load turns eta times as fast."""
MUTATES = "load_acceleration"


def load_acceleration(tau_motor, J_motor, J_load, eta):
    return tau_motor / (J_motor + eta**2 * J_load)
