"""Batch grading: ``course grade LAB SUBMISSIONS --out DIR``.

Every submission becomes ``DIR/results/<id>.json`` (by atomic rename), stamped with what was
graded (the submission's hash and timestamp, the checks' version: :mod:`autograder.resume`); the
other outputs -- ``DIR/grades.csv``, ``DIR/feedback/<id>.html`` and an nbgrader gradebook -- are
derived from the result files, so a run killed at any moment and started again grades only what
is new or changed and then brings the derived files up to date. When the submissions are an
nbgrader course's ``submitted/`` folder, the course's ``gradebook.db``, ``autograded/`` and
``feedback/`` are written as nbgrader would (:mod:`autograder.gradebook`, :mod:`autograder.outputs`).
The submissions are graded by the worker pool of :mod:`autograder.pool`.
Student ids are data: they name files and database rows, and are never passed to a shell.
"""
from __future__ import annotations

import contextlib
import csv
import html
import io
import json
import os
import re
import sys
import tempfile
import threading
import time
from pathlib import Path

from autograder.pool import _dispatch, _fork_workers, _name, _run_dask

__all__ = ["list_submissions", "grade_batch", "write_atomic", "render_feedback", "write_grades_csv",
           "sync_gradebook", "load_results", "CSV_COLUMNS"]

CSV_COLUMNS = ["student_id", "lab", "score", "max_score", "manual_max_score", "status", "message", "sandbox",
               "seconds", "notebook", "timestamp", "graded_at"]
_TMP_PREFIX = ".~tmp-"
_MAX_READ = 64 << 20


def _umask():
    mask = os.umask(0o077)
    os.umask(mask)
    return mask


_UMASK = _umask()


def write_atomic(path, data):
    """Write bytes to ``path`` through a temporary file in the same folder and ``os.replace``.

    The file gets the permissions of a file created normally (``0o666`` less the umask), not the
    private ``0o600`` of a temporary file, so the instructor's group can read grades and feedback.
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=_TMP_PREFIX, dir=path.parent)
    try:
        os.fchmod(fd, 0o666 & ~_UMASK)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def _file_stem(student_id):
    """The file name used for a student id: the id itself when the file system allows it."""
    if student_id and len(student_id.encode("utf-8", "surrogateescape")) <= 200 and "/" not in student_id \
            and "\x00" not in student_id and student_id not in (".", "..") and not student_id.startswith(_TMP_PREFIX):
        return student_id
    import hashlib

    digest = hashlib.sha256(student_id.encode("utf-8", "surrogateescape")).hexdigest()[:16]
    return f"id-{digest}"


def list_submissions(folder, lab):
    """Find submissions: ``<id>/<LAB>/<nb>.ipynb`` (nbgrader layout) or ``<id>.ipynb`` (flat).

    Parameters
    ----------
    folder : Path
    lab : str

    Returns
    -------
    list of (str, Path or None)
        ``(student_id, notebook path)``, sorted by id; ``None`` when a student folder holds no notebook.
    """
    folder = Path(folder)
    found = {}
    # Links and special files are listed, not skipped: reading them is refused with a message
    # (autograder.submission_files), so the student gets a result that says why.
    for entry in sorted(os.scandir(folder), key=lambda e: e.name):
        if entry.name in (".ipynb_checkpoints", ".git") or entry.name.startswith(_TMP_PREFIX):
            continue
        if entry.is_symlink() and not entry.name.endswith(".ipynb"):
            found[entry.name] = Path(entry.path) / lab / f"{lab}.ipynb"  # a linked student folder
        elif entry.is_dir(follow_symlinks=False):
            lab_dir = Path(entry.path) / lab
            if lab_dir.is_symlink():
                found[entry.name] = lab_dir / f"{lab}.ipynb"
                continue
            if not lab_dir.is_dir():
                continue
            notebooks = sorted(Path(e.path) for e in os.scandir(lab_dir)
                               if e.name.endswith(".ipynb") and not e.is_dir(follow_symlinks=False))
            preferred = [p for p in notebooks if p.stem == lab]
            found[entry.name] = (preferred or notebooks or [None])[0]
        elif entry.name.endswith(".ipynb"):
            found.setdefault(entry.name[: -len(".ipynb")], Path(entry.path))
    return sorted(found.items())


def load_results(out, lab=None):
    """Return ``{student_id: result}`` for every complete result file in ``out/results``."""
    results = {}
    folder = Path(out) / "results"
    if not folder.is_dir():
        return results
    for path in folder.glob("*.json"):
        if path.name.startswith(_TMP_PREFIX):
            continue
        try:
            rec = json.loads(path.read_text(encoding="utf-8", errors="surrogateescape"))
        except (OSError, ValueError):
            continue
        if isinstance(rec, dict) and isinstance(rec.get("student_id"), str) and (lab is None or rec.get("lab") == lab):
            results[rec["student_id"]] = rec
    return results


# --------------------------------------------------------------------------------------------
# derived outputs (the gradebook: autograder/gradebook.py; nbgrader's folders: autograder/outputs.py)
# --------------------------------------------------------------------------------------------

def render_feedback(result, submitted=None):
    """Return the HTML feedback page of one result (see :func:`autograder.outputs.render_feedback`).

    Examples
    --------
    >>> page = render_feedback({"student_id": "<b>x</b>", "lab": "lab1", "score": 1, "max_score": 2,
    ...                         "status": "graded", "message": "1/2 points", "checks": []})
    >>> "<b>x</b>" in page
    False
    """
    from autograder import outputs

    return outputs.render_feedback(result, submitted)


def write_grades_csv(out, results):
    """Rewrite ``out/grades.csv`` (atomically) from the result records, sorted by student id."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    for sid in sorted(results):
        rec = results[sid]
        writer.writerow({k: rec.get(k, "") for k in CSV_COLUMNS})
    write_atomic(Path(out) / "grades.csv", buf.getvalue().encode("utf-8", "surrogateescape"))


