"""nbgrader's gradebook as ``course grade`` fills it: grade cells, timestamps, late penalties, manual cells.

The lab's grade cells come from its instructor notebook: the autograded test cells (``grade``
without ``solution``: their score is the points of the checks of the functions they call) and the
manually graded cells (``grade`` and ``solution``: a written answer, scored by a person in
formgrader). A result is written into the gradebook exactly as ``nbgrader autograde`` would:
the submission's timestamp, each test cell's ``auto_score``, every manual cell marked
``needs_manual_grade`` (an untouched answer scores 0 with the comment "No response."), and the
late penalty of nbgrader's :class:`~nbgrader.plugins.LateSubmissionPlugin` as configured for
the course. A score above its cell's maximum is refused loudly, never stored.
"""
from __future__ import annotations

import contextlib
import datetime as _dt
import os
import re
import sys
import threading
from pathlib import Path

__all__ = ["GradebookError", "lab_cells", "grade_cells", "manual_cells", "lab_checks_version", "GradebookWriter",
           "sync_gradebook", "GradebookThread", "cell_scores", "course_config", "late_plugin"]

#: The text nbgrader puts in a released written-answer cell (course/nbgrader_config.py).
TEXT_STUB = "YOUR ANSWER HERE"


class GradebookError(RuntimeError):
    """A result cannot be recorded consistently (a score above its maximum, a cell missing...)."""


def _instructor_notebook(root, lab):
    from autograder import runner
    from course.layout import CourseLayout

    path = CourseLayout(root).solution_notebook(lab)
    return (path, runner.read_notebook(path)) if path is not None else (None, None)


def lab_cells(root, lab, module=None):
    """The lab's notebook name, autograded test cells and manual cells.

    Parameters
    ----------
    root : Path
        Course folder.
    lab : str
    module : module, optional
        The lab's check module (used when the lab has no instructor notebook).

    Returns
    -------
    (str, list, list)
        ``(notebook name, [(grade_id, points, [function names])], [(grade_id, points, cell_type)])``.
    """
    from autograder import framework, runner
    from course import nbcells

    path, nb = _instructor_notebook(root, lab)
    if nb is not None:
        cells = nbcells.graded_cells(nb)
        manual = manual_cells(nb)
        if cells or manual:
            return path.stem, cells, manual
    module = module or runner.load_checks(lab, root)
    names = sorted({n for f in framework.checks_of(module) for n in f.__check__.functions})
    return lab, [("autograder", runner.max_score(module), names)], []


def grade_cells(root, lab, module=None):
    """``(notebook name, [(grade_id, points, [function names])])`` of the lab's autograded cells.

    Parameters
    ----------
    root : Path
    lab : str
    module : module, optional

    Returns
    -------
    (str, list)
    """
    name, cells, _manual = lab_cells(root, lab, module)
    return name, cells


def manual_cells(nb):
    """``[(grade_id, points, cell_type)]`` of a notebook's manually graded cells (``grade`` and ``solution``).

    Parameters
    ----------
    nb : NotebookNode

    Returns
    -------
    list of tuple

    Examples
    --------
    >>> from autograder.runner import Node
    >>> nb = Node.wrap({"cells": [{"cell_type": "markdown", "source": "", "metadata": {"nbgrader": {
    ...     "grade": True, "solution": True, "grade_id": "explain", "points": 2}}}]})
    >>> manual_cells(nb)
    [('explain', 2.0, 'markdown')]
    """
    from course import nbcells

    return [(nbcells.grade_id(c) or "?", nbcells.points(c), c.get("cell_type")) for c in nb.get("cells", [])
            if nbcells.is_grade(c) and nbcells.is_solution(c)]


def lab_checks_version(root, lab, module=None):
    """The version of what grades ``lab`` (see :func:`autograder.resume.checks_version`).

    Parameters
    ----------
    root : Path
    lab : str
    module : module, optional

    Returns
    -------
    str
    """
    from autograder import resume

    try:
        _name, cells, manual = lab_cells(root, lab, module)
    except Exception:  # no notebook and no module: the module hash alone says so
        cells, manual = [], []
    return resume.checks_version(root, lab, [(c[0], c[1]) for c in cells] + [(m[0], m[1]) for m in manual])


