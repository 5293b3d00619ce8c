"""Tests of autograder.framework: registration, comparisons, messages, hidden checks, errors."""
import numpy as np
import pytest

from autograder import framework as fw
from autograder.framework import CheckFailed, check, expect_close, expect_equal, fail


class FakeStudent:
    def __init__(self, **functions):
        self.functions = functions

    def call(self, name, *args, **kwargs):
        fw.note_call(name)
        if name not in self.functions:
            raise fw.MissingFunction(name, "not defined")
        return self.functions[name](*args, **kwargs)


def _module(**ns):
    return ns


def test_check_registers_spec_and_keeps_function():
    @check(["f", "g"], points=2.5, hidden=True, timeout=3)
    def test_x(student, rng):
        pass

    spec = test_x.__check__
    assert (spec.functions, spec.points, spec.hidden, spec.timeout) == (("f", "g"), 2.5, True, 3.0)
    assert callable(test_x)


def test_check_rejects_bad_arguments():
    with pytest.raises(ValueError):
        check("f", points=0)
    with pytest.raises(TypeError):
        check([], points=1)
    with pytest.raises(ValueError):
        check("f", points=1)(lambda student, rng: None)


def test_expect_close_message_names_call_expected_kind_and_result():
    with pytest.raises(CheckFailed) as info:
        expect_close(np.array([1.0, 3.0]), np.array([1.0, 2.0]), what="poles", inputs={"den": [1, 3, 2]},
                     function="poles")
    msg = str(info.value)
    assert "poles(den=[1, 3, 2])" in msg and "shape (2,)" in msg and "array([1, 2])" in msg.replace(".", "")
    assert "1 of 2 entries differ" in msg


def test_hidden_context_hides_expected_values():
    with fw.hidden_context():
        with pytest.raises(CheckFailed) as info:
            expect_close(0.125, 0.3725, what="gain", inputs={"k": 2})
        assert "0.3725" not in str(info.value) and "0.125" in str(info.value)
        with pytest.raises(CheckFailed) as info:
            expect_equal("unstable", "stable-secret", what="verdict")
        assert "stable-secret" not in str(info.value)


def test_expect_close_sort_complex_matches_as_a_set():
    roots = np.array([-1 + 2j, -1 - 2j, -3.0])
    expect_close(roots[::-1], roots, sort="complex")
    with pytest.raises(CheckFailed):
        expect_close(roots[::-1], roots)


def test_expect_close_reports_nan_wrong_shape_and_non_numbers():
    for got, needle in [(np.array([np.nan, 1.0]), "NaN"), (np.ones(3), "shape differs"), ("abc", "Return numbers"),
                        (None, "Return numbers")]:
        with pytest.raises(CheckFailed) as info:
            expect_close(got, np.array([1.0, 1.0]), what="x")
        assert needle in str(info.value)


def test_expect_equal_distinguishes_bool_from_int():
    expect_equal([1, (2, "a")], [1, (2, "a")])
    with pytest.raises(CheckFailed):
        expect_equal(1, True)


def test_fail_message():
    with pytest.raises(CheckFailed, match="must be positive"):
        fail("the gain must be positive")


def test_run_checks_scores_each_check_and_keeps_going_after_errors():
    @check("f", points=1)
    def test_a(student, rng):
        expect_close(student.call("f", 2.0), 4.0)

    @check("g", points=2)
    def test_b(student, rng):
        student.call("g")

    @check("f", points=3, hidden=True)
    def test_c(student, rng):
        expect_close(student.call("f", rng.uniform()), -1.0)

    @check("f", points=1)
    def test_d(student, rng):
        raise KeyError("bug in the check")

    mod = _module(test_a=test_a, test_b=test_b, test_c=test_c, test_d=test_d)
    res = fw.run_checks(mod, FakeStudent(f=lambda x: 2 * x), lab="l", student_id="s")
    assert [r["status"] for r in res] == ["passed", "missing", "failed", "check error"]
    assert [r["points"] for r in res] == [1.0, 0.0, 0.0, 0.0]
    assert "not your fault" in res[3]["message"]
    public = fw.run_checks(mod, FakeStudent(f=lambda x: 2 * x), lab="l", student_id="s", hidden=False)
    assert [r["name"] for r in public] == ["test_a", "test_b", "test_d"]


def test_check_rng_depends_on_lab_student_and_check():
    draws = {(lab, sid, name): fw.check_rng(lab, sid, name).uniform()
             for lab in ("a", "b") for sid in ("x", "y") for name in ("t1", "t2")}
    assert len(set(draws.values())) == len(draws)
    assert fw.check_rng("a", "x", "t1").uniform() == draws[("a", "x", "t1")]


# ---- expect_siso_tf / evaluate_tf (shared by the labs' transfer-function checks) -------------

def test_expect_siso_tf_accepts_a_continuous_siso_transfer_function():
    import control

    G = control.tf([2.0], [1.0, 3.0])
    assert fw.expect_siso_tf(G, what="G") is G


@pytest.mark.parametrize("got, needle", [
    ([1.0, 2.0], "expected a control.TransferFunction, got list"),
    ("tf", "got str"),
    ("mimo", "got 2 input(s) and 1 output(s)"),
    ("discrete", "continuous-time system (dt = 0)"),
])
def test_expect_siso_tf_names_what_is_wrong(got, needle):
    import control

    if got == "mimo":
        got = control.tf([[[1.0], [1.0]]], [[[1.0, 1.0], [1.0, 2.0]]])
    elif got == "discrete":
        got = control.tf([1.0], [1.0, -0.5], 0.1)
    with pytest.raises(CheckFailed, match=None) as info:
        fw.expect_siso_tf(got, what="C/R", input_name="voltage" if needle.startswith("got 2") else None)
    assert needle in str(info.value) and "C/R" in str(info.value)


def test_evaluate_tf_agrees_with_python_control_and_is_quiet_at_a_pole():
    import warnings

    import control

    G = control.tf([1.0, 2.0], [1.0, 3.0, 0.0])
    s = 1j * np.array([0.1, 1.0, 10.0])
    assert np.allclose(fw.evaluate_tf(G, s), G(s), rtol=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.isinf(fw.evaluate_tf(G, 0.0))
