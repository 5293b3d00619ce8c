"""The sandbox: a pre-imported zygote inside bubblewrap that forks one jailed child per submission.

Process tree (``course grade`` is the grader)::

    grader ── bwrap ── zygote            (imports numpy, scipy, control, matplotlib, sympy, course once)
                         └── monitor A    (per submission: new mount + PID namespace, private /tmp)
                              └── init B  (PID 1 of the namespace: reaps, reports how C ended)
                                   └── C  (unprivileged uid, rlimits, no_new_privs: runs the student's cells,
                                           answers ``student.call`` with plain data)

The grader talks to C over a socket pair: it sends the notebook bytes, C executes the student
cells, then answers call requests with plain data (:mod:`autograder.plain`). The checks and the
expected values stay in the grader. Killing A kills B (parent-death signal), and B's exit
kills every process left in the namespace, so nothing outlives a submission.

bubblewrap gives the zygote a read-only system (``/usr``, ``/etc``, the Python installation,
the course packages), no network, and no instructor files: solutions, checks, mutants, alternatives,
submissions and the output folder are simply not mounted. Without ``bwrap`` the zygote runs
directly and only the resource limits (plus namespaces, when the grader runs as root) apply;
the ``sandbox`` field of every result says which.

One module per job (every name is re-exported here): :mod:`~autograder.sandbox.limits` (a leaf:
:class:`Limits`, :class:`ChildDied`), :mod:`~autograder.sandbox.wire` (framing),
:mod:`~autograder.sandbox.bwrap` (the bubblewrap command line), :mod:`~autograder.sandbox.linux`
(libc wrappers), :mod:`~autograder.sandbox.client` (:class:`Sandbox`, :class:`Session`: the grader's
side), :mod:`~autograder.sandbox.zygote`, :mod:`~autograder.sandbox.jail` (processes A, B and C) and
:mod:`~autograder.sandbox.serve` (C's loop).
"""
from autograder.sandbox.bwrap import _bwrap_command, _python_dirs, _venv_python, _zygote_env, bwrap_path
from autograder.sandbox.client import Sandbox, Session
from autograder.sandbox.jail import (_describe_status, _init, _monitor, _open_dirs_under_tmp, _rebind_dirs, _student,
                                     _world_traversable)
from autograder.sandbox.limits import UID_BASE, ChildDied, Limits
from autograder.sandbox.linux import (CLONE_NEWIPC, CLONE_NEWNET, CLONE_NEWNS, CLONE_NEWPID, CLONE_NEWUTS, MS_BIND,
                                      MS_NODEV, MS_NOEXEC, MS_NOSUID, MS_PRIVATE, MS_RDONLY, MS_REC, MS_REMOUNT,
                                      PR_SET_NO_NEW_PRIVS, PR_SET_PDEATHSIG, _lib, _mount, _prctl, _unshare)
from autograder.sandbox.serve import _serve
from autograder.sandbox.wire import _FRAME, MAX_FRAME, _recv_exact, recv_frame, recv_json, send_frame, send_json
from autograder.sandbox.zygote import PRELOAD, _reap, zygote_main

__all__ = ["Limits", "Sandbox", "Session", "ChildDied", "bwrap_path", "zygote_main"]