def cell_scores(result, cells):
    """``{grade_id: points}`` of a result's checks, summed per autograded cell.

    Parameters
    ----------
    result : dict
    cells : list
        ``[(grade_id, points, [function names])]``.

    Returns
    -------
    dict
    """
    scores = {}
    for grade_id, _points, names in cells:
        scores[grade_id] = sum(c.get("points", 0.0) for c in result.get("checks", [])
                               if set(c.get("functions", [])) & set(names))
    return scores


def course_config(config_file=None):
    """Load the course's nbgrader configuration (``course/nbgrader_config.py``) as a traitlets Config.

    Parameters
    ----------
    config_file : Path, optional

    Returns
    -------
    traitlets.config.Config
    """
    from traitlets.config.loader import PyFileConfigLoader

    path = Path(config_file) if config_file else Path(__file__).resolve().parent.parent / "course" / "nbgrader_config.py"
    loader = PyFileConfigLoader(path.name, str(path.parent))
    return loader.load_config()


def late_plugin(config=None):
    """nbgrader's late-submission plugin as the course configures it (``LateSubmissionPlugin.penalty_method``).

    Parameters
    ----------
    config : traitlets.config.Config, optional
        Default :func:`course_config`.

    Returns
    -------
    nbgrader.plugins.LateSubmissionPlugin
    """
    from nbgrader.plugins import LateSubmissionPlugin

    return LateSubmissionPlugin(config=config if config is not None else course_config())


def _parse_timestamp(text):
    """nbgrader's own timestamp parser (``timestamp.txt``), or ``None``."""
    if not text:
        return None
    from nbgrader.utils import parse_utc

    try:
        return parse_utc(text)
    except Exception:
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


def _use_inprocess_alembic_head():
    """Let nbgrader read its schema version in this process instead of running the ``alembic`` script.

    nbgrader asks a subprocess (``alembic heads``) for the version it stamps into a new gradebook;
    that costs a Python start-up. The same answer comes from alembic's API in milliseconds; if that
    fails for any reason nbgrader's own function is used.
    """
    import nbgrader
    import nbgrader.api as api

    if getattr(api.get_alembic_version, "_inprocess", False):
        return
    original = api.get_alembic_version

    def head():
        scripts = os.path.join(os.path.dirname(nbgrader.__file__), "alembic")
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
            return original()

    head._inprocess = True
    api.get_alembic_version = head


@contextlib.contextmanager
def _quiet():
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # nbgrader's SQLAlchemy use warns about its own sessions
        yield


