"""Suite-wide rule: in CI (``CI`` set) a skipped test is a failure.

A green run that skipped the sandbox or browser tests for a missing package proves nothing, so CI turns
every skip (a ``skipif``, ``importorskip`` or ``pytest.skip``, at collection or at run time) into a failure
that keeps the skip's reason. Outside CI a skip stays a skip; its reason names what is missing and
``tools/system-deps.sh``, which installs it. Expected failures (``xfail``) are left alone.
"""
import os

import pytest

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
