"""The check API: register graded checks, call student functions, compare results with teaching messages.

A lab's checks live in ``autograder/checks/labN.py``. Each check is a plain function
``test_*(student, rng)`` decorated with :func:`check`; it calls the student's functions through
``student.call`` (which returns plain data, see :mod:`autograder.plain`), computes the expected
value itself with :mod:`course.models`, and compares with :func:`expect_close`,
:func:`expect_equal` or :func:`fail`. The same module is a pytest module (see
:mod:`autograder.pytest_plugin`).

Messages say what was called with which inputs, what kind of value was expected and what came
back. While a hidden check runs, every message omits the expected values.
"""
from __future__ import annotations

import contextlib
import contextvars
import dataclasses
import math
import time
import traceback as _traceback
from typing import Any, Callable, Protocol, runtime_checkable

import numpy as np

from autograder.results import CheckResult

__all__ = [
    "check", "CheckSpec", "checks_of", "Student",
    "StudentError", "MissingFunction", "NotYetDone", "StudentException", "CallTimeout", "WrongType",
    "ForbiddenCall", "ChangedInput",
    "CheckFailed", "expect_close", "expect_equal", "expect_true", "expect_siso_tf", "evaluate_tf", "fail",
    "format_value", "format_inputs", "note_call", "rule_broken", "check_rng", "run_check", "run_checks",
    "hidden_context",
]


# --------------------------------------------------------------------------------------------
# registration
# --------------------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class CheckSpec:
    """What :func:`check` records about one check.

    Attributes
    ----------
    name : str
        The test function's name (also the seed purpose of its ``rng``).
    functions : tuple of str
        Student functions the check exercises.
    points : float
        Points the check is worth.
    hidden : bool
        Hidden checks run only when grading; their messages never show expected values.
    timeout : float
        Wall-clock seconds allowed for each ``student.call`` inside the check.
    order : int
        Definition order inside the module (source line).
    """

    name: str
    functions: tuple
    points: float
    hidden: bool
    timeout: float
    order: int


def check(functions, points, hidden=False, timeout=10.0):
    """Register a graded check.

    Parameters
    ----------
    functions : str or list of str
        The student function(s) the check exercises; ``check("name")`` in a notebook runs the
        public checks whose ``functions`` include ``"name"``.
    points : float
        Points earned when the check passes (all or nothing).
    hidden : bool, optional
        Hidden checks run only in grading and never reveal expected values.
    timeout : float, optional
        Seconds allowed for each call of a student function inside this check.

    Returns
    -------
    callable
        A decorator that returns the function unchanged (so pytest still collects it) with a
        ``__check__`` attribute holding the :class:`CheckSpec`.

    Examples
    --------
    >>> @check("double", points=2)
    ... def test_double(student, rng):
    ...     expect_close(student.call("double", 2.0), 4.0, what="double(2)")
    >>> test_double.__check__.points
    2.0
    """
    names = (functions,) if isinstance(functions, str) else tuple(functions)
    if not names or not all(isinstance(n, str) and n for n in names):
        raise TypeError(f"check(): functions must be a name or a list of names, got {functions!r}")
    if not (isinstance(points, (int, float)) and points > 0):
        raise ValueError(f"check(): points must be a positive number, got {points!r}")

    def register(fn):
        if not fn.__name__.startswith("test_"):
            raise ValueError(f"check(): the function name must start with 'test_' (pytest collects it), got {fn.__name__!r}")
        fn.__check__ = CheckSpec(fn.__name__, names, float(points), bool(hidden), float(timeout),
                                 fn.__code__.co_firstlineno)
        return fn

    return register


def checks_of(module, *, hidden=None, function=None):
    """Return the checks a module defines, in source order.

    Parameters
    ----------
    module : module or dict
        A check module (or its namespace).
    hidden : bool or None, optional
        ``False``: public only; ``True``: hidden only; ``None``: all.
    function : str, optional
        Keep only checks exercising this student function.

    Returns
    -------
    list of callable
        Decorated test functions; ``fn.__check__`` holds the spec.
    """
    ns = module if isinstance(module, dict) else vars(module)
    found = [v for v in ns.values() if callable(v) and isinstance(getattr(v, "__check__", None), CheckSpec)]
    if hidden is not None:
        found = [f for f in found if f.__check__.hidden == hidden]
    if function is not None:
        found = [f for f in found if function in f.__check__.functions]
    return sorted(found, key=lambda f: f.__check__.order)


