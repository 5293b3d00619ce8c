"""Mutant: Kb is "converted" from Kt as if Kt were per rpm, Kb = Kt * 60 / (2 pi)."""
MUTATES = "motor_transfer_functions"

import math

import control
import numpy as np


def motor_transfer_functions(R, L, Kt, J, B):
    Kb = Kt * 60.0 / (2.0 * math.pi)
    den = np.polyadd(np.polymul([L, R], [J, B]), [Kt * Kb])
    return control.tf([Kt], den), control.tf([Kt], np.polymul(den, [1.0, 0.0]))