def sync_gradebook(out, lab, results, cells_spec, only=None):
    """Record scores in nbgrader's ``out/gradebook.db`` (see :func:`autograder.gradebook.sync_gradebook`).

    Parameters
    ----------
    out : Path
    lab : str
    results : dict
        ``{student_id: result}``.
    cells_spec : tuple
        :func:`autograder.gradebook.lab_cells`.
    only : iterable of str, optional
        Limit to these student ids.
    """
    from autograder import gradebook

    gradebook.sync_gradebook(Path(out) / "gradebook.db", lab, results, cells_spec, only)


# --------------------------------------------------------------------------------------------
# the batch
# --------------------------------------------------------------------------------------------

def _progress(total, initial, enabled):
    try:
        from tqdm import tqdm

        return tqdm(total=total, initial=initial, unit="nb", desc="grading", disable=not enabled, file=sys.stderr,
                    dynamic_ncols=True)
    except ImportError:  # pragma: no cover
        return None


def _nbgrader_course(submissions):
    """The nbgrader course folder when ``submissions`` is its ``submitted/`` folder, else ``None``."""
    parent = submissions.parent
    if submissions.name == "submitted" and ((parent / "nbgrader_config.py").is_file()
                                           or (parent / "gradebook.db").is_file()):
        return parent
    return None


