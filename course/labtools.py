"""Small helpers for lab notebooks, so a lab with unfinished or wrong functions still runs top to bottom.

A figure or table cell of a lab runs inside ``with pending("the figure"):``. When one of the student's
functions is not written yet, or returns something the cell cannot use (a tuple where a transfer function
was expected, say), the cell prints a short note naming the function and the ``check("name")`` that tells
what it should return, and "Run all" goes on to the final ``check()``. An error in a cell that uses no
function of the student's is the course's own bug and is raised as usual.
"""
from __future__ import annotations

import contextlib
import linecache
import re
import traceback
import types

__all__ = ["pending", "being_graded"]


def being_graded():
    """Return True while the autograder executes the notebook (no one watches its figures then).

    Cells use it to skip work that only draws, such as an animation; everything a check needs
    still runs.

    Returns
    -------
    bool
        True when the ``AUTOGRADER_GRADING`` environment variable is set by the grader.

    Examples
    --------
    >>> import os
    >>> os.environ.pop("AUTOGRADER_GRADING", None) and None
    >>> being_graded()
    False
    """
    import os

    return bool(os.environ.get("AUTOGRADER_GRADING"))


def _unfinished_function(exc):
    # The innermost frame is the stub that raised: its name is the function the student has to write.
    frames = traceback.extract_tb(exc.__traceback__)
    return frames[-1].name if frames and frames[-1].name != "<module>" else None


def _student_functions(namespace):
    """Names of the plain functions defined in the notebook itself (the student's, in a lab)."""
    main = namespace.get("__name__", "__main__")
    return {name for name, value in namespace.items()
            if isinstance(value, types.FunctionType) and value.__module__ == main and not name.startswith("_")}


def _suspects(exc):
    """The student functions to blame for ``exc`` and whether the error was raised inside them.

    Returns ``(names, raised)``: the student functions the error passed through (``raised`` true);
    otherwise the student functions named on the cell line that failed, else every student function
    the cell uses (``raised`` false).
    """
    tb = exc.__traceback__
    while tb is not None and tb.tb_frame.f_code.co_filename == __file__:  # pending's own frame
        tb = tb.tb_next
    if tb is None:
        return [], False
    cell = tb.tb_frame
    mine = _student_functions(cell.f_globals)
    through = []
    line = None
    while tb is not None:
        frame = tb.tb_frame
        if frame is cell:
            line = linecache.getline(frame.f_code.co_filename, tb.tb_lineno)
        elif frame.f_code.co_name in mine and frame.f_globals is cell.f_globals and frame.f_code.co_name not in through:
            through.append(frame.f_code.co_name)
        tb = tb.tb_next
    if through:
        return through, True
    used = [name for name in dict.fromkeys(_names_used(cell.f_code)) if name in mine]
    on_line = [name for name in used if line and re.search(rf"\b{re.escape(name)}\b", line)]
    return on_line or used, False


def _names_used(code):
    """Global names a code object uses, with those of its nested comprehensions, lambdas and functions."""
    yield from code.co_names
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            yield from _names_used(const)


def _short(exc, limit=160):
    text = f"{type(exc).__name__}: {exc}".replace("\n", " ")
    return text if len(text) <= limit else text[: limit - 3] + "..."


@contextlib.contextmanager
def pending(what="this cell"):
    """Run a block that uses student functions; a function unwritten or returning the wrong thing becomes a note.

    A ``NotImplementedError`` (a stub not written yet) prints which function the block is waiting for.
    Any other error raised while the block uses the student's functions (a wrong type, an exception
    inside one of them) prints which function to look at and the ``check("name")`` call that says what
    it should return, and the notebook goes on. An error in a block that uses none of the notebook's
    own functions is raised unchanged.

    Parameters
    ----------
    what : str
        Shown in the note, e.g. ``"the step-response figure"``.

    Yields
    ------
    None

    Examples
    --------
    >>> def closed_loop_poles(num, den):
    ...     raise NotImplementedError("not yet done")
    >>> with pending("the pole map"):
    ...     closed_loop_poles([1], [1, 2])
    (the pole map is waiting for closed_loop_poles(), which is not written yet: not yet done)
    >>> def gain(x):
    ...     return (x, 0)
    >>> with pending("the table"):
    ...     print(f"{gain(2.0):.3f}")  # doctest: +NORMALIZE_WHITESPACE
    (the table could not use what gain() returned: TypeError: unsupported format string passed to tuple.__format__.
    Run check("gain") to see what it should return.)
    """
    try:
        yield
    except NotImplementedError as exc:
        name = _unfinished_function(exc)
        target = f"{name}()" if name else "a function"
        print(f"({what} is waiting for {target}, which is not written yet: {exc})")
    except Exception as exc:
        names, raised = _suspects(exc)
        if not names:
            raise
        checks = ", ".join(f'check("{n}")' for n in names)
        if raised:
            listed = ", ".join(f"{n}()" for n in names)
            print(f"({what} stopped: {listed} raised {_short(exc)}.\nRun {checks} to see where it goes wrong.)")
        elif len(names) == 1:
            print(f"({what} could not use what {names[0]}() returned: {_short(exc)}.\n"
                  f"Run {checks} to see what it should return.)")
        else:
            listed = ", ".join(f"{n}()" for n in names)
            print(f"({what} stopped with {_short(exc)}.\nIt uses your {listed}: one of them returns something "
                  f"unexpected or raises. Run {checks} to see which.)")
