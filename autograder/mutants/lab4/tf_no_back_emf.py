"""Mutant: the back-emf is left out of the loop equation, so the speed grows as if only friction held it back."""
MUTATES = "motor_transfer_functions"

import control
import numpy as np


def motor_transfer_functions(R, L, Kt, J, B):
    den = np.polymul([L, R], [J, B])
    return control.tf([Kt], den), control.tf([Kt], np.polymul(den, [1.0, 0.0]))
