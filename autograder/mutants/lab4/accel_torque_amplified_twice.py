"""Mutant: the output torque tau/eta is divided by the motor-side inertia (mixing the two shafts)."""
MUTATES = "load_acceleration"


def load_acceleration(tau_motor, J_motor, J_load, eta):
    return (tau_motor / eta) / (J_motor + eta**2 * J_load)
