"""Mutant: atan(y / x) instead of atan2(y, x), so targets behind the shoulder land in front."""
MUTATES = "arm_inverse_kinematics"

import math


def arm_inverse_kinematics(x, y, elbow):
    l1 = l2 = 0.5
    c2 = (x * x + y * y - l1 ** 2 - l2 ** 2) / (2 * l1 * l2)
    q2 = math.acos(min(1.0, max(-1.0, c2)))
    if elbow == "up":
        q2 = -q2
    q1 = math.atan(y / x) - math.atan2(l2 * math.sin(q2), l1 + l2 * math.cos(q2))
    return (q1, q2)
