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
"""
from __future__ import annotations

import ctypes
import dataclasses
import errno
import gc
import json
import os
import resource
import select
import shutil
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
from pathlib import Path

from course.layout import KIT_ROOT, CourseLayout

__all__ = ["Limits", "Sandbox", "Session", "ChildDied", "bwrap_path", "zygote_main"]

CLONE_NEWNS, CLONE_NEWUTS, CLONE_NEWIPC, CLONE_NEWPID, CLONE_NEWNET = 0x20000, 0x4000000, 0x8000000, 0x20000000, 0x40000000
MS_NOSUID, MS_NODEV, MS_NOEXEC, MS_REC, MS_PRIVATE = 2, 4, 8, 16384, 1 << 18
MS_RDONLY, MS_REMOUNT, MS_BIND = 1, 32, 4096
PR_SET_PDEATHSIG, PR_SET_NO_NEW_PRIVS = 1, 38
UID_BASE = 61000  # one unprivileged uid per worker slot, so RLIMIT_NPROC counts only that slot
PRELOAD = ("numpy", "scipy", "scipy.signal", "scipy.linalg", "scipy.optimize", "scipy.integrate", "control",
           "matplotlib", "matplotlib.pyplot", "sympy", "pymunk", "course", "sim",
           "autograder.runner", "autograder.plain", "autograder.notebook")
_FRAME = struct.Struct(">IB")
MAX_FRAME = 96 << 20


@dataclasses.dataclass
class Limits:
    """Resource and time limits of one submission (seconds, megabytes, counts)."""

    cell_timeout: float = 30.0        # one notebook cell (alarm inside the child, kill 2 s later)
    notebook_timeout: float = 120.0   # all cells together
    call_timeout: float = 60.0        # upper bound for one student.call; each check asks for its own (default 10 s)
    submission_timeout: float = 300.0  # everything, including restarts
    cpu_seconds: int = 300
    memory_mb: int = 1024             # address space on top of the pre-imported zygote
    nproc: int = 64
    fsize_mb: int = 32
    nofile: int = 256
    tmp_mb: int = 64
    max_notebook_mb: float = 20.0
    restarts: int = 3                 # fresh children after a crash or a hung cell
    uid_base: int = dataclasses.field(default_factory=lambda: int(os.environ.get("AUTOGRADER_UID_BASE", UID_BASE)))

    def to_dict(self):
        return dataclasses.asdict(self)


class ChildDied(Exception):
    """The child running the student's code ended or stopped answering."""

    def __init__(self, reason, timed_out=False):
        super().__init__(reason)
        self.reason = reason
        self.timed_out = timed_out


# --------------------------------------------------------------------------------------------
# framing: 4-byte length, 1-byte kind (J = JSON, B = bytes), payload
# --------------------------------------------------------------------------------------------

def send_frame(sock, kind, payload):
    sock.sendall(_FRAME.pack(len(payload), ord(kind)) + payload)


def send_json(sock, obj):
    send_frame(sock, "J", json.dumps(obj, allow_nan=False, separators=(",", ":")).encode("utf-8"))


def _recv_exact(sock, n, deadline):
    chunks, got = [], 0
    while got < n:
        remaining = None if deadline is None else deadline - time.monotonic()
        if remaining is not None and remaining <= 0:
            raise TimeoutError
        sock.settimeout(remaining)
        try:
            chunk = sock.recv(min(n - got, 1 << 20))
        except socket.timeout:
            raise TimeoutError from None
        except OSError as exc:
            raise EOFError(str(exc)) from None
        if not chunk:
            raise EOFError("connection closed")
        chunks.append(chunk)
        got += len(chunk)
    return b"".join(chunks)


def recv_frame(sock, deadline=None, max_bytes=MAX_FRAME):
    """Return ``(kind, payload)``; raises ``EOFError``, ``TimeoutError`` or ``ValueError`` (garbage)."""
    size, kind = _FRAME.unpack(_recv_exact(sock, _FRAME.size, deadline))
    if size > max_bytes or kind not in (ord("J"), ord("B")):
        raise ValueError("malformed frame")
    return chr(kind), _recv_exact(sock, size, deadline)