def grade_batch(lab, submissions, out, *, root=None, jobs=None, scheduler=None, limits=None, use_bwrap=None,
                progress=True, log=print, force=False, students=(), course=None):
    """Grade every submission of ``lab`` in ``submissions`` into ``out`` (resumable).

    A submission is graded again when its content, its timestamp or the lab's checks changed since
    its result was written (see :mod:`autograder.resume`); ``force`` and ``students`` regrade on demand.

    Parameters
    ----------
    lab : str
    submissions : Path
        nbgrader's ``submitted/`` folder or a flat folder of ``<student>.ipynb``.
    out : Path
    root : Path, optional
        Course folder (checks, solutions, labs).
    jobs : int, optional
        Concurrent children (default: all cores).
    scheduler : str, optional
        dask.distributed scheduler address; the grading units then run on its workers.
    limits : autograder.sandbox.Limits, optional
    use_bwrap : bool or None, optional
    progress : bool, optional
        Show a tqdm progress bar on stderr.
    log : callable, optional
    force : bool, optional
        Regrade every submission.
    students : iterable of str, optional
        Regrade these students' submissions.
    course : Path or None, optional
        nbgrader course folder: its ``gradebook.db`` gets the scores and its ``autograded/`` and
        ``feedback/`` folders the notebooks and pages. Default: the parent of ``submissions`` when
        that is a course's ``submitted/`` folder.

    Returns
    -------
    dict
        ``{"graded": n, "skipped": n_unchanged, "reasons": {reason: n}, "results": {id: result},
        "lost": [ids], "rejected": [ids]}``.

    Raises
    ------
    autograder.discovery.SubmissionLayoutError
        The folder holds no submission of ``lab`` (or is one level too deep).
    autograder.resume.OutFolderError
        ``out`` holds another lab's results.
    """
    from autograder import discovery, gradebook, resume, runner
    from autograder.sandbox import Limits
    from autograder.submission_files import RefusedFile, read_submission_file

    root = Path(root or runner.course_root()).resolve()
    submissions, out = Path(submissions).resolve(), Path(out).resolve()
    limits = limits or Limits()
    cap = int(limits.max_notebook_mb * (1 << 20))
    subs = discovery.find_submissions(submissions, lab, root, lister=list_submissions)
    course = Path(course).resolve() if course else _nbgrader_course(submissions)
    resume.claim_out(out, lab)
    for sub in ("results", "feedback"):
        (out / sub).mkdir(parents=True, exist_ok=True)
    for stale in list((out / "results").glob(_TMP_PREFIX + "*")) + list((out / "feedback").glob(_TMP_PREFIX + "*")):
        stale.unlink(missing_ok=True)
    wanted = set(students or ())
    unknown = sorted(wanted - {sid for sid, _ in subs})
    if unknown:
        raise discovery.SubmissionLayoutError(f"no {lab} submission of {', '.join(unknown)} in {submissions}")
    early = None
    if subs and not scheduler:
        from autograder.grading import start_sandbox

        # the zygote first: its imports (seconds) run while this process loads the checks and plans the work
        early = start_sandbox(lab, root, use_bwrap=use_bwrap, hide=[submissions, out] + (
            [course / d for d in ("gradebook.db", "autograded", "feedback")] if course else []))
    try:
        module = runner.load_checks(lab, root)
        spec = gradebook.lab_cells(root, lab, module)
        version = gradebook.lab_checks_version(root, lab, module)
        results = load_results(out, lab)
        todo, reasons, planned = [], {}, {}
        for sid, path in subs:
            sha = resume.file_hash(path, cap)
            stamp = resume.read_timestamp(path)
            planned[sid] = (sha, stamp)
            reason = resume.regrade_reason(results.get(sid), sha256=sha, timestamp=stamp, version=version,
                                           forced=force or sid in wanted)
            if reason is not None:
                todo.append((sid, path))
                reasons[reason] = reasons.get(reason, 0) + 1
            note = discovery.notebook_warning(sid, path, lab)
            if note:
                log(f"{sid}: {note}")
        grader = None
        if todo and early is not None:
            from autograder.grading import Grader

            grader = Grader(lab, root, jobs=jobs, limits=limits, sandbox=early, owns_sandbox=True)
        elif early is not None:
            early.close(now=True)  # every submission unchanged: nothing to grade
    except BaseException:
        if early is not None:
            early.close(now=True)
        raise
    skipped = len(subs) - len(todo)
    if skipped:
        log(f"resuming: {skipped} of {len(subs)} submissions unchanged since they were graded")

    def load(path):
        if path is None:
            return None
        try:
            return read_submission_file(submissions, path.relative_to(submissions),
                                        limit=cap)
        except RefusedFile as exc:  # graded as invalid with this message (autograder.grading)
            return exc
        except OSError:
            return b""

    workers = []
    if grader is not None and grader.jobs > 1:
        # one grading process per job, all sharing the zygote: the checks run on every core
        workers = _fork_workers(grader, lab, root, limits, load)
    # derived files of results written before an interruption; the gradebook (slow to open) is
    # brought up to date in the background while the zygote imports its libraries
    write_grades_csv(out, results)
    todo_ids = {sid for sid, _ in todo}
    from autograder import outputs

    released = _released_notebook(root, lab, spec[0])
    db, gb_kwargs = out / "gradebook.db", {"released": outputs.written_answers(released)}
    if course is not None:
        config = gradebook.course_config(course / "nbgrader_config.py"
                                         if (course / "nbgrader_config.py").is_file() else None)
        db = course / "gradebook.db"
        gb_kwargs.update(course_id=str(config.CourseDirectory.get("course_id", "")) or "",
                         config=config)  # its late-submission plugin is made at the first late submission
    gb_thread = gradebook.GradebookThread(db, lab, spec, [results[sid] for sid, _ in subs
                                                          if sid in results and sid not in todo_ids], **gb_kwargs)
    gb_thread.start()
    if grader is not None:
        try:
            grader.sandbox.wait_ready()  # the workers and the gradebook got ready meanwhile
        except RuntimeError:
            for _pid, conn in workers:
                conn.close()
            gb_thread.finish()
            raise
    bar = _progress(len(subs), skipped, progress)
    lock = threading.Lock()
    new, rejected = [], []
    paths = dict(subs)
    csv_clock = [0.0]

    def record(result, expected=None):
        sid = result.get("student_id")
        why = _mismatch(result, sid if expected is None else expected, lab, version)
        if why:
            # never file one submission's result under another: keep the submission as not graded
            from autograder.grading import failure_record

            sid = sid if expected is None else expected
            log(f"{sid}: a result was rejected ({why}); it will be graded again")
            with lock:
                rejected.append(sid)
            result = failure_record(lab, module, sid, _name(paths.get(sid)), f"result rejected: {why}",
                                    checks_version=version)
        sha, stamp = planned.get(sid, ("", None))
        result["timestamp"] = stamp
        result["manual_max_score"] = float(sum(m[1] for m in spec[2]))
        submitted = _outputs_for(result, paths.get(sid), load, sha)
        if submitted is not None:
            from autograder import outputs

            result["answers"] = outputs.written_answers(submitted)
        stem = _file_stem(sid)
        data = json.dumps(result, indent=1, ensure_ascii=False, allow_nan=False).encode("utf-8", "surrogateescape")
        write_atomic(out / "results" / f"{stem}.json", data)
        page = render_feedback(result, submitted).encode("utf-8", "surrogateescape")
        write_atomic(out / "feedback" / f"{stem}.html", page)
        if course is not None:
            _write_course_outputs(course, lab, spec, result, submitted, released, paths.get(sid), page, log)
        with lock:
            results[sid] = result
            new.append(sid)
            gb_thread.queue.put(result)
            if bar is not None:
                bar.update(1)
            if time.monotonic() - csv_clock[0] > 1.0:  # a crash leaves a grades.csv at most a second old
                write_grades_csv(out, results)
                csv_clock[0] = time.monotonic()

    lost = []
    if todo:
        if scheduler:
            lost = _run_dask(scheduler, lab, root, todo, load, record, limits, use_bwrap, jobs, module, version, log)
        elif workers:
            lost = _dispatch(workers, todo, record)
        else:
            with grader:
                for sid, path in todo:
                    record(grader.grade(sid, load(path), _name(path)), sid)
    if grader is not None:
        grader.close()
    if bar is not None:
        bar.close()
    try:
        gb_thread.finish()
        gb_error = None
    except Exception as exc:  # the result files are complete: write what derives from them, then say so
        gb_error = exc
    write_grades_csv(out, results)
    from autograder import lms, report

    report.write_report(out, lab, {sid: results[sid] for sid, _ in subs if sid in results})
    if gb_error is not None:
        raise gradebook.GradebookError(f"the gradebook {db} was not updated: {gb_error}") from gb_error
    lms.write_lms_csv(db, (course or out) / "grades-lms.csv")
    if lost:
        log(f"{len(lost)} submission(s) were not graded because a grading process died; run again to grade them")
    return {"graded": len(new), "skipped": skipped, "reasons": reasons, "results": results, "lost": lost,
            "rejected": rejected}


