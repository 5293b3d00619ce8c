"""The grading unit: one submission -> sandboxed execution -> checks in the grader -> result.

:class:`Grader` owns a :class:`~autograder.sandbox.Sandbox` (one zygote) and a lab's check
module; :meth:`Grader.grade` is thread-safe (one thread per worker slot). The student's
functions are called through :class:`RemoteStudent`, which restarts a fresh child when a call
or a cell kills the process (skipping a cell that hung or crashed), so one bad function or
cell costs only the checks it affects.
"""
from __future__ import annotations

import datetime as _dt
import os
import queue
import threading
import time
from pathlib import Path

from autograder import framework, plain, resume, runner
from autograder.results import CheckResult, SubmissionResult
from autograder.rules import LabRules
from autograder.sandbox import ChildDied, Limits, Sandbox
from autograder.submission_files import RefusedFile
from course.layout import CourseLayout

__all__ = ["Grader", "RemoteStudent", "grade_unit", "grade_task", "failure_record", "not_run_checks"]


class RemoteStudent:
    """A :class:`~autograder.framework.Student` whose functions run in a sandboxed child."""

    def __init__(self, sandbox, slot, limits, notebook_bytes, student_id, deadline):
        self.sandbox, self.slot, self.limits = sandbox, slot, limits
        self.notebook_bytes, self.student_id, self.deadline = notebook_bytes, student_id, deadline
        self.session = None
        self.skip = set()
        self.restarts = 0
        self.cell_errors = []
        self.notebook_error = None
        self.fatal = None          # why the notebook could not be run at all
        self.notes = []            # crashes and restarts, for the result message
        self.features = {}
        self.timeout = limits.call_timeout
        self.rules = LabRules()     # what graded functions may not call (set by the Grader)
        self._begun = None          # a session whose notebook was sent by begin()

    # --- lifecycle
    def begin(self):
        """Fork the child and send the notebook without waiting: its cells run while the caller grades
        another submission. :meth:`start` then waits for them (and restarts as usual). Returns self."""
        if self._begun is None:
            session = self.sandbox.spawn(self.slot, self.limits)
            try:
                session.send_run(self.notebook_bytes, self.student_id, self.skip, forbid=self.rules.all_patterns())
            except ChildDied:
                pass  # start() sees the session dead and reports it as it would have
            self._begun = session
        return self

    def start(self):
        """Execute the notebook (restarting around cells that hang or crash). Returns self."""
        while True:
            if time.monotonic() > self.deadline:
                self.fatal = {"status": "timeout", "message": "the submission ran out of its time limit"}
                return self
            session, begun, self._begun = self._begun, self._begun is not None, None
            if session is None:
                session = self.sandbox.spawn(self.slot, self.limits)
            try:
                if session.dead:
                    raise ChildDied(session.dead)
                if not begun:
                    session.send_run(self.notebook_bytes, self.student_id, self.skip,
                                     forbid=self.rules.all_patterns())
                ready = session.wait_ready()
            except ChildDied as exc:
                cell = session.current_cell
                if cell is not None and self.restarts < self.limits.restarts:
                    self.skip.add(cell)
                    self.restarts += 1
                    self.notes.append(f"cell {cell} was skipped: {exc.reason}")
                    continue
                status = "timeout" if exc.timed_out else "crashed"
                self.fatal = {"status": status, "message": exc.reason}
                return self
            self.session = session
            self.features = session.features
            self.notebook_error = ready["notebook_error"]
            skipped = [{"cell": c, "error": n} for c, n in zip(sorted(self.skip), self.notes)]
            self.cell_errors = sorted(ready["cell_errors"] + skipped, key=lambda e: (e["cell"] is None, e["cell"] or 0))
            return self

    def close(self):
        for session in (self.session, self._begun):
            if session is not None:
                session.close()
        self.session = self._begun = None

    # --- the Student protocol
    def set_call_timeout(self, seconds):
        self.timeout = min(float(seconds), self.limits.call_timeout)

    def call(self, name, *args, **kwargs):
        framework.note_call(name)
        if self.fatal:
            raise framework.StudentException(name, f"the notebook could not be run: {self.fatal['message']}")
        if self.session is None or self.session.dead:
            if self.restarts >= self.limits.restarts or time.monotonic() > self.deadline:
                raise framework.StudentException(name, "not run: the notebook's process had crashed earlier "
                                                       "and the restart budget is used up")
            self.restarts += 1
            self.start()
            if self.fatal or self.session is None:
                raise framework.StudentException(name, "the notebook's process could not be restarted")
        try:
            args_tree = plain.to_plain(list(args))
            kwargs_tree = plain.to_plain(dict(kwargs))
        except plain.PlainError as exc:  # a check passed something odd: the check's bug, not the student's
            raise RuntimeError(f"check inputs are not plain data: {exc}") from None
        timeout = max(0.05, min(self.timeout, self.deadline - time.monotonic()))
        try:
            status, value = self.session.call(name, args_tree, kwargs_tree, timeout,
                                              forbid=self.rules.patterns_for(name))
        except ChildDied as exc:
            self.notes.append(exc.reason)
            if exc.timed_out:
                raise framework.CallTimeout(name, f"no result after {timeout:g} s") from None
            raise framework.StudentException(name, exc.reason) from None
        if status != "ok":
            runner.raise_for(name, status, value)
        try:
            return plain.from_plain(value)
        except plain.PlainError as exc:
            raise framework.WrongType(name, str(exc)) from None


