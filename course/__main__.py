"""``python -m course`` still runs the command line, which lives in :mod:`coursekit` (the top floor).

The library never imports this file (only ``python -m course`` runs it), so ``course`` stays below the CLI.
"""
import runpy

runpy.run_module("coursekit", run_name="__main__", alter_sys=True)
