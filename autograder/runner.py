"""Run a notebook's student code in a namespace and grade it in the same process.

This is the unsandboxed path used by ``check()`` in a notebook, by the pytest plugin and by
``course check`` on trusted notebooks (solutions and mutants). ``course grade`` runs the same
pieces inside the sandbox (:mod:`autograder.sandbox`): :func:`execute_notebook` in the child and
:func:`call_function` answering ``student.call`` requests, while the checks run in the grader.
"""
from __future__ import annotations

import builtins
import contextlib
import copy
import importlib.util
import inspect
import io
import json
import os
import re
import signal
import sys
import threading
import time
import traceback
from pathlib import Path

from autograder import framework, plain, results
from autograder.rules import LabRules, Watcher
from course import layout, nbcells

__all__ = [
    "NotebookError", "read_notebook", "student_cells", "clean_source", "execute_cells", "execute_notebook",
    "call_function", "NamespaceStudent", "load_checks", "course_root", "find_lab_of", "max_score",
    "grade_namespace", "grade_notebook", "summarise",
]

#: Environment flag set while a submission's cells execute for grading; makes the notebook
#: helpers ``check()``/``grade()`` do nothing there.
GRADING_FLAG = "AUTOGRADER_GRADING"


class NotebookError(ValueError):
    """The submission is not a usable notebook (empty, not JSON, no cells...)."""


class _Timeout(BaseException):
    """Raised by the alarm inside student code; a BaseException so ``except Exception`` cannot swallow it."""


# --------------------------------------------------------------------------------------------
# reading notebooks
# --------------------------------------------------------------------------------------------

def read_notebook(source):
    """Read a notebook from a path or bytes, upgrading old formats to nbformat 4.

    Parameters
    ----------
    source : str, Path or bytes

    Returns
    -------
    nbformat.NotebookNode

    Raises
    ------
    NotebookError
        With a message saying what is wrong (empty, not JSON, not a notebook, no code cells).
    """
    if isinstance(source, (bytes, bytearray)):
        data = bytes(source)
    else:
        try:
            data = Path(source).read_bytes()
        except OSError as exc:
            raise NotebookError(f"the notebook could not be read ({exc.strerror})") from None
    if not data.strip():
        raise NotebookError("the file is empty")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise NotebookError("the file is not text (not a notebook; was the right file submitted?)") from None
    try:
        raw = json.loads(text)
    except (ValueError, RecursionError) as exc:
        raise NotebookError(f"the file is not valid JSON ({str(exc)[:80]}); it may be truncated") from None
    if not isinstance(raw, dict) or "nbformat" not in raw:
        raise NotebookError("the file is JSON but not a Jupyter notebook (no 'nbformat' field)")
    if raw.get("nbformat") == 4 and isinstance(raw.get("cells"), list):
        # current format: take the structure as it is (schema validation costs more than grading a cell,
        # and importing nbformat's validator costs seconds), so it is read as plain JSON
        for cell in raw["cells"]:
            if isinstance(cell, dict) and isinstance(cell.get("source"), list):
                cell["source"] = "".join(str(s) for s in cell["source"])
        nb = Node.wrap(raw)
    else:
        import nbformat

        try:
            nb = nbformat.reads(text, as_version=4)
        except Exception as exc:
            raise NotebookError(f"the notebook could not be read by nbformat ({type(exc).__name__})") from None
    cells = nb.get("cells")
    if not isinstance(cells, list):
        raise NotebookError("the notebook has no list of cells")
    if not any(isinstance(c, dict) and c.get("cell_type") == "code" for c in cells):
        raise NotebookError("the notebook has no code cells")
    return nb