def recv_json(sock, deadline=None, max_bytes=MAX_FRAME):
    kind, payload = recv_frame(sock, deadline, max_bytes)
    if kind != "J":
        raise ValueError("expected a JSON frame")
    obj = json.loads(payload, parse_constant=lambda name: (_ for _ in ()).throw(ValueError(name)))
    if not isinstance(obj, dict):
        raise ValueError("expected a JSON object")
    return obj


# --------------------------------------------------------------------------------------------
# grader side
# --------------------------------------------------------------------------------------------

def bwrap_path():
    """Path of the ``bwrap`` executable, or ``None``."""
    return shutil.which("bwrap")


def _venv_python():
    """The interpreter by a path that exists inside the sandbox (the environment folder, symlinks resolved)."""
    exe = Path(sys.executable)
    candidate = Path(sys.prefix).resolve() / "bin" / exe.name
    return str(candidate if candidate.exists() else exe)


def _python_dirs():
    dirs = {Path(sys.prefix).resolve(), Path(sys.base_prefix).resolve(), Path(sys.executable).resolve().parent.parent}
    return sorted(dirs)


def _bwrap_command(python, course_dirs, hide, labs_dir):
    cmd = [bwrap_path(), "--die-with-parent", "--unshare-net", "--unshare-ipc", "--unshare-uts", "--unshare-pid",
           "--new-session", "--tmpfs", "/tmp", "--ro-bind", "/usr", "/usr", "--ro-bind", "/etc", "/etc"]
    # /tmp is mounted first: a kit or venv that lives under /tmp is bound on top of it below.
    for name in ("bin", "lib", "lib32", "lib64", "libx32", "sbin"):
        p = Path("/") / name
        if p.is_symlink():
            cmd += ["--symlink", os.readlink(p), str(p)]
        elif p.is_dir():
            cmd += ["--ro-bind", str(p), str(p)]
    bound, made = [], set()
    for d in _python_dirs() + [Path(d) for d in course_dirs] + ([Path(labs_dir)] if labs_dir else []):
        d = Path(d).resolve()
        if d.exists() and not str(d).startswith(("/usr/", "/etc/")) and d not in bound:
            for parent in reversed(d.parents):  # bwrap would create missing parents as 0700
                if parent not in (Path("/"), Path("/tmp")) and parent not in made \
                        and not any(parent == b or b in parent.parents for b in bound):
                    cmd += ["--perms", "0755", "--dir", str(parent)]
                    made.add(parent)
            cmd += ["--ro-bind", str(d), str(d)]
            bound.append(d)
    for h in hide:
        h = Path(h).resolve()
        if h.is_dir() and any(h == b or b in h.parents for b in bound):
            cmd += ["--tmpfs", str(h)]
        elif h.is_file() and any(b in h.parents for b in bound):
            cmd += ["--ro-bind", "/dev/null", str(h)]
    cmd += ["--dev", "/dev", "--proc", "/proc", "--chdir", "/tmp", "--clearenv",
            "--cap-add", "CAP_SYS_ADMIN", "--cap-add", "CAP_SETUID", "--cap-add", "CAP_SETGID",
            "--cap-add", "CAP_KILL"]
    for k, v in _zygote_env().items():
        cmd += ["--setenv", k, v]
    return cmd + ["--", python]


def _zygote_env():
    return {"PATH": "/usr/local/bin:/usr/bin:/bin", "HOME": "/tmp", "LANG": "C.UTF-8", "MPLBACKEND": "Agg",
            "PYTHONDONTWRITEBYTECODE": "1", "PYTHONHASHSEED": "0", "OMP_NUM_THREADS": "1",
            "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "MPLCONFIGDIR": "/tmp/.mpl",
            "COURSE_FAST": "1", "AUTOGRADER_SANDBOXED": "1"}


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
        parent, child = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET)
        package_root = KIT_ROOT
        course_dirs = CourseLayout.kit_code_dirs()
        hide = list(hide) + CourseLayout(package_root).instructor_paths()
        python = _venv_python()
        code = "import sys; sys.path.insert(0, %r); from autograder.sandbox import zygote_main; zygote_main()" % str(package_root)
        # the grader's pid is the last argument only so that tools can tell whose zygote this is
        argv = [python, "-I", "-c", code, str(child.fileno()), "1" if self.use_bwrap else "0", f"grader={os.getpid()}"]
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
                   "labs_dir": str(self.labs_dir) if self.labs_dir else None}
            try:
                socket.send_fds(self._ctl, [json.dumps(req).encode()], [data_c.fileno(), stat_c.fileno()])
            finally:
                data_c.close()
                stat_c.close()
        return Session(self, token, data_p, stat_p, limits)

    def kill(self, token):
        with self._lock:
            try:
                self._ctl.send(json.dumps({"op": "kill", "token": token}).encode())
            except OSError:
                pass

    def close(self):
        try:
            self._ctl.close()
        except OSError:
            pass
        if os.getpid() != self._owner:
            return
        try:
            self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _describe_status(status):
    if os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        try:
            name = signal.Signals(sig).name
        except ValueError:
            name = f"signal {sig}"
        why = {"SIGSEGV": " (a segmentation fault)", "SIGXCPU": " (CPU time limit)", "SIGKILL": "",
               "SIGABRT": " (abort)", "SIGXFSZ": " (file size limit)"}.get(name, "")
        return f"was killed by {name}{why}"
    if os.WIFEXITED(status):
        return f"exited with code {os.WEXITSTATUS(status)}"
    return "ended"


