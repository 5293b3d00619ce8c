"""Tests of autograder/checks/lab5.py (parts B, C, E, F): designed inputs are valid, a float Kd_imp is accepted."""
import numpy as np
import pytest
import scipy.linalg

from autograder import framework, runner
from autograder.checks import lab5
from course.models import tendon_finger as tf


@pytest.mark.parametrize("seed", range(5))
def test_general_coupling_has_a_positive_null_direction(seed):
    P = lab5._general_coupling(np.random.default_rng(seed))
    null = scipy.linalg.null_space(P.T)
    assert P.shape == (4, 3) and null.shape == (4, 1)
    h = null[:, 0] * np.sign(null[:, 0].sum())
    assert np.all(h > 0)


def reference():
    return {
        "impedance_torque": tf.impedance_torque,
        "tendon_forces": tf.tendon_forces,
        "cascade_condition": lambda Kd, P, G: (lambda r: (bool(r[0]), float(r[1]["schur"])))(tf.schur_condition(Kd, P, G)),
        "cascade_G": lambda Kd, P: tf.cascade_G(Kd, P),
    }


@pytest.mark.parametrize("name", ["test_impedance_hidden", "test_tendon_forces_hidden", "test_cascade_hidden",
                                  "test_G_hidden"])
def test_reference_passes_the_designed_inputs(name):
    result = framework.run_check(getattr(lab5, name), runner.NamespaceStudent(reference()), lab="lab5",
                                 student_id="ana")
    assert result["passed"], result["message"]


def test_shape_only_code_fails_on_a_float_damping():
    ns = reference()
    ns["cascade_condition"] = lambda Kd, P, G: (bool(Kd.shape), 0.0)
    assert not framework.run_check(lab5.test_cascade_hidden, runner.NamespaceStudent(ns), lab="lab5",
                                   student_id="ana")["passed"]