def _mismatch(result, student_id, lab, version):
    """Why ``result`` is not the result of ``student_id``'s ``lab`` graded with checks ``version`` (or ``None``)."""
    if not isinstance(result, dict):
        return "not a result record"
    if result.get("student_id") != student_id:
        return f"it is for student {result.get('student_id')!r}"
    if result.get("lab") != lab:
        return f"it is for {result.get('lab')!r}"
    if result.get("checks_version") not in (version, "") and result.get("status") != "error":
        return f"it was graded with other checks ({result.get('checks_version')} instead of {version})"
    return None


def _released_notebook(root, lab, nb_name):
    from autograder import runner

    path = Path(root) / "labs" / lab / f"{nb_name}.ipynb"
    try:
        return runner.read_notebook(path)
    except Exception:
        return {"cells": [], "metadata": {}}


def _outputs_for(result, path, load, sha):
    """The submitted notebook a result was graded from (``None`` when it changed or is unreadable)."""
    from autograder import resume, runner

    if path is None:
        return None
    data = load(path)
    if data is None or (result.get("submission_sha256") and resume.content_hash(data) != result["submission_sha256"]):
        return None
    try:
        return runner.read_notebook(data)
    except Exception:
        return None


def _copy_plain(src_dir, dest_dir, names):
    from autograder.submission_files import RefusedFile, read_submission_file

    for name in names:
        try:  # the student's own regular file only (autograder.submission_files)
            data = read_submission_file(Path(src_dir), name, limit=4096)[:4096]
        except (RefusedFile, OSError):
            continue
        write_atomic(Path(dest_dir) / name, data)


def _write_course_outputs(course, lab, spec, result, submitted, released, path, page, log):
    """``autograded/<id>/<lab>/`` in the nbgrader course, as ``nbgrader autograde`` leaves it (autograder.outputs).

    nbgrader's feedback of an earlier grading of this submission is removed: ``nbgrader generate_feedback``
    then writes the page again, with the new scores and the manual grades and comments from formgrader.
    """
    import shutil

    from autograder import outputs

    sid = result["student_id"]
    if _file_stem(sid) != sid:
        log(f"{sid!r}: not a usable folder name; no autograded notebook written for nbgrader")
        return
    nb_name = spec[0]
    auto_dir = course / "autograded" / sid / lab
    auto_dir.mkdir(parents=True, exist_ok=True)
    if submitted is not None:
        text = outputs.autograded_notebook(submitted, released, result, spec[1])
        write_atomic(auto_dir / f"{nb_name}.ipynb", text.encode("utf-8", "surrogateescape"))
    if path is not None:
        _copy_plain(Path(path).parent, auto_dir, outputs.COPIED_FILES)
    stale = course / "feedback" / sid / lab
    if stale.is_dir() and not stale.is_symlink():
        shutil.rmtree(stale)