class Session:
    """The grader's handle on one child: send the notebook, wait for its cells, make calls."""

    def __init__(self, sandbox, token, sock, status_sock, limits):
        self.sandbox, self.token, self.sock, self.status_sock, self.limits = sandbox, token, sock, status_sock, limits
        self.dead = None
        self.current_cell = None
        self.features = {}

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
        lim = self.limits
        try:
            send_json(self.sock, {"op": "run", "student_id": student_id, "cell_timeout": lim.cell_timeout,
                                  "skip": sorted(skip), "forbid": sorted(forbid)})
            send_frame(self.sock, "B", notebook_bytes)
        except OSError:
            raise self._die("the process running your notebook did not start") from None
        deadline = time.monotonic() + lim.notebook_timeout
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


# --------------------------------------------------------------------------------------------
# zygote side (runs inside the sandbox; never executes student code itself)
# --------------------------------------------------------------------------------------------

_libc = None


def _lib():
    global _libc
    if _libc is None:
        _libc = ctypes.CDLL(None, use_errno=True)
        _libc.mount.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_ulong, ctypes.c_char_p]
    return _libc


def _unshare(flags):
    return _lib().unshare(ctypes.c_int(flags)) == 0


def _mount(source, target, fstype, flags, data=None):
    return _lib().mount(source.encode() if source else None, target.encode(), fstype.encode() if fstype else None,
                        ctypes.c_ulong(flags), data.encode() if data else None) == 0


def _prctl(option, arg):
    return _lib().prctl(ctypes.c_int(option), ctypes.c_ulong(arg), ctypes.c_ulong(0), ctypes.c_ulong(0),
                        ctypes.c_ulong(0)) == 0


def zygote_main():
    """Entry point of the zygote: pre-import, then fork a monitor per spawn request."""
    ctl_fd, in_bwrap = int(sys.argv[1]), sys.argv[2] == "1"
    _prctl(PR_SET_PDEATHSIG, signal.SIGKILL)  # the grader died: so does the zygote (bwrap or not)
    ctl = socket.socket(fileno=ctl_fd)
    os.environ.setdefault("MPLBACKEND", "Agg")
    for name in PRELOAD:
        try:
            __import__(name)
        except Exception:
            pass
    try:  # every lab forbids course.models in graded functions: its modules are loaded once, here
        from autograder.rules import _import_all
        import course.models

        _import_all(course.models)
    except Exception:
        pass
    try:
        import matplotlib.pyplot as plt

        plt.figure()
        plt.close("all")
        from autograder import runner

        runner.read_notebook(b'{"nbformat": 4, "nbformat_minor": 5, "metadata": {}, "cells": '
                             b'[{"cell_type": "code", "source": "", "metadata": {}, "outputs": [], "execution_count": null}]}')
        # an old-format notebook goes through nbformat: import and warm it here, not in each child's first seconds
        runner.read_notebook(b'{"nbformat": 3, "nbformat_minor": 0, "metadata": {}, "worksheets": [{"metadata": {}, '
                             b'"cells": [{"cell_type": "code", "input": "", "language": "python", "metadata": {}, '
                             b'"outputs": []}]}]}')
    except Exception:
        pass
    gc.collect()
    gc.freeze()  # keep the imported heap shared with the children (copy-on-write)
    features = {"in_bwrap": in_bwrap, "uid": os.getuid()}
    ctl.send(json.dumps({"op": "hello", "features": features}).encode())
    children = {}
    while True:
        try:
            ready, _, _ = select.select([ctl], [], [], 0.5)
        except InterruptedError:
            ready = []
        _reap(children)
        if not ready:
            continue
        try:
            msg, fds, _flags, _addr = socket.recv_fds(ctl, 65536, 4)
        except OSError:
            break
        if not msg:
            break
        try:
            req = json.loads(msg)
        except ValueError:
            req = {}
        if req.get("op") == "spawn" and len(fds) == 2:
            pid = os.fork()
            if pid == 0:
                try:
                    _monitor(req, fds, ctl, in_bwrap)
                except BaseException:
                    import traceback

                    traceback.print_exc()
                finally:
                    os._exit(70)
            children[req["token"]] = pid
        elif req.get("op") == "kill":
            pid = children.get(req.get("token"))
            if pid:
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
        for fd in fds:
            os.close(fd)
    for pid in children.values():
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    _reap(children, block=True)


