"""Mutant: acos without clipping, so the stretched arm (cos q2 rounded past 1) raises a math domain error."""
MUTATES = "arm_inverse_kinematics"

import math


def arm_inverse_kinematics(x, y, elbow):
    l1 = l2 = 0.5
    q2 = math.acos((x * x + y * y - l1 ** 2 - l2 ** 2) / (2 * l1 * l2))
    if elbow == "up":
        q2 = -q2
    return (math.atan2(y, x) - math.atan2(l2 * math.sin(q2), l1 + l2 * math.cos(q2)), q2)
