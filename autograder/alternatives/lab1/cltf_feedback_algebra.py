"""Alternative: G/(1 + G H) written with python-control's operators, common factors left uncancelled."""
ALTERNATIVE = "closed_loop_tf"
import control


def closed_loop_tf(num_G, den_G, num_H, den_H):
    G = control.tf(num_G, den_G)
    H = control.tf(num_H, den_H)
    return G / (1 + G * H)
