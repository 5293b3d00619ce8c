"""Small helpers for lab notebooks, so a lab with unfinished functions still runs top to bottom."""
from __future__ import annotations

import contextlib

__all__ = ["pending"]


@contextlib.contextmanager
def pending(what="this cell"):
    """Run a block that uses student functions; a ``NotImplementedError`` becomes a short note.

    Parameters
    ----------
    what : str
        Shown in the note, e.g. ``"the step-response figure"``.

    Yields
    ------
    None
        The ``with`` block runs once; a ``NotImplementedError`` raised in it is caught and
        printed as a note, any other exception passes through.

    Examples
    --------
    >>> def unfinished():
    ...     raise NotImplementedError("write me")
    >>> with pending("the demo"):
    ...     unfinished()
    (the demo is waiting for a function you have not written yet: write me)
    """
    try:
        yield
    except NotImplementedError as exc:
        print(f"({what} is waiting for a function you have not written yet: {exc})")
