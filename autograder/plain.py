"""Plain-data transport between student code and the grader.

:func:`to_plain` runs where the student's code ran: it turns a return value into a tree of JSON
types (``None``, bool, int, float, str, list, dict) with tagged nodes for everything else.
:func:`from_plain` runs in the grader: it validates that tree node by node against a whitelist
and rebuilds numbers, numpy arrays, python-control systems and sympy expressions with their
constructors -- never with ``eval``, ``pickle`` or ``sympify``. Whatever the student's code did
to its own interpreter (patched ``numpy``, objects whose ``__eq__`` always says yes), only data
crosses over.

Supported values: ``None``, bool, int, float (NaN and infinities explicitly), complex, str,
list, tuple, dict with str keys, numpy arrays and scalars of bool/int/uint/float/complex dtype,
``control.TransferFunction``, ``control.StateSpace``, sympy expressions built from whitelisted
node types (symbols, numbers, ``+ * **``, elementary functions, relations, tuples, matrices).
Anything else raises :class:`autograder.framework.WrongType`-compatible :class:`PlainError`.
"""
from __future__ import annotations

import base64
import json
import math
import re

import numpy as np

__all__ = ["PlainError", "to_plain", "from_plain", "dumps", "loads", "LIMITS"]

#: Size limits applied on both sides (the grader enforces them on untrusted input).
LIMITS = {
    "depth": 64,            # nesting of containers / expression trees
    "nodes": 200_000,       # total nodes in one value
    "str": 1_000_000,       # characters in one string
    "int_digits": 4000,     # decimal digits of one integer
    "array_bytes": 64 << 20,  # bytes of one array
    "message_bytes": 128 << 20,  # one encoded message
}

_TAG = "$"
_DTYPES = {"b1", "i1", "i2", "i4", "i8", "u1", "u2", "u4", "u8", "f2", "f4", "f8", "c8", "c16"}
_ASSUMPTIONS = {"real", "positive", "negative", "nonnegative", "nonpositive", "nonzero", "integer",
                "rational", "complex", "imaginary", "finite", "zero", "commutative", "extended_real"}
_FUNCTIONS = ("sin", "cos", "tan", "cot", "sec", "csc", "asin", "acos", "atan", "atan2", "sinh", "cosh",
              "tanh", "asinh", "acosh", "atanh", "exp", "log", "Abs", "sign", "re", "im", "arg",
              "conjugate", "Heaviside", "DiracDelta", "Min", "Max", "floor", "ceiling", "factorial",
              "gamma")
_CONSTANTS = ("Pi", "Exp1", "ImaginaryUnit", "Infinity", "NegativeInfinity", "ComplexInfinity", "NaN")
_OPERATORS = ("Add", "Mul", "Pow", "Equality", "Unequality", "StrictLessThan", "LessThan",
              "StrictGreaterThan", "GreaterThan", "Tuple")
_FLOAT_TEXT = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$")
_NAME_TEXT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]{0,63}$")


class PlainError(TypeError):
    """A value is not plain data (or an encoded value is malformed)."""


_INT_BOUND = [None, None]  # [digits, 10 ** digits]: the power is a big-integer computation


def _int_bound():
    digits = LIMITS["int_digits"]
    if _INT_BOUND[0] != digits:
        _INT_BOUND[:] = [digits, 10 ** digits]
    return _INT_BOUND[1]


class _Budget:
    def __init__(self):
        self.nodes = 0

    def tick(self, depth):
        self.nodes += 1
        if self.nodes > LIMITS["nodes"]:
            raise PlainError(f"the value is too large (more than {LIMITS['nodes']} parts)")
        if depth > LIMITS["depth"]:
            raise PlainError(f"the value is nested too deeply (more than {LIMITS['depth']} levels)")


# --------------------------------------------------------------------------------------------
# encoding (runs with the student's code)
# --------------------------------------------------------------------------------------------

def _enc_float(x):
    x = float.__float__(x) if isinstance(x, float) else float(x)
    if math.isfinite(x):
        return x
    return {_TAG: "float", "v": "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")}


#: dtypes an array keeps as it is (native little-endian): their code in the plain form
_NATIVE_CODES = {np.dtype(f"<{code}") if code != "b1" else np.dtype("?"): code
                 for code in ("b1", "i1", "i2", "i4", "i8", "u1", "u2", "u4", "u8", "f2", "f4", "f8", "c8", "c16")}


