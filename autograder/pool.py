"""The worker pool of ``course grade``: grading processes forked to share one zygote, or a dask cluster.

Both take ``(student_id, path)`` pairs and hand every result to the caller's ``record``; the
batch (:mod:`autograder.batch`) decides what is written.
"""
from __future__ import annotations

import gc
import os
import sys
import threading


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
                _pin(i, grader.jobs)
                # what this worker inherited stays out of its collector's walks, which would
                # write to (and so copy) every inherited page
                gc.freeze()
                parent_conn.close()
                for _, other in workers:
                    other.close()
                # only the parent reads the zygote's hello; it sends work only once the zygote is up
                if grader.sandbox.features is None:
                    grader.sandbox.features = {}
                # two slots: the next submission's child runs its cells while this one's checks run
                worker = Grader(lab, root, jobs=2, limits=limits, sandbox=grader.sandbox, slot_base=2 * i)
                try:
                    task = child_conn.recv()
                    data = load(task[1]) if task is not None else None
                except (EOFError, OSError):
                    task = None
                while task is not None:
                    try:
                        following = child_conn.recv()  # sent right after this task (None: no more)
                    except (EOFError, OSError):
                        following = None
                    after = load(following[1]) if following is not None else None
                    sid, path = task
                    child_conn.send(worker.grade(sid, data, _name(path),
                                                 following=(following[0], after) if following else None))
                    task, data = following, after
                worker.discard_pending()
            except BaseException:
                import traceback

                traceback.print_exc()  # the parent reports the submissions this worker left ungraded
                code = 1
            finally:
                os._exit(code)
        child_conn.close()
        workers.append((pid, parent_conn))
    return workers


def _pin(index, jobs):
    """Keep grading process ``index`` of ``jobs`` on one CPU of its own, when there are enough.

    A worker and its sandboxed child take turns, one call and its answer at a time (hundreds of
    calls a submission in the simulator labs). On one CPU each turn is a plain switch; on two, each
    is a wake-up of the other CPU, which on a virtual machine costs about five times the CPU (a
    round trip over the socket: 17 against 86 us of the caller's CPU, 32 against 192 us of wall time).
    The child runs on its worker's CPUs (``cpus`` in the spawn request). With one worker, or more
    workers than CPUs, nothing is pinned: the scheduler places them.
    """
    try:
        cpus = sorted(os.sched_getaffinity(0))
        if 2 <= jobs <= len(cpus):
            os.sched_setaffinity(0, {cpus[index]})
    except (AttributeError, OSError):
        pass


def _dispatch(workers, todo, record):
    """Feed submissions to the worker processes; return the ids left ungraded (a worker died)."""
    import queue as _queue

    tasks = _queue.Queue()
    for item in todo:
        tasks.put(item)
    lost = []
    lost_lock = threading.Lock()

    def next_task():
        try:
            return tasks.get_nowait()
        except _queue.Empty:
            return None

    def drive(conn):
        # the worker always holds the submission after the one it grades (it starts that one's
        # child early), and gets a new one before this thread records the last result (files
        # written with fsync, the feedback page): the worker never waits for the disk
        current = next_task()
        following = next_task() if current is not None else None
        try:
            conn.send(current)
            if current is not None:
                conn.send(following)
        except OSError:
            for task in (current, following):
                if task is not None:
                    with lost_lock:
                        lost.append(task[0])
            return
        while current is not None:
            try:
                result = conn.recv()
            except (EOFError, OSError):
                with lost_lock:
                    lost.append(current[0])
                if following is not None:
                    tasks.put(following)  # not started for good: another worker grades it
                return
            after = next_task() if following is not None else None
            if following is not None:
                try:
                    conn.send(after)
                except OSError:  # the worker died after its result
                    if after is not None:
                        tasks.put(after)
                    tasks.put(following)
                    following = after = None
            record(result, current[0])
            current, following = following, after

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


def _run_dask(address, lab, root, todo, load, record, limits, use_bwrap, jobs, module, version, log=print):
    """Grade ``todo`` on a dask cluster; return the ids no worker could grade.

    Every task key names this run and the submission (two runs on one scheduler never share a
    task), each result is checked against the submission it claims to be for before it is
    recorded (:func:`_mismatch`), and a worker that fails costs only its own tasks: they go to
    the other workers, and a submission no worker can grade is recorded with status ``error``.
    """
    import hashlib
    import uuid

    from dask.distributed import Client, as_completed

    from autograder.grading import failure_record, grade_task

    run = uuid.uuid4().hex[:12]
    with Client(address) as client:
        pending = {}

        def submit(sid, path, data, attempt, avoid):
            digest = hashlib.sha256(sid.encode("utf-8", "surrogateescape")).hexdigest()[:12]
            extra = {}
            if avoid:
                allowed = [w for w in client.scheduler_info()["workers"] if w not in avoid]
                if not allowed:
                    return None
                extra = {"workers": allowed, "allow_other_workers": False}
            fut = client.submit(grade_task, lab, str(root), sid, data, _name(path), limits.to_dict(), use_bwrap,
                                jobs or 2, pure=False, key=f"grade-{lab}-{run}-{digest}-{attempt}", **extra)
            pending[fut.key] = (sid, path, data, attempt, avoid)
            return fut

        futures = [submit(sid, path, load(path), 0, frozenset()) for sid, path in todo]
        queue = as_completed(futures)
        for future in queue:
            sid, path, data, attempt, avoid = pending.pop(future.key)
            try:
                outcome = future.result()
                bad_worker, why = (outcome[1], outcome[2]) if outcome[0] != "ok" else (None, None)
            except Exception as exc:  # the worker died, or the task could not run
                outcome, bad_worker, why = None, None, f"{type(exc).__name__}: {exc}"
                try:
                    bad_worker = next(iter(client.who_has(future).get(future.key, ())), None)
                except Exception:
                    pass
            if why is None:
                record(outcome[1], sid)
                continue
            retry = None
            if attempt < 3:
                retry = submit(sid, path, data, attempt + 1, avoid | ({bad_worker} if bad_worker else set()))
            if retry is not None:
                log(f"{sid}: worker {bad_worker or '?'} failed ({why}); trying another worker")
                queue.add(retry)
            else:
                log(f"{sid}: no worker could grade it ({why})")
                from autograder import resume

                record(failure_record(lab, module, sid, _name(path), f"no dask worker could grade it: {why}",
                                      sha256=resume.content_hash(data), checks_version=version), sid)
    return []
