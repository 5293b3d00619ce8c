"""nbgrader's gradebook file, read and written with :mod:`sqlite3`: its tables, its rows, its score formulas.

``course grade`` records every result in the gradebook that nbgrader's commands and formgrader read.
Going through nbgrader's API costs about 1.5 s of CPU a run (importing it pulls in SQLAlchemy,
setuptools and nbformat; opening a gradebook checks the schema; every row is an ORM object), all of
it in the process that dispatches the work. The same rows written with sqlite3 cost milliseconds.
This module holds what nbgrader would do, in one place:

* :data:`TABLES`, the tables nbgrader's models create, and :data:`SCHEMA_REVISION`, the alembic
  revision nbgrader stamps into a new gradebook. A gradebook of another revision is refused loudly
  (``nbgrader db upgrade`` brings one up to date), and so is an installed nbgrader of another one.
* the rows nbgrader's methods make: ids are ``uuid4().hex``, times are SQLAlchemy's SQLite text
  ``YYYY-MM-DD HH:MM:SS.ffffff`` in UTC without a zone, booleans are 0 and 1, an ``Interval``
  (a submission's extension) is stored as the epoch plus the interval.
* nbgrader's formulas: a grade's score (the manual score when there is one, else the automatic
  one, plus extra credit), a notebook's and a submission's score (their grades' sum), the seconds
  a submission is late, an assignment's maximum.

``tests/autograder/test_nbgrader_db.py`` proves the tables equal to the ones nbgrader creates, and
the rows and scores equal to what nbgrader's own API reads back.
"""
from __future__ import annotations

import datetime as _dt
import importlib.util
import os
import re
import sqlite3
import uuid
from pathlib import Path

__all__ = ["TABLES", "SCHEMA_REVISION", "SchemaError", "open_gradebook", "installed_revision", "new_id",
           "db_time", "parse_db_time", "parse_utc", "assignment_id", "notebook_id", "cell_id", "submission",
           "notebook_score", "seconds_late", "assignment_max_scores", "submission_scores"]

#: The alembic revision whose tables :data:`TABLES` are (nbgrader 0.9).
SCHEMA_REVISION = "e43177bfe90b"