def _enc_array(arr):
    if type(arr) is np.ndarray and arr.flags.c_contiguous:
        code = _NATIVE_CODES.get(arr.dtype)
        if code is not None:  # the common case: nothing to convert
            if arr.nbytes > LIMITS["array_bytes"]:
                raise PlainError(f"an array of {arr.nbytes} bytes (the limit is {LIMITS['array_bytes']})")
            return {"dtype": code, "shape": list(arr.shape), "b64": base64.b64encode(arr.tobytes()).decode("ascii")}
    arr = np.asarray(arr)
    if arr.dtype == object:
        flat = list(arr.ravel())
        if all(isinstance(v, (bool, int, float, np.number)) and not isinstance(v, np.complexfloating)
               for v in flat):
            arr = np.array([float(v) for v in flat], dtype=float).reshape(arr.shape)
        elif all(isinstance(v, (bool, int, float, complex, np.number)) for v in flat):
            arr = np.array([complex(v) for v in flat], dtype=complex).reshape(arr.shape)
        else:
            raise PlainError("a numpy array of Python objects (use numbers only)")
    if arr.dtype.kind == "f" and arr.dtype.itemsize > 8:
        arr = arr.astype(np.float64)
    if arr.dtype.kind == "c" and arr.dtype.itemsize > 16:
        arr = arr.astype(np.complex128)
    code = f"{arr.dtype.kind}{arr.dtype.itemsize}"
    if code not in _DTYPES:
        raise PlainError(f"a numpy array of dtype {arr.dtype} (use numbers)")
    arr = arr.astype(arr.dtype.newbyteorder("<"), order="C", copy=False)
    if arr.nbytes > LIMITS["array_bytes"]:
        raise PlainError(f"an array of {arr.nbytes} bytes (the limit is {LIMITS['array_bytes']})")
    return {"dtype": code, "shape": [int(n) for n in arr.shape], "b64": base64.b64encode(arr.tobytes()).decode("ascii")}


def _enc_sympy(expr, budget, depth):
    import sympy as sp

    budget.tick(depth)
    if isinstance(expr, sp.MatrixBase):
        return ["Matrix", int(expr.rows), int(expr.cols), [_enc_sympy(e, budget, depth + 1) for e in expr]]
    if isinstance(expr, (sp.Symbol,)):
        orig = getattr(expr, "_assumptions_orig", {}) or {}
        assumptions = {k: bool(v) for k, v in orig.items() if k in _ASSUMPTIONS and v is not None}
        return ["Symbol", str.__str__(expr.name), assumptions]
    if isinstance(expr, sp.Integer):
        text = str(int(expr))
        if len(text) > LIMITS["int_digits"]:
            raise PlainError("an integer with too many digits")
        return ["Integer", text]
    if isinstance(expr, sp.Rational):
        return ["Rational", str(int(expr.p)), str(int(expr.q))]
    if isinstance(expr, sp.Float):
        import mpmath

        return ["Float", mpmath.libmp.to_str(expr._mpf_, max(1, int(expr._prec * 0.30103) + 2)), int(expr._prec)]
    name = type(expr).__name__
    if name in _CONSTANTS:
        return [name]
    if isinstance(expr, sp.core.function.AppliedUndef):
        fname = str(expr.func.__name__)
        if not _NAME_TEXT.match(fname):
            raise PlainError(f"an undefined function with an unusual name {fname!r}")
        return ["Undef", fname, [_enc_sympy(a, budget, depth + 1) for a in expr.args]]
    if name in _OPERATORS or name in _FUNCTIONS:
        return [name, [_enc_sympy(a, budget, depth + 1) for a in expr.args]]
    raise PlainError(f"a sympy {name}")  # the student reads this: no list of what travels


def _is_sympy(obj):
    mod = type(obj).__module__ or ""
    return mod.startswith("sympy.")


def _is_control(obj):
    mod = type(obj).__module__ or ""
    return mod.startswith("control.")


