"""Where the course is and what it holds: the one definition of the kit's folders.

A *course folder* (the repository, a copy of it, or the toy course of the tests) holds
``solutions/<lab>/`` (instructor notebooks), ``labs/<lab>/`` (their releases),
``autograder/checks/<lab>.py`` and ``autograder/mutants/<lab>/``. A *lab* is a folder under
``solutions/`` holding an instructor notebook; its notebook is ``<lab>.ipynb`` when present,
otherwise the first ``.ipynb`` in name order. Labs are listed in natural order (``lab10`` after
``lab9``).

The *kit* is the code (``course/``, ``sim/``, ``autograder/``, ``coursekit/``) of the repository this
module is installed from; the course folder defaults to it, or to ``$COURSE_ROOT`` when set.
"""
from __future__ import annotations

import os
import re
from pathlib import Path

__all__ = ["KIT_ROOT", "KIT_PACKAGES", "CourseLayout", "course_root", "natural_key"]

#: The repository holding the installed kit (the folder above ``course/``).
KIT_ROOT = Path(__file__).resolve().parents[1]

#: The kit's Python packages, each a folder under :data:`KIT_ROOT`.
KIT_PACKAGES = ("course", "sim", "autograder", "coursekit")

#: Paths (relative to a course folder) student code must never see: solutions, hidden checks,
#: mutants, the repository's history and a gradebook left at the top.
_INSTRUCTOR_PATHS = ("solutions", "autograder/checks", "autograder/mutants", "autograder/alternatives", ".git",
                     "gradebook.db")

#: Modules of ``autograder/`` a student needs for ``check()`` in a notebook (the sandbox and the
#: batch grader stay with the instructor).
_STUDENT_AUTOGRADER_FILES = ("__init__.py", "framework.py", "results.py", "plain.py", "rules.py", "runner.py",
                             "notebooks.py", "execution.py", "students.py", "registry.py",
                             "notebook.py", "pytest_plugin.py")

#: Files of the bundled packages that are instructor tooling (grading, release, checking).
_INSTRUCTOR_ONLY_FILES = ("course/nbgrader_config.py", "coursekit/commands/release.py",
                          "coursekit/commands/grade.py", "coursekit/commands/check.py")

#: Folders copied whole into the student bundle, and the top-level files that go with them.
_BUNDLE_FOLDERS = ("chapters", "course", "sim", "coursekit")
# (the bundle's README.md and Makefile are written for students by autograder.release, not copied)
_BUNDLE_TOP_FILES = ("pyproject.toml", "requirements.lock", "requirements.in")

_LAB_NAME = re.compile(r"[A-Za-z0-9_]+")


def natural_key(name):
    """Sort key that orders the digit runs of ``name`` as numbers.

    Parameters
    ----------
    name : str
        A name such as ``"lab10"``.

    Returns
    -------
    tuple
        Alternating text and integer parts.

    Examples
    --------
    >>> sorted(["lab10", "lab2", "lab9"], key=natural_key)
    ['lab2', 'lab9', 'lab10']
    """
    return tuple(int(part) if part.isdigit() else part for part in re.split(r"(\d+)", name))


def course_root(root=None):
    """Return the course folder: ``root``, else ``$COURSE_ROOT``, else the kit's repository.

    Parameters
    ----------
    root : str or Path, optional
        An explicit course folder (wins over the environment).

    Returns
    -------
    pathlib.Path
        The folder, resolved.

    Examples
    --------
    >>> course_root("/tmp").as_posix()
    '/tmp'
    """
    if root:
        return Path(root).resolve()
    env = os.environ.get("COURSE_ROOT")
    return Path(env).resolve() if env else KIT_ROOT


