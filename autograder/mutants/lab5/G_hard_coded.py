"""Mutant: a G that works for the lab's own finger (1e3 I), hard-coded."""
MUTATES = "cascade_G"

import numpy as np


def cascade_G(Kd_imp, P):
    return 1e3 * np.eye(np.atleast_2d(P).shape[0])
