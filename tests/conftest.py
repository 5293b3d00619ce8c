"""Suite-wide rules: in CI (``CI`` set) a skipped test is a failure; the longest test files start first; the
summary lists the seconds each test file took (all workers), where CI time goes.

A green run that skipped the sandbox or browser tests for a missing package proves nothing, so CI turns
every skip (a ``skipif``, ``importorskip`` or ``pytest.skip``, at collection or at run time) into a failure
that keeps the skip's reason. Outside CI a skip stays a skip; its reason names what is missing and
``tools/system-deps.sh``, which installs it. Expected failures (``xfail``) are left alone.
"""
import os

import pytest

from course.startup import one_blas_thread, skip_slow_imports

skip_slow_imports()  # as in the kit's own processes: each worker saves 1.4 s importing nbformat
one_blas_thread()  # as `course` does: two test workers on two cores, small matrices

IN_CI = bool(os.environ.get("CI"))


def _reason(longrepr):
    return longrepr[2] if isinstance(longrepr, tuple) and len(longrepr) == 3 else str(longrepr)


def _fail_skip(report):
    if IN_CI and report.skipped and not hasattr(report, "wasxfail"):
        report.outcome = "failed"
        report.longrepr = f"skipped, and CI must run every test: {_reason(report.longrepr)}"


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    _fail_skip(outcome.get_result())


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector):
    outcome = yield
    _fail_skip(outcome.get_result())


#: The longest test files (minutes each, see ``make test``'s durations), started first: under
#: ``--dist loadfile`` a long file that starts last keeps one core busy after the other is done
#: (``make test`` passes ``--no-loadscope-reorder``, else xdist puts the files with most tests first).
LONG_FIRST = ("tests/test_readme.py", "tests/autograder/test_term.py", "tests/autograder/test_student_bundle.py")


def pytest_collection_modifyitems(config, items):
    def rank(item):
        path = item.nodeid.split("::")[0]
        return LONG_FIRST.index(path) if path in LONG_FIRST else len(LONG_FIRST)

    items.sort(key=rank)  # stable: every other test keeps its order


_FILE_SECONDS = {}


def pytest_runtest_logreport(report):
    # on the controller under xdist too: every phase's duration, summed per test file
    path = report.nodeid.split("::")[0]
    _FILE_SECONDS[path] = _FILE_SECONDS.get(path, 0.0) + getattr(report, "duration", 0.0)


def pytest_terminal_summary(terminalreporter):
    if not _FILE_SECONDS or hasattr(terminalreporter.config, "workerinput"):
        return
    total = sum(_FILE_SECONDS.values())
    terminalreporter.write_sep("=", f"seconds per test file (all workers: {total:.0f} s), the 15 largest")
    for path, seconds in sorted(_FILE_SECONDS.items(), key=lambda kv: -kv[1])[:15]:
        terminalreporter.write_line(f"{seconds:8.1f} s  {path}")
