"""The zygote: imports the heavy libraries once, then forks a monitor per spawn request.

The monitor and what it forks are in :mod:`autograder.sandbox.jail`.

It runs inside bubblewrap when available and never executes student code itself.
"""
from __future__ import annotations

import gc
import importlib
import json
import os
import select
import signal
import socket
import sys
from pathlib import Path

from autograder.sandbox.jail import _monitor
from autograder.sandbox.linux import PR_SET_PDEATHSIG, _prctl


PRELOAD = ("numpy", "scipy", "scipy.signal", "scipy.linalg", "scipy.optimize", "scipy.integrate", "control",
           "matplotlib", "matplotlib.pyplot", "sympy", "pymunk", "course", "sim",
           "autograder.runner", "autograder.plain", "autograder.notebook")


def _lab_mentions(labs_dir, word):
    """True when a released notebook of the lab mentions ``word`` (or the lab's folder is unknown)."""
    if not labs_dir:
        return True
    try:
        return any(word in path.read_text(errors="ignore") for path in Path(labs_dir).glob("*.ipynb"))
    except OSError:
        return True


def _lab_imports(labs_dir):
    """The modules the released lab's notebooks import at the top level of a code cell (``import a.b``,
    ``from a.b import c``: ``a.b``, and ``a.b.c`` in case ``c`` is a module), in the order they
    appear; ``[]`` without a lab folder.

    Every child would import them in its first cells; the zygote does it once instead.
    """
    import ast

    names = []
    for path in sorted(Path(labs_dir).glob("*.ipynb")) if labs_dir else []:
        try:
            cells = json.loads(path.read_text(encoding="utf-8")).get("cells", [])
        except (OSError, ValueError, AttributeError):
            continue
        for cell in cells:
            if not isinstance(cell, dict) or cell.get("cell_type") != "code":
                continue
            source = cell.get("source", "")
            source = "".join(source) if isinstance(source, list) else str(source)
            # IPython's line magics and shell lines (``%matplotlib inline``) are not Python
            source = "\n".join("" if line.lstrip().startswith(("%", "!")) else line for line in source.splitlines())
            try:
                tree = ast.parse(source)
            except (SyntaxError, ValueError):
                continue  # other IPython syntax: its imports are the student's to pay
            for node in tree.body:  # a cell's own imports; those under an if or in a function may not run
                if isinstance(node, ast.Import):
                    names += [alias.name for alias in node.names]
                elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                    names += [node.module] + [f"{node.module}.{alias.name}" for alias in node.names
                                              if alias.name != "*"]
    return list(dict.fromkeys(names))


def _kept_out(labs_dir=None):
    """The libraries the zygote leaves out for this lab: sympy unless a notebook of the lab mentions it.

    Importing sympy costs 0.4 s of the zygote's start-up, which every run waits for; in the seven
    labs that never use it, a student who imports it (or ``course.models.laplace``) pays that then.
    """
    return () if _lab_mentions(labs_dir, "sympy") else ("sympy",)


