"""Batch grading: ``course grade LAB SUBMISSIONS --out DIR``.

Every submission becomes ``DIR/results/<id>.json`` (written once, by atomic rename); the other
outputs -- ``DIR/grades.csv``, ``DIR/feedback/<id>.html`` and nbgrader's ``DIR/gradebook.db`` --
are derived from the result files, so a run killed at any moment and started again grades only
what has no result yet and then brings the derived files up to date. Student ids are data: they
name files and database rows, and are never passed to a shell.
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

__all__ = ["list_submissions", "grade_batch", "write_atomic", "render_feedback", "write_grades_csv",
           "sync_gradebook", "load_results", "CSV_COLUMNS"]

CSV_COLUMNS = ["student_id", "lab", "score", "max_score", "status", "message", "sandbox", "seconds", "notebook",
               "graded_at"]
_TMP_PREFIX = ".~tmp-"
_MAX_READ = 64 << 20


def write_atomic(path, data):
    """Write bytes to ``path`` through a temporary file in the same folder and ``os.replace``."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=_TMP_PREFIX, dir=path.parent)
    try:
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


def _read_capped(path, limit):
    with open(path, "rb") as fh:
        return fh.read(limit + 1)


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
# derived outputs
# --------------------------------------------------------------------------------------------

def render_feedback(result):
    """Return the HTML feedback page of one result (every text escaped; no solution code, no hidden values).

    Examples
    --------
    >>> page = render_feedback({"student_id": "<b>x</b>", "lab": "lab1", "score": 1, "max_score": 2,
    ...                         "status": "graded", "message": "1/2 points", "checks": []})
    >>> "<b>x</b>" in page
    False
    """
    e = lambda v: html.escape(str(v), quote=True)  # noqa: E731
    rows = []
    for c in result.get("checks", []):
        ok = c.get("passed")
        rows.append(
            f"<tr class=\"{'pass' if ok else 'fail'}\"><td>{e(c.get('name'))}{' (hidden)' if c.get('hidden') else ''}</td>"
            f"<td>{e(', '.join(c.get('functions', [])))}</td><td>{e(format(c.get('points', 0), 'g'))}/"
            f"{e(format(c.get('max_points', 0), 'g'))}</td><td>{'passed' if ok else e(c.get('status'))}</td>"
            f"<td>{e(c.get('message', ''))}</td></tr>")
    cells = "".join(f"<li>cell {e(x.get('cell'))}: {e(x.get('error'))}</li>" for x in result.get("cell_errors", []))
    return (
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
        f"<title>Feedback: {e(result.get('lab'))} for {e(result.get('student_id'))}</title>"
        "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto}td,th{border:1px solid #ccc;"
        "padding:.3em;vertical-align:top}table{border-collapse:collapse}.pass td{background:#eef8ee}"
        ".fail td{background:#fbeeee}</style></head><body>\n"
        f"<h1>{e(result.get('lab'))}: {e(format(result.get('score', 0), 'g'))} / "
        f"{e(format(result.get('max_score', 0), 'g'))} points</h1>\n"
        f"<p>Student: {e(result.get('student_id'))}. Status: {e(result.get('status'))}. {e(result.get('message'))}</p>\n"
        "<table><tr><th>check</th><th>function</th><th>points</th><th>result</th><th>message</th></tr>\n"
        + "\n".join(rows) + "\n</table>\n"
        + (f"<h2>Cells that raised errors</h2><ul>{cells}</ul>\n" if cells else "")
        + "</body></html>\n")


def write_grades_csv(out, results):
    """Rewrite ``out/grades.csv`` (atomically) from the result records, sorted by student id."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    for sid in sorted(results):
        rec = results[sid]
        writer.writerow({k: rec.get(k, "") for k in CSV_COLUMNS})
    write_atomic(Path(out) / "grades.csv", buf.getvalue().encode("utf-8", "surrogateescape"))


def _grade_cells(root, lab, module):
    """``(notebook name, [(grade_id, points, functions)])`` from the instructor notebook's test cells."""
    from autograder import course_check, framework, runner

    sol = Path(root) / "solutions" / lab
    paths = sorted(sol.glob("*.ipynb")) if sol.is_dir() else []
    preferred = [p for p in paths if p.stem == lab] or paths
    if preferred:
        nb = runner.read_notebook(preferred[0])
        cells = course_check._test_cell_functions(nb)
        if cells:
            return preferred[0].stem, cells
    names = sorted({n for f in framework.checks_of(module) for n in f.__check__.functions})
    return lab, [("autograder", runner.max_score(module), names)]


def _cell_scores(result, cells):
    scores = {}
    for grade_id, _points, names in cells:
        scores[grade_id] = sum(c.get("points", 0.0) for c in result.get("checks", [])
                               if set(c.get("functions", [])) & set(names))
    return scores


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
        try:
            from alembic.config import Config
            from alembic.script import ScriptDirectory

            cfg = Config()
            cfg.set_main_option("script_location", os.path.join(os.path.dirname(nbgrader.__file__), "alembic"))
            return ScriptDirectory.from_config(cfg).get_current_head()
        except Exception:
            return original()

    head._inprocess = True
    api.get_alembic_version = head