class CourseLayout:
    """The folders of one course and the rules about them.

    Parameters
    ----------
    root : str or Path, optional
        Course folder; default :func:`course_root` (``$COURSE_ROOT`` or the kit's repository).

    Attributes
    ----------
    root : pathlib.Path
        The course folder.
    solutions, labs, checks, mutants, dist : pathlib.Path
        ``solutions/``, ``labs/``, ``autograder/checks/``, ``autograder/mutants/`` and
        ``dist/student/`` (the student bundle) under ``root``.

    Examples
    --------
    >>> layout = CourseLayout("/srv/course")
    >>> layout.check_module("lab1").as_posix(), layout.mutant_dir("lab1").as_posix()
    ('/srv/course/autograder/checks/lab1.py', '/srv/course/autograder/mutants/lab1')
    """

    #: Modules of ``autograder/`` copied into the student bundle.
    STUDENT_AUTOGRADER_FILES = _STUDENT_AUTOGRADER_FILES
    #: Bundled files (relative to the kit) that are instructor tooling.
    INSTRUCTOR_ONLY_FILES = _INSTRUCTOR_ONLY_FILES
    #: Folders of the course copied whole into the student bundle.
    BUNDLE_FOLDERS = _BUNDLE_FOLDERS
    #: Top-level files copied into the student bundle.
    BUNDLE_TOP_FILES = _BUNDLE_TOP_FILES

    def __init__(self, root=None):
        self.root = course_root(root)
        self.solutions = self.root / "solutions"
        self.labs = self.root / "labs"
        self.checks = self.root / "autograder" / "checks"
        self.mutants = self.root / "autograder" / "mutants"
        self.alternatives = self.root / "autograder" / "alternatives"
        self.dist = self.root / "dist" / "student"

    def __repr__(self):
        return f"CourseLayout({str(self.root)!r})"

    def __eq__(self, other):
        return isinstance(other, CourseLayout) and other.root == self.root

    def __hash__(self):
        return hash(self.root)

    def lab_names(self):
        """Return the labs: folders of ``solutions/`` holding a notebook, in natural order.

        Returns
        -------
        list of str
            For example ``['lab1', 'lab2', ..., 'lab9', 'lab10']``.

        Examples
        --------
        >>> CourseLayout("/nonexistent").lab_names()
        []
        """
        if not self.solutions.is_dir():
            return []
        found = [p.name for p in self.solutions.iterdir() if self.is_lab(p.name)]
        return sorted(found, key=natural_key)

    def is_lab(self, lab):
        """Return whether ``lab`` names a lab of this course (an instructor notebook exists).

        Parameters
        ----------
        lab : str
            A folder name under ``solutions/``.

        Returns
        -------
        bool
            ``True`` when ``solutions/<lab>/`` holds a notebook and the name is a plain identifier.

        Examples
        --------
        >>> CourseLayout("/nonexistent").is_lab("lab1")
        False
        """
        if not isinstance(lab, str) or not _LAB_NAME.fullmatch(lab):
            return False
        folder = self.solutions / lab
        return folder.is_dir() and any(folder.glob("*.ipynb"))

    def solution_notebook(self, lab):
        """Return the instructor notebook of ``lab``: ``<lab>.ipynb``, else the first notebook of its folder.

        Parameters
        ----------
        lab : str
            The lab's folder name.

        Returns
        -------
        pathlib.Path or None
            ``None`` when the lab has no notebook.

        Examples
        --------
        >>> CourseLayout("/nonexistent").solution_notebook("lab1") is None
        True
        """
        folder = self.solutions / lab
        preferred = folder / f"{lab}.ipynb"
        if preferred.is_file():
            return preferred
        candidates = sorted(folder.glob("*.ipynb")) if folder.is_dir() else []
        return candidates[0] if candidates else None

    def released_notebook(self, lab):
        """Return the path of ``lab``'s released notebook (same file name as the instructor's).

        Parameters
        ----------
        lab : str
            The lab's folder name.

        Returns
        -------
        pathlib.Path
            ``labs/<lab>/<name>.ipynb`` (it may not exist yet).

        Examples
        --------
        >>> CourseLayout("/srv/c").released_notebook("lab1").as_posix()
        '/srv/c/labs/lab1/lab1.ipynb'
        """
        sol = self.solution_notebook(lab)
        return self.labs / lab / (sol.name if sol else f"{lab}.ipynb")

    def check_module(self, lab):
        """Return the path of ``lab``'s check module.

        Parameters
        ----------
        lab : str
            The lab's folder name.

        Returns
        -------
        pathlib.Path
            ``autograder/checks/<lab>.py``.

        Examples
        --------
        >>> CourseLayout("/srv/c").check_module("lab2").name
        'lab2.py'
        """
        return self.checks / f"{lab}.py"

    def mutant_dir(self, lab):
        """Return the folder of ``lab``'s mutants.

        Parameters
        ----------
        lab : str
            The lab's folder name.

        Returns
        -------
        pathlib.Path
            ``autograder/mutants/<lab>/``.

        Examples
        --------
        >>> CourseLayout("/srv/c").mutant_dir("lab2").name
        'lab2'
        """
        return self.mutants / lab

    def mutant_files(self, lab):
        """Return ``lab``'s mutant files in name order (files starting with ``_`` are not mutants).

        Parameters
        ----------
        lab : str
            The lab's folder name.

        Returns
        -------
        list of pathlib.Path
            The ``*.py`` files of :meth:`mutant_dir`.

        Examples
        --------
        >>> CourseLayout("/nonexistent").mutant_files("lab1")
        []
        """
        return _py_files(self.mutant_dir(lab))

    def alternative_files(self, lab):
        """Return ``lab``'s correct alternative versions of graded functions, in name order.

        Parameters
        ----------
        lab : str
            The lab's folder name.

        Returns
        -------
        list of pathlib.Path
            The ``*.py`` files of ``autograder/alternatives/<lab>/`` (``_`` files left out).

        Examples
        --------
        >>> CourseLayout("/nonexistent").alternative_files("lab1")
        []
        """
        return _py_files(self.alternatives / lab)

    def check_lab_names(self):
        """Return the labs that have a check module, in natural order.

        Returns
        -------
        list of str
            Stems of ``autograder/checks/*.py`` (``conftest`` and ``_private`` files left out).

        Examples
        --------
        >>> CourseLayout("/nonexistent").check_lab_names()
        []
        """
        if not self.checks.is_dir():
            return []
        stems = [p.stem for p in self.checks.glob("*.py") if not p.stem.startswith("_") and p.stem != "conftest"]
        return sorted(stems, key=natural_key)

    def instructor_paths(self):
        """Return the paths of this course that student code must never see.

        Returns
        -------
        list of pathlib.Path
            Solutions, check modules, mutants, ``.git`` and a top-level ``gradebook.db``.

        Examples
        --------
        >>> [p.name for p in CourseLayout("/srv/c").instructor_paths()]
        ['solutions', 'checks', 'mutants', 'alternatives', '.git', 'gradebook.db']
        """
        return [self.root / rel for rel in _INSTRUCTOR_PATHS]

    @staticmethod
    def kit_code_dirs():
        """Return the folders of the kit's own code (what the sandbox mounts read-only).

        Returns
        -------
        list of pathlib.Path
            ``course/``, ``sim/``, ``autograder/`` under :data:`KIT_ROOT` (the CLI is not needed there).

        Examples
        --------
        >>> [p.name for p in CourseLayout.kit_code_dirs()]
        ['course', 'sim', 'autograder']
        """
        return [KIT_ROOT / name for name in ("course", "sim", "autograder")]

    @staticmethod
    def nbgrader_config_dir():
        """Return the folder holding ``nbgrader_config.py`` (nbgrader is run from there).

        Returns
        -------
        pathlib.Path
            The kit's ``course/`` folder.

        Examples
        --------
        >>> (CourseLayout.nbgrader_config_dir() / "nbgrader_config.py").is_file()
        True
        """
        return KIT_ROOT / "course"


def _py_files(folder):
    """The ``*.py`` files of ``folder`` in name order, less those starting with ``_``; none if it is missing."""
    if not folder.is_dir():
        return []
    return sorted(p for p in folder.glob("*.py") if not p.name.startswith("_"))
