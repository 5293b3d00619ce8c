"""Turn an executed chapter into what a static page can show.

* The first heading becomes the chapter's title in the site's one pattern (:func:`course.site.chapter_title`).
* A markdown cell tagged ``exercise`` becomes an ``{exercise}`` block (sphinx-exercise); the cells right after
  it tagged ``worked-answer`` (markdown, and code that computes a numeric answer) become its solution,
  collapsed until the reader opens it. A ``worked-answer`` cell that follows no exercise is an error.
* An ipywidgets output cannot run on a static page: it is replaced by what the widget showed when the chapter
  was executed, i.e. the figure at the sliders' default values, and a note naming those values and saying
  that the sliders work in JupyterLab.

The notebook in ``chapters/`` is never changed; :func:`static_notebook` returns a copy.
"""
from __future__ import annotations

import html
import re

import nbformat

from course.site.sources import chapter_title

__all__ = ["WIDGET_VIEW", "SiteSourceError", "static_notebook", "widget_snapshot"]

#: MIME type of an ipywidgets view in a cell's outputs.
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
_WIDGET_STATE = "application/vnd.jupyter.widget-state+json"
_CONTROL_MODELS = re.compile(r"(Slider|Text|Dropdown|Checkbox|ToggleButtons|RadioButtons|Select|IntText)")
_HEADING = re.compile(r"^(#{1,6})\s+(.*)$")
_FENCE = "::::::"  # longer than any colon fence a chapter writes inside an exercise


class SiteSourceError(ValueError):
    """A chapter cannot be turned into a page as it stands (e.g. a worked answer with no exercise).

    Examples
    --------
    >>> issubclass(SiteSourceError, ValueError)
    True
    """


def _widget_state(nb):
    return nb.metadata.get("widgets", {}).get(_WIDGET_STATE, {}).get("state", {})


def _model_ids(value):
    """Model ids referenced by a widget state value (``IPY_MODEL_<id>`` strings, possibly in lists)."""
    if isinstance(value, str) and value.startswith("IPY_MODEL_"):
        return [value[len("IPY_MODEL_"):]]
    if isinstance(value, (list, tuple)):
        return [i for v in value for i in _model_ids(v)]
    return []


def widget_snapshot(model_id, state):
    """Return what a widget showed when the notebook ran: its outputs and its controls' values.

    Parameters
    ----------
    model_id : str
        The widget view's model id.
    state : dict
        The notebook's widget state (``metadata.widgets[...]["state"]``), as nbclient stores it.

    Returns
    -------
    outputs : list of dict
        The outputs captured by the ``Output`` widgets inside it (e.g. the figure of an ``interact``).
    controls : list of (str, object)
        ``(description, value)`` of each slider or other control, in display order.

    Examples
    --------
    >>> state = {"box": {"model_name": "VBoxModel", "state": {"children": ["IPY_MODEL_k", "IPY_MODEL_out"]}},
    ...          "k": {"model_name": "FloatSliderModel", "state": {"description": "K", "value": 2.0}},
    ...          "out": {"model_name": "OutputModel", "state": {"outputs": [{"output_type": "stream",
    ...                  "name": "stdout", "text": "hi"}]}}}
    >>> outputs, controls = widget_snapshot("box", state)
    >>> [o["text"] for o in outputs], controls
    (['hi'], [('K', 2.0)])
    """
    outputs, controls, seen = [], [], set()

    def walk(mid):
        if mid in seen or mid not in state:
            return
        seen.add(mid)
        model = state[mid]
        name, st = model.get("model_name", ""), model.get("state", {})
        if name == "OutputModel":
            outputs.extend(st.get("outputs", []))
        elif _CONTROL_MODELS.search(name) and "value" in st:
            controls.append((st.get("description") or "value", st["value"]))
        for child in _model_ids(st.get("children", [])):
            walk(child)

    walk(model_id)
    return outputs, controls


def _format_value(value):
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def _static_outputs(outputs, state):
    """Outputs with every widget view replaced by its snapshot and a note (recursively)."""
    kept = []
    for out in outputs:
        view = out.get("data", {}).get(WIDGET_VIEW)
        if not view:
            kept.append(out)
            continue
        captured, controls = widget_snapshot(view.get("model_id", ""), state)
        kept.extend(_static_outputs([nbformat.from_dict(o) for o in captured], state))
        if controls:
            values = ", ".join(f"{html.escape(str(d))} = {html.escape(_format_value(v))}" for d, v in controls)
            what = ("the figure above is drawn at the default values" if captured
                    else "an interactive widget, shown here at its default values")
            works = "The slider works" if len(controls) == 1 else "The sliders work"
            note = (f"<p class=\"static-widget-note\"><strong>Static page:</strong> {what} ({values}). "
                    f"{works} when you open this chapter in JupyterLab.</p>")
        else:
            note = ("<p class=\"static-widget-note\"><strong>Static page:</strong> an interactive widget; "
                    "it works when you open this chapter in JupyterLab.</p>")
        kept.append(nbformat.v4.new_output("display_data", data={"text/html": note}))
    return kept


