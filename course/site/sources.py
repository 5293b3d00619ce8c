"""What the site is made of: the chapter notebooks, their titles, and the released labs.

Titles follow one pattern, taken from each notebook's first level-1 heading: ``Chapter N — Title`` and
``Lab N — Title`` (a heading written ``Chapter 4: Title`` or ``Lab 6 - Title`` is read the same way), and
``Appendix — Title`` for an appendix. Labs are listed from the folders of ``labs/`` in natural order
(``lab10`` after ``lab9``), so a new lab appears without editing any list.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import nbformat

from course.layout import KIT_ROOT, natural_key

__all__ = ["chapter_paths", "first_heading", "chapter_title", "natural_key", "Lab", "released_labs"]

ROOT = KIT_ROOT
_NUMBERED = re.compile(r"^(?P<kind>Chapter|Lab)\s+(?P<num>\d+)\s*(?:[—–:.\-]+\s*)?(?P<rest>.*)$", re.I)
_APPENDIX = re.compile(r"^Appendix\b\s*(?:[—–:.\-]+\s*)?(?P<rest>.*)$", re.I)
_LEADING_NUMBER = re.compile(r"^(\d+)")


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
    return sorted((p for p in folder.glob("*.ipynb") if not p.name.startswith(".")),
                  key=lambda p: natural_key(p.name))



def first_heading(nb):
    """Return the text of the first level-1 heading of a notebook, or ``None``.

    Parameters
    ----------
    nb : nbformat.NotebookNode

    Returns
    -------
    str or None

    Examples
    --------
    >>> nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("Intro\\n# Closed loops\\ntext")])
    >>> first_heading(nb)
    'Closed loops'
    """
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("# "):
                    return line[2:].strip()
    return None


def chapter_title(nb, fallback="Untitled chapter", number=None):
    """Return a notebook's title in the site's one pattern, from its first level-1 heading.

    ``Chapter 4: Latency`` and ``Chapter 4 - Latency`` both become ``Chapter 4 — Latency``; ``Lab N``
    headings likewise; ``Appendix: Errata`` becomes ``Appendix — Errata``. A heading without a number
    takes ``number`` (the file's) when one is given.

    Parameters
    ----------
    nb : nbformat.NotebookNode
    fallback : str
        Used when the notebook has no level-1 heading.
    number : int, optional
        Chapter number for a heading that does not carry one.

    Returns
    -------
    str

    Examples
    --------
    >>> md = nbformat.v4.new_markdown_cell
    >>> chapter_title(nbformat.v4.new_notebook(cells=[md("# Chapter 4: Digital control")]))
    'Chapter 4 — Digital control'
    >>> chapter_title(nbformat.v4.new_notebook(cells=[md("# Lab 6 - Flexible joint")]))
    'Lab 6 — Flexible joint'
    >>> chapter_title(nbformat.v4.new_notebook(cells=[md("# Actuators")]), number=6)
    'Chapter 6 — Actuators'
    """
    heading = first_heading(nb)
    if heading is None:
        return fallback
    match = _NUMBERED.match(heading)
    if match:
        kind = match["kind"].capitalize()
        return f"{kind} {int(match['num'])} — {match['rest']}" if match["rest"] else f"{kind} {int(match['num'])}"
    match = _APPENDIX.match(heading)
    if match:
        return f"Appendix — {match['rest']}" if match["rest"] else "Appendix"
    return f"Chapter {number} — {heading}" if number is not None else heading


def file_number(path):
    """Return the leading number of a file name (``06-actuators.ipynb`` -> 6), or ``None``."""
    match = _LEADING_NUMBER.match(Path(path).name)
    return int(match.group(1)) if match else None


@dataclass(frozen=True)
class Lab:
    """A released lab as the site lists it.

    Parameters
    ----------
    name : str
        Folder name, e.g. ``lab3``.
    notebook : pathlib.Path
        The released notebook ``labs/<name>/<name>.ipynb``.
    title : str
        ``Lab N — Title``, from the notebook's first heading.
    covers : str
        Markdown: what the lab asks for, from its first cell (the introduction up to the end of its first
        list of parts).

    Examples
    --------
    >>> labs = released_labs()
    >>> all(lab.notebook.name == lab.name + ".ipynb" for lab in labs)
    True
    """

    name: str
    notebook: Path
    title: str
    covers: str


def _covers(nb):
    """The introduction of a lab: its first cell up to its first list, and that list if it lists the parts.

    A list whose items open with a bold label (``* **A.** ...``) is the list of parts; any other list
    (conventions, instructions) is left to the notebook, with the sentence that announces it.
    """
    first = next((c for c in nb.cells if c.cell_type == "markdown"), None)
    if first is None:
        return ""
    body = "\n".join(line for line in first.source.splitlines() if not line.startswith("# "))
    blocks = [b.strip("\n") for b in re.split(r"\n\s*\n", body) if b.strip()]
    kept = []
    for block in blocks:
        if re.match(r"^\s*[*\-+]\s", block):  # the first list ends the introduction
            if re.match(r"^\s*[*\-+]\s+\*\*", block):
                kept.append(block)
            elif kept and kept[-1].rstrip().endswith(":"):
                kept.pop()  # the sentence that announced the list we leave out
            break
        kept.append(block)
    return "\n\n".join(kept)


def released_labs(labs_dir=None):
    """Return the released labs, in natural order, with their titles and what they cover.

    Parameters
    ----------
    labs_dir : path-like, optional
        Folder holding ``<lab>/<lab>.ipynb``; the kit's ``labs/`` by default (written by
        ``course release``).

    Returns
    -------
    list of Lab

    Examples
    --------
    >>> names = [lab.name for lab in released_labs()]
    >>> names == sorted(names, key=natural_key)
    True
    """
    folder = Path(labs_dir) if labs_dir else ROOT / "labs"
    if not folder.is_dir():
        return []
    labs = []
    for sub in sorted((p for p in folder.iterdir() if p.is_dir()), key=lambda p: natural_key(p.name)):
        notebook = sub / f"{sub.name}.ipynb"
        if not notebook.exists():
            continue
        nb = nbformat.read(notebook, as_version=4)
        labs.append(Lab(sub.name, notebook, chapter_title(nb, fallback=sub.name), _covers(nb)))
    return labs
