"""Tests of course.layout: the one definition of where the course is and what a lab is."""
from pathlib import Path

import pytest

from course import layout
from course.layout import KIT_ROOT, CourseLayout, course_root, natural_key


def _lab(root, name, notebook=None):
    folder = root / "solutions" / name
    folder.mkdir(parents=True)
    (folder / (notebook or f"{name}.ipynb")).write_text("{}")


def test_labs_sort_naturally_and_need_a_notebook(tmp_path):
    for name in ("lab10", "lab2", "lab9", "lab1"):
        _lab(tmp_path, name)
    (tmp_path / "solutions" / "notes").mkdir()            # a folder without a notebook is not a lab
    (tmp_path / "solutions" / "README.md").write_text("")  # nor is a file
    assert CourseLayout(tmp_path).lab_names() == ["lab1", "lab2", "lab9", "lab10"]


def test_a_lab_notebook_is_its_own_name_first_then_the_first_one(tmp_path):
    _lab(tmp_path, "lab1", "b.ipynb")
    (tmp_path / "solutions" / "lab1" / "a.ipynb").write_text("{}")
    lay = CourseLayout(tmp_path)
    assert lay.solution_notebook("lab1").name == "a.ipynb"
    (tmp_path / "solutions" / "lab1" / "lab1.ipynb").write_text("{}")
    assert lay.solution_notebook("lab1").name == "lab1.ipynb"
    assert lay.released_notebook("lab1") == tmp_path.resolve() / "labs" / "lab1" / "lab1.ipynb"
    assert lay.solution_notebook("lab2") is None


@pytest.mark.parametrize("name", ["", "../lab1", "lab 1", "lab1/x", None])
def test_odd_names_are_not_labs(tmp_path, name):
    _lab(tmp_path, "lab1")
    assert not CourseLayout(tmp_path).is_lab(name)


def test_root_honours_course_root_and_an_explicit_root_wins(tmp_path, monkeypatch):
    monkeypatch.delenv("COURSE_ROOT", raising=False)
    assert CourseLayout().root == KIT_ROOT == Path(layout.__file__).resolve().parents[1]
    monkeypatch.setenv("COURSE_ROOT", str(tmp_path))
    assert CourseLayout().root == tmp_path.resolve() == course_root()
    other = tmp_path / "other"
    assert CourseLayout(other).root == other.resolve()


def test_the_kit_is_a_course_with_its_labs_in_order():
    lay = CourseLayout(KIT_ROOT)
    labs = lay.lab_names()
    assert labs and labs == sorted(labs, key=natural_key)
    assert set(labs) <= set(lay.check_lab_names())
    for lab in labs:
        assert lay.check_module(lab).is_file() and lay.mutant_files(lab)


def test_instructor_paths_cover_what_student_code_must_not_see(tmp_path):
    hidden = CourseLayout(tmp_path).instructor_paths()
    rel = {p.relative_to(tmp_path.resolve()).as_posix() for p in hidden}
    assert {"solutions", "autograder/checks", "autograder/mutants", ".git", "gradebook.db"} <= rel


def test_the_sandbox_and_the_grader_hide_the_layouts_paths(tmp_path):
    """Both hide lists come from the layout (one list, not two that can drift apart)."""
    import inspect

    from autograder import grading, sandbox

    assert "instructor_paths()" in inspect.getsource(sandbox.Sandbox.__init__)
    assert "instructor_paths()" in inspect.getsource(grading.start_sandbox)
    assert "start_sandbox(" in inspect.getsource(grading.Grader.__init__)  # and the batch's early zygote


def test_bundle_lists_name_real_files():
    for name in CourseLayout.STUDENT_AUTOGRADER_FILES:
        assert (KIT_ROOT / "autograder" / name).is_file(), name
    for rel in CourseLayout.INSTRUCTOR_ONLY_FILES:
        assert (KIT_ROOT / rel).is_file(), rel
    assert (CourseLayout.nbgrader_config_dir() / "nbgrader_config.py").is_file()


def test_student_autograder_files_import_nothing_outside_the_bundle():
    """The bundle's autograder modules import only each other, course, and third-party packages."""
    import ast

    shipped = {name[:-3] for name in CourseLayout.STUDENT_AUTOGRADER_FILES}
    for name in CourseLayout.STUDENT_AUTOGRADER_FILES:
        tree = ast.parse((KIT_ROOT / "autograder" / name).read_text())
        for node in ast.walk(tree):
            mods = []
            if isinstance(node, ast.ImportFrom) and node.module:
                mods = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
            elif isinstance(node, ast.Import):
                mods = [a.name for a in node.names]
            for mod in mods:
                parts = mod.split(".")
                if parts[0] == "autograder" and len(parts) > 1 and parts[1] not in shipped | {"checks"}:
                    # a lazy import inside a function is allowed only for instructor-side paths
                    pytest.fail(f"autograder/{name} imports {mod}, which the student bundle does not ship")
