"""Render the chapter notebooks, executed, into a static site that opens offline.

Math is converted to MathML at build time (browsers render it natively), figures are embedded
as data URIs, and no page loads anything from the network.
"""
from __future__ import annotations

import concurrent.futures
import hashlib
import html
import os
import re
from pathlib import Path

import nbformat

from course.layout import KIT_ROOT

__all__ = ["CACHE_DIR", "chapter_paths", "chapter_title", "source_fingerprint", "execute_notebook", "render_chapter",
           "build_site"]

ROOT = KIT_ROOT
#: Executed chapters, keyed by the fingerprint of what they depend on.
CACHE_DIR = ROOT / "build" / "executed"
_WIDGET_MIME = "application/vnd.jupyter.widget-view+json"
_DISPLAY_MATH = re.compile(r"\$\$(.+?)\$\$", re.S)
_INLINE_MATH = re.compile(r"(?<![\\$])\$(?!\$)([^$\n]+?)(?<!\\)\$")
_CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",sans-serif;max-width:56rem;margin:0 auto;padding:1rem 1.5rem;line-height:1.5;color:#1d2329}
nav.kit{display:flex;gap:1.5rem;border-bottom:1px solid #d5dbe0;padding:.5rem 0 .75rem;margin-bottom:1rem}
nav.kit a{color:#1f5fa8;text-decoration:none} nav.kit a:hover{text-decoration:underline}
ol.toc li{margin:.35rem 0} .note{color:#5b6670;font-size:.9rem}
"""


def chapter_paths(chapters_dir=None):
    """Return the chapter notebooks in reading order.

    Parameters
    ----------
    chapters_dir : path-like, optional
        Folder of ``NN-topic.ipynb`` files; the kit's ``chapters/`` by default.

    Returns
    -------
    list of pathlib.Path

    Examples
    --------
    >>> all(p.suffix == ".ipynb" for p in chapter_paths())
    True
    """
    folder = Path(chapters_dir) if chapters_dir else ROOT / "chapters"
    return sorted(p for p in folder.glob("*.ipynb") if not p.name.startswith("."))


def chapter_title(nb, fallback="Untitled chapter"):
    """Return the text of the first level-1 heading of a notebook.

    Parameters
    ----------
    nb : nbformat.NotebookNode
    fallback : str

    Returns
    -------
    str

    Examples
    --------
    >>> nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# Closed loops\\ntext")])
    >>> chapter_title(nb)
    'Closed loops'
    """
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("# "):
                    return line[2:].strip()
    return fallback


def source_fingerprint(path):
    """Return a hash of a notebook and of everything its execution depends on in the kit.

    Two executions with the same fingerprint give the same outputs: the notebook's bytes, the
    library sources (``course/``, ``sim/``, ``autograder/``) and the pinned environment are hashed.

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
    >>> p = chapter_paths()[0]
    >>> source_fingerprint(p) == source_fingerprint(p)
    True
    """
    digest = hashlib.sha256(Path(path).read_bytes())
    for pkg in ("course", "sim", "autograder"):
        for src in sorted((ROOT / pkg).rglob("*.py")):
            digest.update(str(src.relative_to(ROOT)).encode())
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
    from nbclient import NotebookClient

    path = Path(path)
    cached = _cache_path(path, cache_dir) if cache_dir else None
    if cached is not None and cached.exists() and not refresh:
        return nbformat.read(cached, as_version=4)
    nb = nbformat.read(path, as_version=4)
    # The kernel inherits this; the inline backend turns figures into the image outputs the page shows.
    os.environ["MPLBACKEND"] = "module://matplotlib_inline.backend_inline"
    # The kernel's start-up warnings (e.g. about its loopback transport) would drown the progress bar.
    NotebookClient(nb, timeout=timeout, kernel_name="python3", extra_arguments=["--IPKernelApp.log_level=ERROR"],
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    if cached is not None and not _has_error(nb):
        cached.parent.mkdir(parents=True, exist_ok=True)
        tmp = cached.with_suffix(".tmp")
        nbformat.write(nb, tmp)
        os.replace(tmp, cached)  # atomic: a half-written cache entry is never read
    return nb


def _has_error(nb):
    return any(o.get("output_type") == "error" for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []))


def _latex_to_mathml(latex, display):
    import latex2mathml.converter

    try:
        return latex2mathml.converter.convert(latex.strip(), display="block" if display else "inline")
    except Exception:  # an unsupported macro should not break the page: show the source instead
        return f"<code>{html.escape(latex)}</code>"


def _math_to_mathml(markdown_text):
    text = _DISPLAY_MATH.sub(lambda m: "\n\n" + _latex_to_mathml(m.group(1), True) + "\n\n", markdown_text)
    return _INLINE_MATH.sub(lambda m: _latex_to_mathml(m.group(1), False), text)


def _prepare_for_static(nb):
    nb = nbformat.from_dict(nb)  # a copy: the caller's notebook is left as it was
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            cell.source = _math_to_mathml(cell.source)
        elif cell.cell_type == "code":
            kept = []
            for out in cell.get("outputs", []):
                if _WIDGET_MIME in out.get("data", {}):
                    kept.append(nbformat.v4.new_output(
                        "display_data", data={"text/html": '<p class="note">(interactive widget: open this '
                                                           "chapter in JupyterLab to use it)</p>"}))
                else:
                    kept.append(out)
            cell.outputs = kept
    nb.metadata.pop("widgets", None)
    return nb


def render_chapter(nb, nav_html=""):
    """Return a self-contained HTML page for an executed notebook.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        Notebook with outputs.
    nav_html : str
        Navigation links placed at the top of the page.

    Returns
    -------
    str
        The page: math converted to MathML, widget outputs replaced by a note, and the
        scripts nbconvert would fetch from a CDN removed.

    Examples
    --------
    >>> nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# Loops\\nThe gain is $K$.")])
    >>> page = render_chapter(nb, "<nav>top</nav>")
    >>> "<math" in page, "<nav>top</nav>" in page, "MathJax.js" in page
    (True, True, False)
    """
    from nbconvert import HTMLExporter

    exporter = HTMLExporter(template_name="lab")
    exporter.mathjax_url = ""  # math is already MathML; nothing is fetched
    body, _ = exporter.from_notebook_node(_prepare_for_static(nb),
                                          resources={"metadata": {"name": chapter_title(nb)}})
    # nbconvert pulls require.js and MathJax from a CDN; offline they are dead weight.
    body = re.sub(r"<script\b[^>]*>(?:(?!</script>).)*?(?:https?://|MathJax)(?:(?!</script>).)*?</script>", "",
                  body, flags=re.S)
    body = re.sub(r'<script[^>]*\bsrc="(?:https?://[^"]*)?"[^>]*>\s*</script>', "", body)
    body = re.sub(r"<!--\s*(?:Load mathjax|MathJax configuration|End of mathjax configuration)\s*-->", "", body)
    header = f"<style>{_CSS}</style>{nav_html}"
    if re.search(r"<body[^>]*>", body):
        return re.sub(r"(<body[^>]*>)", lambda m: m.group(1) + header, body, count=1)
    return header + body


def _execute_and_render(path, index_name, prev_page, next_page, out_dir, execute, cache_dir):
    nb = execute_notebook(path, cache_dir=cache_dir) if execute else nbformat.read(path, as_version=4)
    links = [f'<a href="{index_name}">Contents</a>']
    if prev_page:
        links.append(f'<a href="{prev_page}">&larr; Previous</a>')
    if next_page:
        links.append(f'<a href="{next_page}">Next &rarr;</a>')
    page = Path(out_dir) / (path.stem + ".html")
    page.write_text(render_chapter(nb, f'<nav class="kit">{"".join(links)}</nav>'), encoding="utf-8")
    return path.stem, chapter_title(nb, path.stem), page


def build_site(out_dir=None, chapters_dir=None, execute=True, jobs=2, progress=None, cache_dir=CACHE_DIR):
    """Execute every chapter and write ``index.html`` plus one page per chapter.

    Parameters
    ----------
    out_dir : path-like, optional
        Destination; ``build/site`` by default.
    chapters_dir : path-like, optional
        Where the chapter notebooks are.
    execute : bool
        Run the notebooks first (figures are produced by execution; stored notebooks have no outputs).
    jobs : int
        Chapters executed at once (each in its own kernel process).
    progress : callable, optional
        Called with the chapter name after each page is written.
    cache_dir : path-like or None
        Reuse executed notebooks whose sources have not changed (see :func:`execute_notebook`).

    Returns
    -------
    pathlib.Path
        The index page.

    Examples
    --------
    Rendering a one-chapter folder without executing it:

    >>> import tempfile
    >>> tmp = Path(tempfile.mkdtemp()); (tmp / "chapters").mkdir()
    >>> nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# Loops")])
    >>> nbformat.write(nb, tmp / "chapters" / "01-loops.ipynb")
    >>> index = build_site(tmp / "site", tmp / "chapters", execute=False, jobs=1)
    >>> sorted(p.name for p in index.parent.iterdir()), "Loops" in index.read_text()
    (['01-loops.html', 'index.html'], True)
    """
    out = Path(out_dir) if out_dir else ROOT / "build" / "site"
    out.mkdir(parents=True, exist_ok=True)
    paths = chapter_paths(chapters_dir)
    pages = [p.stem + ".html" for p in paths]
    entries = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = {
            pool.submit(_execute_and_render, p, "index.html", pages[i - 1] if i else None,
                        pages[i + 1] if i + 1 < len(pages) else None, out, execute, cache_dir): p
            for i, p in enumerate(paths)
        }
        for fut in concurrent.futures.as_completed(futures):
            stem, title, _ = fut.result()
            entries[stem] = title
            if progress:
                progress(stem)
    items = "\n".join(f'<li><a href="{html.escape(s)}.html">{html.escape(entries[s])}</a></li>'
                      for s in sorted(entries))
    index = out / "index.html"
    index.write_text(
        "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">"
        "<title>Feedback control and robotics: chapters</title>"
        f"<style>{_CSS}</style></head><body>"
        "<h1>Feedback control and robotics</h1>"
        "<p>The chapters of the course kit, executed when this site was built. Each page is self-contained "
        "and opens without a network connection; the interactive widgets work when the notebook is opened "
        "in JupyterLab.</p>"
        f"<ol class=\"toc\">{items}</ol></body></html>",
        encoding="utf-8")
    return index
