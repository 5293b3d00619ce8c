"""Mutant: the position error is taken as theta - theta_des (positive feedback on the motor position)."""
MUTATES = "tendon_force_torque"
import numpy as np


def tendon_force_torque(theta, theta_dot, theta_des, theta_dot_des, f_des, pulley, Kp, Kd, viscous, coulomb):
    theta, theta_dot, theta_des, theta_dot_des, f_des, r = (np.asarray(v, dtype=float) for v in
                                                            (theta, theta_dot, theta_des, theta_dot_des, f_des, pulley))
    b_hat = (viscous * theta_dot + coulomb * np.sign(theta_dot)) / r
    return r * (f_des + Kp * (theta - theta_des) + Kd * (theta_dot_des - theta_dot) + b_hat)