class GradebookWriter:
    """Writes scores into nbgrader's ``out/gradebook.db`` through nbgrader's API, from one thread.

    Opening a gradebook is slow (nbgrader checks the schema), so one writer stays open for a
    whole run; :meth:`write` is idempotent (it sets each grade cell's score).
    """

    def __init__(self, out, lab, cells_spec):
        from nbgrader.api import Gradebook, MissingEntry

        # nbgrader runs the `alembic` script of its own environment when it creates a database
        bindir = str(Path(sys.executable).parent)
        if bindir not in os.environ.get("PATH", "").split(os.pathsep):
            os.environ["PATH"] = bindir + os.pathsep + os.environ.get("PATH", "")
        _use_inprocess_alembic_head()
        self.lab, (self.nb_name, self.cells) = lab, cells_spec
        self._missing = MissingEntry
        with self._quiet():
            self.gb = Gradebook(f"sqlite:///{Path(out).resolve() / 'gradebook.db'}")
            self.gb.update_or_create_assignment(lab)
            self.gb.update_or_create_notebook(self.nb_name, lab)
            for grade_id, points, _names in self.cells:
                self.gb.update_or_create_grade_cell(grade_id, self.nb_name, lab, max_score=float(points),
                                                    cell_type="code")
            self.gb.db.commit()

    @staticmethod
    @contextlib.contextmanager
    def _quiet():
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # nbgrader's SQLAlchemy use warns about its own sessions
            yield

    def write(self, results):
        """Record every result in ``results`` (a list of result records) and commit."""
        gb, lab = self.gb, self.lab
        with self._quiet():
            for rec in results:
                sid = rec["student_id"]
                gb.update_or_create_student(sid)
                try:
                    gb.find_submission(lab, sid)
                except self._missing:
                    gb.add_submission(lab, sid)
                scores = _cell_scores(rec, self.cells)
                for grade_id, _points, _names in self.cells:
                    grade = gb.find_grade(grade_id, self.nb_name, lab, sid)
                    grade.auto_score = float(scores.get(grade_id, 0.0))
                    grade.needs_manual_grade = False
            gb.db.commit()

    def close(self):
        self.gb.close()


def sync_gradebook(out, lab, results, cells_spec, only=None):
    """Record scores in nbgrader's ``out/gradebook.db`` (idempotent).

    Parameters
    ----------
    out : Path
    lab : str
    results : dict
        ``{student_id: result}``.
    cells_spec : (str, list)
        Notebook name and its grade cells (see :func:`_grade_cells`).
    only : iterable of str, optional
        Limit to these student ids.
    """
    writer = GradebookWriter(out, lab, cells_spec)
    try:
        writer.write([results[sid] for sid in sorted(only if only is not None else results)])
    finally:
        writer.close()


class _GradebookThread(threading.Thread):
    """Keeps the gradebook up to date while grading runs: resumed results first, then each new one."""

    def __init__(self, out, lab, cells_spec, resumed):
        super().__init__(daemon=True)
        import queue

        self.args_ = (out, lab, cells_spec)
        self.queue = queue.Queue()
        self.resumed = resumed
        self.error = None

    def run(self):
        import queue

        try:
            writer = GradebookWriter(*self.args_)
        except Exception as exc:  # reported by finish(); the result files stay the source of truth
            self.error = exc
            return
        try:
            if self.resumed:
                writer.write(self.resumed)
            done = False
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
        finally:
            writer.close()

    def finish(self):
        self.queue.put(None)
        self.join()
        if self.error is not None:
            raise self.error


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


