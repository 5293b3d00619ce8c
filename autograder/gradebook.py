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
    """A submission's ``timestamp.txt`` as nbgrader reads it (naive UTC), or ``None``."""
    from autograder import nbgrader_db

    return nbgrader_db.parse_utc(text) if text else None


class GradebookWriter:
    """Writes results into an nbgrader gradebook, as ``nbgrader autograde`` would, from one thread.

    The rows are nbgrader's; :mod:`autograder.nbgrader_db` writes them with sqlite3 (nbgrader's
    API costs about 1.5 s of CPU a run). One writer stays open for a whole run; :meth:`write` is
    idempotent.

    Parameters
    ----------
    db : Path
        The gradebook file (created when missing).
    lab : str
    spec : (str, list, list)
        :func:`lab_cells`.
    course_id : str, optional
    late : LateSubmissionPlugin, optional
        Default: the one ``config`` (or the course's configuration) makes, made at the first late submission.
    released : dict, optional
        ``{grade_id: source}`` of the released manual cells (an unchanged answer scores 0).
    config : traitlets.config.Config, optional
        The course's nbgrader configuration, for the late-submission plugin.

    Raises
    ------
    autograder.nbgrader_db.SchemaError
        The gradebook is not of the schema the installed nbgrader writes.
    """

    def __init__(self, db, lab, spec, *, course_id="", late=None, released=None, config=None):
        from autograder import nbgrader_db as ndb

        self.lab = lab
        self.nb_name, self.cells, self.manual = spec[0], spec[1], (spec[2] if len(spec) > 2 else [])
        self._late, self._config = late, config
        self.released = released or {}
        self.conn = ndb.open_gradebook(db, course_id)
        try:
            self._assignment = ndb.assignment_id(self.conn, lab, course_id)
            self._notebook_id = ndb.notebook_id(self.conn, self.nb_name, self._assignment)
            # every cell's id, read here once: a submission's rows are found by it
            self._grade_cell, self._solution_cell = {}, {}
            for grade_id, points, _names in self.cells:
                self._grade_cell[grade_id] = ndb.cell_id(self.conn, "GradeCell", grade_id, self._notebook_id,
                                                         max_score=float(points), cell_type="code")
            for grade_id, points, cell_type in self.manual:
                self._grade_cell[grade_id] = ndb.cell_id(self.conn, "GradeCell", grade_id, self._notebook_id,
                                                         max_score=float(points), cell_type=cell_type or "markdown")
                self._solution_cell[grade_id] = ndb.cell_id(self.conn, "SolutionCell", grade_id, self._notebook_id)
            self.conn.commit()
        except BaseException:
            self.conn.close()
            raise

    @property
    def late(self):
        """The late-submission plugin, made when first needed (importing nbgrader's costs 0.7 s)."""
        if self._late is None:
            self._late = late_plugin(self._config)
        return self._late

    def write(self, results, fresh=True):
        """Record every result in ``results`` (a list of result records) and commit.

        ``fresh`` says the results were graded just now: a manual score given earlier is then
        marked for review (as ``nbgrader autograde`` does); results carried over keep their marks.

        Raises
        ------
        GradebookError
            When a cell's score would exceed its maximum (nothing of the batch is kept).
        """
        try:
            for rec in results:
                self._write_one(rec, fresh)
        except BaseException:
            self.conn.rollback()
            raise
        self.conn.commit()

    def _write_one(self, rec, fresh=True):
        from autograder import nbgrader_db as ndb

        conn, lab = self.conn, self.lab
        sid = rec["student_id"]
        sub = ndb.submission(conn, self._assignment, sid, _parse_timestamp(rec.get("timestamp")))
        nb = conn.execute("SELECT id FROM submitted_notebook WHERE assignment_id = ? AND notebook_id = ?",
                          (sub, self._notebook_id)).fetchone()[0]
        grades = {cell: (gid, manual) for gid, cell, manual in
                  conn.execute("SELECT id, cell_id, manual_score FROM grade WHERE notebook_id = ?", (nb,))}
        comments = dict((cell, cid) for cid, cell in
                        conn.execute("SELECT id, cell_id FROM comment WHERE notebook_id = ?", (nb,)))

        def grade_row(cell):
            if cell not in grades:
                # a cell added to the lab after this submission was first recorded: nbgrader makes
                # the rows only when a submission is added, so add the missing one now
                grades[cell] = (ndb.new_id(), None)
                conn.execute("INSERT INTO grade (id, notebook_id, cell_id, auto_score, manual_score, extra_credit, "
                             "needs_manual_grade) VALUES (?, ?, ?, NULL, NULL, NULL, 1)", (grades[cell][0], nb, cell))
            return grades[cell]

        def comment_row(cell):
            if cell not in comments:
                comments[cell] = ndb.new_id()
                conn.execute("INSERT INTO comment (id, notebook_id, cell_id, auto_comment, manual_comment) "
                             "VALUES (?, ?, ?, NULL, NULL)", (comments[cell], nb, cell))
            return comments[cell]

        def set_grade(cell, auto_score, flag):
            """``flag``: the new ``needs_manual_grade``, or ``None`` to keep it."""
            gid = grade_row(cell)[0]
            if flag is None:
                conn.execute("UPDATE grade SET auto_score = ? WHERE id = ?", (auto_score, gid))
            else:
                conn.execute("UPDATE grade SET auto_score = ?, needs_manual_grade = ? WHERE id = ?",
                             (auto_score, int(flag), gid))

        scores = cell_scores(rec, self.cells)
        for grade_id, points, _names in self.cells:
            score = float(scores.get(grade_id, 0.0))
            if score > float(points) + 1e-9:
                raise GradebookError(f"{lab} {sid}: cell {grade_id} would score {score:g} of {float(points):g} "
                                     "points (the checks and the notebook's points disagree: run course check)")
            cell = self._grade_cell[grade_id]
            manual = grade_row(cell)[1]
            # like nbgrader: an instructor's manual override stays and is marked for review
            set_grade(cell, score, (manual is not None) if (fresh or manual is None) else None)
        answers = rec.get("answers") or {}
        for grade_id, _points, _cell_type in self.manual:
            cell = self._grade_cell[grade_id]
            comment = comment_row(self._solution_cell[grade_id])
            text = answers.get(grade_id)
            if text is None or text.strip() in ("", TEXT_STUB, self.released.get(grade_id, TEXT_STUB).strip()):
                set_grade(cell, 0.0, False)
                conn.execute("UPDATE comment SET auto_comment = 'No response.' WHERE id = ?", (comment,))
            else:
                # a person grades it; a score given before is kept, and reviewed when the answer was resubmitted
                manual = grade_row(cell)[1]
                set_grade(cell, None, True if (fresh or manual is None) else None)
                conn.execute("UPDATE comment SET auto_comment = NULL WHERE id = ?", (comment,))
        penalty = None
        late = ndb.seconds_late(conn, sub)
        if late > 0:
            score = ndb.notebook_score(conn, nb)  # nbgrader's sum over the grades just set
            penalty = self.late.late_submission_penalty(sid, score, late)
            if penalty is not None:
                penalty = max(0.0, min(float(penalty), float(score)))
        conn.execute("UPDATE submitted_notebook SET late_submission_penalty = ? WHERE id = ?", (penalty, nb))

    def close(self):
        """Close the gradebook."""
        self.conn.close()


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
