"""Alternative: the transfer functions written with s = control.tf('s') and position = speed * (1/s)."""
ALTERNATIVE = "motor_transfer_functions"
import control


def motor_transfer_functions(R, L, Kt, J, B):
    s = control.tf("s")
    speed = Kt / ((L * s + R) * (J * s + B) + Kt * Kt)
    return speed, speed * (1 / s)
