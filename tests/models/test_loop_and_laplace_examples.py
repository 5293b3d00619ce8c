"""The worked examples of sections 6.1-6.4, recomputed, checked against independent arithmetic."""
import numpy as np
import sympy as sp

from course.examples import loop_and_laplace as ex
from course.models.laplace import s, t


def test_step_example_denominator_from_the_definition():
    # (1/s) * K/(s(s + a) + K) with K = 1, a = 2, expanded by hand: s^3 + 2 s^2 + s
    got = ex.step_example(1, 2)
    assert sp.expand(got["denominator"] - (s**3 + 2 * s**2 + s)) == 0
    # the source prints s^2 (s + 2) + 1; we check whether our value agrees (it does not)
    assert sp.expand(s**2 * (s + 2) + 1 - got["denominator"]) != 0


def test_step_example_time_response_solves_the_ode():
    # theta'' + a theta' + K theta = K for t > 0, theta(0) = theta'(0) = 0
    theta = ex.step_example(1, 2)["theta"]
    assert sp.simplify(sp.diff(theta, t, 2) + 2 * sp.diff(theta, t) + theta - 1) == 0
    assert theta.subs(t, 0) == 0 and sp.diff(theta, t).subs(t, 0) == 0


def test_other_gains_give_other_shapes():
    # K = 5, a = 2: complex poles -1 +- 2j; the response must still solve the ODE
    theta = ex.step_example(5, 2)["theta"]
    assert sp.simplify(sp.diff(theta, t, 2) + 2 * sp.diff(theta, t) + 5 * theta - 5) == 0
    assert not theta.has(sp.I)


def test_worked_examples_flag_the_typos_found():
    examples = {e.key: e for e in ex.worked_examples()}
    assert not examples["arm.step_transform"].agrees
    assert examples["arm.step_partial_fractions"].agrees
    assert not examples["laplace.convergence_condition"].agrees
    for e in examples.values():
        assert e.agrees or len(e.note) > 20


def test_convergence_counterexample_is_finite_then_infinite():
    r = ex.convergence_counterexample(T=3.0)
    assert np.isfinite(r["bounded_before_T"]) and r["integrand_limit"] == sp.oo
