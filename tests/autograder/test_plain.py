"""Tests of autograder.plain: every supported kind round-trips; everything else is refused."""
import json
import math

import control as ct
import numpy as np
import pytest
import sympy as sp

from autograder import plain
from autograder.plain import PlainError, from_plain, to_plain


def roundtrip(value):
    return plain.loads(plain.dumps(value))


@pytest.mark.parametrize("value", [None, True, False, 0, -12345678901234567890, 1.5, "text ü ∑", [1, [2.0, "x"]],
                                   (1, (2,)), {"a": 1, "b": [1, 2]}, 1 + 2j, float("inf")])
def test_python_values_roundtrip(value):
    out = roundtrip(value)
    assert out == value and type(out) is type(value)


def test_nan_is_explicit_and_json_has_no_nan_literal():
    data = plain.dumps([float("nan"), complex(float("nan"), 1)])
    assert b"NaN" not in data
    out = plain.loads(data)
    assert math.isnan(out[0]) and math.isnan(out[1].real)
    with pytest.raises(PlainError):
        plain.loads(b"[NaN]")


@pytest.mark.parametrize("arr", [np.arange(6, dtype=np.int32).reshape(2, 3), np.array([1.5, np.nan]),
                                 np.array([1 + 1j]), np.array([True, False]), np.zeros((0, 3))])
def test_arrays_roundtrip_with_dtype_and_shape(arr):
    out = roundtrip(arr)
    assert out.dtype == arr.dtype and out.shape == arr.shape
    np.testing.assert_array_equal(out, arr)


def test_numpy_scalars_and_object_arrays_of_numbers():
    out = roundtrip(np.float32(1.25))
    assert isinstance(out, np.float32) and out == 1.25
    np.testing.assert_array_equal(roundtrip(np.array([1, 2.5], dtype=object)), [1.0, 2.5])


def test_control_systems_roundtrip():
    g = ct.tf([1.0, 2.0], [1.0, 3.0, 2.0], 0.1)
    out = roundtrip(g)
    assert isinstance(out, ct.TransferFunction) and out.dt == 0.1
    np.testing.assert_allclose(out.num_array[0, 0], [1.0, 2.0])
    s = ct.ss([[0, 1], [-2, -3]], [[0], [1]], [[1, 0]], [[0]])
    out = roundtrip(s)
    assert isinstance(out, ct.StateSpace)
    np.testing.assert_allclose(out.A, s.A)


def test_sympy_expressions_roundtrip_without_eval():
    s, k = sp.symbols("s k", positive=True)
    expr = k / (s**2 + 2 * sp.Rational(1, 3) * s + sp.sin(sp.pi * s)) + sp.Float("1.25", 30) * sp.exp(-s) + sp.I
    out = roundtrip(expr)
    assert sp.simplify(out - expr) == 0
    assert roundtrip(sp.Matrix([[s, 1], [0, k]])) == sp.ImmutableMatrix([[s, 1], [0, k]])
    assert roundtrip(sp.Eq(s, 1)) == sp.Eq(s, 1)


def test_unsupported_values_are_refused():
    class Weird:
        pass

    for value in [Weird(), {1: 2}, b"bytes", np.array(["a"]), sp.Integral(sp.Symbol("x")), lambda: 1, {"a": object()}]:
        with pytest.raises(PlainError):
            to_plain(value)


def test_self_referential_and_deep_values_are_refused():
    a = []
    a.append(a)
    with pytest.raises(PlainError):
        to_plain(a)


def test_lying_subclasses_become_plain_values():
    class AlwaysEqual(float):
        def __eq__(self, other):
            return True

    out = roundtrip(AlwaysEqual(3.0))
    assert type(out) is float and out != 4.0


@pytest.mark.parametrize("tree", [
    {"$": "ndarray", "dtype": "O", "shape": [1], "b64": ""},
    {"$": "ndarray", "dtype": "f8", "shape": [10**9], "b64": ""},
    {"$": "ndarray", "dtype": "f8", "shape": [2], "b64": "AAAA"},
    {"$": "sympy", "tree": ["Function", "eval", []]},
    {"$": "sympy", "tree": ["Symbol", "x", {"evil": True}]},
    {"$": "sympy", "tree": ["Pow", [["Integer", "10"], ["Integer", "100000000"]]]},
    {"$": "pickle", "v": "..."},
    {"$": "dict", "v": [[1, 2]]},
    {"no": "tag"},
])
def test_malformed_trees_are_refused(tree):
    with pytest.raises(PlainError):
        from_plain(json.loads(json.dumps(tree)))


def test_dumps_is_json():
    assert json.loads(plain.dumps({"x": np.arange(2.0)}))["$"] == "dict"


def test_the_integer_digit_limit_follows_a_changed_limit(monkeypatch):
    assert to_plain(10 ** 50) == 10 ** 50
    monkeypatch.setitem(plain.LIMITS, "int_digits", 3)
    assert to_plain(999) == 999 and from_plain(999) == 999
    with pytest.raises(PlainError):
        to_plain(1000)
    with pytest.raises(PlainError):
        from_plain(-1000)


@pytest.mark.parametrize("code", ["?", "<i1", "<i4", "<i8", "<u2", "<f2", "<f4", "<f8", "<c8", "<c16"])
def test_an_array_as_stored_or_strided_or_big_endian_encodes_as_its_native_copy(code):
    base = np.arange(12).reshape(3, 4).astype(code)
    plain_form = to_plain(base)
    for other in (base.T.copy().T, base.astype(np.dtype(code).newbyteorder(">")), np.asfortranarray(base)):
        assert to_plain(other) == plain_form
    back = from_plain(plain_form)
    assert back.dtype == base.dtype and np.array_equal(back, base)
