"""Mutant: the back-emf is added to the supply instead of opposing it (positive feedback)."""
MUTATES = "motor_transfer_functions"

import control
import numpy as np


def motor_transfer_functions(R, L, Kt, J, B):
    den = np.polysub(np.polymul([L, R], [J, B]), [Kt * Kt])
    return control.tf([Kt], den), control.tf([Kt], np.polymul(den, [1.0, 0.0]))