class GradebookWriter:
    """Writes results into an nbgrader gradebook through nbgrader's API, from one thread.

    Opening a gradebook is slow (nbgrader checks the schema), so one writer stays open for a
    whole run; :meth:`write` is idempotent.

    Parameters
    ----------
    db : Path
        The gradebook file (created when missing).
    lab : str
    spec : (str, list, list)
        :func:`lab_cells`.
    course_id : str, optional
    late : LateSubmissionPlugin, optional
        Default: the course's configuration.
    released : dict, optional
        ``{grade_id: source}`` of the released manual cells (an unchanged answer scores 0).
    """

    def __init__(self, db, lab, spec, *, course_id="", late=None, released=None):
        from nbgrader.api import Gradebook

        # nbgrader runs the `alembic` script of its own environment when it creates a database
        bindir = str(Path(sys.executable).parent)
        if bindir not in os.environ.get("PATH", "").split(os.pathsep):
            os.environ["PATH"] = bindir + os.pathsep + os.environ.get("PATH", "")
        _use_inprocess_alembic_head()
        self.lab = lab
        self.nb_name, self.cells, self.manual = spec[0], spec[1], (spec[2] if len(spec) > 2 else [])
        self.late = late if late is not None else late_plugin()
        self.released = released or {}
        with _quiet():
            self.gb = Gradebook(f"sqlite:///{Path(db).resolve()}", course_id)
            self._assignment = self.gb.update_or_create_assignment(lab)
            self._notebook_id = self.gb.update_or_create_notebook(self.nb_name, lab).id
            # the rows of a submission are found by their cell's primary key, read here once: looking
            # each one up by name is a joined query per cell and submission
            self._grade_cell, self._solution_cell = {}, {}
            for grade_id, points, _names in self.cells:
                cell = self.gb.update_or_create_grade_cell(grade_id, self.nb_name, lab, max_score=float(points),
                                                           cell_type="code")
                self._grade_cell[grade_id] = cell.id
            for grade_id, points, cell_type in self.manual:
                cell = self.gb.update_or_create_grade_cell(grade_id, self.nb_name, lab, max_score=float(points),
                                                           cell_type=cell_type or "markdown")
                self._grade_cell[grade_id] = cell.id
                self._solution_cell[grade_id] = self.gb.update_or_create_solution_cell(grade_id, self.nb_name, lab).id
            self.gb.db.commit()

    def write(self, results, fresh=True):
        """Record every result in ``results`` (a list of result records) and commit.

        ``fresh`` says the results were graded just now: a manual score given earlier is then
        marked for review (as ``nbgrader autograde`` does); results carried over keep their marks.

        Raises
        ------
        GradebookError
            When a cell's score would exceed its maximum (nothing of that result is kept).
        """
        gb, lab = self.gb, self.lab
        with _quiet():
            for rec in results:
                try:
                    self._write_one(rec, fresh)
                except Exception:
                    gb.db.rollback()
                    raise
            gb.db.commit()

    def _submission(self, sid, stamp):
        """The student's submission of this lab and its notebook, created as ``Gradebook.add_submission``
        would (every cell's rows) when missing; uncommitted: :meth:`write` commits once per batch
        (nbgrader's own methods commit twice a result)."""
        from nbgrader.api import Comment, Grade, Student, SubmittedAssignment, SubmittedNotebook

        db, assignment = self.gb.db, self._assignment
        student = db.get(Student, sid)
        if student is None:
            student = Student(id=sid)
            db.add(student)
        submission = (db.query(SubmittedAssignment).filter_by(assignment_id=assignment.id, student_id=sid)
                      .one_or_none())
        if submission is None:
            submission = SubmittedAssignment(assignment=assignment, student=student,
                                             **({"timestamp": stamp} if stamp else {}))
            for notebook in assignment.notebooks:
                nb = SubmittedNotebook(notebook=notebook, assignment=submission)
                for cell in notebook.grade_cells:
                    Grade(cell_id=cell.id, notebook=nb)
                for cell in notebook.solution_cells:
                    Comment(cell_id=cell.id, notebook=nb)
                for cell in notebook.task_cells:
                    Comment(cell_id=cell.id, notebook=nb)
                    Grade(cell_id=cell.id, notebook=nb)
            db.add(submission)
        elif stamp:
            submission.timestamp = stamp
        # notebook_id is set at the flush; a row made just now knows its notebook object
        nb = next(n for n in submission.notebooks if (n.notebook_id or n.notebook.id) == self._notebook_id)
        return submission, nb

    def _write_one(self, rec, fresh=True):
        from nbgrader.api import Comment, Grade

        gb, lab = self.gb, self.lab
        sid = rec["student_id"]
        submission, nb = self._submission(sid, _parse_timestamp(rec.get("timestamp")))
        grades = {g.cell_id: g for g in nb.grades}
        comments = {c.cell_id: c for c in nb.comments}

        def row(rows, kind, cell_id):
            if cell_id not in rows:
                # a cell added to the lab after this submission was first recorded: nbgrader creates
                # the rows only when a submission is added, so add the missing one now
                rows[cell_id] = kind(cell_id=cell_id, notebook=nb)
                gb.db.add(rows[cell_id])
            return rows[cell_id]

        scores = cell_scores(rec, self.cells)
        for grade_id, points, _names in self.cells:
            score = float(scores.get(grade_id, 0.0))
            if score > float(points) + 1e-9:
                raise GradebookError(f"{lab} {sid}: cell {grade_id} would score {score:g} of {float(points):g} "
                                     "points (the checks and the notebook's points disagree: run course check)")
            grade = row(grades, Grade, self._grade_cell[grade_id])
            grade.auto_score = score
            # like nbgrader: an instructor's manual override stays and is marked for review
            if fresh or grade.manual_score is None:
                grade.needs_manual_grade = grade.manual_score is not None
        answers = rec.get("answers") or {}
        for grade_id, _points, _cell_type in self.manual:
            grade = row(grades, Grade, self._grade_cell[grade_id])
            comment = row(comments, Comment, self._solution_cell[grade_id])
            text = answers.get(grade_id)
            if text is None or text.strip() in ("", TEXT_STUB, self.released.get(grade_id, TEXT_STUB).strip()):
                grade.auto_score, grade.needs_manual_grade = 0.0, False
                comment.auto_comment = "No response."
            else:
                # a person grades it; a score given before is kept, and reviewed when the answer was resubmitted
                grade.auto_score = None
                if fresh or grade.manual_score is None:
                    grade.needs_manual_grade = True
                comment.auto_comment = None
        nb.late_submission_penalty = None
        if submission.total_seconds_late > 0:
            gb.db.flush()
            gb.db.expire(nb, ["score"])  # nbgrader's sum over the grades just set
            penalty = self.late.late_submission_penalty(sid, nb.score, submission.total_seconds_late)
            if penalty is not None:
                nb.late_submission_penalty = max(0.0, min(float(penalty), float(nb.score)))

    def close(self):
        """Close the gradebook."""
        self.gb.close()


