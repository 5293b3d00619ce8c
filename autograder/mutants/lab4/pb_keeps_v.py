"""Mutant: V is never replaced by the loop equation, so the answer still depends on the supply voltage."""
MUTATES = "torque_constant_from_power_balance"

import sympy


def torque_constant_from_power_balance():
    I, omega, R, K_t, V = sympy.symbols("I omega R K_t V", positive=True)
    return sympy.solve(sympy.Eq(K_t * I * omega, V * I - I**2 * R), K_t)[0]
