"""What ``course grade`` writes in nbgrader's course layout: autograded notebooks and feedback pages.

``autograded/<student>/<lab>/<lab>.ipynb`` is the submitted notebook with the lab's test cells
restored from the released notebook (a student cannot edit them away) and each test cell's
output set to the messages of the checks it stands for, so formgrader shows a submission the
way it shows one that ``nbgrader autograde`` wrote, and ``nbgrader generate_feedback`` works on
it (its pages show the student's code with each test cell's checks under it). The autograded folder
gets the submission's ``timestamp.txt`` and ``submission_secret.txt``, which nbgrader's exchange
needs. :func:`render_feedback` is the kit's own one-page summary (``DIR/feedback/<id>.html``).

Hidden checks never show their inputs or expected values: their messages are replaced by a
statement of what kind of failure it was.
"""
from __future__ import annotations

import html
import json
import re
from pathlib import Path

from course import nbcells

__all__ = ["check_title", "public_message", "autograded_notebook", "written_answers", "render_feedback",
           "COPIED_FILES"]

#: Files of a submission folder that nbgrader's exchange needs beside the notebook.
COPIED_FILES = ("timestamp.txt", "submission_secret.txt")

_HIDDEN_TEXT = {
    "failed": "wrong result on inputs you do not see",
    "missing": "the function was not found",
    "not yet done": "not yet done",
    "timeout": "did not return in time on inputs you do not see",
    "exception": "raised an error on inputs you do not see",
    "wrong type": "returned a value of the wrong kind",
    "check error": "the check itself failed; tell the instructor",
    "not run": "not run",
}


def check_title(check):
    """A title a student understands: the function, the kind of inputs and what the check is about.

    Parameters
    ----------
    check : dict
        A check record (``name``, ``functions``, ``hidden``).

    Returns
    -------
    str

    Examples
    --------
    >>> check_title({"name": "test_closed_loop_tf_public", "functions": ["closed_loop_tf"], "hidden": False})
    'closed_loop_tf(): your inputs'
    >>> check_title({"name": "test_poles_third_order", "functions": ["poles"], "hidden": True})
    'poles(): hidden inputs (third order)'
    """
    functions = list(check.get("functions") or [])
    rest = str(check.get("name", ""))
    rest = rest[5:] if rest.startswith("test_") else rest
    for fn in functions:
        rest = rest.replace(fn, "")
    rest = re.sub(r"(^|_)(public|hidden)(_|$)", "_", rest).strip("_").replace("_", " ")
    kind = "hidden inputs" if check.get("hidden") else "your inputs"
    head = ", ".join(f"{fn}()" for fn in functions) or str(check.get("name"))
    return f"{head}: {kind}" + (f" ({rest})" if rest else "")


def public_message(check):
    """The message a student may see: a hidden check's message never shows its inputs or expected values.

    Parameters
    ----------
    check : dict

    Returns
    -------
    str

    Examples
    --------
    >>> public_message({"hidden": True, "passed": False, "status": "failed", "message": "f(3.7) gave 2, want 5"})
    'wrong result on inputs you do not see'
    """
    if check.get("passed"):
        return ""
    if check.get("hidden"):
        status = str(check.get("status", "failed"))
        return _HIDDEN_TEXT.get(status, status)
    return str(check.get("message", ""))


def _lines(checks):
    out = []
    for c in checks:
        mark = "passed" if c.get("passed") else "FAILED"
        line = f"[{mark}] {check_title(c)}: {format(c.get('points', 0), 'g')}/{format(c.get('max_points', 0), 'g')}"
        msg = public_message(c)
        out.append(line + (f"\n    {msg}" if msg else ""))
    return "\n".join(out)


def written_answers(nb):
    """``{grade_id: text}`` of a notebook's manually graded cells (``grade`` and ``solution``).

    Parameters
    ----------
    nb : dict
        A notebook (from :func:`autograder.runner.read_notebook`).

    Returns
    -------
    dict
    """
    out = {}
    for cell in nb.get("cells", []):
        if nbcells.is_grade(cell) and nbcells.is_solution(cell) and nbcells.grade_id(cell):
            src = cell.get("source", "")
            out[str(nbcells.grade_id(cell))] = "".join(src) if isinstance(src, list) else str(src)
    return out


