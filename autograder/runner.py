"""Run a notebook's student code in a namespace and grade it in the same process.

The pieces live in their own modules and are re-exported here: :mod:`autograder.notebooks`
(reading a submission), :mod:`autograder.execution` (running cells, calling a function with a
time limit), :mod:`autograder.students` (:class:`NamespaceStudent`) and :mod:`autograder.registry`
(a lab's checks). This module adds in-process grading: :func:`grade_namespace`, :func:`grade_notebook`.

This is the unsandboxed path used by ``check()`` in a notebook, by the pytest plugin and by
``course check`` on trusted notebooks (solutions and mutants). ``course grade`` runs the same
pieces inside the sandbox (:mod:`autograder.sandbox`): :func:`execute_notebook` in the child and
:func:`call_function` answering ``student.call`` requests, while the checks run in the grader.
"""
from __future__ import annotations

import contextlib
import io
import os
import time

from autograder import framework, results
# the private names are re-exported too, for callers of the single module this was
from autograder.execution import (GRADING_FLAG, _alarm, _changed_arguments, _describe_exception, _noop,
                                  _raising_function, _Shell, _Timeout, call_function, execute_cells, execute_notebook,
                                  fresh_namespace)
from autograder.notebooks import (_MAGIC_LINE, _RUNNABLE_CELL_MAGICS, Node, NotebookError, _is_test_cell,
                                  clean_source, read_notebook, student_cells)
from autograder.registry import _MODULES, course_root, find_lab_of, load_checks, max_score
from autograder.rules import LabRules
from autograder.students import _ERRORS, NamespaceStudent, raise_for

__all__ = [
    "NotebookError", "read_notebook", "student_cells", "clean_source", "execute_cells", "execute_notebook",
    "call_function", "NamespaceStudent", "load_checks", "course_root", "find_lab_of", "max_score",
    "grade_namespace", "grade_notebook", "summarise",
]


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
