"""Process start-up: keep slow imports the kit does not use out of its own processes.

Three costs, each paid by every process that imports nbformat, nbgrader or scipy.signal
(``course grade``, its sandbox zygote, ``course release``, the test workers):

* jsonschema, when ``rfc3987-syntax`` is installed (Jupyter's event library asks for it), imports
  it for the ``"iri"`` format checks, and that module builds a grammar at import (1.4 s of CPU).
  No schema the kit validates uses a format (nbformat's notebook schemas have none), so the
  module is marked absent before jsonschema loads; jsonschema then leaves the two formats
  unchecked, as it does whenever the package is not installed.
* ``import nbgrader.api`` runs nbgrader's package ``__init__``, which imports its Jupyter server
  extensions (tornado, jupyter_server, the exchange: about 0.7 s) for the grader's process, which
  serves nothing. :func:`defer_nbgrader_init` lets its submodules load without it; the first use
  of a name the ``__init__`` defines runs it then, so nothing is missing.
* scipy 1.17 decorates about 800 functions with ``xp_capabilities``, which parses each docstring
  with numpydoc's ``FunctionDoc`` to append an array-API support table (0.3 s of CPU for
  scipy.signal and scipy.stats). :func:`skip_scipy_doc_notes` leaves the docstrings as written;
  no code of the kit or of the libraries reads that table.

:func:`one_blas_thread` is about running, not importing: the kit's processes do linear algebra
on matrices of a few rows, where OpenBLAS's thread pool costs more than it gives (an 8 x 8
``expm`` took 28 ms with it on a busy machine, 25 us without), and ``course grade`` already runs
one process per core.

``tests/test_startup.py`` checks each premise and that nothing is lost.
"""
from __future__ import annotations

import contextlib
import importlib.abc
import importlib.machinery
import importlib.util
import sys

__all__ = ["SLOW_OPTIONAL", "skip_slow_imports", "without_slow_imports", "defer_nbgrader_init",
           "skip_scipy_doc_notes", "one_blas_thread", "BLAS_THREAD_VARIABLES"]

#: Modules whose import costs more than the kit uses of them (a ``None`` entry in ``sys.modules``
#: makes ``import`` raise ImportError, which their importers handle).
SLOW_OPTIONAL = ("rfc3987_syntax",)

#: The scipy module whose ``FunctionDoc`` builds the array-API notes, and the decorator using it.
SCIPY_NOTES_MODULE = "scipy._lib._array_api"


