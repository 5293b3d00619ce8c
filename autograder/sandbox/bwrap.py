"""The bubblewrap command line of the zygote: what is mounted read-only, what is hidden, its environment.
"""
from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path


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
    for path in _font_lists():  # read-only in a writable folder: matplotlib may still write its other caches
        cmd += ["--dir", _ZYGOTE_MPL, "--ro-bind", path, os.path.join(_ZYGOTE_MPL, os.path.basename(path))]
    cmd += ["--dev", "/dev", "--proc", "/proc", "--chdir", "/tmp", "--clearenv",
            "--cap-add", "CAP_SYS_ADMIN", "--cap-add", "CAP_SETUID", "--cap-add", "CAP_SETGID",
            "--cap-add", "CAP_KILL"]
    for k, v in _zygote_env().items():
        cmd += ["--setenv", k, v]
    return cmd + ["--", python]


#: matplotlib's configuration folder inside the sandbox (on its private /tmp).
_ZYGOTE_MPL = "/tmp/.mpl"


def _font_lists():
    """This user's matplotlib font lists (``fontlist-*.json`` in matplotlib's cache folder).

    A font list is a JSON scan of the installed fonts, which are the same files inside the sandbox;
    bound into the zygote's configuration folder, it spares the zygote a rescan (0.15 s, and an
    ``fc-list`` run) at the start of every run. matplotlib rescans when a list does not fit its version.
    """
    folder = os.environ.get("MPLCONFIGDIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"), "matplotlib")
    try:
        return sorted(str(p) for p in Path(folder).glob("fontlist-*.json") if p.is_file())
    except OSError:
        return []


def _zygote_env():
    return {"PATH": "/usr/local/bin:/usr/bin:/bin", "HOME": "/tmp", "LANG": "C.UTF-8", "MPLBACKEND": "Agg",
            "PYTHONDONTWRITEBYTECODE": "1", "PYTHONHASHSEED": "0", "OMP_NUM_THREADS": "1",
            "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "MPLCONFIGDIR": _ZYGOTE_MPL,
            "COURSE_FAST": "1", "AUTOGRADER_SANDBOXED": "1"}
