"""Alternative: control.lqr, returning its 1 x 4 gain matrix as it comes."""
ALTERNATIVE = "lqr_gains"

import control


def lqr_gains(params, Q, R):
    A, B = flexible_joint_matrices(params)
    K, _S, _E = control.lqr(A, B, Q, R)
    return K