def _preload(labs_dir=None):
    """Import and warm what every child needs (inherited, copy-on-write, by each fork).

    ``labs_dir``: the released lab; a warm-up only some labs need runs only for them. Run inside
    ``without_slow_imports(also=_kept_out(labs_dir))``: the modules that need what is kept out
    are skipped.
    """
    kept_out = set(_kept_out(labs_dir))
    for name in PRELOAD:
        if name in kept_out:
            continue
        try:
            __import__(name)
        except Exception:
            pass
    for name in _lab_imports(labs_dir):
        if name.split(".")[0] in kept_out or name in sys.modules:
            continue
        try:
            importlib.import_module(name)
        except Exception:  # a name imported from a module, not a module (or one that fails: the child says so)
            pass
    try:  # every lab forbids course.models in graded functions: its modules are loaded once, here
        from autograder.rules import _import_all
        import course.models

        _import_all(course.models)
    except Exception:
        pass
    try:
        import matplotlib.pyplot as plt
        import numpy as np

        # what lab figure cells do, once here: the caches it fills (fonts, text, transforms) are
        # inherited by every child instead of being rebuilt in each (about 6 ms a submission)
        fig, axes = plt.subplots(2, 2, sharex=True)
        for ax in axes.flat:
            ax.plot(np.arange(3.0), np.arange(3.0), "k--", lw=1.5, label="a")
            ax.step([0.0, 1.0], [1.0, 2.0], where="post")
            ax.axhline(1.0, ls=":", color="C1")
            ax.set_xlabel("time t [s]")
            ax.set_ylabel(r"$\theta$ [rad]")
            ax.set_title("t")
            ax.grid(True)
            ax.legend(loc="best")
        ax.semilogx([1.0, 10.0], [1.0, 2.0])
        fig.suptitle("t")
        plt.close("all")
        import control

        control.step_response(control.tf([1.0], [1.0, 2.0, 1.0]), np.linspace(0.0, 1.0, 20))
        if "sympy" not in kept_out:
            import sympy

            # sympy builds its Laplace rule tables at the first transform (0.1-0.3 s) and imports
            # its code printers at the first lambdify: once here instead of in every child (in
            # the other labs a student who uses them pays it)
            t, s = sympy.symbols("t s", positive=True)
            sympy.laplace_transform(t, t, s, noconds=True)
            sympy.inverse_laplace_transform(1 / (s + 1), s, t)
            sympy.lambdify(t, sympy.exp(-t), "numpy")(0.5)
        from autograder import runner

        runner.read_notebook(b'{"nbformat": 4, "nbformat_minor": 5, "metadata": {}, "cells": '
                             b'[{"cell_type": "code", "source": "", "metadata": {}, "outputs": [], "execution_count": null}]}')
        # not nbformat, which only an old-format notebook needs (0.3 s here, at the start of every run;
        # a child given one imports it then, without its slow grammar: autograder.notebooks)
    except Exception:
        pass


def zygote_main():
    """Entry point of the zygote: pre-import, then fork a monitor per spawn request."""
    ctl_fd, in_bwrap = int(sys.argv[1]), sys.argv[2] == "1"
    labs_dir = next((a[len("labs="):] for a in sys.argv[3:] if a.startswith("labs=")), None) or None
    _prctl(PR_SET_PDEATHSIG, signal.SIGKILL)  # the grader died: so does the zygote (bwrap or not)
    ctl = socket.socket(fileno=ctl_fd)
    os.environ.setdefault("MPLBACKEND", "Agg")
    from course.startup import without_slow_imports

    kept_out = _kept_out(labs_dir)
    with without_slow_imports(also=kept_out):   # the libraries skip them; a student's own import still works
        _preload(labs_dir)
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
                    _run_on(req.get("cpus"))
                    _monitor(req, fds, ctl, in_bwrap)
                except BaseException:
                    import traceback

                    traceback.print_exc()
                finally:
                    os._exit(70)
            children[req["token"]] = pid
        elif req.get("op") == "prepare" and isinstance(req.get("patterns"), list):
            try:  # the lab's forbidden names, guarded once here for every child (best effort)
                from autograder.rules import prepare

                with without_slow_imports(also=kept_out):
                    prepare([str(p) for p in req["patterns"]])
                gc.collect()
                gc.freeze()
            except Exception:
                pass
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


def _run_on(cpus):
    """Keep this process (and what it forks) on ``cpus``, the CPUs of the grader that asked for it.

    A child and its grader take turns (a call, its answer), so on one CPU they lose no parallelism,
    and each turn is a switch on that CPU instead of a wake-up of another one (on a virtual machine
    that costs about five times the CPU; see :func:`autograder.pool._pin`). Best effort: CPUs
    this process may not use are dropped.
    """
    try:
        wanted = {int(c) for c in cpus} & os.sched_getaffinity(0) if isinstance(cpus, list) else set()
        if wanted:
            os.sched_setaffinity(0, wanted)
    except (OSError, ValueError, TypeError):
        pass


def _reap(children, block=False):
    for token, pid in list(children.items()):
        try:
            done, _ = os.waitpid(pid, 0 if block else os.WNOHANG)
        except ChildProcessError:
            done = pid
        if done:
            del children[token]
