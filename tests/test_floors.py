"""The kit's floors only look down: course/ imports nothing of the kit, sim/ and autograder/ stand on course/,
and nothing imports the command line (coursekit/)."""
import ast

import pytest

from course.layout import KIT_ROOT

#: package -> kit packages it may import (besides itself)
ALLOWED = {
    "course": set(),
    "sim": {"course"},
    "autograder": {"course", "sim"},  # a lab's checks may drive the simulator
    "coursekit": {"course", "sim", "autograder"},
}
KIT = set(ALLOWED)


def _imports(path):
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name.split(".")[0]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.lineno, node.module.split(".")[0]


@pytest.mark.parametrize("package", sorted(ALLOWED))
def test_floors_only_look_down(package):
    wrong = []
    for path in sorted((KIT_ROOT / package).rglob("*.py")):
        for line, top in _imports(path):
            if top in KIT and top != package and top not in ALLOWED[package]:
                wrong.append(f"{path.relative_to(KIT_ROOT)}:{line} imports {top}")
    assert not wrong, "\n".join(wrong)


def test_sim_and_autograder_need_not_know_about_each_other_except_the_checks():
    wrong = [f"{p.relative_to(KIT_ROOT)}:{line}" for p in sorted((KIT_ROOT / "autograder").rglob("*.py"))
             if "checks" not in p.relative_to(KIT_ROOT).parts
             for line, top in _imports(p) if top == "sim"]
    assert not wrong, wrong
