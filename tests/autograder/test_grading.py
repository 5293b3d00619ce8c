"""Tests of the sandboxed grading unit on the toy lab: correct, partial, wrong and broken work, and
each failure kind (missing, wrong type, NaN, exception, timeout, crash) costing only its own checks."""
import json
import os
from pathlib import Path

import pytest

from autograder import synth
from autograder.grading import Grader
from autograder.sandbox import Limits, bwrap_path

TOY = Path(__file__).parent / "fixtures" / "toycourse"
LIMITS = Limits(cell_timeout=2, call_timeout=2, notebook_timeout=20, submission_timeout=60, restarts=3)
RELEASED, SOLUTION = synth.load_lab(TOY, "toylab")
FULL = synth.fill(RELEASED, SOLUTION)


@pytest.fixture(scope="module")
def grader():
    with Grader("toylab", TOY, jobs=2, limits=LIMITS) as g:
        yield g


def grade(grader, nb, sid="ana"):
    data = nb if isinstance(nb, bytes) else synth.to_bytes(nb)
    return grader.grade(sid, data, "toylab.ipynb")


def by_function(result):
    out = {}
    for c in result["checks"]:
        for f in c["functions"]:
            out.setdefault(f, []).append(c)
    return out


def test_sandbox_kind_is_reported(grader):
    res = grade(grader, FULL)
    assert res["sandbox"] == ("bwrap" if bwrap_path() else "rlimits")
    assert res["score"] == res["max_score"] == 6.0 and res["status"] == "graded"


def test_released_partial_wrong_and_broken(grader):
    assert grade(grader, RELEASED)["score"] == 0.0
    partial = grade(grader, synth.fill(RELEASED, SOLUTION, ["dc_gain"]))
    assert partial["score"] == 3.0 and "not yet done" in partial["message"]
    mutant = (TOY / "autograder/mutants/toylab/negated_roots.py").read_text()
    wrong = grade(grader, synth.append(FULL, mutant))
    assert wrong["score"] == 3.0
    assert {c["name"] for c in wrong["checks"] if not c["passed"]} == {"test_poles_second_order", "test_poles_third_order"}
    broken = synth.append(FULL, "def poles(den):\n    return [1, 2\n")
    res = grade(grader, broken)
    assert res["score"] == 6.0 and "SyntaxError" in res["message"]  # the earlier definition still counts


@pytest.mark.parametrize("body, status, needle", [
    ("return 'abc'", "failed", "Return numbers"),
    ("return object()", "wrong type", "returned the wrong kind of value"),
    ("import sympy\n    return sympy.true", "wrong type", "returned the wrong kind of value: it returned a sympy BooleanTrue;"),
    ("return float('nan') * np.ones(len(den) - 1)", "failed", "NaN"),
    ("return 1 / 0", "exception", "ZeroDivisionError"),
    ("while True:\n        pass", "timeout", "did not return in time"),
])
def test_failure_kinds_cost_only_their_checks(grader, body, status, needle):
    nb = synth.append(FULL, f"def poles(den):\n    {body}\n")
    res = grade(grader, nb)
    checks = by_function(res)
    assert all(c["passed"] for c in checks["dc_gain"])
    assert all(not c["passed"] and c["status"] == status for c in checks["poles"]), res["checks"]
    assert needle in checks["poles"][0]["message"]
    # the student reads the message: none of the transport's vocabulary
    assert not any(w in checks["poles"][0]["message"] for w in ("supported:", "sent back", "plain", "* **"))
    assert res["score"] == 3.0


def test_missing_function_is_named(grader):
    nb = synth.append(FULL, "del poles")
    res = grade(grader, nb)
    poles = by_function(res)["poles"]
    assert all(c["status"] == "missing" for c in poles) and "No function named poles" in poles[0]["message"]
    assert res["score"] == 3.0