class Node(dict):
    """A dict whose keys read as attributes, like nbformat's NotebookNode (without importing nbformat)."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    def __setattr__(self, name, value):
        self[name] = value

    @classmethod
    def wrap(cls, value):
        if isinstance(value, dict):
            return cls((k, cls.wrap(v)) for k, v in value.items())
        if isinstance(value, list):
            return [cls.wrap(v) for v in value]
        return value


_is_test_cell = nbcells.is_test  # the old private name, kept for callers outside this module


def student_cells(nb):
    """Return ``[(index, source), ...]`` of the code cells to execute (nbgrader test cells skipped).

    Parameters
    ----------
    nb : nbformat.NotebookNode

    Returns
    -------
    list of (int, str)
    """
    out = []
    for i, cell in enumerate(nb.get("cells", [])):
        if not isinstance(cell, dict) or cell.get("cell_type") != "code" or nbcells.is_test(cell):
            continue
        src = cell.get("source", "")
        if isinstance(src, list):
            src = "".join(str(s) for s in src)
        out.append((i, str(src)))
    return out


_RUNNABLE_CELL_MAGICS = {"time", "timeit", "capture", "prun"}
_MAGIC_LINE = re.compile(r"^(\s*)([%!]|\w+\s*=\s*[%!])")


def clean_source(src):
    """Turn IPython cell text into plain Python: magics and shell lines become ``pass``.

    Parameters
    ----------
    src : str

    Returns
    -------
    str or None
        ``None`` when the whole cell is a non-Python cell magic (``%%bash``...).

    Examples
    --------
    >>> clean_source("%matplotlib inline\\nx = 1\\n!pip install foo")
    'pass\\nx = 1\\npass'
    >>> clean_source("%%bash\\necho hi") is None
    True
    """
    lines = src.split("\n")
    if lines and lines[0].lstrip().startswith("%%"):
        magic = lines[0].lstrip()[2:].split(None, 1)[0] if lines[0].lstrip()[2:].strip() else ""
        if magic not in _RUNNABLE_CELL_MAGICS:
            return None
        lines = lines[1:]
    out = []
    for line in lines:
        m = _MAGIC_LINE.match(line)
        out.append(f"{m.group(1)}pass" if m else line)
    return "\n".join(out)


# --------------------------------------------------------------------------------------------
# executing cells
# --------------------------------------------------------------------------------------------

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


@contextlib.contextmanager
def _alarm(seconds):
    """Interrupt the block after ``seconds`` of wall time (main thread only; otherwise no limit)."""
    if not seconds or threading.current_thread() is not threading.main_thread():
        yield
        return

    def on_alarm(signum, frame):
        raise _Timeout()

    old = signal.signal(signal.SIGALRM, on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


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

    Sets ``MPLBACKEND=Agg`` and the grading flag so ``check()`` cells do nothing.
    """
    os.environ.setdefault("MPLBACKEND", "Agg")
    ns = fresh_namespace() if namespace is None else namespace
    previous = os.environ.get(GRADING_FLAG)
    os.environ[GRADING_FLAG] = "1"
    try:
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


# --------------------------------------------------------------------------------------------
# calling student functions
# --------------------------------------------------------------------------------------------

def call_function(namespace, name, args, kwargs, timeout=None, *, watcher=None, forbid=()):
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
    args = copy.deepcopy(list(args))
    kwargs = copy.deepcopy(dict(kwargs))
    try:
        before = plain.to_plain([args, kwargs])
    except plain.PlainError:
        before = None
    forbid = tuple(forbid) if watcher is not None else ()
    outcome = None
    try:
        with _alarm(timeout):
            value = watcher.run(name, forbid, fn, args, kwargs) if forbid else fn(*args, **kwargs)
            tree = plain.to_plain(value)
            changed = _changed_arguments(fn, before, args, kwargs)  # under the alarm: student objects now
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


def _changed_arguments(fn, before, args, kwargs):
    """Names of the arguments whose plain-data form differs from ``before`` (``[]`` when unknown)."""
    if before is None:
        return []
    try:
        after = plain.to_plain([args, kwargs])
        if after == before:
            return []
    except Exception:  # an argument replaced by something that is not plain data: it changed
        after = None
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


_ERRORS = {"missing": framework.MissingFunction, "not yet done": framework.NotYetDone,
           "exception": framework.StudentException, "timeout": framework.CallTimeout,
           "wrong type": framework.WrongType, "forbidden": framework.ForbiddenCall,
           "changed its input": framework.ChangedInput}


def raise_for(name, kind, detail):
    """Raise the :class:`~autograder.framework.StudentError` subclass for ``kind``."""
    raise _ERRORS.get(kind, framework.StudentException)(name, str(detail)[:600])


class NamespaceStudent:
    """A :class:`~autograder.framework.Student` whose functions live in a namespace of this process.

    Return values make the same plain-data round trip as in the sandbox, so checks see the
    same types either way.
    """

    def __init__(self, namespace, timeout=10.0, rules=None, cell_errors=()):
        self.namespace = namespace
        self.timeout = timeout
        self.rules = rules or LabRules()
        self.watcher = Watcher(self.rules.all_patterns()) if self.rules else None
        self.cell_errors = list(cell_errors)

    def set_call_timeout(self, seconds):
        self.timeout = seconds

    def call(self, name, *args, **kwargs):
        framework.note_call(name)
        status, value = call_function(self.namespace, name, args, kwargs, self.timeout, watcher=self.watcher,
                                      forbid=self.rules.patterns_for(name))
        if status == "forbidden":
            framework.rule_broken(name, value["message"])
            status, value = value["then"]
        if status != "ok":
            raise_for(name, status, value)
        try:
            return plain.from_plain(json.loads(json.dumps(value, allow_nan=False)))
        except (plain.PlainError, ValueError) as exc:
            raise framework.WrongType(name, str(exc)) from None