def skip_slow_imports():
    """Keep the slow imports of this module's docstring out of the rest of this process.

    For processes that run no student code (the command line, nbgrader workers, test workers):
    marks the :data:`SLOW_OPTIONAL` modules absent, defers nbgrader's package ``__init__``
    (:func:`defer_nbgrader_init`) and skips scipy's docstring notes (:func:`skip_scipy_doc_notes`).
    What is already imported stays as it is.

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
    marked = _mark_absent()
    defer_nbgrader_init()
    skip_scipy_doc_notes()
    return marked


def _mark_absent(names=SLOW_OPTIONAL):
    marked = []
    for name in names:
        if name not in sys.modules:
            sys.modules[name] = None
            marked.append(name)
    return marked


@contextlib.contextmanager
def without_slow_imports(also=()):
    """While the block runs: the :data:`SLOW_OPTIONAL` modules absent and scipy's notes skipped.

    The sandbox's zygote imports the libraries inside this block: the libraries skip the slow
    module, and a student's own ``import rfc3987_syntax`` afterwards still works (scipy's
    docstrings stay as written, the only trace).

    Parameters
    ----------
    also : tuple of str
        More top-level modules kept absent in the block (not imported already): what imports
        them fails there, as if they were not installed, and works again afterwards.

    Examples
    --------
    >>> import sys
    >>> with without_slow_imports():
    ...     print(sys.modules["rfc3987_syntax"])
    None
    """
    marked = _mark_absent(SLOW_OPTIONAL + tuple(also))
    hook = skip_scipy_doc_notes()
    try:
        yield
    finally:
        for name in marked:
            if sys.modules.get(name, 0) is None:
                del sys.modules[name]
        if hook is not None:
            hook.undo()


# --------------------------------------------------------------------------------------------
# nbgrader: its submodules without the package's server-extension imports
# --------------------------------------------------------------------------------------------

def defer_nbgrader_init():
    """Register nbgrader's package so that ``import nbgrader.api`` does not run its ``__init__``.

    The package module is created from its spec but not executed; its ``__path__``, ``__file__``
    and ``__spec__`` are set, so every submodule imports as usual. The first attribute it lacks
    (``__version__``, ``_jupyter_server_extension_points``, ...) runs the real ``__init__`` in it.

    Returns
    -------
    bool
        True when the deferred package was registered (False: nbgrader is imported already, or
        not installed).

    Examples
    --------
    >>> import sys
    >>> defer_nbgrader_init() or "nbgrader" in sys.modules
    True
    """
    if "nbgrader" in sys.modules:
        return False
    spec = importlib.util.find_spec("nbgrader")
    if spec is None or not spec.submodule_search_locations or spec.loader is None:
        return False
    package = importlib.util.module_from_spec(spec)

    def __getattr__(name):
        # `from . import utils` asks for the attribute before importing the submodule: let it import
        if importlib.machinery.PathFinder.find_spec(f"nbgrader.{name}", package.__path__) is not None:
            raise AttributeError(f"module 'nbgrader' has no attribute {name!r} (a submodule not imported yet)")
        # a name only the package's __init__ defines: run it now, once, in this same module
        if package.__dict__.pop("__getattr__", None) is None:
            raise AttributeError(f"module 'nbgrader' has no attribute {name!r}")
        spec.loader.exec_module(package)
        return getattr(package, name)

    package.__getattr__ = __getattr__
    sys.modules["nbgrader"] = package
    return True


# --------------------------------------------------------------------------------------------
# scipy: the array-API notes appended to ~800 docstrings at import
# --------------------------------------------------------------------------------------------

class _DocAsWritten:
    """Stands in for numpydoc's ``FunctionDoc`` in scipy's ``xp_capabilities``: the docstring as written.

    The decorator does ``doc = FunctionDoc(f); doc["Notes"].append(note); str(doc).split("\\n", 1)[1]``
    (the first line of ``str`` is a signature); this gives back ``f.__doc__`` with the note dropped.
    """

    def __init__(self, func, *args, **kwargs):
        self._doc = getattr(func, "__doc__", None) or ""

    def __getitem__(self, section):
        return []

    def __str__(self):
        return "\n" + self._doc


class _AfterImport(importlib.abc.MetaPathFinder):
    """Finds one module through the other finders and patches it right after it executes."""

    def __init__(self, name, patch):
        self.name, self.patch, self.module, self.original = name, patch, None, None

    def find_spec(self, fullname, path, target=None):
        if fullname != self.name:
            return None
        self.remove()
        spec = importlib.util.find_spec(fullname)
        if spec is None or spec.loader is None or not hasattr(spec.loader, "exec_module"):
            return spec
        loader, hook = spec.loader, self

        class _Patching(importlib.abc.Loader):
            def create_module(self, spec):
                return loader.create_module(spec)

            def exec_module(self, module):
                loader.exec_module(module)
                hook.module, hook.original = module, hook.patch(module)

        spec.loader = _Patching()
        return spec

    def remove(self):
        with contextlib.suppress(ValueError):
            sys.meta_path.remove(self)

    def undo(self):
        """Stop waiting for the import; restore what the patch replaced if it ran."""
        self.remove()
        if self.module is not None and self.original is not None:
            self.module.FunctionDoc = self.original


def _drop_notes(module):
    original = getattr(module, "FunctionDoc", None)
    if original is None or not hasattr(module, "xp_capabilities"):
        return None  # another scipy: leave it alone
    module.FunctionDoc = _DocAsWritten
    return original


def skip_scipy_doc_notes():
    """Make scipy's ``xp_capabilities`` keep docstrings as written (no numpydoc parse per function).

    Takes effect if ``scipy._lib._array_api`` is not imported yet (a hook patches it as it loads);
    a scipy without that module or decorator is left alone.

    Returns
    -------
    object or None
        The hook (its ``undo()`` restores scipy's own ``FunctionDoc``), or ``None`` when scipy is
        imported already.

    Examples
    --------
    >>> hook = skip_scipy_doc_notes()
    >>> hook is None or hook.name == SCIPY_NOTES_MODULE
    True
    """
    if SCIPY_NOTES_MODULE in sys.modules:
        return None
    for finder in sys.meta_path:
        if isinstance(finder, _AfterImport) and finder.name == SCIPY_NOTES_MODULE:
            return finder
    hook = _AfterImport(SCIPY_NOTES_MODULE, _drop_notes)
    sys.meta_path.insert(0, hook)
    return hook


#: The variables the BLAS libraries numpy may load read for their thread count, at load time.
BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def one_blas_thread():
    """Ask numpy's BLAS for one thread in this process and its children, unless the user chose.

    Takes effect only before numpy is imported (the libraries read the variables when they load);
    a variable already set is left as it is.

    Returns
    -------
    bool
        True when numpy was not imported yet (the setting applies to this process too).

    Examples
    --------
    >>> import os
    >>> _ = one_blas_thread()
    >>> all(os.environ.get(name) for name in BLAS_THREAD_VARIABLES)
    True
    """
    import os

    for name in BLAS_THREAD_VARIABLES:
        os.environ.setdefault(name, "1")
    return "numpy" not in sys.modules
