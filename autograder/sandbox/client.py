"""The grader's side: :class:`Sandbox` starts the zygote, :class:`Session` talks to one jailed child.
"""
from __future__ import annotations

import json
import os
import socket
import subprocess
import threading
import time
from pathlib import Path

from course.layout import KIT_ROOT, CourseLayout

from autograder.sandbox.bwrap import _bwrap_command, _venv_python, _zygote_env, bwrap_path
from autograder.sandbox.limits import ChildDied
from autograder.sandbox.wire import recv_json, send_frame, send_json


class Sandbox:
    """One zygote process (inside bubblewrap when available) that forks a jailed child per submission.

    Parameters
    ----------
    labs_dir : Path, optional
        Released lab folder (read-only inside; its data files are copied into the child's /tmp).
    hide : list of Path
        Instructor paths that must not be visible (masked if they fall under a mounted folder).
    use_bwrap : bool or None
        ``None``: use bwrap when installed; ``False``: resource limits only.
    """

    def __init__(self, *, labs_dir=None, hide=(), use_bwrap=None, start_timeout=180.0):
        self.use_bwrap = bool(bwrap_path()) if use_bwrap is None else bool(use_bwrap and bwrap_path())
        self.labs_dir = Path(labs_dir).resolve() if labs_dir else None
        self.hide = list(hide)
        self._lock = threading.Lock()
        self._counter = 0
        self._prepared = None
        parent, child = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET)
        package_root = KIT_ROOT
        course_dirs = CourseLayout.kit_code_dirs()
        hide = list(hide) + CourseLayout(package_root).instructor_paths()
        python = _venv_python()
        code = "import sys; sys.path.insert(0, %r); from autograder.sandbox import zygote_main; zygote_main()" % str(package_root)
        # the grader's pid is the last argument only so that tools can tell whose zygote this is
        argv = [python, "-I", "-c", code, str(child.fileno()), "1" if self.use_bwrap else "0",
                f"labs={self.labs_dir or ''}", f"grader={os.getpid()}"]
        if self.use_bwrap:
            argv = _bwrap_command(python, course_dirs, hide, self.labs_dir)[:-1] + argv
            env = None
        else:
            env = dict(os.environ, **{k: v for k, v in _zygote_env().items() if k not in ("HOME", "MPLCONFIGDIR")})
        debug = os.environ.get("AUTOGRADER_DEBUG")
        self.proc = subprocess.Popen(argv, pass_fds=[child.fileno()], stdin=subprocess.DEVNULL,
                                     stdout=None if debug else subprocess.DEVNULL,
                                     stderr=None if debug else subprocess.DEVNULL,
                                     env=env, start_new_session=True, close_fds=True)
        child.close()
        self._ctl = parent
        self._owner = os.getpid()
        self._start_timeout = start_timeout
        self.features = None
        self.kind = "bwrap" if self.use_bwrap else "rlimits"

    def wait_ready(self):
        """Wait for the zygote's imports to finish (done lazily so the grader can prepare meanwhile)."""
        if self.features is not None:
            return
        self._ctl.settimeout(self._start_timeout)
        try:
            hello = json.loads(self._ctl.recv(65536) or b"{}")
        except (socket.timeout, ValueError, OSError):
            hello = {}
        self._ctl.settimeout(None)
        if hello.get("op") != "hello":
            self.close()
            raise RuntimeError("the grading zygote did not start (run with AUTOGRADER_DEBUG=1 to see why)")
        self.features = hello.get("features", {})

    def alive(self):
        if os.getpid() != self._owner:  # a forked grader worker: the zygote is not its child
            try:
                os.kill(self.proc.pid, 0)
                return True
            except OSError:
                return False
        return self.proc.poll() is None

    def spawn(self, slot, limits):
        """Fork a fresh child for one run of a submission; return its :class:`Session`."""
        data_p, data_c = socket.socketpair(socket.AF_UNIX, socket.SOCK_STREAM)
        stat_p, stat_c = socket.socketpair(socket.AF_UNIX, socket.SOCK_STREAM)
        with self._lock:
            self.wait_ready()
            self._counter += 1
            token = f"{os.getpid()}-{self._counter}"  # unique across grader processes sharing this zygote
            req = {"op": "spawn", "token": token, "slot": int(slot), "limits": limits.to_dict(),
                   "labs_dir": str(self.labs_dir) if self.labs_dir else None,
                   # the child runs on this process's CPUs: see autograder.pool._pin
                   "cpus": sorted(os.sched_getaffinity(0))}
            try:
                socket.send_fds(self._ctl, [json.dumps(req).encode()], [data_c.fileno(), stat_c.fileno()])
            finally:
                data_c.close()
                stat_c.close()
        return Session(self, token, data_p, stat_p, limits)

    def prepare(self, patterns):
        """Have the zygote guard the code of a lab's forbidden names once (:func:`autograder.rules.prepare`).

        Every child forked afterwards inherits the guarded code instead of preparing it again (about
        20 ms a submission). Best effort: a child whose zygote did not prepare them does it itself.
        """
        patterns = sorted(set(patterns))
        if not patterns or patterns == self._prepared:
            return
        with self._lock:
            try:
                self._ctl.send(json.dumps({"op": "prepare", "patterns": patterns}).encode())
                self._prepared = patterns
            except OSError:
                pass

    def kill(self, token):
        with self._lock:
            try:
                self._ctl.send(json.dumps({"op": "kill", "token": token}).encode())
            except OSError:
                pass

    def close(self, now=False):
        """Stop the zygote: after the work it is doing, or at once with ``now`` (it was never needed)."""
        try:
            self._ctl.close()
        except OSError:
            pass
        if os.getpid() != self._owner:
            return
        if now:
            self.proc.kill()
        try:
            self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Session:
    """The grader's handle on one child: send the notebook, wait for its cells, make calls."""

    def __init__(self, sandbox, token, sock, status_sock, limits):
        self.sandbox, self.token, self.sock, self.status_sock, self.limits = sandbox, token, sock, status_sock, limits
        self.dead = None
        self.current_cell = None
        self.features = {}
        self._run_deadline = None

    def _exit_reason(self, default):
        try:
            report = recv_json(self.status_sock, time.monotonic() + 1.0, 4096)
            return f"the process running your notebook {report.get('how', 'ended')}"
        except Exception:
            return default

    def start(self, notebook_bytes, student_id, skip=(), forbid=()):
        """Send the notebook; return ``{"cell_errors": [...], "notebook_error": str|None}``.

        ``forbid`` lists every name some graded function may not call (:mod:`autograder.rules`); the
        child resolves them before it runs the student's first cell. Raises :class:`ChildDied` with
        ``current_cell`` set when a cell hangs or kills the process.
        """
        self.send_run(notebook_bytes, student_id, skip, forbid)
        return self.wait_ready()

    def send_run(self, notebook_bytes, student_id, skip=(), forbid=()):
        """The first half of :meth:`start`: send the notebook; its cells run while the caller does other work.

        The notebook's time limit counts from here.
        """
        lim = self.limits
        try:
            send_json(self.sock, {"op": "run", "student_id": student_id, "cell_timeout": lim.cell_timeout,
                                  "skip": sorted(skip), "forbid": sorted(forbid)})
            send_frame(self.sock, "B", notebook_bytes)
        except OSError:
            raise self._die("the process running your notebook did not start") from None
        self._run_deadline = time.monotonic() + lim.notebook_timeout

    def wait_ready(self):
        """The second half of :meth:`start`: wait until the cells have run (see :meth:`start`)."""
        lim = self.limits
        deadline = self._run_deadline
        while True:
            cell_deadline = min(deadline, time.monotonic() + lim.cell_timeout + 2.0)
            try:
                msg = recv_json(self.sock, cell_deadline)
            except TimeoutError:
                overall = time.monotonic() >= deadline - 0.01
                what = (f"the notebook did not finish running within {lim.notebook_timeout:g} s" if overall else
                        f"cell {self.current_cell} did not finish within {lim.cell_timeout:g} s and ignored the interrupt")
                raise self._die(what, timed_out=True) from None
            except (EOFError, ValueError):
                where = f" while running cell {self.current_cell}" if self.current_cell is not None else ""
                raise self._die(self._exit_reason("the process running your notebook ended") + where) from None
            op = msg.get("op")
            if op == "cell":
                self.current_cell = msg.get("index") if isinstance(msg.get("index"), int) else None
            elif op == "ready":
                self.current_cell = None
                self.features = msg.get("features") if isinstance(msg.get("features"), dict) else {}
                errs = msg.get("cell_errors") if isinstance(msg.get("cell_errors"), list) else []
                errs = [{"cell": e.get("cell"), "error": str(e.get("error"))[:500],
                         **({"function": e["function"][:100]} if isinstance(e.get("function"), str) else {})}
                        for e in errs[:50] if isinstance(e, dict)]
                nerr = msg.get("notebook_error")
                if msg.get("rules_error"):
                    raise RuntimeError(f"the lab's FORBIDDEN_CALLS could not be resolved in the sandbox: "
                                       f"{msg['rules_error']}")
                return {"cell_errors": errs, "notebook_error": str(nerr)[:500] if nerr else None}
            else:
                raise self._die("the notebook's process sent something unexpected")

    def _die(self, reason, timed_out=False):
        self.dead = reason
        self.close()
        return ChildDied(reason, timed_out)

    def call(self, name, args_tree, kwargs_tree, timeout, forbid=()):
        """Return ``(status, value_tree_or_detail)`` (see :func:`autograder.runner.call_function`).

        ``forbid``: the names this function may not call (a subset of those given to :meth:`start`).
        """
        if self.dead:
            raise ChildDied(self.dead)
        try:
            send_json(self.sock, {"op": "call", "name": name, "args": args_tree, "kwargs": kwargs_tree,
                                  "timeout": timeout, "forbid": list(forbid)})
            msg = recv_json(self.sock, time.monotonic() + timeout + 2.0)
        except TimeoutError:
            raise self._die(f"{name} did not return within {timeout:g} s (and ignored the interrupt)", True) from None
        except (EOFError, OSError):
            raise self._die(self._exit_reason("the process running your notebook ended") + f" while running {name}") from None
        except ValueError:
            raise self._die("the notebook's process sent malformed data") from None
        if msg.get("op") != "result" or not isinstance(msg.get("status"), str):
            raise self._die("the notebook's process sent something unexpected")
        if msg.get("forbidden"):
            from autograder import framework

            framework.rule_broken(name, str(msg["forbidden"])[:600])  # raises when the running check grades it
        if msg["status"] == "ok":
            return "ok", msg.get("value")
        if msg["status"] == "check error":  # the grader's own mistake: never the student's fault
            raise RuntimeError(str(msg.get("detail", ""))[:600])
        return msg["status"], str(msg.get("detail", ""))[:600]

    def close(self):
        try:
            send_json(self.sock, {"op": "bye"})
        except OSError:
            pass
        self.sandbox.kill(self.token)
        for s in (self.sock, self.status_sock):
            try:
                s.close()
            except OSError:
                pass
