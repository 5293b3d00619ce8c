"""Execute student cells in a namespace and call a student function with a time limit.

The same code runs in the sandboxed child (:mod:`autograder.sandbox.serve`) and in-process
(:mod:`autograder.runner`).
"""
from __future__ import annotations

import builtins
import contextlib
import copy
import inspect
import os
import signal
import _signal
import threading
import traceback

from autograder import plain
from autograder.notebooks import clean_source, student_cells

__all__ = [
    "GRADING_FLAG",
    "fresh_namespace",
    "execute_cells",
    "execute_notebook",
    "call_function",
    "figures_unarranged",
]


#: Environment flag set while a submission's cells execute for grading; makes the notebook
#: helpers ``check()``/``grade()`` do nothing there.
GRADING_FLAG = "AUTOGRADER_GRADING"


class _Timeout(BaseException):
    """Raised by the alarm inside student code; a BaseException so ``except Exception`` cannot swallow it."""


class _Shell:
    """Stands in for ``get_ipython()``: every attribute is a function that does nothing."""

    def __getattr__(self, name):
        return lambda *a, **k: None


def _noop(*args, **kwargs):
    return None


def fresh_namespace():
    """Return the globals a notebook's cells run in (``display`` and ``get_ipython`` stubbed)."""
    return {"__name__": "__main__", "__builtins__": builtins, "display": _noop, "get_ipython": _Shell}


def _describe_exception(exc, tb=None):
    """One line: ``ZeroDivisionError: division by zero (cell 5, line 3)``."""
    try:
        text = str(exc)
    except BaseException:
        text = ""
    text = " ".join(text.split())[:300]
    where = ""
    try:
        for frame in reversed(traceback.extract_tb(tb or exc.__traceback__)):
            if frame.filename.startswith("<cell "):
                where = f" ({frame.filename[1:-1]}, line {frame.lineno})"
                break
    except BaseException:
        pass
    name = type(exc).__name__
    return f"{name}: {text}{where}" if text else f"{name}{where}"


def _raising_function(exc):
    """The innermost notebook-defined function the exception passed through, or ``None``."""
    try:
        for frame in reversed(traceback.extract_tb(exc.__traceback__)):
            if frame.filename.startswith("<cell ") and frame.name != "<module>":
                return frame.name
    except BaseException:
        pass
    return None


def _on_alarm(signum, frame):
    raise _Timeout()


def keep_alarm_handler():
    """Install the SIGALRM handler of :func:`_alarm` for good (a sandboxed child: one per process).

    Each limited call then only sets the timer; swapping the handler in and out costs more than
    a short student function.
    """
    signal.signal(signal.SIGALRM, _on_alarm)


class _alarm:
    """Interrupt the block after ``seconds`` of wall time (main thread only; otherwise no limit).

    A class, not a generator, and ``_signal`` itself: this runs around every graded call (hundreds
    a submission in the simulator labs), and the ``signal`` module's wrappers turn each handler they
    read into an enum first. The handler is checked on every entry: a student may have replaced it.
    """
    __slots__ = ("seconds", "old")

    def __init__(self, seconds):
        self.seconds = seconds if seconds and threading.current_thread() is threading.main_thread() else None
        self.old = None

    def __enter__(self):
        if self.seconds is None:
            return self
        # installed for good (keep_alarm_handler) or by this block, and then put back afterwards
        if _signal.getsignal(_SIGALRM) is not _on_alarm:
            self.old = _signal.signal(_SIGALRM, _on_alarm)
        _signal.setitimer(_ITIMER_REAL, self.seconds)
        return self

    def __exit__(self, *exc):
        if self.seconds is not None:
            _signal.setitimer(_ITIMER_REAL, 0)
            if self.old is not None:
                _signal.signal(_SIGALRM, self.old)
        return False


_SIGALRM, _ITIMER_REAL = int(signal.SIGALRM), signal.ITIMER_REAL


#: What a graded run leaves out of matplotlib: the layout pass and the window. Neither changes a
#: value a function returns (the figure's artists and data stay), nobody sees a graded run's
#: figures, and ``tight_layout`` alone is most of some labs' cell time (it draws every label to
#: measure it). Saving a figure still writes the file: a cell may read it back.
_PRESENTATION_ONLY = (("matplotlib.figure", "Figure", "tight_layout"), ("matplotlib.pyplot", None, "show"))


