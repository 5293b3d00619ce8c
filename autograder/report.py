"""Item analysis of a graded lab: per check, how many failed and the most common message; the scores' spread.

``course grade`` writes ``report.md``, ``items.csv`` and ``scores.png`` (a histogram) into its
output folder after every run. Messages are grouped with their numbers replaced by ``#`` (the
inputs differ per student), so "the most common message" names a mistake, not one student's inputs.
"""
from __future__ import annotations

import collections
import csv
import io
import re
from pathlib import Path

__all__ = ["item_analysis", "message_pattern", "write_report"]

_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?:[-+]\d*\.?\d*j)?")


def message_pattern(message):
    """A message with every number replaced by ``#`` (so the same mistake groups across students).

    Parameters
    ----------
    message : str

    Returns
    -------
    str

    Examples
    --------
    >>> message_pattern("poles([1, 3.5]) gave -2.0, expected 2.0")
    'poles([#, #]) gave #, expected #'
    """
    return _NUMBER.sub("#", str(message or "")).strip()


def item_analysis(results):
    """Per check: how many students failed it, and the most common failure message.

    Parameters
    ----------
    results : dict
        ``{student_id: result}``.

    Returns
    -------
    list of dict
        ``check, functions, hidden, max_points, students, failed, failed_share, common_message, common_count``,
        in check order.

    Examples
    --------
    >>> rec = lambda ok: {"checks": [{"name": "test_a", "functions": ["a"], "hidden": False, "max_points": 1,
    ...                               "passed": ok, "message": "" if ok else "a(1) gave 2"}]}
    >>> row = item_analysis({"x": rec(True), "y": rec(False), "z": rec(False)})[0]
    >>> row["failed"], row["common_message"], row["common_count"]
    (2, 'a(#) gave #', 2)
    """
    order, rows = [], {}
    for rec in results.values():
        for c in rec.get("checks", []):
            name = c.get("name")
            if name not in rows:
                order.append(name)
                rows[name] = {"check": name, "functions": ", ".join(c.get("functions", [])),
                              "hidden": bool(c.get("hidden")), "max_points": c.get("max_points", 0), "students": 0,
                              "failed": 0, "messages": collections.Counter()}
            row = rows[name]
            row["students"] += 1
            if not c.get("passed"):
                row["failed"] += 1
                row["messages"][f"{c.get('status', 'failed')}: {message_pattern(c.get('message'))}"] += 1
    out = []
    for name in order:
        row = rows.pop(name)
        common = row.pop("messages").most_common(1)
        row["failed_share"] = round(row["failed"] / row["students"], 3) if row["students"] else 0.0
        row["common_message"], row["common_count"] = (common[0][0].split(": ", 1)[-1], common[0][1]) if common \
            else ("", 0)
        out.append(row)
    return out


def write_report(out, lab, results):
    """Write ``report.md``, ``items.csv`` and ``scores.png`` for one lab into ``out``.

    Parameters
    ----------
    out : Path
    lab : str
    results : dict
        ``{student_id: result}``.

    Returns
    -------
    Path
        ``out/report.md``.
    """
    from autograder.batch import write_atomic

    out = Path(out)
    items = item_analysis(results)
    buf = io.StringIO()
    fields = ["check", "functions", "hidden", "max_points", "students", "failed", "failed_share", "common_message",
              "common_count"]
    writer = csv.DictWriter(buf, fieldnames=fields, lineterminator="\n")
    writer.writeheader()
    writer.writerows(items)
    write_atomic(out / "items.csv", buf.getvalue().encode("utf-8", "surrogateescape"))
    scores = sorted(float(r.get("score", 0)) for r in results.values())
    top = max((float(r.get("max_score", 0)) for r in results.values()), default=0.0)
    _histogram(out / "scores.png", lab, scores, top)
    lines = [f"# {lab}: item analysis", "", f"{len(scores)} submissions; autograded maximum {top:g} points.", ""]
    if scores:
        mid = scores[len(scores) // 2] if len(scores) % 2 else (scores[len(scores) // 2 - 1] + scores[len(scores) // 2]) / 2
        lines += [f"Scores: min {scores[0]:g}, median {mid:g}, max {scores[-1]:g}, mean {sum(scores) / len(scores):.3g}.",
                  "", "![score distribution](scores.png)", ""]
    lines += ["| check | function | failed | most common message |", "| --- | --- | --- | --- |"]
    for row in items:
        msg = row["common_message"].replace("|", "\\|").replace("\n", " ")[:160]
        if msg:
            msg += f" ({row['common_count']}x)"
        hidden = " (hidden)" if row["hidden"] else ""
        lines.append(f"| {row['check']}{hidden} | {row['functions']} | {row['failed']}/{row['students']} | {msg} |")
    path = out / "report.md"
    write_atomic(path, ("\n".join(lines) + "\n").encode("utf-8", "surrogateescape"))
    return path


def _histogram(path, lab, scores, top):
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6, 3.5))
    ax = fig.add_subplot()
    edges = [x - 0.5 for x in range(int(top) + 2)] if top and top <= 60 else 20
    ax.hist(scores, bins=edges, color="#4a7ab5", edgecolor="white")
    ax.set_xlabel("autograded score (points)")
    ax.set_ylabel("students")
    ax.set_title(f"{lab}: score distribution ({len(scores)} submissions)")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90, bbox_inches="tight")
    from autograder.batch import write_atomic

    write_atomic(path, buf.getvalue())
