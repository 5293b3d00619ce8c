"""Process start-up: keep one optional, slow import out of the kit's own processes.

jsonschema, when ``rfc3987-syntax`` is installed (Jupyter's event library asks for it), imports it
for the ``"iri"`` and ``"iri-reference"`` format checks, and that module builds its grammar at
import: about 1.4 s of CPU in every process that imports nbformat or nbgrader (``course grade``,
its sandbox zygote, ``course release``). No schema the kit validates uses those formats
(nbformat's notebook schemas have no ``"format"`` at all), so the kit's processes tell Python the
module is absent before jsonschema loads; jsonschema then leaves the two formats unchecked, as it
does whenever the package is not installed. ``tests/test_startup.py`` checks both halves.
"""
from __future__ import annotations

import contextlib
import sys

__all__ = ["SLOW_OPTIONAL", "skip_slow_imports", "without_slow_imports"]

#: Modules whose import costs more than the kit uses of them (a ``None`` entry in ``sys.modules``
#: makes ``import`` raise ImportError, which their importers handle).
SLOW_OPTIONAL = ("rfc3987_syntax",)


def skip_slow_imports():
    """Make the :data:`SLOW_OPTIONAL` modules look absent for the rest of this process.

    For processes that run no student code (the command line, nbgrader workers). A module
    already imported stays as it is.

    Returns
    -------
    list of str
        The modules now marked absent.

    Examples
    --------
    >>> import sys
    >>> marked = skip_slow_imports()
    >>> all(sys.modules[name] is None for name in marked)
    True
    """
    marked = []
    for name in SLOW_OPTIONAL:
        if name not in sys.modules:
            sys.modules[name] = None
            marked.append(name)
    return marked


@contextlib.contextmanager
def without_slow_imports():
    """Mark the :data:`SLOW_OPTIONAL` modules absent while the block runs, then present again.

    The sandbox's zygote imports the libraries inside this block: the libraries skip the slow
    module, and a student's own ``import rfc3987_syntax`` afterwards still works.

    Examples
    --------
    >>> import sys
    >>> with without_slow_imports():
    ...     print(sys.modules["rfc3987_syntax"])
    None
    """
    marked = skip_slow_imports()
    try:
        yield
    finally:
        for name in marked:
            if sys.modules.get(name, 0) is None:
                del sys.modules[name]