# --------------------------------------------------------------------------------------------
# the student side of a check
# --------------------------------------------------------------------------------------------

@runtime_checkable
class Student(Protocol):
    """Anything that can call a student's function by name and return plain data."""

    def call(self, name: str, *args: Any, **kwargs: Any) -> Any:  # pragma: no cover - protocol
        ...


class StudentError(Exception):
    """A call into student code did not produce a usable value; the check scores 0.

    Attributes
    ----------
    function : str
        The student function that was called.
    detail : str
        What happened, in words a student understands.
    """

    kind = "error"

    def __init__(self, function, detail):
        super().__init__(f"{function}: {detail}")
        self.function = function
        self.detail = detail


class MissingFunction(StudentError):
    """The notebook defines no callable with that name."""

    kind = "missing"


class NotYetDone(MissingFunction):
    """The function still raises ``NotImplementedError`` (the released stub)."""

    kind = "not yet done"


class StudentException(StudentError):
    """The student's function raised an exception."""

    kind = "exception"


class CallTimeout(StudentError):
    """The student's function did not return within the time limit."""

    kind = "timeout"


class WrongType(StudentError):
    """The function returned something that is not plain data (see :mod:`autograder.plain`)."""

    kind = "wrong type"


class ForbiddenCall(StudentError):
    """The function called something its lab does not allow (see :mod:`autograder.rules`)."""

    kind = "forbidden"


class ChangedInput(StudentError):
    """The function changed one of its arguments in place."""

    kind = "changed its input"


class CheckFailed(AssertionError):
    """A comparison failed; the message teaches what went wrong."""


# Set while a hidden check runs, so messages omit expected values without every check saying so.
_HIDDEN = contextvars.ContextVar("autograder_hidden_check", default=False)
# Graded functions that broke their lab's rule during the running run_checks: {function: message}.
_VIOLATIONS = contextvars.ContextVar("autograder_rule_violations", default=None)
# The functions the running check grades (None outside a check).
_CHECK_FUNCTIONS = contextvars.ContextVar("autograder_check_functions", default=None)
# The student function called last inside the running check, so messages can name it.
_LAST_CALL = contextvars.ContextVar("autograder_last_call", default=None)


def rule_broken(function, message):
    """Record that graded function ``function`` broke its lab's rule (see :mod:`autograder.rules`).

    The function then scores 0 on all of its checks (:func:`run_checks`). Raised at once as
    :class:`ForbiddenCall` when the running check grades that function; a check of another
    function that merely uses it goes on with the value it returned.

    Parameters
    ----------
    function : str
    message : str
        Names the rule and the call.

    Raises
    ------
    ForbiddenCall
        When the running check exercises ``function`` (or no check is running).
    """
    violations = _VIOLATIONS.get()
    if violations is not None:
        violations.setdefault(function, message)
    graded = _CHECK_FUNCTIONS.get()
    if graded is None or function in graded:
        raise ForbiddenCall(function, message)


def note_call(name):
    """Record that the running check called student function ``name`` (used by Student implementations)."""
    if _CHECK_FUNCTIONS.get() is not None:  # outside a check (a test, a notebook) nothing may leak into messages
        _LAST_CALL.set(name)


@contextlib.contextmanager
def hidden_context(hidden=True):
    """Run a block as if inside a hidden check (messages omit expected values)."""
    token = _HIDDEN.set(bool(hidden))
    try:
        yield
    finally:
        _HIDDEN.reset(token)


# --------------------------------------------------------------------------------------------
# message formatting
# --------------------------------------------------------------------------------------------