@contextlib.contextmanager
def figures_unarranged():
    """Within the block, ``Figure.tight_layout`` and ``pyplot.show`` do nothing (see ``_PRESENTATION_ONLY``).

    Used around a graded run's cells (in-process) and for a sandboxed child's whole life.
    matplotlib not imported yet is imported here (the zygote has it loaded already).

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg"); import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> before = fig.subplotpars.left
    >>> with figures_unarranged():
    ...     fig.tight_layout()
    ...     bool(fig.subplotpars.left == before)
    True
    >>> fig.tight_layout(); bool(fig.subplotpars.left == before)
    False
    >>> plt.close(fig)
    """
    import importlib

    saved = []
    try:
        for module_name, owner_name, attr in _PRESENTATION_ONLY:
            module = importlib.import_module(module_name)
            owner = getattr(module, owner_name) if owner_name else module
            saved.append((owner, attr, owner.__dict__[attr] if owner_name else getattr(owner, attr)))
            setattr(owner, attr, _noop)
    except (ImportError, AttributeError, KeyError):  # another matplotlib: run everything as written
        pass
    try:
        yield
    finally:
        for owner, attr, original in reversed(saved):
            setattr(owner, attr, original)


def execute_cells(cells, namespace, *, cell_timeout=None, on_cell=None):
    """Execute cell sources in ``namespace``; a failing cell is recorded and the next one still runs.

    Parameters
    ----------
    cells : list of (int, str)
        From :func:`student_cells`.
    namespace : dict
        Globals (see :func:`fresh_namespace`).
    cell_timeout : float, optional
        Wall-clock seconds per cell (main thread only).
    on_cell : callable, optional
        Called with ``(index, error_or_None)`` after each cell.

    Returns
    -------
    list of dict
        ``{"cell": index, "error": text}`` for each cell that raised.
    """
    errors = []
    for index, src in cells:
        code_text = clean_source(src)
        error = function = None
        if code_text is None or not code_text.strip():
            continue
        try:
            code = compile(code_text, f"<cell {index}>", "exec")
        except (SyntaxError, ValueError, OverflowError, MemoryError, RecursionError) as exc:
            error = f"{type(exc).__name__}: {getattr(exc, 'msg', exc)} (cell {index}, line {getattr(exc, 'lineno', '?')})"
            code = None
        if code is not None:
            try:
                with _alarm(cell_timeout):
                    exec(code, namespace)
            except _Timeout:
                error = f"the cell did not finish within {cell_timeout:g} s (cell {index})"
            except SystemExit as exc:
                error = f"the cell called sys.exit({exc.code!r}) (cell {index})"
            except KeyboardInterrupt:
                error = f"KeyboardInterrupt (cell {index})"
            except BaseException as exc:  # any student error: record it, keep going
                error = _describe_exception(exc)
                function = _raising_function(exc)
        if error is not None:
            errors.append({"cell": index, "error": error, **({"function": function} if function else {})})
        if on_cell is not None:
            on_cell(index, error)
    return errors


def execute_notebook(nb, namespace=None, *, cell_timeout=None):
    """Execute a notebook's student cells headless; return ``(namespace, cell_errors)``.

    Sets ``MPLBACKEND=Agg`` and the grading flag so ``check()`` cells do nothing; figures are
    made but not laid out (:func:`figures_unarranged`).
    """
    os.environ.setdefault("MPLBACKEND", "Agg")
    ns = fresh_namespace() if namespace is None else namespace
    previous = os.environ.get(GRADING_FLAG)
    os.environ[GRADING_FLAG] = "1"
    try:
        with figures_unarranged():
            errors = execute_cells(student_cells(nb), ns, cell_timeout=cell_timeout)
    finally:
        if previous is None:
            os.environ.pop(GRADING_FLAG, None)
        else:
            os.environ[GRADING_FLAG] = previous
        try:
            import matplotlib.pyplot as plt

            plt.close("all")
        except Exception:
            pass
    return ns, errors


