"""Mutant: position_tf is the speed transfer function again (the integrator 1/s forgotten)."""
MUTATES = "motor_transfer_functions"
import control
import numpy as np


def motor_transfer_functions(R, L, Kt, J, B):
    den = np.polyadd(np.polymul([L, R], [J, B]), [Kt * Kt])
    return control.tf([Kt], den), control.tf([Kt], den)
