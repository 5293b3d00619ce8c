"""The stages of one submission: monitor A (namespaces, private /tmp), init B (PID 1), student C (uid, rlimits).
"""
from __future__ import annotations

import os
import resource
import shutil
import signal
import socket
import sys
from pathlib import Path

from course.layout import CourseLayout

from autograder.sandbox.bwrap import _python_dirs
from autograder.sandbox.limits import Limits
from autograder.sandbox.linux import (CLONE_NEWIPC, CLONE_NEWNET, CLONE_NEWNS, CLONE_NEWPID, MS_BIND, MS_NODEV,
                                     MS_NOEXEC, MS_NOSUID, MS_PRIVATE, MS_RDONLY, MS_REC, MS_REMOUNT,
                                     PR_SET_NO_NEW_PRIVS, PR_SET_PDEATHSIG, _mount, _prctl, _unshare)
from autograder.sandbox.serve import _serve
from autograder.sandbox.wire import send_json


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
    paths = [Path(sys.base_prefix), Path(sys.prefix), Path(__file__).resolve().parents[1]]  # autograder/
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
    # every other descriptor the zygote's fork inherited (close_range: one system call, not a thousand)
    os.closerange(3, data_fd)
    os.closerange(data_fd + 1, 1024)
    os.environ.update(HOME=work, TMPDIR=work, MPLCONFIGDIR=os.path.join(work, ".mpl"))
    sock = socket.socket(fileno=data_fd)
    _serve(sock, features)
