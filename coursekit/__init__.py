"""The ``course`` command line: the kit's top floor.

``coursekit`` stands on the library packages (``course``, ``sim``, ``autograder``); none of them
imports it. Each sub-command is one module of :mod:`coursekit.commands`.
"""