def _reap(children, block=False):
    for token, pid in list(children.items()):
        try:
            done, _ = os.waitpid(pid, 0 if block else os.WNOHANG)
        except ChildProcessError:
            done = pid
        if done:
            del children[token]


def _monitor(req, fds, ctl, in_bwrap):
    """Process A: new namespaces and a private /tmp, then fork the namespace's init."""
    ctl.close()
    _prctl(PR_SET_PDEATHSIG, signal.SIGKILL)  # the zygote died: so does this submission
    data_fd, status_fd = fds
    limits = Limits(**req["limits"])
    slot = int(req["slot"])
    features = {"in_bwrap": in_bwrap}
    flags = CLONE_NEWNS | CLONE_NEWPID | (0 if in_bwrap else CLONE_NEWNET | CLONE_NEWIPC)
    features["namespaces"] = _unshare(flags)
    features["network"] = "none" if (in_bwrap or features["namespaces"]) else "host"
    work = "/tmp/work"
    if features["namespaces"]:
        _mount(None, "/", None, MS_REC | MS_PRIVATE)
        kept = _open_dirs_under_tmp(req.get("labs_dir"))
        features["private_tmp"] = _mount("tmpfs", "/tmp", "tmpfs", MS_NOSUID | MS_NODEV,
                                         f"size={int(limits.tmp_mb)}m,mode=1777")
        if features["private_tmp"]:
            _rebind_dirs(kept)
    else:
        features["private_tmp"] = False
    if not features["private_tmp"]:
        import tempfile

        work = tempfile.mkdtemp(prefix="autograder-")
    os.makedirs(work, exist_ok=True)
    labs_dir = req.get("labs_dir")
    if labs_dir and os.path.isdir(labs_dir):
        for entry in os.scandir(labs_dir):
            if entry.is_file() and not entry.name.endswith(".ipynb") and entry.stat().st_size < (8 << 20):
                try:
                    shutil.copyfile(entry.path, os.path.join(work, entry.name))
                except OSError:
                    pass
    uid = limits.uid_base + slot if os.getuid() == 0 and _world_traversable() else None
    if uid is not None:
        for dirpath, dirnames, filenames in os.walk(work):
            for n in [dirpath] + [os.path.join(dirpath, f) for f in dirnames + filenames]:
                try:
                    os.chown(n, uid, uid)
                except OSError:
                    pass
    a_pid = os.getpid()
    child = os.fork()
    if child == 0:
        try:
            if features["namespaces"]:
                _init(data_fd, status_fd, a_pid, work, uid, limits, features)
            else:
                os.close(status_fd)
                _student(data_fd, work, uid, limits, features)
        except BaseException:
            import traceback

            traceback.print_exc()
        os._exit(0)
    os.close(data_fd)

    def _kill_child(*_):
        for target in (lambda: os.kill(child, signal.SIGKILL), lambda: os.killpg(child, signal.SIGKILL)):
            try:
                target()
            except OSError:
                pass

    signal.signal(signal.SIGTERM, lambda s, f: (_kill_child(), os._exit(0)))
    signal.signal(signal.SIGALRM, lambda s, f: _kill_child())
    signal.alarm(int(limits.submission_timeout) + 5)
    try:
        os.setpgid(child, child)
    except OSError:
        pass
    while True:
        try:
            _, status = os.waitpid(child, 0)
            break
        except InterruptedError:
            continue
        except ChildProcessError:
            status = 0
            break
    if not features["namespaces"]:
        _kill_child()  # without a PID namespace the student's own children die with the group
        try:
            send_json(socket.socket(fileno=status_fd), {"op": "exit", "how": _describe_status(status)})
        except OSError:
            pass
        shutil.rmtree(work, ignore_errors=True)
    os._exit(0)


