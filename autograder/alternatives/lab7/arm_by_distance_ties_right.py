"""Alternative: the arm by the distances to both shoulders (math.dist); a tie at y = 0 goes to the right arm."""
ALTERNATIVE = "choose_arm"

import math


def choose_arm(x, y):
    return "left" if math.dist((x, y), (0.0, 0.18)) < math.dist((x, y), (0.0, -0.18)) else "right"
