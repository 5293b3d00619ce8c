"""An LMS-ready grade sheet from nbgrader's course gradebook: one row per student, a column per lab, a total.

The layout is Canvas's gradebook import format: the columns ``Student, ID, SIS User ID, SIS Login ID,
Section``, then one column per assignment, and a second row ``Points Possible`` with each maximum.
The scores are nbgrader's (manual scores included, late penalties taken off), as ``nbgrader export``
gives them. Student ids go into ``SIS Login ID``; Canvas matches rows on it.
"""
from __future__ import annotations

import csv
import io
from pathlib import Path

__all__ = ["lms_rows", "write_lms_csv", "CANVAS_COLUMNS"]

CANVAS_COLUMNS = ["Student", "ID", "SIS User ID", "SIS Login ID", "Section"]


def lms_rows(db):
    """Read the gradebook: ``(labs, maxima, rows)`` with one row ``{student, name, scores: {lab: score}}`` per student.

    A lab's score is the one ``nbgrader export`` gives: the submission's score less its late
    penalty, never below 0; ``None`` when the student has no submission of it.

    Parameters
    ----------
    db : Path
        nbgrader's ``gradebook.db``.

    Returns
    -------
    (list of str, dict, list of dict)
    """
    from autograder import nbgrader_db

    from course.layout import natural_key

    conn = nbgrader_db.open_gradebook(db)
    try:
        maxima = nbgrader_db.assignment_max_scores(conn)
        submitted = nbgrader_db.submission_scores(conn)
        students = conn.execute("SELECT id, first_name, last_name FROM student ORDER BY id").fetchall()
    finally:
        conn.close()
    labs = sorted(maxima, key=natural_key)
    rows = []
    for sid, first, last in students:
        scores = {}
        for lab in labs:
            raw, penalty = submitted.get((lab, sid), (None, 0.0))
            scores[lab] = None if raw is None else max(0.0, raw - penalty)
        name = " ".join(x for x in (first, last) if x) or sid
        rows.append({"student": sid, "name": name, "scores": scores})
    return labs, maxima, rows


def write_lms_csv(db, path):
    """Write the Canvas-format grade sheet of the course gradebook ``db`` to ``path``.

    Parameters
    ----------
    db : Path
    path : Path

    Returns
    -------
    Path

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> from autograder import gradebook
    >>> rec = {"student_id": "ana", "lab": "lab1", "checks": [{"functions": ["f"], "points": 1.0}]}
    >>> gradebook.sync_gradebook(d / "gradebook.db", "lab1", {"ana": rec}, ("lab1", [("t", 2.0, ["f"])], []))
    >>> print(write_lms_csv(d / "gradebook.db", d / "lms.csv").read_text().strip())
    Student,ID,SIS User ID,SIS Login ID,Section,lab1,Total
    Points Possible,,,,,2,2
    ana,,,ana,,1,1
    """
    from autograder.batch import write_atomic

    labs, maxima, rows = lms_rows(db)
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(CANVAS_COLUMNS + labs + ["Total"])
    writer.writerow(["Points Possible", "", "", "", ""] + [format(maxima[lab], "g") for lab in labs]
                    + [format(sum(maxima.values()), "g")])
    for row in rows:
        values = [row["scores"][lab] for lab in labs]
        writer.writerow([row["name"], "", "", row["student"], ""]
                        + ["" if v is None else format(v, "g") for v in values]
                        + [format(sum(v for v in values if v is not None), "g")])
    path = Path(path)
    write_atomic(path, buf.getvalue().encode("utf-8"))
    return path