def _open_dirs_under_tmp(labs_dir=None):
    """O_PATH handles on the kit and Python folders that live under /tmp (a clone or CI run there).

    The child's private /tmp would otherwise hide them; the handles let :func:`_rebind_dirs` mount
    them again at the same paths, read-only with whatever was masked inside them still masked.
    """
    wanted = _python_dirs() + CourseLayout.kit_code_dirs()
    if labs_dir:
        wanted.append(Path(labs_dir))
    kept = []
    for d in wanted:
        d = Path(d).resolve()
        if Path("/tmp") in d.parents and d.is_dir():
            try:
                kept.append((str(d), os.open(str(d), os.O_PATH | os.O_DIRECTORY)))
            except OSError:
                pass
    return kept


def _rebind_dirs(kept):
    for path, fd in kept:
        try:
            os.makedirs(path, mode=0o755, exist_ok=True)
            _mount(f"/proc/self/fd/{fd}", path, None, MS_BIND | MS_REC)
            _mount(None, path, None, MS_BIND | MS_REMOUNT | MS_RDONLY | MS_REC)
        finally:
            os.close(fd)


def _world_traversable():
    """True when an unprivileged uid can still read the Python installation and the course packages."""
    paths = [Path(sys.base_prefix), Path(sys.prefix), Path(__file__).resolve().parent]
    for p in paths:
        for d in [p.resolve()] + list(p.resolve().parents):
            try:
                if not d.stat().st_mode & 0o001:
                    return False
            except OSError:
                return False
    return True


def _init(data_fd, status_fd, a_pid, work, uid, limits, features):
    """Process B: PID 1 of the submission's namespace. Reaps everything; its exit ends them all."""
    _prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    if os.getppid() not in (0, a_pid):  # the parent is outside the namespace: it shows as 0
        os._exit(0)
    features["private_proc"] = _mount("proc", "/proc", "proc", MS_NOSUID | MS_NODEV | MS_NOEXEC)
    child = os.fork()
    if child == 0:
        try:
            os.close(status_fd)
            _student(data_fd, work, uid, limits, features)
        except BaseException:
            import traceback

            traceback.print_exc()
        os._exit(0)
    os.close(data_fd)
    status = 0
    while True:
        try:
            pid, st = os.waitpid(-1, 0)
        except InterruptedError:
            continue
        except ChildProcessError:
            break
        if pid == child:
            status = st
            break
    try:
        send_json(socket.socket(fileno=status_fd), {"op": "exit", "how": _describe_status(status)})
    except OSError:
        pass
    os._exit(0)


def _student(data_fd, work, uid, limits, features):
    """Process C: drop privileges, limit resources, run the student's cells, answer calls."""
    try:
        os.setsid()
    except OSError:
        pass
    if uid is not None:
        try:
            os.setgroups([])
            os.setgid(uid)
            os.setuid(uid)
            features["uid"] = uid
        except OSError:
            features["uid"] = os.getuid()
    else:
        features["uid"] = os.getuid()
    _prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    features["no_new_privs"] = _prctl(PR_SET_NO_NEW_PRIVS, 1)
    vm = 0
    try:
        with open("/proc/self/statm") as fh:
            vm = int(fh.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError):
        pass
    mb = 1 << 20
    for res, value in ((resource.RLIMIT_AS, vm + limits.memory_mb * mb),
                       (resource.RLIMIT_CPU, int(limits.cpu_seconds)),
                       (resource.RLIMIT_FSIZE, int(limits.fsize_mb * mb)),
                       (resource.RLIMIT_NOFILE, int(limits.nofile)),
                       (resource.RLIMIT_CORE, 0),
                       (resource.RLIMIT_NPROC, int(limits.nproc))):
        try:
            hard = value + 2 if res == resource.RLIMIT_CPU else value
            resource.setrlimit(res, (value, hard))
        except (ValueError, OSError):
            pass
    features["rlimits"] = True
    os.chdir(work)
    out = os.open(os.path.join(work, ".output"), os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o600)
    null = os.open(os.devnull, os.O_RDONLY)
    os.dup2(null, 0)
    os.dup2(out, 1)
    os.dup2(out, 2)
    keep = {0, 1, 2, data_fd}
    for fd in range(3, 1024):
        if fd not in keep:
            try:
                os.close(fd)
            except OSError:
                pass
    os.environ.update(HOME=work, TMPDIR=work, MPLCONFIGDIR=os.path.join(work, ".mpl"))
    sock = socket.socket(fileno=data_fd)
    _serve(sock, features)


