"""The worked examples of the source documents, recomputed by :mod:`course.models`.

Each topic module in this package defines ``worked_examples()`` returning a list of
:class:`WorkedExample`. ``course demo`` prints them; ``docs/errata.md`` is generated from the
ones whose printed value does not follow from the source's own parameters.
"""
from __future__ import annotations

import dataclasses
import importlib
import pkgutil

__all__ = ["WorkedExample", "collect"]


@dataclasses.dataclass(frozen=True)
class WorkedExample:
    """One worked example: what the source printed and what the kit computes.

    Parameters
    ----------
    key : str
        Stable identifier, ``"<topic>.<name>"``.
    title : str
        One line, in the kit's words.
    source : str
        Where the source prints it (document, section, equation number).
    printed : str or None
        The value as the source prints it (a quotation, not a result), or None when the source gives none.
    computed : str
        The value the kit computes, formatted for reading.
    agrees : bool
        Whether ``printed`` matches ``computed`` (computed by comparison, never typed in).
    note : str
        What differs and why, for the errata; may be empty when ``agrees``.
    """

    key: str
    title: str
    source: str
    printed: str | None
    computed: str
    agrees: bool
    note: str = ""


def collect():
    """Return every worked example of every topic module, in module order.

    Returns
    -------
    list of WorkedExample
    """
    examples = []
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda i: i.name):
        module = importlib.import_module(f"{__name__}.{info.name}")
        examples.extend(module.worked_examples())
    return examples