def test_a_call_that_kills_its_process_or_ignores_the_alarm(grader):
    exits = synth.append(FULL, "import os\ndef poles(den):\n    os._exit(3)\n")
    res = grade(grader, exits)
    assert res["score"] == 3.0
    assert "exited with code 3" in by_function(res)["poles"][0]["message"]
    stubborn = synth.append(FULL, "def poles(den):\n    while True:\n        try:\n            while True: pass\n"
                                  "        except BaseException:\n            pass\n")
    res = grade(grader, stubborn)
    assert res["score"] == 3.0 and by_function(res)["poles"][0]["status"] == "timeout"


def test_a_cell_that_crashes_or_hangs_is_skipped_and_the_rest_graded(grader):
    nb = synth.append(FULL, "import os\nos._exit(0)", "import signal\nsignal.signal(signal.SIGALRM, signal.SIG_IGN)\n"
                                                     "while True: pass")
    res = grade(grader, nb)
    assert res["score"] == 6.0
    errors = " ".join(e["error"] for e in res["cell_errors"])
    assert "exited with code 0" in errors and "did not finish" in errors


def test_invalid_files(grader):
    for data, needle in [(b"", "empty"), (b"\x00\xff" * 10, "not text"), (b'{"cells": [', "truncated")]:
        res = grade(grader, data)
        assert res["status"] == "invalid" and needle in res["message"] and res["score"] == 0
        assert res["max_score"] == 6.0


def probe(grader, code):
    """Run ``code`` (which sets ``result``) inside the sandbox and return ``result`` via a graded call."""
    nb = synth.append(FULL, "def dc_gain(num, den):\n" + "\n".join("    " + ln for ln in code.split("\n"))
                      + "\n    return result\n")
    res = grade(grader, nb)
    msg = by_function(res)["dc_gain"][0]["message"]
    return msg


@pytest.mark.skipif(not bwrap_path(), reason="needs bubblewrap: tools/system-deps.sh test installs it")
def test_sandbox_isolation_seen_from_inside(grader):
    # The probe returns a string; the check fails and the message shows what came back.
    msg = probe(grader, "import os, socket\nr = []\n"
                        "r.append('uid=%d' % os.getuid())\n"
                        f"r.append('sol=%s' % os.path.exists({str(TOY / 'solutions')!r}))\n"
                        "r.append('checks=%s' % os.listdir(os.path.join(os.path.dirname(__import__('autograder').__file__), 'checks')))\n"
                        "s = socket.socket()\ns.settimeout(1)\n"
                        "try:\n    s.connect(('1.1.1.1', 80)); r.append('net=yes')\nexcept OSError:\n    r.append('net=no')\n"
                        "try:\n    open('/usr/evil', 'w'); r.append('rw=yes')\nexcept OSError:\n    r.append('rw=no')\n"
                        "r.append('pids=%d' % len([p for p in os.listdir('/proc') if p.isdigit()]))\n"
                        "result = ' '.join(r)")
    assert "uid=0" not in msg and "uid=6100" in msg
    assert "sol=False" in msg and "checks=[]" in msg and "net=no" in msg and "rw=no" in msg
    assert "pids=2" in msg  # its own PID namespace: the namespace init and itself


def test_private_tmp_per_submission(grader):
    first = probe(grader, "open('/tmp/leak.txt', 'w').write('secret')\nresult = 'written'")
    assert "written" in first
    second = probe(grader, "import os\nresult = 'seen=%s' % os.path.exists('/tmp/leak.txt')")
    assert "seen=False" in second
    assert not Path("/tmp/leak.txt").exists()


def test_student_id_seeds_the_notebook_and_is_only_data(grader):
    msg = grader.grade("$(touch /tmp/pwned) 'o\"k' Ελένη", synth.to_bytes(synth.append(
        FULL, "import os\ndef dc_gain(num, den):\n    return os.environ['COURSE_STUDENT_ID']\n")), None)
    assert "Ελένη" in json.dumps(msg, ensure_ascii=False)
    assert not Path("/tmp/pwned").exists()