def call_function(namespace, name, args, kwargs, timeout=None, *, watcher=None, forbid=(), fresh=False, sent=None):
    """Call ``namespace[name](*args, **kwargs)`` and return ``("ok", plain_tree)`` or ``(kind, detail)``.

    The return value is encoded with :func:`autograder.plain.to_plain`; ``kind`` is one of
    ``"missing"``, ``"not yet done"``, ``"exception"``, ``"timeout"``, ``"wrong type"``,
    ``"forbidden"`` (the function reached a name in ``forbid``, see :mod:`autograder.rules`) and
    ``"changed its input"`` (an argument differs after the call from what was passed).

    Parameters
    ----------
    namespace : dict
    name : str
    args : sequence
    kwargs : dict
    timeout : float, optional
    watcher : autograder.rules.Watcher, optional
        Follows the call; required for ``forbid`` to be enforced.
    forbid : iterable of str, optional
        Names the function may not call.
    fresh : bool, optional
        ``args`` and ``kwargs`` belong to nobody else (just decoded from plain data, as in the
        sandbox): the function gets them without a defensive deep copy.
    sent : list, optional
        With ``fresh``: ``[args_tree, kwargs_tree]``, the plain data they were decoded from. The
        input check then encodes the arguments once, after the call, and compares with it; only
        when that differs is their state before the call rebuilt from it (a second decoding).

    Returns
    -------
    (str, object)
        For ``"forbidden"`` the object is ``{"message": text, "then": [status, value]}``: the broken
        rule, and what the call gave otherwise (see :func:`autograder.framework.rule_broken`).
    """
    fn = namespace.get(name)
    if fn is None:
        return "missing", "define it in the notebook with exactly this name (and run its cell)."
    if not callable(fn):
        return "missing", f"the name {name} holds a {type(fn).__name__}, not a function."
    if fresh:
        args, kwargs = list(args), dict(kwargs)
    else:  # the caller's objects: a function that changes its input must not change them
        args = copy.deepcopy(list(args))
        kwargs = copy.deepcopy(dict(kwargs))
    if not fresh:
        sent = None
    before = None
    if sent is None:
        try:
            before = plain.to_plain([args, kwargs])
        except plain.PlainError:
            pass
    forbid = tuple(forbid) if watcher is not None else ()
    outcome = None
    try:
        with _alarm(timeout):
            value = watcher.run(name, forbid, fn, args, kwargs) if forbid else fn(*args, **kwargs)
            tree = plain.to_plain(value)
            changed = _changed_arguments(fn, before, args, kwargs, sent)  # under the alarm: student objects now
    except _Timeout:
        outcome = "timeout", f"no result after {timeout:g} s (an endless loop, or a very slow computation?)"
    except plain.PlainError as exc:
        outcome = "wrong type", (f"it returned {exc}; return numbers, arrays, lists, a control system or a sympy "
                                 "expression.")
    except NotImplementedError as exc:
        outcome = "not yet done", _describe_exception(exc)
    except SystemExit as exc:
        outcome = "exception", f"it called sys.exit({exc.code!r})"
    except BaseException as exc:
        outcome = "exception", _describe_exception(exc)
    if outcome is None:
        if changed:
            outcome = "changed its input", (
                f"it changed its argument{'s' if len(changed) > 1 else ''} {', '.join(changed)} in place, so the "
                "caller's value changed too (in your notebook every later cell would see the changed value); work "
                "on a copy instead, e.g. np.array(x, dtype=float) or dict(params).")
        else:
            outcome = "ok", tree
    if forbid and watcher.violation is not None:
        # the rule costs this function's checks; what the call returned still serves checks of other functions
        return "forbidden", {"message": str(watcher.violation), "then": list(outcome)}
    return outcome


def _changed_arguments(fn, before, args, kwargs, sent=None):
    """Names of the arguments whose plain-data form differs from ``before`` (``[]`` when unknown).

    ``before`` may be ``None`` with ``sent`` given (see :func:`call_function`): the arguments are
    unchanged when they encode to ``sent``; otherwise ``before`` is what ``sent`` decodes and encodes to.
    """
    if before is None and sent is None:
        return []
    try:
        after = plain.to_plain([args, kwargs])
        if after == (before if before is not None else sent):
            return []
    except Exception:  # an argument replaced by something that is not plain data: it changed
        after = None
    if before is None:
        try:
            before = plain.to_plain(plain.from_plain(sent))
        except Exception:
            return []
        if after == before:
            return []
    try:
        names = list(inspect.signature(fn).parameters)
    except (TypeError, ValueError):
        names = []
    changed = []
    for i, old in enumerate(before[0]):
        new = after[0][i] if after is not None and i < len(after[0]) else None
        if new != old:
            changed.append(names[i] if i < len(names) else f"#{i + 1}")
    for key, old in before[1].items():
        if after is None or after[1].get(key) != old:
            changed.append(key)
    return changed or ["(one of them)"]