#: ``CREATE TABLE`` statements in the order nbgrader's ``Base.metadata.create_all`` issues them.
TABLES = (
    """CREATE TABLE student (
    id VARCHAR(128) NOT NULL,
    first_name VARCHAR(128),
    last_name VARCHAR(128),
    email VARCHAR(128),
    lms_user_id VARCHAR(128),
    PRIMARY KEY (id)
)""",
    """CREATE TABLE course (
    id VARCHAR(128) NOT NULL,
    PRIMARY KEY (id),
    UNIQUE (id)
)""",
    """CREATE TABLE assignment (
    id VARCHAR(32) NOT NULL,
    name VARCHAR(128) NOT NULL,
    duedate DATETIME,
    course_id VARCHAR(128) NOT NULL,
    PRIMARY KEY (id),
    UNIQUE (name),
    FOREIGN KEY(course_id) REFERENCES course (id)
)""",
    """CREATE TABLE notebook (
    id VARCHAR(32) NOT NULL,
    name VARCHAR(128) NOT NULL,
    assignment_id VARCHAR(32),
    kernelspec VARCHAR(1024),
    PRIMARY KEY (id),
    UNIQUE (name, assignment_id),
    FOREIGN KEY(assignment_id) REFERENCES assignment (id)
)""",
    """CREATE TABLE submitted_assignment (
    id VARCHAR(32) NOT NULL,
    assignment_id VARCHAR(32),
    student_id VARCHAR(128),
    timestamp DATETIME,
    extension DATETIME,
    PRIMARY KEY (id),
    UNIQUE (assignment_id, student_id),
    FOREIGN KEY(assignment_id) REFERENCES assignment (id),
    FOREIGN KEY(student_id) REFERENCES student (id)
)""",
    """CREATE TABLE base_cell (
    id VARCHAR(32) NOT NULL,
    name VARCHAR(128) NOT NULL,
    notebook_id VARCHAR(32) NOT NULL,
    type VARCHAR(50),
    PRIMARY KEY (id),
    UNIQUE (name, notebook_id, type),
    FOREIGN KEY(notebook_id) REFERENCES notebook (id)
)""",
    """CREATE TABLE source_cell (
    id VARCHAR(32) NOT NULL,
    name VARCHAR(128) NOT NULL,
    cell_type VARCHAR(8) NOT NULL,
    locked BOOLEAN NOT NULL,
    source TEXT,
    checksum VARCHAR(128),
    notebook_id VARCHAR(32),
    PRIMARY KEY (id),
    UNIQUE (name, notebook_id),
    FOREIGN KEY(notebook_id) REFERENCES notebook (id)
)""",
    """CREATE TABLE submitted_notebook (
    id VARCHAR(32) NOT NULL,
    assignment_id VARCHAR(32),
    notebook_id VARCHAR(32),
    flagged BOOLEAN,
    late_submission_penalty FLOAT,
    PRIMARY KEY (id),
    UNIQUE (notebook_id, assignment_id),
    FOREIGN KEY(assignment_id) REFERENCES submitted_assignment (id),
    FOREIGN KEY(notebook_id) REFERENCES notebook (id)
)""",
    """CREATE TABLE grade_cells (
    id VARCHAR(32) NOT NULL,
    max_score FLOAT NOT NULL,
    cell_type VARCHAR(8) NOT NULL,
    PRIMARY KEY (id),
    FOREIGN KEY(id) REFERENCES base_cell (id)
)""",
    """CREATE TABLE solution_cells (
    id VARCHAR(32) NOT NULL,
    PRIMARY KEY (id),
    FOREIGN KEY(id) REFERENCES base_cell (id)
)""",
    """CREATE TABLE task_cells (
    id VARCHAR(32) NOT NULL,
    max_score FLOAT NOT NULL,
    cell_type VARCHAR(8) NOT NULL,
    PRIMARY KEY (id),
    FOREIGN KEY(id) REFERENCES base_cell (id)
)""",
    """CREATE TABLE grade (
    id VARCHAR(32) NOT NULL,
    notebook_id VARCHAR(32),
    cell_id VARCHAR(32),
    auto_score FLOAT,
    manual_score FLOAT,
    extra_credit FLOAT,
    needs_manual_grade BOOLEAN NOT NULL,
    PRIMARY KEY (id),
    UNIQUE (cell_id, notebook_id),
    FOREIGN KEY(notebook_id) REFERENCES submitted_notebook (id),
    FOREIGN KEY(cell_id) REFERENCES base_cell (id)
)""",
    """CREATE TABLE comment (
    id VARCHAR(32) NOT NULL,
    notebook_id VARCHAR(32),
    cell_id VARCHAR(32),
    auto_comment TEXT,
    manual_comment TEXT,
    PRIMARY KEY (id),
    UNIQUE (cell_id, notebook_id),
    FOREIGN KEY(notebook_id) REFERENCES submitted_notebook (id),
    FOREIGN KEY(cell_id) REFERENCES base_cell (id)
)""",
)

#: nbgrader's own statement for its version table (written after the models' tables).
VERSION_TABLE = "CREATE TABLE alembic_version (version_num VARCHAR(32) NOT NULL)"

#: A grade's score as nbgrader's ``Grade.score`` computes it.
GRADE_SCORE = ("(CASE WHEN g.manual_score IS NOT NULL THEN g.manual_score + COALESCE(g.extra_credit, 0.0) "
               "WHEN g.auto_score IS NOT NULL THEN g.auto_score + COALESCE(g.extra_credit, 0.0) ELSE 0.0 END)")

_EPOCH = _dt.datetime(1970, 1, 1)


class SchemaError(RuntimeError):
    """The gradebook, or the installed nbgrader, has tables this module does not write."""


def new_id():
    """A new row id, as nbgrader's ``new_uuid``."""
    return uuid.uuid4().hex


def db_time(when):
    """A naive UTC datetime as SQLAlchemy stores it in SQLite (``None`` stays ``None``).

    Examples
    --------
    >>> db_time(_dt.datetime(2026, 1, 2, 3, 4, 5))
    '2026-01-02 03:04:05.000000'
    """
    return None if when is None else when.strftime("%Y-%m-%d %H:%M:%S.%f")


def parse_db_time(text):
    """The datetime of a stored time (``None`` stays ``None``).

    Examples
    --------
    >>> parse_db_time('2026-01-02 03:04:05.000000')
    datetime.datetime(2026, 1, 2, 3, 4, 5)
    """
    return None if text is None else _dt.datetime.fromisoformat(str(text))