def test_without_bubblewrap_the_result_says_so():
    with Grader("toylab", TOY, jobs=1, limits=LIMITS, use_bwrap=False) as g:
        res = g.grade("ana", synth.to_bytes(FULL))
        crash = g.grade("ben", synth.to_bytes(synth.append(FULL, "import os\nos._exit(1)")))
    assert res["sandbox"] == "rlimits" and res["sandbox_detail"]["in_bwrap"] is False
    assert res["sandbox_detail"]["rlimits"] is True
    assert res["score"] == crash["score"] == 6.0


def _same(result):
    return (result["score"], result["status"], [(c["name"], c["status"], c["points"]) for c in result["checks"]],
            [e["error"][:40] for e in result["cell_errors"]])


def test_a_submission_begun_while_the_previous_is_checked_grades_as_it_would_alone(grader):
    crashing = synth.append(FULL, "import os\nos._exit(0)")
    hanging = synth.append(FULL, "import signal\nsignal.signal(signal.SIGALRM, signal.SIG_IGN)\nwhile True: pass")
    wrong = synth.append(FULL, "def poles(den):\n    return [0.0]\n")
    raising = synth.append(FULL, "1 / 0")
    subs = [(f"s{i}", synth.to_bytes(nb))
            for i, nb in enumerate([FULL, crashing, RELEASED, raising, hanging, wrong, FULL])]
    alone = [_same(grader.grade(sid, data, "toylab.ipynb")) for sid, data in subs]
    # the cases differ (the test can tell them apart): cells that crash, raise, hang
    assert alone[0] != alone[2] and alone[1][3] and "ZeroDivision" in alone[3][3][0] and alone[4][3]
    begun = []
    for k, (sid, data) in enumerate(subs):
        following = subs[k + 1] if k + 1 < len(subs) else None
        begun.append(_same(grader.grade(sid, data, "toylab.ipynb", following=following)))
        # the next one's child was forked and sent its notebook in the second slot
        assert (grader._pending is not None) == (following is not None)
        if following is not None:
            assert grader._pending.student_id == following[0] and grader._pending._begun is not None
    assert begun == alone
    assert grader._slots.qsize() == grader.jobs


def test_a_begun_submission_that_is_not_graded_next_is_discarded(grader):
    nb = synth.to_bytes(FULL)
    other = synth.to_bytes(synth.append(FULL, "def poles(den):\n    return [0.0]\n"))
    grader.grade("a", nb, "toylab.ipynb", following=("b", other))
    session = grader._pending._begun
    res = grader.grade("c", nb, "toylab.ipynb")  # not "b": its child is stopped, its slot given back
    assert res["score"] == 6.0 and grader._pending is None and grader._slots.qsize() == grader.jobs
    with pytest.raises(OSError):
        session.sock.send(b"x")
    grader.grade("a", nb, "toylab.ipynb", following=("b", other))
    grader.discard_pending()
    assert grader._pending is None and grader._slots.qsize() == grader.jobs


def test_a_child_runs_on_the_cpus_of_the_grader_that_asked_for_it(grader):
    # autograder.pool pins each worker to a CPU; the child it asks for must run there too (the two
    # take turns, and a turn on one CPU is a switch, not a wake-up of the other CPU)
    allowed = os.sched_getaffinity(0)
    one = max(allowed)
    try:
        os.sched_setaffinity(0, {one})
        pinned = probe(grader, "import os\nresult = 'cpus=%s' % sorted(os.sched_getaffinity(0))")
    finally:
        os.sched_setaffinity(0, allowed)
    assert f"cpus={[one]}" in pinned
    unpinned = probe(grader, "import os\nresult = 'cpus=%s' % sorted(os.sched_getaffinity(0))")
    assert f"cpus={sorted(allowed)}" in unpinned