# --------------------------------------------------------------------------------------------
# check modules and grading
# --------------------------------------------------------------------------------------------

def course_root():
    """The course folder: ``$COURSE_ROOT`` or the repository holding this package (see :mod:`course.layout`)."""
    return layout.course_root()


_MODULES = {}


def load_checks(lab, root=None):
    """Import ``<root>/autograder/checks/<lab>.py`` (cached per file and modification time).

    Parameters
    ----------
    lab : str
    root : str or Path, optional
        Course folder (default :func:`course_root`).

    Returns
    -------
    module

    Raises
    ------
    LookupError
        When the lab has no check module.
    """
    if not re.fullmatch(r"[A-Za-z0-9_]+", lab or ""):
        raise LookupError(f"not a lab name: {lab!r}")
    path = layout.CourseLayout(root).check_module(lab)
    if not path.is_file():
        raise LookupError(f"no checks for {lab} (looked for {path})")
    key = (str(path.resolve()), path.stat().st_mtime_ns)
    if key in _MODULES:
        return _MODULES[key]
    package_file = Path(__file__).resolve().parent / "checks" / f"{lab}.py"
    name = f"autograder.checks.{lab}" if path.resolve() == package_file else f"_autograder_checks_{abs(hash(key))}_{lab}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        sys.modules.pop(name, None)
        raise
    _MODULES[key] = module
    return module


def find_lab_of(function, root=None):
    """Return the only lab whose checks exercise ``function``, or ``None``."""
    hits = []
    for lab in layout.CourseLayout(root).check_lab_names():
        try:
            module = load_checks(lab, root)
        except Exception:
            continue
        if framework.checks_of(module, function=function):
            hits.append(lab)
    return hits[0] if len(hits) == 1 else None


def max_score(module, hidden=None):
    """Total points of a check module (all checks by default)."""
    return float(sum(f.__check__.points for f in framework.checks_of(module, hidden=hidden)))


summarise = results.summarise  # kept here for callers of the old name


def grade_namespace(lab, namespace, *, student_id, hidden=None, function=None, root=None, cell_errors=()):
    """Run the checks of ``lab`` against functions in ``namespace`` (in this process).

    Returns
    -------
    SubmissionResult
        ``lab, student_id, score, max_score, status, message, checks, cell_errors``.
    """
    module = load_checks(lab, root)
    student = NamespaceStudent(namespace, rules=LabRules.of(module), cell_errors=cell_errors)
    checks = framework.run_checks(module, student, lab=lab, student_id=student_id, hidden=hidden, function=function)
    return results.SubmissionResult.build(lab, student_id, checks, list(cell_errors))


def grade_notebook(path, lab, *, student_id="anonymous", root=None, extra_cells=(), cell_timeout=None,
                   quiet=True):
    """Execute a trusted notebook in this process and grade it with all checks of ``lab``.

    Parameters
    ----------
    path : str, Path, bytes or NotebookNode
    lab : str
    student_id : str, optional
    root : Path, optional
        Course folder holding ``autograder/checks``.
    extra_cells : sequence of str, optional
        Code appended after the notebook's cells (``course check`` appends a mutant this way).
    cell_timeout : float, optional
    quiet : bool, optional
        Swallow the notebook's printed output.

    Returns
    -------
    dict
        As :func:`grade_namespace`, plus ``seconds``.
    """
    t0 = time.perf_counter()
    nb = path if hasattr(path, "cells") else read_notebook(path)
    ns = fresh_namespace()
    old_env = os.environ.get("COURSE_STUDENT_ID")
    os.environ["COURSE_STUDENT_ID"] = student_id
    sink = io.StringIO()
    try:
        with contextlib.ExitStack() as stack:
            if quiet:
                stack.enter_context(contextlib.redirect_stdout(sink))
                stack.enter_context(contextlib.redirect_stderr(sink))
            import warnings

            stack.enter_context(warnings.catch_warnings())
            warnings.simplefilter("ignore")
            ns, errors = execute_notebook(nb, ns, cell_timeout=cell_timeout)
            if extra_cells:
                os.environ[GRADING_FLAG] = "1"
                try:
                    errors += execute_cells([(len(nb.cells) + i, s) for i, s in enumerate(extra_cells)], ns,
                                            cell_timeout=cell_timeout)
                finally:
                    os.environ.pop(GRADING_FLAG, None)
            result = grade_namespace(lab, ns, student_id=student_id, root=root, cell_errors=errors)
    finally:
        if old_env is None:
            os.environ.pop("COURSE_STUDENT_ID", None)
        else:
            os.environ["COURSE_STUDENT_ID"] = old_env
    result["seconds"] = round(time.perf_counter() - t0, 3)
    result["sandbox"] = "none"
    return result
