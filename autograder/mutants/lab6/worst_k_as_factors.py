"""Mutant: k_values read as factors of the model's stiffness (k = params["k"] * value)."""
MUTATES = "worst_real_parts"

import numpy as np


def worst_real_parts(params, K, k_values):
    return np.array([perturbed_poles(params, K, params["k"] * k).real.max() for k in k_values])
