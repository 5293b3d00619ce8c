"""Notebook side of the checks: ``check()`` for students, ``grade()`` for nbgrader test cells.

``check()`` runs the lab's public checks against the functions defined in the calling
notebook and prints a table. ``grade("name")`` is what a lab's test cell calls; it returns the
points earned as a float (nbgrader gives partial credit for a float output) and writes nothing
to stderr (nbgrader scores a cell 0 on any stderr output).

The lab is found from, in order: the ``lab=`` argument, a global ``LAB`` in the notebook,
``$COURSE_LAB``, the notebook folder's name, or the only lab whose checks exercise the function.
"""
from __future__ import annotations

import contextlib
import io
import os
import sys
import textwrap
import warnings
from pathlib import Path

from autograder import framework, runner
from course.seeding import student_id_warning
from autograder.rules import LabRules

__all__ = ["check", "grade", "format_table", "failure_lines"]


def _caller_globals(depth=2):
    return sys._getframe(depth).f_globals


def _find_lab(lab, ns, function=None):
    if lab:
        return lab
    if isinstance(ns.get("LAB"), str):
        return ns["LAB"]
    if os.environ.get("COURSE_LAB"):
        return os.environ["COURSE_LAB"]
    here = Path.cwd().name
    try:
        runner.load_checks(here)
        return here
    except Exception:
        pass
    if function:
        found = runner.find_lab_of(function)
        if found:
            return found
    raise LookupError("could not tell which lab this notebook belongs to; call check(lab='labN') "
                      "or define LAB = 'labN' in the first cell")


def _student_id():
    """The graded student's id: the grader's variable, nbgrader's folder layout, or the default."""
    from course.seeding import current_student_id

    if os.environ.get("COURSE_STUDENT_ID"):
        return os.environ["COURSE_STUDENT_ID"]
    cwd = Path.cwd()
    # nbgrader autograde runs a submission in <course>/{submitted,autograded}/<student>/<lab>/
    if len(cwd.parts) >= 3 and cwd.parent.parent.name in ("submitted", "autograded"):
        return cwd.parent.name
    return current_student_id()


def _adopt_nbgrader_student_id():
    """Under ``nbgrader autograde`` (cwd ``.../autograded/<student>/<lab>``) make the student id known.

    ``course grade`` sets ``COURSE_STUDENT_ID`` for the notebook; nbgrader cannot, so the folder
    layout stands in for it. Then ``course.seeding.student_rng`` inside the notebook gives the same
    per-student inputs under both graders, and the two agree on every score.
    """
    if os.environ.get("COURSE_STUDENT_ID"):
        return
    cwd = Path.cwd()
    if len(cwd.parts) >= 3 and cwd.parent.parent.name in ("submitted", "autograded"):
        os.environ["COURSE_STUDENT_ID"] = cwd.parent.name


_adopt_nbgrader_student_id()


