"""Mutant: the inductance is dropped even when L > 0 (always the first-order model)."""
MUTATES = "motor_transfer_functions"

import control


def motor_transfer_functions(R, L, Kt, J, B):
    den = [R * J, R * B + Kt * Kt]
    return control.tf([Kt], den), control.tf([Kt], den + [0.0])
