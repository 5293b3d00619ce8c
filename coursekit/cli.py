"""The ``course`` command: one sub-command per module in :mod:`coursekit.commands`.

Each module in ``coursekit/commands/`` defines ``HELP`` (one line), ``add_arguments(parser)``
and ``run(args) -> int``, and imports what it needs inside those functions: listing the
commands imports only these small modules, and only the chosen command's ``add_arguments``
runs, so ``course --help`` does not load the simulator or the control libraries. A command
module that fails to import is an error, not a missing command (a missing file is: the student
bundle leaves the instructor's commands out).
"""
from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import sys

import coursekit.commands as _commands

__all__ = ["main", "available_commands"]


def available_commands(package=None):
    """Return ``{name: module}`` for every sub-command module of ``package``.

    Parameters
    ----------
    package : module, optional
        The package holding the command modules (default :mod:`coursekit.commands`).

    Returns
    -------
    dict
        Command name (module name with ``_`` as ``-``) to its module, in name order.

    Raises
    ------
    ImportError
        When a command module does not import (a real bug, never hidden).
    TypeError
        When a module lacks ``HELP``, ``add_arguments`` or ``run``.
    """
    package = package or _commands
    found = {}
    for info in sorted(pkgutil.iter_modules(package.__path__), key=lambda i: i.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{package.__name__}.{info.name}")
        missing = [attr for attr in ("HELP", "add_arguments", "run") if not hasattr(module, attr)]
        if missing:
            raise TypeError(f"command module {module.__name__} lacks {', '.join(missing)}")
        found[info.name.replace("_", "-")] = module
    return found


def _chosen_command(argv):
    """The command the arguments name (the first that is not an option), or None."""
    return next((a for a in argv if not a.startswith("-")), None)


def main(argv=None):
    """Run the ``course`` command line.

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name; defaults to ``sys.argv[1:]``.

    Returns
    -------
    int
        Process exit status.
    """
    from course.startup import one_blas_thread, skip_slow_imports

    skip_slow_imports()   # this process runs no student code: jsonschema's IRI grammar costs 1.4 s here
    one_blas_thread()     # small matrices, one process per core: a BLAS thread pool only adds contention
    argv = list(sys.argv[1:] if argv is None else argv)
    commands = available_commands()
    # only the chosen command's arguments are built: building them may import heavy modules
    chosen = _chosen_command(argv)
    parser = argparse.ArgumentParser(
        prog="course",
        description="Feedback-control course kit: demo, chapters, labs, grading and simulation.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, module in commands.items():
        p = sub.add_parser(name, help=module.HELP, description=module.HELP)
        if name == chosen:
            module.add_arguments(p)
    args = parser.parse_args(argv)
    if not args.command:
        parser.print_help()
        return 2
    return int(commands[args.command].run(args) or 0)


def console(argv=None):
    """The ``course`` program: :func:`main`, then, after a command that says so, an immediate exit.

    A command module with ``EXIT_AT_ONCE = True`` (``grade``, ``check``) has closed and written
    everything when it returns; tearing down the interpreter's heap of scientific libraries would
    cost about a second more, so the process ends without it (output flushed first). Code that
    calls :func:`main` itself (the tests) keeps its process.

    Parameters
    ----------
    argv : list of str, optional
        As for :func:`main`.

    Returns
    -------
    int
        Exit status (when the process goes on).
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    status = main(argv)
    chosen = _chosen_command(argv)
    module = sys.modules.get(f"{__package__}.commands.{chosen}") if chosen else None
    if getattr(module, "EXIT_AT_ONCE", False):
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
    return status