def start_sandbox(lab, root, *, use_bwrap=None, hide=()):
    """Start the sandbox (its zygote) that grades ``lab``: the lab's folder visible, the instructor's paths hidden.

    Parameters
    ----------
    lab : str
    root : Path
        Course folder.
    use_bwrap : bool or None, optional
        ``None`` uses bubblewrap when installed.
    hide : list of Path, optional
        Folders hidden besides the instructor paths of :class:`~course.layout.CourseLayout`.

    Returns
    -------
    autograder.sandbox.Sandbox
        Started; its zygote imports the libraries in the background (``wait_ready`` waits for it).
    """
    root = Path(root).resolve()
    hidden = CourseLayout(root).instructor_paths() + [Path(h) for h in hide]
    return Sandbox(labs_dir=root / "labs" / lab, hide=hidden, use_bwrap=use_bwrap)


class Grader:
    """Grades submissions of one lab in sandboxed children of one zygote.

    Parameters
    ----------
    lab : str
    root : Path, optional
        Course folder (checks, solutions, labs); default :func:`autograder.runner.course_root`.
    jobs : int, optional
        Worker slots (concurrent children).
    limits : Limits, optional
    use_bwrap : bool or None, optional
        ``None`` uses bubblewrap when installed.
    hide : list of Path, optional
        Extra folders that must not be visible inside the sandbox (submissions, output).
    """

    def __init__(self, lab, root=None, *, jobs=None, limits=None, use_bwrap=None, hide=(), sandbox=None,
                 slot_base=0, owns_sandbox=None):
        self.lab = lab
        self.root = Path(root or runner.course_root()).resolve()
        self.limits = limits or Limits()
        self.jobs = max(1, int(jobs or os.cpu_count() or 1))
        self._owns_sandbox = sandbox is None if owns_sandbox is None else bool(owns_sandbox)
        # the zygote starts first: its imports run while this process loads the checks
        self.sandbox = sandbox or start_sandbox(lab, self.root, use_bwrap=use_bwrap, hide=hide)
        try:
            self.module = runner.load_checks(lab, self.root)
        except BaseException:
            if self._owns_sandbox:
                self.sandbox.close()
            raise
        self.max_score = runner.max_score(self.module)
        from autograder import gradebook

        # what grades this lab, stamped on every result so that resume (and the batch) can tell
        self.checks_version = gradebook.lab_checks_version(self.root, lab, self.module)
        self.rules = LabRules.of(self.module)
        self.rules.validate()  # a wrong declaration stops grading here, before any submission
        self.sandbox.prepare(self.rules.all_patterns())
        import scipy.optimize  # noqa: F401  (used by expect_close(sort="complex"); import while the zygote starts)
        self._slots = queue.Queue()
        for i in range(self.jobs):
            self._slots.put(slot_base + i)
        self._pending = None  # a RemoteStudent begun for the next submission (see grade)
        self._restart_lock = threading.Lock()

    def close(self):
        self.discard_pending()
        if self._owns_sandbox:
            self.sandbox.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _ensure_sandbox(self):
        with self._restart_lock:
            if not self.sandbox.alive():
                old = self.sandbox
                self.sandbox = Sandbox(labs_dir=old.labs_dir, hide=old.hide, use_bwrap=old.use_bwrap)
                self.sandbox.prepare(self.rules.all_patterns())

    def grade(self, student_id, notebook_bytes, notebook_name=None, following=None):
        """Grade one submission; never raises. Returns the result record (see docs/architecture.md).

        ``following``, ``(student_id, notebook_bytes)`` of the submission this caller grades next
        (a pool worker knows it): once this notebook's cells have run, the next one's child is
        forked in a second slot and runs its cells while this one's checks run. The next call
        with that submission takes it up; any other call discards it. Only for a caller that
        grades one submission at a time (the begun one is this Grader's, not a thread's).
        """
        student, self._pending = self._pending, None
        if student is not None and not (student.student_id == str(student_id)
                                        and student.notebook_bytes is notebook_bytes):
            self._discard(student)
            student = None
        slot = student.slot if student is not None else self._slots.get()
        try:
            self._ensure_sandbox()
            if student is not None and student.sandbox is not self.sandbox:  # begun in a zygote that died
                student.close()
                student = None
            rec = self._grade(slot, str(student_id), notebook_bytes, notebook_name, student, following)
        except Exception as exc:  # the grader's own failure: say so, never lose the batch
            why = f"internal grader error: {type(exc).__name__}: {exc}"
            rec = self._record(student_id, notebook_name, self._not_run(why), [], time.perf_counter(), {},
                               fatal={"status": "error", "message": why})
        finally:
            self._slots.put(slot)
        # what was graded: the batch checks these before it records the result, and resumes on them
        # a refused file (a link, a FIFO) was never read: it has no content to hash
        rec["submission_sha256"] = resume.content_hash(notebook_bytes if isinstance(notebook_bytes, bytes) else None)
        rec["checks_version"] = self.checks_version
        return rec

    def _not_run(self, reason):
        return not_run_checks(self.module, reason)

    def _begin_next(self, following):
        """Fork the child of the submission graded next and send it its notebook (see :meth:`grade`)."""
        sid, data = following
        if not isinstance(data, bytes) or len(data) > self.limits.max_notebook_mb * (1 << 20):
            return  # graded without a child
        try:
            slot = self._slots.get_nowait()
        except queue.Empty:
            return  # no second slot (one per concurrent child): the next one starts when it is graded
        student = RemoteStudent(self.sandbox, slot, self.limits, data, str(sid),
                                time.monotonic() + self.limits.submission_timeout)
        student.rules = self.rules
        try:
            student.begin()
        except Exception:
            self._discard(student)
            return
        self._pending = student

    def _discard(self, student):
        student.close()
        self._slots.put(student.slot)

    def discard_pending(self):
        """Stop the child begun for a next submission that will not be graded here."""
        student, self._pending = self._pending, None
        if student is not None:
            self._discard(student)

    def _grade(self, slot, student_id, notebook_bytes, notebook_name, student=None, following=None):
        t0 = time.perf_counter()
        lim = self.limits
        if notebook_bytes is None:
            return self._record(student_id, notebook_name, self._not_run("no notebook was submitted"), [], t0, {},
                                notebook_error="no notebook was submitted")
        if isinstance(notebook_bytes, RefusedFile):  # a link or special file in the submissions folder
            why = str(notebook_bytes)
            return self._record(student_id, notebook_name, self._not_run(f"not graded: {why}"), [], t0, {},
                                notebook_error=why)
        if len(notebook_bytes) > lim.max_notebook_mb * (1 << 20):
            why = f"the notebook is larger than {lim.max_notebook_mb:g} MB"
            return self._record(student_id, notebook_name, self._not_run(why), [], t0, {}, notebook_error=why)
        if student is None:
            student = RemoteStudent(self.sandbox, slot, lim, notebook_bytes, student_id,
                                    time.monotonic() + lim.submission_timeout)
            student.rules = self.rules
        else:
            # begun while the previous submission was graded: its time limit counts from now (its
            # cells are bounded by the notebook's own limit, counted from when they were sent)
            student.deadline = time.monotonic() + lim.submission_timeout
        try:
            student.start()
            if following is not None:
                self._begin_next(following)
            if student.notebook_error:
                checks = self._not_run(f"not graded: {student.notebook_error}")
                return self._record(student_id, notebook_name, checks, [], t0, student.features,
                                    notebook_error=student.notebook_error)
            if student.fatal:
                checks = self._not_run(f"not run: {student.fatal['message']}")
            else:
                checks = framework.run_checks(self.module, student, lab=self.lab, student_id=student_id)
            return self._record(student_id, notebook_name, checks, student.cell_errors, t0, student.features,
                                fatal=student.fatal, notes=student.notes)
        finally:
            student.close()

    def _record(self, student_id, notebook_name, checks, cell_errors, t0, features, *, notebook_error=None,
                fatal=None, notes=()):
        return SubmissionResult.build(
            self.lab, student_id, checks, cell_errors, notebook_error=notebook_error, fatal=fatal, notes=notes,
            max_score=self.max_score, notebook=notebook_name, sandbox=self.sandbox.kind, sandbox_detail=features,
            seconds=round(time.perf_counter() - t0, 3),
            graded_at=_dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"))


# --------------------------------------------------------------------------------------------
# dask scale-out: each worker process keeps one Grader per (lab, root, options)
# --------------------------------------------------------------------------------------------

_GRADERS = {}
_GRADERS_LOCK = threading.Lock()


def not_run_checks(module, reason):
    """Return a "not run" record for every check of ``module`` (all worth 0 points).

    Parameters
    ----------
    module : module
        A check module.
    reason : str
        Why the checks did not run (shown to the student).

    Returns
    -------
    list of CheckResult
    """
    return [CheckResult.not_run(fn.__check__, reason) for fn in framework.checks_of(module)]


def failure_record(lab, module, student_id, notebook_name, message, *, sha256="", checks_version=""):
    """The result of a submission the grading machinery (not the student) failed to grade.

    Its status is ``"error"``: it scores 0 now and is graded again by the next ``course grade`` run.

    Parameters
    ----------
    lab : str
    module : module
        The lab's check module.
    student_id : str
    notebook_name : str or None
    message : str
    sha256, checks_version : str, optional

    Returns
    -------
    dict
        A result record.
    """
    checks = not_run_checks(module, f"not graded: {message}")
    return SubmissionResult.build(
        lab, student_id, checks, fatal={"status": "error", "message": message}, max_score=runner.max_score(module),
        notebook=notebook_name, sandbox="none", sandbox_detail={}, seconds=0.0,
        graded_at=_dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        submission_sha256=sha256, checks_version=checks_version)


def grade_task(lab, root, student_id, notebook_bytes, notebook_name=None, limits=None, use_bwrap=None, jobs=2):
    """Run :func:`grade_unit` on a dask worker and report a failure of the worker itself as data.

    A worker that cannot grade (its kit has no checks for the lab, its sandbox cannot start...) must
    cost only the submissions it was given, which the batch sends to another worker.

    Parameters
    ----------
    lab, root, student_id, notebook_bytes, notebook_name, limits, use_bwrap, jobs
        As :func:`grade_unit`.

    Returns
    -------
    tuple
        ``("ok", result)`` or ``("worker error", worker address, message)``.
    """
    try:
        return ("ok", grade_unit(lab, root, student_id, notebook_bytes, notebook_name, limits, use_bwrap, jobs))
    except Exception as exc:
        try:
            from distributed import get_worker

            address = get_worker().address
        except Exception:
            address = None
        return ("worker error", address, f"{type(exc).__name__}: {exc}")


def grade_unit(lab, root, student_id, notebook_bytes, notebook_name=None, limits=None, use_bwrap=None, jobs=2):
    """Grade one submission with this process's cached :class:`Grader` (used by dask workers).

    Parameters
    ----------
    lab, root : str
    student_id : str
    notebook_bytes : bytes or None
    notebook_name : str, optional
    limits : dict, optional
        :class:`~autograder.sandbox.Limits` fields.
    use_bwrap : bool or None, optional
    jobs : int, optional
        Slots of the worker's grader.

    Returns
    -------
    dict
        The result record.
    """
    # a changed check module (new mtime) gets a new grader: a long-lived worker never grades with old checks
    path = Path(root) / "autograder" / "checks" / f"{lab}.py"
    stamp = path.stat().st_mtime_ns if path.is_file() else None
    key = (lab, str(root), repr(sorted((limits or {}).items())), use_bwrap, stamp)
    with _GRADERS_LOCK:
        grader = _GRADERS.get(key)
        if grader is None:
            grader = Grader(lab, root, jobs=jobs, limits=Limits(**(limits or {})), use_bwrap=use_bwrap)
            _GRADERS[key] = grader
    return grader.grade(student_id, notebook_bytes, notebook_name)


def close_cached_graders():
    """Stop the zygotes of :func:`grade_unit` (called at worker shutdown and by tests)."""
    with _GRADERS_LOCK:
        for g in _GRADERS.values():
            g.close()
        _GRADERS.clear()