def _encode(obj, budget, depth):
    budget.tick(depth)
    t = type(obj)
    if t is float:  # the common cases first; subclasses (numpy's float64) go the long way below
        return obj if math.isfinite(obj) else _enc_float(obj)
    if t is np.ndarray:
        return {_TAG: "ndarray", **_enc_array(obj)}
    if obj is None or obj is True or obj is False:
        return obj
    if isinstance(obj, bool):
        return bool(obj)
    if isinstance(obj, np.ndarray):
        return {_TAG: "ndarray", **_enc_array(obj)}
    if isinstance(obj, np.generic):
        if isinstance(obj, (np.number, np.bool_)):
            return {_TAG: "npscalar", **_enc_array(np.asarray(obj))}
        raise PlainError(f"a numpy {type(obj).__name__}")
    if isinstance(obj, int):
        value = int.__int__(obj)
        if abs(value) >= _int_bound():
            raise PlainError("an integer with too many digits")
        return value
    if isinstance(obj, float):
        return _enc_float(obj)
    if isinstance(obj, complex):
        value = complex.__complex__(obj) if hasattr(complex, "__complex__") else complex(obj)
        return {_TAG: "complex", "re": _enc_float(value.real), "im": _enc_float(value.imag)}
    if isinstance(obj, str):
        text = str.__str__(obj)
        if len(text) > LIMITS["str"]:
            raise PlainError(f"a string of {len(text)} characters")
        return text
    if isinstance(obj, list):
        return [_encode(v, budget, depth + 1) for v in list.__iter__(obj)]
    if isinstance(obj, tuple):
        return {_TAG: "tuple", "v": [_encode(v, budget, depth + 1) for v in tuple.__iter__(obj)]}
    if isinstance(obj, dict):
        items = []
        for k, v in dict.items(obj):
            if not isinstance(k, str):
                raise PlainError(f"a dict with a {type(k).__name__} key (use str keys)")
            items.append([str.__str__(k), _encode(v, budget, depth + 1)])
        return {_TAG: "dict", "v": items}
    if _is_control(obj):
        import control as ct

        if isinstance(obj, ct.TransferFunction):
            num = [[_enc_array(np.asarray(c, dtype=float)) for c in row] for row in obj.num_list]
            den = [[_enc_array(np.asarray(c, dtype=float)) for c in row] for row in obj.den_list]
            return {_TAG: "tf", "num": num, "den": den, "dt": _encode(obj.dt, budget, depth + 1)}
        if isinstance(obj, ct.StateSpace):
            return {_TAG: "ss", **{k: _enc_array(np.asarray(getattr(obj, k), dtype=float)) for k in "ABCD"},
                    "dt": _encode(obj.dt, budget, depth + 1)}
        raise PlainError(f"a python-control {type(obj).__name__} (use a TransferFunction or StateSpace)")
    if _is_sympy(obj):
        import sympy as sp

        if isinstance(obj, (sp.Basic, sp.MatrixBase)):
            return {_TAG: "sympy", "tree": _enc_sympy(obj, budget, depth + 1)}
    raise PlainError(f"a {type(obj).__module__}.{type(obj).__qualname__} object" if type(obj).__module__ not in (None, "builtins")
                     else f"a {type(obj).__qualname__}")


def to_plain(obj):
    """Encode a value as plain data (JSON types with tagged nodes).

    Parameters
    ----------
    obj : object
        A student function's return value.

    Returns
    -------
    object
        A tree of ``None``/bool/int/float/str/list/dict.

    Raises
    ------
    PlainError
        When ``obj`` (or a part of it) is not one of the supported kinds.

    Examples
    --------
    >>> to_plain((1, 2.5, float("nan")))
    {'$': 'tuple', 'v': [1, 2.5, {'$': 'float', 'v': 'nan'}]}
    """
    try:
        return _encode(obj, _Budget(), 0)
    except RecursionError:
        raise PlainError("the value is nested too deeply") from None


# --------------------------------------------------------------------------------------------
# decoding (runs in the grader, on untrusted input)
# --------------------------------------------------------------------------------------------

def _dec_float(x):
    if type(x) is float:
        return x
    if type(x) is int:
        return float(x)
    if type(x) is dict and set(x) == {_TAG, "v"} and x[_TAG] == "float" and x["v"] in ("nan", "inf", "-inf"):
        return float(x["v"])
    raise PlainError("malformed float")


_DECODE_DTYPES = {code: (dtype, dtype.newbyteorder("="))
                  for code, dtype in ((c, np.dtype("<" + c if c != "b1" else "?")) for c in _DTYPES)}


