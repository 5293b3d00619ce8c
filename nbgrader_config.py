"""nbgrader's configuration when its commands run from the kit's root (``nbgrader autograde lab1``...).

The course's settings live in ``course/nbgrader_config.py``; this file only loads them, so the
kit's root is the nbgrader course folder the README describes (``gradebook.db``, ``submitted/``,
``autograded/``, ``feedback/``).
"""
import os

load_subconfig(os.path.join(os.path.dirname(os.path.abspath(__file__)), "course", "nbgrader_config.py"))  # noqa: F821