def autograded_notebook(submitted, released, result, cells):
    """The autograded notebook: the submission, its test cells restored and their outputs the checks' messages.

    Parameters
    ----------
    submitted : dict
        The submitted notebook (from :func:`autograder.runner.read_notebook`).
    released : dict
        The released notebook (its test cells are the reference).
    result : dict
        The result record.
    cells : list
        ``[(grade_id, points, [function names])]`` of the autograded cells.

    Returns
    -------
    str
        nbformat 4 JSON.
    """
    import nbformat

    by_id = {}
    for cell in released.get("cells", []):
        gid = nbcells.grade_id(cell)
        if gid:
            by_id[str(gid)] = cell
    spec = {gid: names for gid, _points, names in cells}
    points = {gid: p for gid, p, _names in cells}
    checks = result.get("checks", [])
    errors = {e.get("cell"): e.get("error") for e in result.get("cell_errors", []) if e.get("cell") is not None}
    out_cells, seen, count = [], set(), 0
    for index, cell in enumerate(submitted.get("cells", [])):
        gid = str(nbcells.grade_id(cell)) if nbcells.grade_id(cell) is not None else None
        if gid in seen:
            continue  # a duplicated grade cell: nbgrader refuses duplicates, the first one counts
        if gid in by_id and (nbcells.is_test(cell) or nbcells.is_test(by_id[gid])):
            cell = dict(by_id[gid])  # a test cell: the released version, whatever the student did to it
        if gid:
            seen.add(gid)
        new = _copy_cell(cell)
        if new["cell_type"] == "code":
            count += 1
            new["execution_count"] = count
            new["outputs"] = []
            if gid in spec:
                mine = [c for c in checks if set(c.get("functions", [])) & set(spec[gid])]
                score = sum(c.get("points", 0) for c in mine)
                new["outputs"] = [{"output_type": "stream", "name": "stdout", "text": _lines(mine) + "\n"},
                                  {"output_type": "execute_result", "execution_count": count, "metadata": {},
                                   "data": {"text/plain": format(float(min(score, points[gid])), "g")}}]
            elif index in errors:
                new["outputs"] = [{"output_type": "stream", "name": "stdout", "text": f"{errors[index]}\n"}]
        out_cells.append(new)
    for gid, cell in by_id.items():  # a test cell the student deleted comes back at the end (as nbgrader does)
        if gid not in seen and gid in spec:
            new = _copy_cell(cell)
            mine = [c for c in checks if set(c.get("functions", [])) & set(spec[gid])]
            count += 1
            new["execution_count"] = count
            new["outputs"] = [{"output_type": "stream", "name": "stdout", "text": _lines(mine) + "\n"}]
            out_cells.append(new)
    ids = set()
    for i, cell in enumerate(out_cells):  # nbformat 4.5 wants unique cell ids
        if not cell.get("id") or cell["id"] in ids or not re.fullmatch(r"[A-Za-z0-9_-]{1,64}", str(cell["id"])):
            cell["id"] = f"autograded-{i}"
        ids.add(cell["id"])
    nb = {"cells": out_cells, "metadata": dict(released.get("metadata") or {}), "nbformat": 4, "nbformat_minor": 5}
    node = nbformat.from_dict(json.loads(json.dumps(nb)))
    return nbformat.writes(node) + "\n"


def _copy_cell(cell):
    src = cell.get("source", "")
    new = {"cell_type": cell.get("cell_type", "code"), "metadata": json.loads(json.dumps(cell.get("metadata") or {})),
           "source": "".join(src) if isinstance(src, list) else str(src)}
    if cell.get("id"):
        new["id"] = str(cell["id"])
    if new["cell_type"] not in ("code", "markdown", "raw"):
        new["cell_type"] = "raw"
    if new["cell_type"] == "code":
        new["outputs"], new["execution_count"] = [], None
    return new


def _code_cell_numbers(nb):
    """``{notebook cell index: code cell number as Jupyter counts it}`` (1-based)."""
    out, count = {}, 0
    for i, cell in enumerate((nb or {}).get("cells", [])):
        if cell.get("cell_type") == "code":
            count += 1
            out[i] = count
    return out


