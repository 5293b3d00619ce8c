"""Mutant: the position is taken as s times the speed (differentiating instead of integrating)."""
MUTATES = "motor_transfer_functions"

import control
import numpy as np


def motor_transfer_functions(R, L, Kt, J, B):
    den = np.polyadd(np.polymul([L, R], [J, B]), [Kt * Kt])
    return control.tf([Kt], den), control.tf([Kt, 0.0], den)
