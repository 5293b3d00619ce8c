"""Alternative: folds each frequency in a Python loop; returns a list for an array and a float for a number."""
ALTERNATIVE = "alias_frequency"
import math


def alias_frequency(f, fs):
    def fold(x):
        x = math.fmod(float(x), fs)
        return fs - x if x > fs / 2 else x

    if hasattr(f, "__len__"):
        return [fold(x) for x in f]
    return fold(f)