def _dec_array(node):
    # on every array of every call, both ways: plain checks, one pass each
    if not (isinstance(node, dict) and "dtype" in node and "shape" in node and "b64" in node):
        raise PlainError("malformed array")
    code, shape, data = node["dtype"], node["shape"], node["b64"]
    if type(code) is not str or code not in _DTYPES or type(shape) is not list or type(data) is not str:
        raise PlainError("malformed array")
    if len(shape) > 32:
        raise PlainError("malformed array shape")
    count = 1
    for n in shape:
        if type(n) is not int or n < 0:
            raise PlainError("malformed array shape")
        count *= n
    dtype, native = _DECODE_DTYPES[code]
    if count * dtype.itemsize > LIMITS["array_bytes"]:
        raise PlainError("array too large")
    try:
        raw = base64.b64decode(data.encode("ascii"), validate=True)
    except Exception:
        raise PlainError("malformed array data") from None
    if len(raw) != count * dtype.itemsize:
        raise PlainError("array data does not match its shape")
    arr = np.frombuffer(raw, dtype=dtype).reshape(shape).astype(native, copy=True)
    return arr


def _dec_dt(node, budget, depth):
    dt = _decode(node, budget, depth)
    if dt is None or dt is True or (isinstance(dt, (int, float)) and not isinstance(dt, bool) and dt >= 0):
        return dt
    raise PlainError("malformed time step dt")


def _dec_sympy(node, budget, depth):
    import sympy as sp

    budget.tick(depth)
    if type(node) is not list or not node or type(node[0]) is not str:
        raise PlainError("malformed sympy node")
    head, rest = node[0], node[1:]

    def children(lst):
        if type(lst) is not list:
            raise PlainError("malformed sympy node")
        return [_dec_sympy(a, budget, depth + 1) for a in lst]

    if head == "Symbol" and len(rest) == 2 and type(rest[0]) is str and type(rest[1]) is dict:
        if len(rest[0]) > 200:
            raise PlainError("symbol name too long")
        kw = {k: v for k, v in rest[1].items() if k in _ASSUMPTIONS and type(v) is bool}
        if len(kw) != len(rest[1]):
            raise PlainError("unknown symbol assumption")
        return sp.Symbol(rest[0], **kw)
    if head == "Integer" and len(rest) == 1 and type(rest[0]) is str and re.fullmatch(r"-?\d{1,4000}", rest[0]):
        return sp.Integer(int(rest[0]))
    if head == "Rational" and len(rest) == 2 and all(type(r) is str and re.fullmatch(r"-?\d{1,4000}", r) for r in rest):
        q = int(rest[1])
        if q == 0:
            raise PlainError("rational with zero denominator")
        return sp.Rational(int(rest[0]), q)
    if head == "Float" and len(rest) == 2 and type(rest[0]) is str and type(rest[1]) is int:
        text = rest[0].lower()
        if text in ("+inf", "inf", "-inf", "nan"):
            return sp.Float(text.lstrip("+"))
        if not _FLOAT_TEXT.match(text) or len(text) > 2000 or not 1 <= rest[1] <= 10000:
            raise PlainError("malformed sympy Float")
        return sp.Float(text, precision=rest[1])
    if head in _CONSTANTS and not rest:
        return {"Pi": sp.pi, "Exp1": sp.E, "ImaginaryUnit": sp.I, "Infinity": sp.oo,
                "NegativeInfinity": -sp.oo, "ComplexInfinity": sp.zoo, "NaN": sp.nan}[head]
    if head == "Undef" and len(rest) == 2 and type(rest[0]) is str and _NAME_TEXT.match(rest[0]):
        return sp.Function(rest[0])(*children(rest[1]))
    if head == "Matrix" and len(rest) == 3 and type(rest[0]) is int and type(rest[1]) is int:
        rows, cols, elems = rest
        if rows < 0 or cols < 0 or type(elems) is not list or len(elems) != rows * cols:
            raise PlainError("malformed sympy Matrix")
        return sp.ImmutableMatrix(rows, cols, children(elems))
    if head in _OPERATORS and len(rest) == 1:
        args = children(rest[0])
        if head == "Pow":
            if len(args) != 2:
                raise PlainError("malformed power")
            base, exp = args
            if exp.is_Integer and base.is_number and abs(int(exp)) > 1000:
                raise PlainError("a power with a huge integer exponent")
        cls = {"Tuple": sp.Tuple, "Equality": sp.Eq, "Unequality": sp.Ne, "StrictLessThan": sp.Lt,
               "LessThan": sp.Le, "StrictGreaterThan": sp.Gt, "GreaterThan": sp.Ge}.get(head) or getattr(sp, head)
        if head in ("Equality", "Unequality", "StrictLessThan", "LessThan", "StrictGreaterThan", "GreaterThan"):
            if len(args) != 2:
                raise PlainError("malformed relation")
            return cls(*args, evaluate=False)
        return cls(*args)
    if head in _FUNCTIONS and len(rest) == 1:
        return getattr(sp, head)(*children(rest[0]))
    raise PlainError(f"sympy node {head!r} is not allowed")


