"""Mutant: H is forgotten, the loop is closed as if with unity feedback, G/(1 + G)."""
MUTATES = "closed_loop_tf"
import control
import numpy as np


def closed_loop_tf(num_G, den_G, num_H, den_H):
    return control.tf(num_G, np.polyadd(den_G, num_G))
