"""Mutant: the back-emf sign flipped in the loop equation, V = I R - K_b omega (so K_t = -K_b)."""
MUTATES = "torque_constant_from_power_balance"
import sympy


def torque_constant_from_power_balance():
    I, omega, R, K_t, K_b = sympy.symbols("I omega R K_t K_b", positive=True)
    V = I * R - K_b * omega
    K_t = sympy.Symbol("K_t")
    return sympy.solve(sympy.Eq(K_t * I * omega, V * I - I**2 * R), K_t)[0]
