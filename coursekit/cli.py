"""The ``course`` command: one sub-command per module in :mod:`course.commands`.

Each module in ``course/commands/`` defines ``HELP`` (one line), ``add_arguments(parser)``
and ``run(args) -> int``. Only modules that import cleanly are listed, so ``course --help``
never advertises a command that cannot run.
"""
from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

import course.commands as _commands

__all__ = ["main", "available_commands"]


def available_commands():
    """Return ``{name: module}`` for every sub-command that imports.

    Returns
    -------
    dict
        Command name (module name with ``_`` as ``-``) to its module.
    """
    found = {}
    for info in sorted(pkgutil.iter_modules(_commands.__path__), key=lambda i: i.name):
        if info.name.startswith("_"):
            continue
        try:
            module = importlib.import_module(f"course.commands.{info.name}")
        except ImportError:  # a command whose optional dependency is missing is not offered
            continue
        if all(hasattr(module, attr) for attr in ("HELP", "add_arguments", "run")):
            found[info.name.replace("_", "-")] = module
    return found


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
    commands = available_commands()
    parser = argparse.ArgumentParser(
        prog="course",
        description="Feedback-control course kit: demo, chapters, labs, grading and simulation.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, module in commands.items():
        p = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(p)
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    if not args.command:
        parser.print_help()
        return 2
    return int(commands[args.command].run(args) or 0)
