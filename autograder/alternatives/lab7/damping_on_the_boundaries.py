"""Alternative: zeta = 0.8 and 1.2 exactly (the inclusive boundaries) at omega_n = 3 and 6 rad/s."""
ALTERNATIVE = "damping_cases"


def damping_cases():
    # 2 * 0.8 * 6 / (2 * 6) rounds to 0.8000000000000002: the boundary must still count as allowed
    return {"under": (36.0, 2 * 0.8 * 6.0), "critical": (9.0, 6.0), "over": (9.0, 2 * 1.2 * 3.0)}
