"""Mutant: the friction torque is put in the force bracket without dividing by the pulley radius."""
MUTATES = "tendon_force_torque"
import numpy as np


def tendon_force_torque(theta, theta_dot, theta_des, theta_dot_des, f_des, pulley, Kp, Kd, viscous, coulomb):
    theta, theta_dot, theta_des, theta_dot_des, f_des, r = (np.asarray(v, dtype=float) for v in
                                                            (theta, theta_dot, theta_des, theta_dot_des, f_des, pulley))
    b_hat = viscous * theta_dot + coulomb * np.sign(theta_dot)
    return r * (f_des + Kp * (theta_des - theta) + Kd * (theta_dot_des - theta_dot) + b_hat)
