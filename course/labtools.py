"""Small helpers for lab notebooks, so a lab with unfinished functions still runs top to bottom."""
from __future__ import annotations

import contextlib
import traceback

__all__ = ["pending", "being_graded"]


def _unfinished_function(exc):
    # The innermost frame is the stub that raised: its name is the function the student has to write.
    frames = traceback.extract_tb(exc.__traceback__)
    return frames[-1].name if frames and frames[-1].name != "<module>" else None


@contextlib.contextmanager
def pending(what="this cell"):
    """Run a block that uses student functions; a ``NotImplementedError`` becomes a short note.

    The note names the unfinished function, so a student knows which one to write next.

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
    """
    try:
        yield
    except NotImplementedError as exc:
        name = _unfinished_function(exc)
        target = f"{name}()" if name else "a function"
        print(f"({what} is waiting for {target}, which is not written yet: {exc})")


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
