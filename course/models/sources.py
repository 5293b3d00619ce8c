"""The thesis's tables, in one place: Table 12.1 (the flexible joint and its target dynamics), Table 13.1
(the LQR costs) and the stiffness range of Figs. 12.3 and 12.4.

Values are in SI units. :mod:`course.models.flexible_joint` and :mod:`course.models.tendon_finger`
read them from here.

Examples
--------
>>> TABLE_12_1["k"]
0.605
"""
from __future__ import annotations

import numpy as np

__all__ = [
    "TABLE_12_1",
    "TABLE_12_1_TARGET",
    "TABLE_13_1_Q",
    "TABLE_13_1_R",
    "TABLE_13_1_INPUT_COSTS",
    "STIFFNESS_RANGE",
]


#: Plant parameters of the thesis's Table 12.1 (SI units: kg m^2, N m/rad, N m s/rad).
TABLE_12_1 = {"m": 4e-7, "b": 2e-3, "k": 0.605, "d_q": 0.0012, "d_theta": 0.0012}


#: Target dynamics of Table 12.1: two damped oscillators (rad/s and dimensionless).
TABLE_12_1_TARGET = {"omega1": 100.0, "omega2": 30.0, "xi1": 0.7, "xi2": 0.7}


#: State cost of the thesis's LQR design (eq. 13.9, Table 13.1).
TABLE_13_1_Q = np.diag([10.0, 0.01, 1.0, 0.01])


#: Input cost of eq. 13.10.
TABLE_13_1_R = 0.01


#: The three input costs simulated in Table 13.1 / Fig. 13.2.
TABLE_13_1_INPUT_COSTS = (1e-4, 1e-2, 1.0)


#: Range of spring stiffness [N m/rad] swept in the thesis's Figs. 12.3 and 12.4.
STIFFNESS_RANGE = (0.43, 1.15)
