"""An LMS-ready grade sheet from nbgrader's course gradebook: one row per student, a column per lab, a total.

The layout is Canvas's gradebook import format: the columns ``Student, ID, SIS User ID, SIS Login ID,
Section``, then one column per assignment, and a second row ``Points Possible`` with each maximum.
The scores are nbgrader's (manual scores and late penalties included), so the sheet agrees with
``nbgrader export``. Student ids go into ``SIS Login ID``; Canvas matches rows on it.
"""
from __future__ import annotations

import csv
import io
from pathlib import Path

__all__ = ["lms_rows", "write_lms_csv", "CANVAS_COLUMNS"]

CANVAS_COLUMNS = ["Student", "ID", "SIS User ID", "SIS Login ID", "Section"]


def lms_rows(db):
    """Read the gradebook: ``(labs, maxima, rows)`` with one row ``{student, scores: {lab: score}}`` per student.

    Parameters
    ----------
    db : Path
        nbgrader's ``gradebook.db``.

    Returns
    -------
    (list of str, dict, list of dict)
    """
    import warnings

    from nbgrader.api import Gradebook, MissingEntry

    from course.layout import natural_key

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with Gradebook(f"sqlite:///{Path(db).resolve()}") as gb:
            labs = sorted((a.name for a in gb.assignments), key=natural_key)
            maxima = {a.name: float(a.max_score) for a in gb.assignments}
            rows = []
            for student in sorted(gb.students, key=lambda s: s.id):
                scores = {}
                for lab in labs:
                    try:
                        scores[lab] = float(gb.find_submission(lab, student.id).score)
                    except MissingEntry:
                        scores[lab] = None
                name = " ".join(x for x in (student.first_name, student.last_name) if x) or student.id
                rows.append({"student": student.id, "name": name, "scores": scores})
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