def _decode(node, budget, depth):
    budget.tick(depth)
    t = type(node)
    if node is None or t is bool or t is int:
        if t is int and abs(node) >= _int_bound():
            raise PlainError("integer too large")
        return node
    if t is float:
        if not math.isfinite(node):
            raise PlainError("non-finite float must be tagged")
        return node
    if t is str:
        if len(node) > LIMITS["str"]:
            raise PlainError("string too long")
        return node
    if t is list:
        return [_decode(v, budget, depth + 1) for v in node]
    if t is not dict or type(node.get(_TAG)) is not str:
        raise PlainError(f"malformed plain value of type {t.__name__}")
    tag = node[_TAG]
    if tag == "float":
        return _dec_float(node)
    if tag == "complex" and set(node) == {_TAG, "re", "im"}:
        return complex(_dec_float(node["re"]), _dec_float(node["im"]))
    if tag == "tuple" and type(node.get("v")) is list:
        return tuple(_decode(v, budget, depth + 1) for v in node["v"])
    if tag == "dict" and type(node.get("v")) is list:
        out = {}
        for item in node["v"]:
            if type(item) is not list or len(item) != 2 or type(item[0]) is not str:
                raise PlainError("malformed dict item")
            out[item[0]] = _decode(item[1], budget, depth + 1)
        return out
    if tag == "ndarray":
        return _dec_array(node)
    if tag == "npscalar":
        arr = _dec_array(node)
        if arr.shape != ():
            raise PlainError("malformed numpy scalar")
        return arr[()]
    if tag == "tf":
        import control as ct

        num, den = node.get("num"), node.get("den")
        if not (type(num) is list and type(den) is list and len(num) == len(den) and num
                and all(type(r) is list for r in num + den)):
            raise PlainError("malformed transfer function")
        num = [[_dec_array(c).astype(float) for c in row] for row in num]
        den = [[_dec_array(c).astype(float) for c in row] for row in den]
        if any(len(a) != len(b) for a, b in zip(num, den)) or any(a.ndim != 1 for row in num + den for a in row):
            raise PlainError("malformed transfer function")
        dt = _dec_dt(node.get("dt"), budget, depth + 1)
        try:
            return ct.TransferFunction(num, den, dt)
        except Exception as exc:
            raise PlainError(f"transfer function could not be rebuilt: {exc}") from None
    if tag == "ss":
        import control as ct

        mats = [_dec_array(node.get(k)).astype(float) for k in "ABCD"]
        if any(m.ndim != 2 for m in mats):
            raise PlainError("malformed state-space matrices")
        dt = _dec_dt(node.get("dt"), budget, depth + 1)
        try:
            return ct.StateSpace(*mats, dt)
        except Exception as exc:
            raise PlainError(f"state-space system could not be rebuilt: {exc}") from None
    if tag == "sympy":
        return _dec_sympy(node.get("tree"), budget, depth + 1)
    raise PlainError(f"unknown plain tag {tag!r}")


def from_plain(tree):
    """Rebuild a value from :func:`to_plain` output, validating every node.

    Parameters
    ----------
    tree : object
        Parsed JSON (untrusted).

    Returns
    -------
    object
        Plain Python/numpy values, ``control`` systems, sympy expressions.

    Raises
    ------
    PlainError
        When the tree is malformed, too large, or holds a node type that is not whitelisted.

    Examples
    --------
    >>> from_plain(to_plain({"poles": np.array([-1.0, -2.0])}))
    {'poles': array([-1., -2.])}
    """
    try:
        return _decode(tree, _Budget(), 0)
    except RecursionError:
        raise PlainError("the value is nested too deeply") from None


def dumps(obj):
    """Encode ``obj`` with :func:`to_plain` and serialise it to JSON bytes (no NaN literals)."""
    return json.dumps(to_plain(obj), allow_nan=False, separators=(",", ":")).encode("utf-8")


def _reject_constant(name):
    raise PlainError(f"JSON constant {name} is not plain data")


def loads(data):
    """Parse JSON bytes (untrusted) and rebuild the value with :func:`from_plain`."""
    if len(data) > LIMITS["message_bytes"]:
        raise PlainError("message too large")
    try:
        tree = json.loads(data, parse_constant=_reject_constant)
    except PlainError:
        raise
    except (ValueError, RecursionError) as exc:
        raise PlainError(f"malformed JSON: {type(exc).__name__}") from None
    return from_plain(tree)
