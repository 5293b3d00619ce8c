"""Tests of autograder.pool's dispatch: every submission is graded once or reported lost, never both.

The workers here are forked processes running a stand-in for a grading worker's loop (the same
protocol as ``pool._fork_workers``: a stream of tasks ending in ``None``, the worker reading one
ahead; a result out per task).
"""
import os
import threading
import time
from multiprocessing import Pipe

from autograder import pool


def _fake_workers(count, die_on=(), started=None, pause=0.0):
    """Fork ``count`` workers; a worker exits without answering on a student id in ``die_on``.

    ``started`` (a pipe's sending end) hears every student id a worker receives, as it receives it;
    ``pause`` seconds pass before each answer.
    """
    workers = []
    for _ in range(count):
        parent, child = Pipe()
        pid = os.fork()
        if pid == 0:
            code = 0
            try:
                parent.close()
                task = child.recv()
                while task is not None:
                    following = child.recv()  # the worker holds the next task while it grades one
                    sid, path = task
                    if started is not None:
                        started.send(sid)
                    if sid in die_on:
                        os._exit(3)
                    time.sleep(pause)
                    child.send({"student_id": sid, "score": float(path),
                                "held": following[0] if following is not None else None})
                    task = following
            except BaseException:
                code = 1
            finally:
                os._exit(code)
        child.close()
        workers.append((pid, parent))
    return workers


def test_every_submission_is_recorded_once_under_its_own_id():
    todo = [(f"s{i}", i) for i in range(12)]
    recorded, lock = [], threading.Lock()

    def record(result, sid):
        with lock:
            recorded.append((sid, result["student_id"], result["score"]))

    lost = pool._dispatch(_fake_workers(2), todo, record)
    assert lost == []
    assert sorted(recorded) == sorted((sid, sid, float(i)) for sid, i in todo)


def test_a_worker_that_dies_loses_the_submission_it_was_grading_and_nothing_is_dropped():
    todo = [(f"s{i}", i) for i in range(10)]
    recorded = []
    lost = pool._dispatch(_fake_workers(2, die_on={"s3"}), todo,
                          lambda result, sid: recorded.append(sid))
    # the one it held next goes back to the queue: graded by the other worker if that one is
    # still grading, else reported lost (graded by the next run), never dropped or graded twice
    assert lost[0] == "s3" and len(lost) <= 2
    assert sorted(recorded + lost) == sorted(sid for sid, _ in todo)


def test_when_every_worker_dies_the_rest_is_reported_lost_not_dropped():
    todo = [(f"s{i}", i) for i in range(6)]
    recorded = []
    lost = pool._dispatch(_fake_workers(1, die_on={"s2"}), todo, lambda result, sid: recorded.append(sid))
    assert recorded == ["s0", "s1"]
    assert sorted(lost) == ["s2", "s3", "s4", "s5"]


def test_the_worker_has_its_next_submission_while_the_last_result_is_recorded():
    """Recording (files written with fsync) must not keep the worker waiting."""
    heard, tell = Pipe(duplex=False)
    todo = [("first", 1), ("second", 2)]
    seen_during_record = []

    def record(result, sid):
        if sid == "first":
            # the worker must already have received "second" while this result is being recorded
            got = []
            while heard.poll(30):
                got.append(heard.recv())
                if "second" in got:
                    break
            seen_during_record.extend(got)

    workers = _fake_workers(1, started=tell)
    lost = pool._dispatch(workers, todo, record)
    assert lost == []
    assert "second" in seen_during_record


def test_a_worker_holds_the_submission_after_the_one_it_grades():
    """So that its child is forked and runs its cells while the checks of the current one run."""
    todo = [(f"s{i}", i) for i in range(7)]
    held = {}
    lost = pool._dispatch(_fake_workers(1), todo, lambda result, sid: held.update({sid: result["held"]}))
    assert lost == []
    assert held == {f"s{i}": (f"s{i + 1}" if i < 6 else None) for i in range(7)}


def test_the_submission_a_dead_worker_held_is_graded_by_another():
    todo = [(f"s{i}", i) for i in range(8)]
    recorded = []
    # the other worker is still grading (it pauses) when the first dies on s0
    lost = pool._dispatch(_fake_workers(2, die_on={"s0"}, pause=0.02), todo, lambda result, sid: recorded.append(sid))
    assert lost == ["s0"]  # s1 was held by the worker that died on s0: graded elsewhere, not lost
    assert sorted(recorded) == [f"s{i}" for i in range(1, 8)]


def _affinity_after_pin(index, jobs):
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:
        try:
            pool._pin(index, jobs)
            os.write(write, ",".join(map(str, sorted(os.sched_getaffinity(0)))).encode())
        finally:
            os._exit(0)
    os.close(write)
    got = os.read(read, 4096).decode()
    os.close(read)
    os.waitpid(pid, 0)
    return [int(c) for c in got.split(",")]


def test_each_worker_gets_a_cpu_of_its_own_when_there_are_enough():
    cpus = sorted(os.sched_getaffinity(0))
    if len(cpus) >= 2:
        assert _affinity_after_pin(0, 2) == [cpus[0]]
        assert _affinity_after_pin(1, 2) == [cpus[1]]
    # one worker, or more workers than CPUs: the scheduler places them
    assert _affinity_after_pin(0, 1) == cpus
    assert _affinity_after_pin(0, len(cpus) + 1) == cpus
