"""Alternative: theta(t) from sympy.apart term by term, without Heaviside, and Theta(s) written as a factored product."""
ALTERNATIVE = ("arm_step_transform", "arm_step_response")
import sympy

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")


def arm_step_transform(K, a):
    return sympy.Rational(1, 1) / s * K / (s**2 + a * s + K)


def arm_step_response(K, a):
    F = sympy.apart(sympy.together(arm_step_transform(K, a)), s, full=True).doit()
    return sympy.expand(sum(sympy.inverse_laplace_transform(term, s, t) for term in sympy.Add.make_args(F))
                        ).subs(sympy.Heaviside(t), 1)