def format_table(results):
    """Return the check table printed by :func:`check`.

    Parameters
    ----------
    results : list of dict
        Check records (see :func:`autograder.framework.run_check`).

    Returns
    -------
    str
    """
    labels = {"passed": "passed", "failed": "FAILED", "not yet done": "not yet done", "missing": "missing",
              "timeout": "TIMEOUT", "exception": "ERROR", "wrong type": "WRONG TYPE", "check error": "check error",
              "forbidden": "NOT ALLOWED", "changed its input": "CHANGED INPUT"}
    rows = [("check", "function", "points", "result")]
    for r in results:
        rows.append((r["name"], ", ".join(r["functions"]), f"{r['points']:g}/{r['max_points']:g}",
                     labels.get(r["status"], r["status"])))
    widths = [max(len(row[i]) for row in rows) for i in range(4)]
    lines = []
    for j, row in enumerate(rows):
        lines.append("  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip())
        if j == 0:
            lines.append("  ".join("-" * w for w in widths))
    earned = sum(r["points"] for r in results)
    total = sum(r["max_points"] for r in results)
    lines.append(f"public checks: {earned:g}/{total:g} points")
    notes = [r for r in results if r["message"] and r["status"] not in ("passed", "not yet done")]
    if notes:
        lines.append("")
    for r in notes:
        body = textwrap.fill(r["message"], width=100, initial_indent="    ", subsequent_indent="    ")
        lines.append(f"{r['name']}:\n{body}")
    return "\n".join(lines)


def check(function=None, *, lab=None):
    """Run the public checks of this lab (or of one function) against this notebook and print a table.

    Parameters
    ----------
    function : str, optional
        Only the checks of this student function.
    lab : str, optional
        The lab name, when it cannot be found from the notebook.

    Returns
    -------
    None
        The table is printed; functions not written yet show as "not yet done".
    """
    if os.environ.get(runner.GRADING_FLAG):
        return None
    ns = _caller_globals()
    lab = _find_lab(lab, ns, function)
    module = runner.load_checks(lab)
    # the lab's rules apply here as in grading, so a delegating function shows up before submission
    student = runner.NamespaceStudent(ns, rules=LabRules.of(module))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with contextlib.redirect_stdout(io.StringIO()):
            results = framework.run_checks(module, student, lab=lab, student_id=_student_id(), hidden=False,
                                           function=function)
    warning = student_id_warning()
    if warning and not os.environ.get(runner.GRADING_FLAG):
        print(warning)
    if not results:
        print(f"no public checks for {function!r} in {lab}" if function else f"no public checks in {lab}")
        return None
    print(format_table(results))
    return None


@contextlib.contextmanager
def _silenced():
    """Silence Python-level and file-descriptor-level stdout/stderr and all warnings."""
    sink = io.StringIO()
    saved = []
    for fd in (1, 2):
        try:
            sys.stdout.flush() if fd == 1 else sys.stderr.flush()
        except Exception:
            pass
        try:
            saved.append((fd, os.dup(fd)))
        except OSError:
            continue
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        for fd, _ in saved:
            os.dup2(devnull, fd)
        with warnings.catch_warnings(), contextlib.redirect_stdout(sink), contextlib.redirect_stderr(sink):
            warnings.simplefilter("ignore")
            yield
    finally:
        for fd, copy in saved:
            os.dup2(copy, fd)
            os.close(copy)
        os.close(devnull)


def grade(function, hidden=False, *, lab=None):
    """Return the points this notebook's ``function`` earns on the lab's public (or hidden) checks.

    Used by nbgrader test cells. Prints one line per failing public check (the message of
    ``check()``; nothing for hidden checks), writes nothing to stderr, never raises (a problem scores 0).

    Parameters
    ----------
    function : str
        The student function whose checks run.
    hidden : bool, optional
        Run the hidden checks instead of the public ones.
    lab : str, optional

    Returns
    -------
    float
        Points earned.
    """
    if os.environ.get(runner.GRADING_FLAG):
        return 0.0
    ns = _caller_globals()
    try:
        with _silenced():
            lab = _find_lab(lab, ns, function)
            module = runner.load_checks(lab)
            results = framework.run_checks(module, runner.NamespaceStudent(ns, rules=LabRules.of(module)), lab=lab,
                                           student_id=_student_id(),
                                           hidden=bool(hidden), function=function)
    except Exception:
        return 0.0
    if not hidden:  # hidden checks say nothing here: their inputs stay hidden
        lines = failure_lines(results)
        if lines:
            print(lines)
    return float(sum(r["points"] for r in results))


def failure_lines(results):
    """Return what a ``grade()`` cell prints: one line per failing check, with the message ``check()`` shows.

    A function not written yet gets one line, not one per check.

    Parameters
    ----------
    results : list of dict
        Check records (see :func:`autograder.framework.run_check`).

    Returns
    -------
    str
        The lines (empty when every check passed).

    Examples
    --------
    >>> failure_lines([{"name": "test_a", "functions": ["f"], "status": "failed", "message": "f(1) gave 2, expected 1"},
    ...                {"name": "test_b", "functions": ["f"], "status": "passed", "message": ""}])
    'test_a: f(1) gave 2, expected 1'
    """
    lines, waiting = [], []
    for r in results:
        if r["status"] == "passed":
            continue
        if r["status"] == "not yet done":
            waiting += [f for f in r["functions"] if f not in waiting]
            continue
        message = " ".join((r["message"] or r["status"]).split())
        lines.append(f"{r['name']}: {message}")
    lines += [f"{f} is not written yet (it still raises NotImplementedError)." for f in waiting]
    return "\n".join(lines)