def parse_utc(text):
    """A submission's time as nbgrader reads ``timestamp.txt``: naive UTC, or ``None`` when unreadable.

    The rule of ``nbgrader.utils.parse_utc``: ``"DATE TIME ZONE"`` (three words) takes the zone
    by name or as a numeric offset; anything else is left to dateutil; an aware time is converted to UTC.

    Examples
    --------
    >>> parse_utc("2026-01-02 12:00:00 UTC")
    datetime.datetime(2026, 1, 2, 12, 0)
    >>> parse_utc("2026-01-02T12:00:00+02:00")
    datetime.datetime(2026, 1, 2, 10, 0)
    """
    if not text:
        return None
    import dateutil.parser
    import dateutil.tz

    try:
        parts = text.split(" ")
        if len(parts) == 3:
            zone = parts[2]
            try:
                zone = int(zone)
            except ValueError:
                zone = dateutil.tz.gettz(zone)
            when = dateutil.parser.parse(" ".join(parts[:2] + ["TZ"]), tzinfos={"TZ": zone})
        else:
            when = dateutil.parser.parse(text)
        if when.tzinfo is not None:
            when = (when - when.utcoffset()).replace(tzinfo=None)
        return when
    except (ValueError, OverflowError, TypeError):
        return None


_REVISION = re.compile(r"""^(down_revision|revision)\s*=\s*(?:'([0-9a-f]+)'|"([0-9a-f]+)"|None)\s*$""", re.M)


def _head_of_migrations(folder):
    """The one revision no migration script in ``folder`` revises, read off the scripts' text
    (importing alembic to ask costs 0.2 s), or ``None`` when that is not a single plain chain."""
    revisions, parents = set(), set()
    try:
        for name in os.listdir(folder):
            if not name.endswith(".py"):
                continue
            with open(os.path.join(folder, name), encoding="utf-8") as fh:
                found = dict((key, a or b or None) for key, a, b in _REVISION.findall(fh.read()))
            if "revision" not in found or "down_revision" not in found:
                return None  # a script this reading does not understand (a merge, a tuple): ask alembic
            revisions.add(found["revision"])
            if found["down_revision"]:
                parents.add(found["down_revision"])
    except OSError:
        return None
    heads = revisions - parents
    return heads.pop() if len(heads) == 1 and parents <= revisions else None


def installed_revision():
    """The schema revision of the installed nbgrader (the head of its alembic migrations).

    Read off the migration scripts without importing nbgrader; alembic is asked when they are
    not one plain chain.

    Returns
    -------
    str or None
    """
    spec = importlib.util.find_spec("nbgrader")
    if spec is None or not spec.submodule_search_locations:
        return None
    scripts = os.path.join(list(spec.submodule_search_locations)[0], "alembic")
    found = _head_of_migrations(os.path.join(scripts, "versions"))
    if found is not None:
        return found
    try:
        from alembic.config import Config
        from alembic.script import ScriptDirectory

        cfg = Config()
        cfg.set_main_option("script_location", scripts)
        return ScriptDirectory.from_config(cfg).get_current_head()
    except Exception:
        return None


def open_gradebook(db, course_id=""):
    """Open (creating when missing) an nbgrader gradebook; return the connection, in a transaction.

    As nbgrader's ``Gradebook(url, course_id)``: a new file gets the tables and the schema version,
    and a non-empty ``course_id`` gets its row.

    Parameters
    ----------
    db : Path
    course_id : str, optional

    Returns
    -------
    sqlite3.Connection

    Raises
    ------
    SchemaError
        The file's schema revision (or, for a new file, the installed nbgrader's) is not
        :data:`SCHEMA_REVISION`, or a table is missing.
    """
    db = Path(db)
    conn = sqlite3.connect(str(db), timeout=60.0)
    try:
        tables = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        if not tables:
            installed = installed_revision()
            if installed != SCHEMA_REVISION:
                raise SchemaError(f"the installed nbgrader's gradebook schema is {installed}; course grade writes "
                                  f"{SCHEMA_REVISION} (autograder/nbgrader_db.py): install the nbgrader of "
                                  "requirements.lock")
            for statement in TABLES + (VERSION_TABLE,):
                conn.execute(statement)
            conn.execute("INSERT INTO alembic_version (version_num) VALUES (?)", (SCHEMA_REVISION,))
        else:
            missing = [re.match(r"CREATE TABLE (\w+)", t).group(1) for t in TABLES + (VERSION_TABLE,)]
            missing = [name for name in missing if name not in tables]
            stored = None if "alembic_version" in missing else \
                [r[0] for r in conn.execute("SELECT version_num FROM alembic_version")]
            if missing or stored != [SCHEMA_REVISION]:
                raise SchemaError(f"{db} is not an nbgrader gradebook of schema {SCHEMA_REVISION} (it has "
                                  + (f"no table {', '.join(missing)}" if missing else f"schema {stored}")
                                  + "): `nbgrader db upgrade` brings an older one up to date")
        if course_id and conn.execute("SELECT 1 FROM course WHERE id = ?", (course_id,)).fetchone() is None:
            conn.execute("INSERT INTO course (id) VALUES (?)", (course_id,))
        conn.commit()
    except BaseException:
        conn.close()
        raise
    return conn