def _fmt(value, depth=0):
    if depth > 4:
        return "..."
    if isinstance(value, (bool, np.bool_)):
        return repr(bool(value))
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return f"{float(value):.6g}"
    if isinstance(value, (complex, np.complexfloating)):
        value = complex(value)
        return f"({value.real:.6g}{value.imag:+.6g}j)"
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "biufc":
            with np.printoptions(precision=6, threshold=20, edgeitems=3, linewidth=10_000):
                return "array(" + np.array2string(value, separator=", ") + ")"
        return f"<array of {value.dtype}>"
    if isinstance(value, list):
        items = [_fmt(v, depth + 1) for v in value[:12]]
        return "[" + ", ".join(items) + (", ..." if len(value) > 12 else "") + "]"
    if isinstance(value, tuple):
        items = [_fmt(v, depth + 1) for v in value[:12]]
        return "(" + ", ".join(items) + (", ..." if len(value) > 12 else "") + ("," if len(value) == 1 else "") + ")"
    if isinstance(value, dict):
        items = [f"{k!r}: {_fmt(v, depth + 1)}" for k, v in list(value.items())[:12]]
        return "{" + ", ".join(items) + (", ..." if len(value) > 12 else "") + "}"
    return repr(value)


def format_value(value, limit=300):
    """Return a short, readable text for a value shown in a message.

    Parameters
    ----------
    value : object
        Plain data (numbers, arrays, lists, systems, expressions).
    limit : int, optional
        Longer texts are cut with an ellipsis.

    Returns
    -------
    str

    Examples
    --------
    >>> format_value(np.array([1.0, 2.5]))
    'array([1. , 2.5])'
    >>> format_value([np.float64(1.0), 2])
    '[1, 2]'
    """
    try:
        text = _fmt(value)
    except Exception:  # a value that cannot describe itself is still reported
        text = f"<{type(value).__name__}>"
    text = " ".join(text.split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def format_inputs(function, inputs):
    """Return ``function(a=..., b=...)`` for a message.

    Examples
    --------
    >>> format_inputs("f", {"x": 1.5})
    'f(x=1.5)'
    """
    if inputs is None:
        return f"{function}(...)" if function else ""
    if isinstance(inputs, dict):
        args = ", ".join(f"{k}={format_value(v, 120)}" for k, v in inputs.items())
    elif isinstance(inputs, (list, tuple)):
        args = ", ".join(format_value(v, 120) for v in inputs)
    else:
        args = format_value(inputs, 240)
    return f"{function}({args})" if function else args


def kind_of(value):
    """Describe the kind of a value without its numbers (shape, dtype)."""
    if isinstance(value, np.ndarray):
        dt = "complex" if np.iscomplexobj(value) else "real"
        return f"a {dt} array of shape {value.shape}"
    if isinstance(value, bool):
        return "a bool"
    if isinstance(value, (int, np.integer)):
        return "an integer"
    if isinstance(value, (float, np.floating)):
        return "a real number"
    if isinstance(value, (complex, np.complexfloating)):
        return "a complex number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, (list, tuple)):
        return f"a {type(value).__name__} of {len(value)} items"
    if isinstance(value, dict):
        return f"a dict with keys {sorted(map(str, value))}"
    if value is None:
        return "None"
    return f"a {type(value).__name__}"


def _called(function, inputs):
    function = function or _LAST_CALL.get()
    if function:
        return f"Called {format_inputs(function, inputs)}."
    if inputs is not None:
        return f"Inputs: {format_inputs('', inputs)}."
    return ""


def _compose(what, inputs, function, expected_text, got_text, extra=""):
    called = _called(function, inputs)
    parts = []
    if called:
        parts.append(called)
    parts.append(f"Expected {what}: {expected_text}.")
    parts.append(f"Got {got_text}.")
    if extra:
        parts.append(extra)
    return " ".join(parts)


def fail(message, *, what=None, inputs=None, function=None):
    """Fail the current check with a teaching message.

    Parameters
    ----------
    message : str
        What went wrong, in the student's terms.
    what : str, optional
        What was being checked (prefixed).
    inputs : dict, optional
        Inputs of the call, shown in the message.
    function : str, optional
        The function called, shown with the inputs.

    Raises
    ------
    CheckFailed
        Always.

    Examples
    --------
    >>> try:
    ...     fail("the gain must be positive", what="controller gain")
    ... except CheckFailed as exc:
    ...     print(exc)
    controller gain: the gain must be positive
    """
    parts = []
    called = _called(function, inputs)
    if called:
        parts.append(called)
    parts.append(f"{what}: {message}" if what else message)
    raise CheckFailed(" ".join(parts))


def expect_true(condition, message, *, what=None, inputs=None, function=None):
    """Fail with ``message`` unless ``condition`` holds (see :func:`fail`)."""
    if not bool(condition):
        fail(message, what=what, inputs=inputs, function=function)


def _as_numeric_array(value):
    """Return ``value`` as a numeric ndarray, or ``None`` when it is not numbers."""
    if isinstance(value, (str, bytes, dict)) or value is None:
        return None
    try:
        arr = np.asarray(value)
    except Exception:
        return None
    if arr.dtype == object:
        try:
            arr = arr.astype(complex)
            if np.all(arr.imag == 0):
                arr = arr.real.copy()
        except Exception:
            return None
    if arr.dtype.kind not in "biufc":
        return None
    return arr


def _match_order(got, expected):
    """Reorder ``got`` (1-D) to best match ``expected`` (1-D), as a multiset of complex values."""
    from scipy.optimize import linear_sum_assignment

    cost = np.abs(got[:, None] - expected[None, :])
    cost = np.where(np.isfinite(cost), cost, 1e300)
    rows, cols = linear_sum_assignment(cost)
    out = np.empty_like(got)
    out[cols] = got[rows]
    return out


def expect_close(got, expected, *, rtol=1e-6, atol=1e-9, what="the result", inputs=None, sort=None,
                 function=None, hint=None):
    """Fail unless ``got`` is numerically close to ``expected``.

    Parameters
    ----------
    got : array_like
        What the student's function returned (plain data).
    expected : array_like
        The reference value, computed by the check with :mod:`course.models`.
    rtol, atol : float, optional
        Relative and absolute tolerances (as in :func:`numpy.allclose`).
    what : str, optional
        What the value is, e.g. ``"closed-loop poles"``.
    inputs : dict, optional
        The inputs the function was called with (shown in the message).
    sort : {None, "real", "complex"}, optional
        Compare as an unordered set: ``"real"`` sorts both, ``"complex"`` pairs each expected value
        with its nearest returned value (for roots and eigenvalues).
    function : str, optional
        Name of the function called (shown with ``inputs``).
    hint : str, optional
        An extra sentence appended to a failure message (e.g. a common mistake to look for).

    Raises
    ------
    CheckFailed
        With a message naming the call, the expected kind and tolerance, and what came back;
        inside a hidden check the expected values are left out.

    Examples
    --------
    >>> expect_close([1.0, 2.0], np.array([1.0, 2.0 + 1e-12]), what="roots")
    >>> try:
    ...     expect_close(3.0, 2.0, what="gain", inputs={"k": 1})
    ... except CheckFailed as exc:
    ...     print(exc)
    Inputs: k=1. Expected gain: a real number equal to 2 within rtol=1e-06, atol=1e-09. Got 3.
    """
    hidden = _HIDDEN.get()
    exp = _as_numeric_array(expected)
    if exp is None:
        raise TypeError(f"expect_close: the expected value must be numbers, got {type(expected).__name__}")
    tol = f"within rtol={rtol:g}, atol={atol:g}"
    kind = kind_of(exp if exp.ndim else exp[()])
    shown = "" if hidden else f" equal to {format_value(exp if exp.ndim else exp[()])}"
    expected_text = f"{kind}{shown} {tol}"
    arr = _as_numeric_array(got)
    if arr is None:
        raise CheckFailed(_compose(what, inputs, function, expected_text, f"{kind_of(got)}: {format_value(got)}",
                                   "Return numbers (a float or a numpy array)."))
    if np.any(np.isnan(arr)) and not np.any(np.isnan(exp)):
        raise CheckFailed(_compose(what, inputs, function, expected_text, f"NaN ({format_value(got)})",
                                   "NaN usually comes from 0/0, a log or sqrt of a negative number, or an "
                                   "uninitialised value."))
    if arr.ndim == 0 and exp.ndim == 1 and exp.shape == (1,):
        arr = arr.reshape(1)
    if exp.ndim == 0 and arr.shape == (1,):
        arr = arr.reshape(())
    if arr.shape != exp.shape:
        raise CheckFailed(_compose(what, inputs, function, expected_text,
                                   f"{kind_of(arr if arr.ndim else arr[()])}: {format_value(got)}",
                                   f"The shape differs: expected {exp.shape}, got {arr.shape}."))
    if np.iscomplexobj(arr) and not np.iscomplexobj(exp):
        if np.all(np.abs(arr.imag) <= atol + rtol * np.abs(arr.real)):
            arr = arr.real
    cmp_got, cmp_exp = arr, exp
    if sort and arr.ndim == 1:
        if sort == "complex":
            cmp_got = _match_order(arr.astype(complex), exp.astype(complex))
        elif sort in ("real", True):
            cmp_got, cmp_exp = np.sort(arr), np.sort(exp)
        else:
            raise ValueError(f"expect_close: sort must be None, 'real' or 'complex', got {sort!r}")
    ok = np.allclose(cmp_got, cmp_exp, rtol=rtol, atol=atol, equal_nan=True)
    if not ok:
        extra = ""
        if not hidden and cmp_got.size > 1:
            bad = ~np.isclose(cmp_got, cmp_exp, rtol=rtol, atol=atol, equal_nan=True)
            extra = f"{int(bad.sum())} of {bad.size} entries differ."
        if hint:
            extra = (extra + " " + hint).strip()
        raise CheckFailed(_compose(what, inputs, function, expected_text, format_value(got), extra))


def _deep_equal(a, b):
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        try:
            return np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True)
        except Exception:
            return False
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return type(a) is type(b) and len(a) == len(b) and all(_deep_equal(x, y) for x, y in zip(a, b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_deep_equal(a[k], b[k]) for k in a)
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    try:
        return bool(a == b)
    except Exception:
        return False


def expect_equal(got, expected, *, what="the result", inputs=None, function=None, hint=None):
    """Fail unless ``got`` equals ``expected`` exactly (strings, integers, booleans, structures).

    Parameters
    ----------
    got, expected : object
        Plain data; arrays compare element-wise, containers recursively, NaN equals NaN.
    what, inputs, function, hint
        As in :func:`expect_close`.

    Raises
    ------
    CheckFailed

    Examples
    --------
    >>> expect_equal("stable", "stable", what="verdict")
    >>> try:
    ...     expect_equal(2, 3, what="number of poles")
    ... except CheckFailed as exc:
    ...     print(exc)
    Expected number of poles: an integer equal to 3. Got 2.
    """
    hidden = _HIDDEN.get()
    if type(got) is bool or type(expected) is bool:
        same = type(got) is type(expected) and got == expected
    else:
        same = _deep_equal(got, expected)
    if not same:
        shown = "" if hidden else f" equal to {format_value(expected)}"
        raise CheckFailed(_compose(what, inputs, function, f"{kind_of(expected)}{shown}", format_value(got),
                                   hint or ""))


def expect_siso_tf(got, *, what="the result", inputs=None, function=None, input_name=None):
    """Fail unless ``got`` is a continuous-time ``control.TransferFunction`` with one input and one output.

    Parameters
    ----------
    got : object
        What the student's function returned.
    what, inputs, function
        As in :func:`fail`.
    input_name : str, optional
        Names the input in the message (``"voltage"`` gives "one input (voltage)").

    Returns
    -------
    control.TransferFunction
        ``got``, for chaining.

    Raises
    ------
    CheckFailed
        Naming what was wrong: not a transfer function, the wrong number of inputs or outputs, or
        discrete time.

    Examples
    --------
    >>> import control
    >>> expect_siso_tf(control.tf([1], [1, 1])).ninputs
    1
    >>> try:
    ...     expect_siso_tf([1, 1], what="G")
    ... except CheckFailed as exc:
    ...     print(exc)
    G: expected a control.TransferFunction, got list
    """
    import control  # here, not at the top: the notebook's check() must not pay for it when unused

    if not isinstance(got, control.TransferFunction):
        fail(f"expected a control.TransferFunction, got {type(got).__name__}", what=what, inputs=inputs,
             function=function)
    if got.ninputs != 1 or got.noutputs != 1:
        one = f"one input ({input_name})" if input_name else "one input"
        fail(f"expected {one} and one output, got {got.ninputs} input(s) and {got.noutputs} output(s)",
             what=what, inputs=inputs, function=function)
    if not got.isctime():
        fail("expected a continuous-time system (dt = 0), got a discrete-time one", what=what, inputs=inputs,
             function=function)
    return got


def evaluate_tf(sys, s):
    """Evaluate a SISO transfer function's numerator over denominator at ``s`` (no warning at a pole).

    Parameters
    ----------
    sys : control.TransferFunction
        One input, one output (see :func:`expect_siso_tf`).
    s : complex or array_like
        Where to evaluate it.

    Returns
    -------
    complex or ndarray
        ``num(s) / den(s)``; ``inf`` or ``nan`` at a pole, never a warning.

    Examples
    --------
    >>> import control
    >>> complex(evaluate_tf(control.tf([2], [1, 1]), 1j))
    (1-1j)
    >>> float(evaluate_tf(control.tf([1, 0], [1, 2, 0]), 0.0))   # s/(s(s + 2)): the common s cancels
    0.5
    """
    num = sys.num_list[0][0] if hasattr(sys, "num_list") else sys.num[0][0]
    den = sys.den_list[0][0] if hasattr(sys, "den_list") else sys.den[0][0]
    num = np.trim_zeros(np.atleast_1d(np.asarray(num, dtype=float)), "f")
    den = np.trim_zeros(np.atleast_1d(np.asarray(den, dtype=float)), "f")
    # G/(1 + G H) built with python-control keeps the common factors a student is told not to cancel;
    # with an integrator that factor is s^k, and num/den taken literally reads 0/0 at s = 0. Cancel the
    # exactly-zero trailing coefficients both share (relative 1e-13): the function is unchanged elsewhere.
    k = min(_trailing_zeros(num), _trailing_zeros(den)) if num.size and den.size else 0
    if k:
        num, den = num[:-k], den[:-k]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return np.divide(np.polyval(num, s), np.polyval(den, s))


def _trailing_zeros(c):
    """How many lowest-order coefficients of ``c`` are zero relative to its largest (a factor s^k)."""
    scale = np.max(np.abs(c)) if c.size else 0.0
    k = 0
    while k < c.size - 1 and abs(c[c.size - 1 - k]) <= 1e-13 * scale:
        k += 1
    return k


#: How much of a crashed check's traceback is kept (its end: where it crashed).
_TRACEBACK_CHARS = 6000


# --------------------------------------------------------------------------------------------
# running checks
# --------------------------------------------------------------------------------------------

def check_rng(lab, student_id, check_name):
    """Return the seeded generator a check gets: one stream per (lab, student id, check name).

    Examples
    --------
    >>> a = check_rng("lab1", "ana", "test_x").uniform()
    >>> a == check_rng("lab1", "ana", "test_x").uniform()
    True
    """
    from course.seeding import student_rng

    return student_rng(lab, student_id, purpose=f"check:{check_name}")


def run_check(fn, student, *, lab, student_id):
    """Run one check and return its result record (never raises for student or check failures).

    Parameters
    ----------
    fn : callable
        A function decorated with :func:`check`.
    student : Student
        Calls the student's functions.
    lab : str
        Lab name (seeds ``rng``).
    student_id : str
        Student id (seeds ``rng``).

    Returns
    -------
    CheckResult
        ``name, functions, hidden, points, max_points, passed, status, message, seconds``; ``status`` is
        ``"passed"``, ``"failed"``, ``"check error"`` (its traceback in the instructor-only
        :attr:`~autograder.results.CheckResult.traceback`) or the kind of :class:`StudentError`
        (``"missing"``, ``"timeout"``, ...).
    """
    spec = fn.__check__
    rng = check_rng(lab, student_id, spec.name)
    t0 = time.perf_counter()
    token = _HIDDEN.set(spec.hidden)
    call_token = _LAST_CALL.set(None)
    crash = None
    functions_token = _CHECK_FUNCTIONS.set(spec.functions)
    limit = getattr(student, "set_call_timeout", None)
    if limit is not None:
        limit(spec.timeout)
    try:
        fn(student, rng)
        passed, status, message = True, "passed", ""
    except CheckFailed as exc:
        passed, status, message = False, "failed", str(exc)
    except StudentError as exc:
        passed, status, message = False, exc.kind, _student_error_message(exc)
        if isinstance(exc, ForbiddenCall) and _VIOLATIONS.get() is not None:
            _VIOLATIONS.get().setdefault(exc.function, exc.detail)
    except Exception as exc:  # a bug in the check itself must not look like the student's fault
        passed, status = False, "check error"
        message = (f"The check itself failed ({type(exc).__name__}); this is not your fault, "
                   "please tell the instructor.")
        crash = _traceback.format_exc()[-_TRACEBACK_CHARS:]  # instructor-only: not a key of the record
    finally:
        _HIDDEN.reset(token)
        _LAST_CALL.reset(call_token)
        _CHECK_FUNCTIONS.reset(functions_token)
    return CheckResult.of(spec, passed=passed, status=status, message=message,
                          seconds=time.perf_counter() - t0, traceback=crash)


def _student_error_message(exc):
    if isinstance(exc, NotYetDone):
        return f"{exc.function} is not yet done (it still raises NotImplementedError)."
    if isinstance(exc, MissingFunction):
        return f"No function named {exc.function} was found in the notebook: {exc.detail}"
    if isinstance(exc, CallTimeout):
        return f"{exc.function} did not return in time: {exc.detail}"
    if isinstance(exc, WrongType):
        return f"{exc.function} returned the wrong kind of value: {exc.detail}"
    if isinstance(exc, ForbiddenCall):
        return exc.detail
    if isinstance(exc, ChangedInput):
        return f"{exc.function} {exc.detail}"
    return f"{exc.function} raised an error: {exc.detail}"


def run_checks(module, student, *, lab, student_id, hidden=None, function=None, on_result=None):
    """Run the checks of ``module`` against ``student``.

    Parameters
    ----------
    module : module
        A check module.
    student : Student
    lab, student_id : str
        Seed the per-check ``rng``.
    hidden : bool or None, optional
        ``False``: public checks only; ``True``: hidden only; ``None``: all.
    function : str, optional
        Only checks exercising this function.
    on_result : callable, optional
        Called with each result record as it is produced.

    Returns
    -------
    list of dict
        One record per check (see :func:`run_check`).
    """
    results = []
    violations = {}
    token = _VIOLATIONS.set(violations)
    try:
        for fn in checks_of(module, hidden=hidden, function=function):
            rec = run_check(fn, student, lab=lab, student_id=student_id)
            results.append(rec)
            if on_result is not None:
                on_result(rec)
    finally:
        _VIOLATIONS.reset(token)
    # A function that broke its lab's rule in any check loses all of its checks, not only the ones
    # whose inputs happened to reach the forbidden call.
    for rec in results:
        broken = [violations[f] for f in rec["functions"] if f in violations]
        if broken and rec["status"] != "forbidden":
            rec.update(points=0.0, passed=False, status="forbidden", message=broken[0])
    _note_cell_errors(results, getattr(student, "cell_errors", None) or ())
    return results


def _note_cell_errors(results, cell_errors):
    """Add to each check of a function the errors it raised in the student's own notebook cells."""
    for rec in results:
        notes = [e for e in cell_errors for f in rec["functions"] if e.get("function") == f]
        if notes:
            first = notes[0]
            more = f" (and {len(notes) - 1} more)" if len(notes) > 1 else ""
            note = (f"In your notebook, cell {first.get('cell')} raised an error inside {first['function']}: "
                    f"{first.get('error')}{more}.")
            rec["message"] = f"{rec['message']} {note}".strip()
