"""Mutant: the armature polynomial written [R, L] (R s + L) instead of [L, R] (L s + R)."""
MUTATES = "motor_transfer_functions"
import control
import numpy as np


def motor_transfer_functions(R, L, Kt, J, B):
    den = np.polyadd(np.polymul([R, L], [J, B]), [Kt * Kt])
    return control.tf([Kt], den), control.tf([Kt], np.polymul(den, [1.0, 0.0]))