def assignment_id(conn, name, course_id=""):
    """The id of assignment ``name``, added (no due date) when missing, as ``update_or_create_assignment``."""
    row = conn.execute("SELECT id FROM assignment WHERE name = ?", (name,)).fetchone()
    if row is not None:
        return row[0]
    new = new_id()
    conn.execute("INSERT INTO assignment (id, name, duedate, course_id) VALUES (?, ?, NULL, ?)",
                 (new, name, course_id))
    return new


def notebook_id(conn, name, assignment):
    """The id of notebook ``name`` of assignment id ``assignment``, added when missing."""
    row = conn.execute("SELECT id FROM notebook WHERE name = ? AND assignment_id = ?", (name, assignment)).fetchone()
    if row is not None:
        return row[0]
    new = new_id()
    conn.execute("INSERT INTO notebook (id, name, assignment_id, kernelspec) VALUES (?, ?, ?, NULL)",
                 (new, name, assignment))
    return new


def cell_id(conn, kind, name, notebook, max_score=None, cell_type=None):
    """The id of a ``"GradeCell"`` (its maximum and type set) or ``"SolutionCell"``, added when missing."""
    table = {"GradeCell": "grade_cells", "SolutionCell": "solution_cells"}[kind]
    row = conn.execute("SELECT id FROM base_cell WHERE name = ? AND notebook_id = ? AND type = ?",
                       (name, notebook, kind)).fetchone()
    if row is None:
        cell = new_id()
        conn.execute("INSERT INTO base_cell (id, name, notebook_id, type) VALUES (?, ?, ?, ?)",
                     (cell, name, notebook, kind))
        if kind == "GradeCell":
            conn.execute("INSERT INTO grade_cells (id, max_score, cell_type) VALUES (?, ?, ?)",
                         (cell, float(max_score), cell_type))
        else:
            conn.execute("INSERT INTO solution_cells (id) VALUES (?)", (cell,))
        return cell
    if kind == "GradeCell":
        conn.execute("UPDATE grade_cells SET max_score = ?, cell_type = ? WHERE id = ?",
                     (float(max_score), cell_type, row[0]))
    return row[0]


