"""Execute chapter notebooks once per change of their sources: the fingerprint cache.

The chapter test (``tests/test_chapters.py``) and ``course build`` share this cache, so a build after the
tests only renders. An executed notebook is stored as ``build/executed/<stem>.<fingerprint>.ipynb``.
"""
from __future__ import annotations

import fcntl
import hashlib
import os
from pathlib import Path

import nbformat

from course.layout import KIT_ROOT

__all__ = ["CACHE_DIR", "source_fingerprint", "execute_notebook"]

ROOT = KIT_ROOT
#: Executed chapters, keyed by the fingerprint of what they depend on.
CACHE_DIR = ROOT / "build" / "executed"
#: Code no notebook imports (the site's rendering, the command line): editing it must not invalidate
#: executed chapters. ``course/site/execute.py`` itself stays in: how a notebook is run shapes its outputs.
_NOT_IMPORTED_BY_NOTEBOOKS = ("course/site/__init__.py", "course/site/sources.py", "course/site/static.py",
                              "course/site/book.py", "course/site/serve.py", "course/site/conf.py",
                              "course/__main__.py")


def source_fingerprint(path):
    """Return a hash of a notebook and of everything its execution depends on in the kit.

    Two executions with the same fingerprint give the same outputs: the notebook's bytes, the
    library sources (``course/``, ``sim/``, ``autograder/``, less the site's rendering modules and the
    command line, which no notebook imports) and the pinned environment are hashed.

    Parameters
    ----------
    path : path-like
        A notebook.

    Returns
    -------
    str
        Hex digest.

    Examples
    --------
    >>> p = ROOT / "chapters" / "01-closed-loop.ipynb"
    >>> source_fingerprint(p) == source_fingerprint(p)
    True
    """
    digest = hashlib.sha256(Path(path).read_bytes())
    for pkg in ("course", "sim", "autograder"):
        for src in sorted((ROOT / pkg).rglob("*.py")):
            rel = src.relative_to(ROOT).as_posix()
            if rel.startswith(_NOT_IMPORTED_BY_NOTEBOOKS):
                continue
            digest.update(rel.encode())
            digest.update(src.read_bytes())
    lock = ROOT / "requirements.lock"
    if lock.exists():
        digest.update(lock.read_bytes())
    # Chapters shorten their long sweeps under COURSE_FAST=1, so it changes the outputs.
    digest.update(f"COURSE_FAST={os.environ.get('COURSE_FAST', '')}".encode())
    return digest.hexdigest()


def _cache_path(path, cache_dir):
    return Path(cache_dir) / f"{Path(path).stem}.{source_fingerprint(path)[:20]}.ipynb"


def execute_notebook(path, timeout=300, cache_dir=None, refresh=False):
    """Execute a notebook in its own folder with a fresh kernel and return it with outputs.

    Parameters
    ----------
    path : path-like
        The notebook to run.
    timeout : float
        Seconds allowed per cell.
    cache_dir : path-like, optional
        Where executed notebooks are kept, keyed by :func:`source_fingerprint`. A notebook whose
        fingerprint is already there is not run again (the test of the chapters fills this cache,
        so ``course build`` after ``make test`` only renders).
    refresh : bool
        Execute even when the cache has the notebook (the result still replaces the cache entry).
        Two processes executing the same notebook with the same fingerprint take turns (a lock file
        beside the entry); the second reuses the first one's result unless ``refresh`` is set.

    Returns
    -------
    nbformat.NotebookNode
        The executed notebook (or the cached copy); an execution without errors is stored in
        ``cache_dir`` when one is given.

    Examples
    --------
    A notebook whose fingerprint is in the cache is read from there, without starting a kernel:

    >>> import tempfile
    >>> tmp = Path(tempfile.mkdtemp())
    >>> nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("1 + 1")])
    >>> nbformat.write(nb, tmp / "demo.ipynb")
    >>> nb.cells[0].outputs = [nbformat.v4.new_output("execute_result", data={"text/plain": "2"})]
    >>> nbformat.write(nb, tmp / f"demo.{source_fingerprint(tmp / 'demo.ipynb')[:20]}.ipynb")
    >>> execute_notebook(tmp / "demo.ipynb", cache_dir=tmp).cells[0].outputs[0].data["text/plain"]
    '2'
    """
    path = Path(path)
    cached = _cache_path(path, cache_dir) if cache_dir else None
    if cached is None:
        return _execute(path, timeout)
    if cached.exists() and not refresh:
        return nbformat.read(cached, as_version=4)
    cached.parent.mkdir(parents=True, exist_ok=True)
    with open(cached.with_suffix(".lock"), "a+") as lock:
        # another build (a test, the demo) executing the same chapter: wait for it and reuse its result
        fcntl.flock(lock, fcntl.LOCK_EX)
        if cached.exists() and not refresh:
            return nbformat.read(cached, as_version=4)
        nb = _execute(path, timeout)
        if not _has_error(nb):
            tmp = cached.with_suffix(f".{os.getpid()}.tmp")
            nbformat.write(nb, tmp)
            os.replace(tmp, cached)  # atomic: a half-written cache entry is never read
    return nb


def _execute(path, timeout):
    from nbclient import NotebookClient

    nb = nbformat.read(path, as_version=4)
    # The kernel inherits this; the inline backend turns figures into the image outputs the page shows.
    os.environ["MPLBACKEND"] = "module://matplotlib_inline.backend_inline"
    # The kernel's start-up warnings (e.g. about its loopback transport) would drown the progress bar.
    NotebookClient(nb, timeout=timeout, kernel_name="python3", extra_arguments=["--IPKernelApp.log_level=ERROR"],
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    return nb


def _has_error(nb):
    return any(o.get("output_type") == "error" for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []))
