"""Alternative: K_t = (V I - I^2 R) / (I omega) with V substituted, simplified instead of solved."""
ALTERNATIVE = "torque_constant_from_power_balance"
import sympy


def torque_constant_from_power_balance():
    I, omega, R, K_b = sympy.symbols("I omega R K_b", positive=True)
    V = I * R + K_b * omega
    return sympy.simplify((V * I - I**2 * R) / (I * omega))