def submission(conn, assignment, student, timestamp=None):
    """The id of ``student``'s submission of assignment id ``assignment``, made when missing.

    A new one gets what nbgrader's ``add_student`` and ``add_submission`` make: the student, and
    for every notebook of the assignment a submitted notebook with a grade row per grade cell, a
    comment row per solution cell, and both per task cell. ``timestamp`` (naive UTC), when given,
    is the submission's time.
    """
    if conn.execute("SELECT 1 FROM student WHERE id = ?", (student,)).fetchone() is None:
        conn.execute("INSERT INTO student (id, first_name, last_name, email, lms_user_id) "
                     "VALUES (?, NULL, NULL, NULL, NULL)", (student,))
    row = conn.execute("SELECT id FROM submitted_assignment WHERE assignment_id = ? AND student_id = ?",
                       (assignment, student)).fetchone()
    if row is not None:
        if timestamp is not None:
            conn.execute("UPDATE submitted_assignment SET timestamp = ? WHERE id = ?", (db_time(timestamp), row[0]))
        return row[0]
    sub = new_id()
    conn.execute("INSERT INTO submitted_assignment (id, assignment_id, student_id, timestamp, extension) "
                 "VALUES (?, ?, ?, ?, NULL)", (sub, assignment, student, db_time(timestamp)))
    cells = conn.execute("SELECT n.id, c.id, c.type FROM notebook n JOIN base_cell c ON c.notebook_id = n.id "
                         "WHERE n.assignment_id = ?", (assignment,)).fetchall()
    for (nb,) in conn.execute("SELECT id FROM notebook WHERE assignment_id = ?", (assignment,)).fetchall():
        snb = new_id()
        conn.execute("INSERT INTO submitted_notebook (id, assignment_id, notebook_id, flagged, "
                     "late_submission_penalty) VALUES (?, ?, ?, 0, NULL)", (snb, sub, nb))
        for owner, cell, kind in cells:
            if owner != nb:
                continue
            if kind in ("GradeCell", "TaskCell"):
                conn.execute("INSERT INTO grade (id, notebook_id, cell_id, auto_score, manual_score, extra_credit, "
                             "needs_manual_grade) VALUES (?, ?, ?, NULL, NULL, NULL, 1)", (new_id(), snb, cell))
            if kind in ("SolutionCell", "TaskCell"):
                conn.execute("INSERT INTO comment (id, notebook_id, cell_id, auto_comment, manual_comment) "
                             "VALUES (?, ?, ?, NULL, NULL)", (new_id(), snb, cell))
    return sub


def notebook_score(conn, submitted_notebook):
    """A submitted notebook's score (``SubmittedNotebook.score``: its grades' scores summed)."""
    return float(conn.execute(f"SELECT COALESCE(SUM({GRADE_SCORE}), 0.0) FROM grade g WHERE g.notebook_id = ?",
                              (submitted_notebook,)).fetchone()[0])


def seconds_late(conn, submitted_assignment):
    """``SubmittedAssignment.total_seconds_late``: seconds past the due date plus any extension, at least 0."""
    stamp, extension, due = conn.execute(
        "SELECT s.timestamp, s.extension, a.duedate FROM submitted_assignment s JOIN assignment a "
        "ON a.id = s.assignment_id WHERE s.id = ?", (submitted_assignment,)).fetchone()
    stamp, due = parse_db_time(stamp), parse_db_time(due)
    if stamp is None or due is None:
        return 0
    if extension is not None:
        due = due + (parse_db_time(extension) - _EPOCH)
    return max(0, (stamp - due).total_seconds())


def assignment_max_scores(conn):
    """``{assignment name: Assignment.max_score}`` (its notebooks' grade and task cells' maxima summed)."""
    rows = conn.execute(
        "SELECT a.name, "
        "(SELECT COALESCE(SUM(gc.max_score), 0.0) FROM grade_cells gc JOIN base_cell c ON c.id = gc.id "
        " JOIN notebook n ON n.id = c.notebook_id WHERE n.assignment_id = a.id AND c.type = 'GradeCell') + "
        "(SELECT COALESCE(SUM(tc.max_score), 0.0) FROM task_cells tc JOIN base_cell c ON c.id = tc.id "
        " JOIN notebook n ON n.id = c.notebook_id WHERE n.assignment_id = a.id AND c.type = 'TaskCell') "
        "FROM assignment a").fetchall()
    return {name: float(score) for name, score in rows}


def submission_scores(conn):
    """``{(assignment name, student id): (raw score, late penalty)}`` of every submission.

    The raw score is ``SubmittedAssignment.score`` (its grades' scores summed), the penalty
    ``SubmittedAssignment.late_submission_penalty`` (its notebooks' penalties summed).
    """
    rows = conn.execute(
        "SELECT a.name, s.student_id, "
        f"(SELECT COALESCE(SUM({GRADE_SCORE}), 0.0) FROM grade g JOIN submitted_notebook sn ON sn.id = g.notebook_id "
        " WHERE sn.assignment_id = s.id), "
        "(SELECT COALESCE(SUM(sn.late_submission_penalty), 0.0) FROM submitted_notebook sn "
        " WHERE sn.assignment_id = s.id) "
        "FROM submitted_assignment s JOIN assignment a ON a.id = s.assignment_id").fetchall()
    return {(name, sid): (float(raw), float(penalty)) for name, sid, raw, penalty in rows}