def _tags(cell):
    return set(cell.get("metadata", {}).get("tags", []))


def _exercise_source(source, label):
    lines = source.strip("\n").splitlines()
    title = ""
    if lines and _HEADING.match(lines[0]):  # a heading cannot sit inside a block: it becomes the title
        title = _HEADING.match(lines[0]).group(2).strip()
        title = re.sub(r"^(Exercise|Problem)\b[\s\d.]*[—–:.\-]*\s*", "", title, flags=re.I)
        lines = lines[1:]
    body = "\n".join(lines).strip("\n")
    return f"{_FENCE}{{exercise}} {title}".rstrip() + f"\n:label: {label}\n\n{body}\n{_FENCE}"


def _mark(text, cell_id):
    # A fixed id: the prepared chapter is byte-identical from one build to the next, so Sphinx skips it.
    return nbformat.v4.new_markdown_cell(text, id=cell_id)


def static_notebook(nb, name, number=None):
    """Return a copy of an executed chapter ready for the book: title, exercises, static widgets.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        The executed chapter.
    name : str
        The chapter's file stem (labels of its exercises are ``ex-<name>-<n>``).
    number : int, optional
        The chapter's number, for a first heading that does not carry one.

    Returns
    -------
    nbformat.NotebookNode

    Raises
    ------
    SiteSourceError
        A cell tagged ``worked-answer`` does not follow an exercise (or another worked answer of one).

    Examples
    --------
    >>> md, code = nbformat.v4.new_markdown_cell, nbformat.v4.new_code_cell
    >>> ex = md("Compute $2 + 2$."); ex.metadata.tags = ["exercise"]
    >>> ans = code("2 + 2"); ans.metadata.tags = ["worked-answer"]
    >>> nb = static_notebook(nbformat.v4.new_notebook(cells=[md("# Chapter 1: Sums"), ex, ans]), "01-sums")
    >>> [c.source.splitlines()[0] for c in nb.cells]
    ['# Chapter 1 — Sums', '::::::{exercise}', '```{solution-start} ex-01-sums-1', '2 + 2', '```{solution-end}']
    """
    src = nbformat.from_dict(nb)  # a copy: the caller's notebook is left as it was
    state = _widget_state(src)
    title = chapter_title(src, fallback=name, number=number)
    cells, exercise, in_answer, count = [], None, False, 0
    titled = False
    for index, cell in enumerate(src.cells):
        tags = _tags(cell)
        if cell.cell_type == "markdown" and not titled:
            lines = cell.source.splitlines()
            for i, line in enumerate(lines):
                if line.startswith("# "):
                    lines[i] = f"# {title}"
                    cell.source = "\n".join(lines)
                    titled = True
                    break
        if cell.cell_type == "code":
            cell.outputs = _static_outputs(cell.get("outputs", []), state)
        if "worked-answer" in tags:
            if exercise is None:
                raise SiteSourceError(f"{name}: cell {index} is tagged 'worked-answer' but follows no cell tagged "
                                      "'exercise' (a worked answer comes right after its exercise)")
            if not in_answer:
                cells.append(_mark(f"```{{solution-start}} {exercise}\n:class: dropdown\n```", f"{exercise}-start"))
                in_answer = True
            cells.append(cell)
            continue
        if in_answer:
            cells.append(_mark("```{solution-end}\n```", f"{exercise}-end"))
            in_answer = False
        exercise = None
        if "exercise" in tags:
            if cell.cell_type != "markdown":
                raise SiteSourceError(f"{name}: cell {index} is tagged 'exercise' but is a {cell.cell_type} cell "
                                      "(an exercise is a markdown cell)")
            count += 1
            exercise = f"ex-{name}-{count}"
            cell.source = _exercise_source(cell.source, exercise)
        cells.append(cell)
    if in_answer:
        cells.append(_mark("```{solution-end}\n```", f"{exercise}-end"))
    src.cells = cells
    src.metadata.pop("widgets", None)  # nothing on the page runs widgets; their state would only weigh
    return src