def _function_sources(nb):
    """``{function name: (code cell number as Jupyter counts it, source)}`` of the student's definitions."""
    found, count = {}, 0
    for cell in (nb or {}).get("cells", []):
        if cell.get("cell_type") != "code":
            continue
        count += 1
        src = cell.get("source", "")
        src = "".join(src) if isinstance(src, list) else str(src)
        for name in re.findall(r"^def\s+([A-Za-z_]\w*)\s*\(", src, flags=re.M):
            found[name] = (count, src)
    return found


def render_feedback(result, submitted=None):
    """Return the HTML feedback page of one result (every text escaped; no solution code, no hidden values).

    Parameters
    ----------
    result : dict
    submitted : dict, optional
        The submitted notebook: each function's checks name the code cell that defines it.

    Returns
    -------
    str

    Examples
    --------
    >>> page = render_feedback({"student_id": "<b>x</b>", "lab": "lab1", "score": 1, "max_score": 2,
    ...                         "status": "graded", "message": "1/2 points", "checks": []})
    >>> "<b>x</b>" in page
    False
    """
    e = lambda v: html.escape(str(v), quote=True)  # noqa: E731
    sources = _function_sources(submitted)
    groups = {}
    for c in result.get("checks", []):
        groups.setdefault(tuple(c.get("functions", [])), []).append(c)
    parts = []
    for functions, checks in groups.items():
        got = sum(c.get("points", 0) for c in checks)
        of = sum(c.get("max_points", 0) for c in checks)
        parts.append(f"<h2>{e(', '.join(f + '()' for f in functions))}: {e(format(got, 'g'))} / {e(format(of, 'g'))}"
                     "</h2>")
        # where the student's code is (the cell number Jupyter shows); the page never repeats code, so it
        # can never carry solution code (nbgrader's generate_feedback shows the notebook itself)
        where = [f"{fn}() is defined in code cell {sources[fn][0]}" for fn in functions if fn in sources]
        if where:
            parts.append(f"<p>{e('; '.join(where))} of your notebook.</p>")
        rows = "".join(
            f"<tr class=\"{'pass' if c.get('passed') else 'fail'}\"><td>{e(check_title(c))}</td>"
            f"<td>{e(format(c.get('points', 0), 'g'))}/{e(format(c.get('max_points', 0), 'g'))}</td>"
            f"<td>{'passed' if c.get('passed') else e(c.get('status'))}</td><td>{e(public_message(c))}</td></tr>"
            for c in checks)
        parts.append("<table><tr><th>check</th><th>points</th><th>result</th><th>message</th></tr>"
                     f"{rows}</table>")
    numbers = _code_cell_numbers(submitted)
    cells = "".join(f"<li>code cell {e(numbers.get(x.get('cell'), x.get('cell')))}: {e(x.get('error'))}</li>"
                    for x in result.get("cell_errors", []))
    manual = result.get("manual_max_score") or 0
    return (
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
        f"<title>Feedback: {e(result.get('lab'))} for {e(result.get('student_id'))}</title>"
        "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto}td,th{border:1px solid #ccc;"
        "padding:.3em;vertical-align:top}table{border-collapse:collapse}.pass td{background:#eef8ee}"
        ".fail td{background:#fbeeee}pre{background:#f6f6f6;padding:.5em;overflow:auto}</style></head><body>\n"
        f"<h1>{e(result.get('lab'))}: {e(format(result.get('score', 0), 'g'))} / "
        f"{e(format(result.get('max_score', 0), 'g'))} points (checks)</h1>\n"
        f"<p>Student: {e(result.get('student_id'))}. Status: {e(result.get('status'))}. {e(result.get('message'))}</p>\n"
        + (f"<p>Written answers ({e(format(manual, 'g'))} more points) are graded by hand.</p>\n" if manual else "")
        + "\n".join(parts) + "\n"
        + (f"<h2>Cells that raised errors</h2><ul>{cells}</ul>\n" if cells else "")
        + "</body></html>\n")