def _serve(sock, features):
    from autograder import plain, runner

    try:
        header = recv_json(sock)
        _, notebook_bytes = recv_frame(sock)
    except Exception:
        os._exit(0)
    os.environ["COURSE_STUDENT_ID"] = str(header.get("student_id", ""))
    skip = set(header.get("skip") or [])
    # The lab's rules are resolved to code before any student code runs; the watcher is held only
    # here (no module global leads to it).
    forbidden = tuple(str(p) for p in header.get("forbid") or [])
    watcher = None
    if forbidden:
        from autograder.rules import Watcher

        try:
            watcher = Watcher(forbidden)
        except Exception as exc:  # the kit's declaration is wrong: grading must stop, loudly
            send_json(sock, {"op": "ready", "notebook_error": None, "cell_errors": [], "features": features,
                             "rules_error": f"{type(exc).__name__}: {exc}"[:500]})
            os._exit(0)
    cell_timeout = float(header.get("cell_timeout") or 30)
    try:
        nb = runner.read_notebook(notebook_bytes)
    except runner.NotebookError as exc:
        send_json(sock, {"op": "ready", "notebook_error": str(exc), "features": features})
        nb = None
    ns = runner.fresh_namespace()
    me = os.getpid()
    if nb is not None:
        cells = [(i, s) for i, s in runner.student_cells(nb) if i not in skip]
        errors = []
        os.environ[runner.GRADING_FLAG] = "1"
        me = os.getpid()
        for index, src in cells:
            send_json(sock, {"op": "cell", "index": index})
            errors += runner.execute_cells([(index, src)], ns, cell_timeout=cell_timeout)
            if os.getpid() != me:  # a process the student forked must not go on as the server
                os._exit(0)
        try:
            import matplotlib.pyplot as plt

            plt.close("all")
        except Exception:
            pass
        send_json(sock, {"op": "ready", "cell_errors": errors[:50], "notebook_error": None, "features": features})
    while True:
        try:
            msg = recv_json(sock)
        except Exception:
            break
        if msg.get("op") != "call":
            break
        name = str(msg.get("name"))
        try:
            args = plain.from_plain(msg.get("args"))
            kwargs = plain.from_plain(msg.get("kwargs"))
        except plain.PlainError:
            args, kwargs = [], {}
        forbid = [p for p in msg.get("forbid") or [] if p in forbidden]
        if len(forbid) != len(msg.get("forbid") or []):
            status, value = "check error", "the call names a rule that was not resolved at start"
        else:
            status, value = runner.call_function(ns, name, args, kwargs, float(msg.get("timeout") or 10),
                                                 watcher=watcher, forbid=forbid)
        if os.getpid() != me:
            os._exit(0)
        reply = {"op": "result"}
        if status == "forbidden":  # the broken rule, then what the call gave
            reply["forbidden"] = value["message"]
            status, value = value["then"]
        reply["status"] = status
        if status == "ok":
            reply["value"] = value
        else:
            reply["detail"] = value
        try:
            payload = json.dumps(reply, allow_nan=False, separators=(",", ":")).encode("utf-8")
            if len(payload) > MAX_FRAME - 1024:
                raise ValueError
        except (ValueError, TypeError):
            payload = json.dumps({"op": "result", "status": "wrong type",
                                  "detail": "the value is too large to send back"}).encode()
        try:
            send_frame(sock, "J", payload)
        except OSError:
            break
    os._exit(0)
