"""Mutant: position_tf divides by s twice (Theta = W / s^2, as if integrating an acceleration)."""
MUTATES = "motor_transfer_functions"
import control
import numpy as np


def motor_transfer_functions(R, L, Kt, J, B):
    den = np.polyadd(np.polymul([L, R], [J, B]), [Kt * Kt])
    return control.tf([Kt], den), control.tf([Kt], np.polymul(den, [1.0, 0.0, 0.0]))