def grade_batch(lab, submissions, out, *, root=None, jobs=None, scheduler=None, limits=None, use_bwrap=None,
                progress=True, log=print):
    """Grade every submission of ``lab`` in ``submissions`` into ``out`` (resumable).

    Parameters
    ----------
    lab : str
    submissions : Path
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

    Returns
    -------
    dict
        ``{"graded": n_new, "skipped": n_resumed, "results": {id: result}}``.
    """
    from autograder import runner
    from autograder.sandbox import Limits
    from autograder.submission_files import RefusedFile, read_submission_file

    root = Path(root or runner.course_root()).resolve()
    submissions, out = Path(submissions).resolve(), Path(out).resolve()
    limits = limits or Limits()
    for sub in ("results", "feedback"):
        (out / sub).mkdir(parents=True, exist_ok=True)
    for stale in list((out / "results").glob(_TMP_PREFIX + "*")) + list((out / "feedback").glob(_TMP_PREFIX + "*")):
        stale.unlink(missing_ok=True)
    subs = list_submissions(submissions, lab)
    results = load_results(out, lab)
    todo = [(sid, path) for sid, path in subs if sid not in results]
    grader = None
    if todo and not scheduler:
        from autograder.grading import Grader

        # start the zygote first: its imports overlap with the preparation below
        grader = Grader(lab, root, jobs=jobs, limits=limits, use_bwrap=use_bwrap, hide=[submissions, out])
    module = runner.load_checks(lab, root)
    cells_spec = _grade_cells(root, lab, module)
    skipped = len(subs) - len(todo)
    if skipped:
        log(f"resuming: {skipped} of {len(subs)} submissions already graded")
    def load(path):
        if path is None:
            return None
        try:
            return read_submission_file(submissions, path.relative_to(submissions),
                                        limit=int(limits.max_notebook_mb * (1 << 20)))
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
    gb_thread = _GradebookThread(out, lab, cells_spec, [results[sid] for sid, _ in subs if sid in results])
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
    new = []

    def record(result):
        sid = result["student_id"]
        stem = _file_stem(sid)
        data = json.dumps(result, indent=1, ensure_ascii=False, allow_nan=False).encode("utf-8", "surrogateescape")
        write_atomic(out / "results" / f"{stem}.json", data)
        write_atomic(out / "feedback" / f"{stem}.html", render_feedback(result).encode("utf-8", "surrogateescape"))
        with lock:
            results[sid] = result
            new.append(sid)
            gb_thread.queue.put(result)
            if bar is not None:
                bar.update(1)

    lost = []
    if todo:
        if scheduler:
            _run_dask(scheduler, lab, root, todo, load, record, limits, use_bwrap, jobs)
        elif workers:
            lost = _dispatch(workers, todo, record)
        else:
            with grader:
                for sid, path in todo:
                    record(grader.grade(sid, load(path), _name(path)))
    if grader is not None:
        grader.close()
    if bar is not None:
        bar.close()
    gb_thread.finish()
    write_grades_csv(out, results)
    if lost:
        log(f"{len(lost)} submission(s) were not graded because a grading process died; run again to grade them")
    return {"graded": len(new), "skipped": skipped, "results": results, "lost": lost}


def _fork_workers(grader, lab, root, limits, load):
    """Fork ``grader.jobs`` grading processes that share ``grader``'s zygote; return ``[(pid, conn)]``."""
    from multiprocessing import Pipe

    from autograder.grading import Grader
    from autograder.sandbox import PR_SET_PDEATHSIG, _prctl

    workers = []
    for i in range(grader.jobs):
        parent_conn, child_conn = Pipe()
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:
            code = 0
            try:
                _prctl(PR_SET_PDEATHSIG, 9)
                parent_conn.close()
                for _, other in workers:
                    other.close()
                # only the parent reads the zygote's hello; it sends work only once the zygote is up
                if grader.sandbox.features is None:
                    grader.sandbox.features = {}
                worker = Grader(lab, root, jobs=1, limits=limits, sandbox=grader.sandbox, slot_base=i)
                while True:
                    try:
                        task = child_conn.recv()
                    except (EOFError, OSError):
                        break
                    if task is None:
                        break
                    sid, path = task
                    child_conn.send(worker.grade(sid, load(path), _name(path)))
            except BaseException:
                code = 1
            finally:
                os._exit(code)
        child_conn.close()
        workers.append((pid, parent_conn))
    return workers


def _dispatch(workers, todo, record):
    """Feed submissions to the worker processes; return the ids left ungraded (a worker died)."""
    import queue as _queue

    tasks = _queue.Queue()
    for item in todo:
        tasks.put(item)
    lost = []
    lost_lock = threading.Lock()

    def drive(conn):
        while True:
            try:
                sid, path = tasks.get_nowait()
            except _queue.Empty:
                break
            try:
                conn.send((sid, path))
                result = conn.recv()
            except (EOFError, OSError):
                with lost_lock:
                    lost.append(sid)
                return
            record(result)
        try:
            conn.send(None)
        except OSError:
            pass

    threads = [threading.Thread(target=drive, args=(conn,), daemon=True) for _, conn in workers]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for pid, conn in workers:
        conn.close()
        try:
            os.waitpid(pid, 0)
        except ChildProcessError:
            pass
    while not tasks.empty():
        lost.append(tasks.get_nowait()[0])
    return lost


def _name(path):
    return path.name if path is not None else None


def _run_dask(address, lab, root, todo, load, record, limits, use_bwrap, jobs):
    from dask.distributed import Client, as_completed

    from autograder.grading import grade_unit

    with Client(address) as client:
        futures = [client.submit(grade_unit, lab, str(root), sid, load(path), _name(path), limits.to_dict(), use_bwrap,
                                 jobs or 2, pure=False, key=f"grade-{i}") for i, (sid, path) in enumerate(todo)]
        for future in as_completed(futures):
            record(future.result())
