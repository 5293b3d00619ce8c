"""Tests of autograder.execution's time limit on a graded call, in this process."""
import signal

from autograder import execution

# slow enough for any limit below, and bounded: a limit that never fires fails the test instead of hanging it
SLOW = "import time\ndef slow():\n    end = time.monotonic() + 3.0\n    while time.monotonic() < end:\n        time.sleep(0.01)\n    return 0.0\n"
RESETS = ("import signal\ndef resets():\n    signal.signal(signal.SIGALRM, signal.SIG_DFL)\n    return 1.0\n"
          "def ignores():\n    signal.signal(signal.SIGALRM, signal.SIG_IGN)\n    return 2.0\n")


def _namespace(source):
    ns = {}
    exec(source, ns)
    return ns


def test_a_slow_call_is_stopped_and_the_caller_s_handler_put_back():
    def mine(signum, frame):
        raise AssertionError("the caller's handler must not fire")

    old = signal.signal(signal.SIGALRM, mine)
    try:
        status, detail = execution.call_function(_namespace(SLOW), "slow", [], {}, 0.2)
        assert status == "timeout" and "0.2 s" in detail
        assert signal.getsignal(signal.SIGALRM) is mine
        assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)
    finally:
        signal.signal(signal.SIGALRM, old)


def test_a_function_that_replaces_the_handler_does_not_disarm_the_next_call():
    ns = {**_namespace(SLOW), **_namespace(RESETS)}
    execution.keep_alarm_handler()  # as in a sandboxed child: installed for good
    try:
        for name, value in (("resets", 1.0), ("ignores", 2.0)):
            assert execution.call_function(ns, name, [], {}, 1.0) == ("ok", value)
            status, _ = execution.call_function(ns, "slow", [], {}, 0.2)
            assert status == "timeout"
    finally:
        signal.signal(signal.SIGALRM, signal.SIG_DFL)