def sync_gradebook(db, lab, results, spec, only=None, **kwargs):
    """Record results in an nbgrader gradebook (idempotent).

    Parameters
    ----------
    db : Path
        Gradebook file.
    lab : str
    results : dict
        ``{student_id: result}``.
    spec : tuple
        :func:`lab_cells`.
    only : iterable of str, optional
        Limit to these student ids.
    **kwargs
        Passed to :class:`GradebookWriter`.
    """
    writer = GradebookWriter(db, lab, spec, **kwargs)
    try:
        writer.write([results[sid] for sid in sorted(only if only is not None else results)])
    finally:
        writer.close()


class GradebookThread(threading.Thread):
    """Keeps the gradebook up to date while grading runs: resumed results first, then each new one.

    Parameters
    ----------
    db : Path
    lab : str
    spec : tuple
    resumed : list of dict
    **kwargs
        Passed to :class:`GradebookWriter`.
    """

    def __init__(self, db, lab, spec, resumed, **kwargs):
        super().__init__(daemon=True)
        import queue

        self.args_ = (db, lab, spec)
        self.kwargs_ = kwargs
        self.queue = queue.Queue()
        self.resumed = resumed
        self.error = None

    def run(self):
        import queue

        try:
            writer = GradebookWriter(*self.args_, **self.kwargs_)
        except Exception as exc:  # reported by finish(); the result files stay the source of truth
            self.error = exc
            return
        done = False
        try:
            if self.resumed:
                writer.write(self.resumed, fresh=False)
            while not done:
                batch = [self.queue.get()]
                while True:
                    try:
                        batch.append(self.queue.get_nowait())
                    except queue.Empty:
                        break
                done = batch[-1] is None
                writer.write([r for r in batch if r is not None])
        except Exception as exc:
            self.error = exc
            while not done and self.queue.get() is not None:  # drain, so finish() never blocks
                pass
        finally:
            writer.close()

    def finish(self):
        """Wait for the last write; re-raise its error."""
        self.queue.put(None)
        self.join()
        if self.error is not None:
            raise self.error
