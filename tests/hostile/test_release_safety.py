"""The student bundle and labs/ hold no solution code and no hidden check (every lab, and the toy lab)."""
import ast
import re
from pathlib import Path

import nbformat
import pytest

from autograder import release, runner
from autograder.framework import checks_of

ROOT = Path(__file__).resolve().parent.parent.parent
TOY = ROOT / "tests" / "autograder" / "fixtures" / "toycourse"
MARKERS = ("### BEGIN SOLUTION", "### END SOLUTION", "### BEGIN HIDDEN TESTS", "### END HIDDEN TESTS")


def _solution_lines(root, lab):
    """Lines inside the solution regions and hidden-test blocks of the instructor notebook (non-trivial ones)."""
    lines = []
    for path in (root / "solutions" / lab).glob("*.ipynb"):
        nb = nbformat.read(path, as_version=4)
        for cell in nb.cells:
            inside = False
            for line in cell.source.split("\n"):
                s = line.strip()
                if s in ("### BEGIN SOLUTION", "### BEGIN HIDDEN TESTS"):
                    inside = True
                elif s in ("### END SOLUTION", "### END HIDDEN TESTS"):
                    inside = False
                elif inside and len(s) >= 16 and not s.startswith("#") and not re.fullmatch(r"[\w\s,.=()\[\]'\"]*", s):
                    lines.append(s)
    return lines


def _hidden_check_names(root, lab):
    return [f.__name__ for f in checks_of(runner.load_checks(lab, root), hidden=True)]


CASES = [pytest.param(ROOT, lab, id=lab) for lab in release.lab_names(ROOT)
         if (ROOT / "labs" / lab).is_dir() and (ROOT / "autograder" / "checks" / f"{lab}.py").is_file()]
CASES.append(pytest.param(TOY, "toylab", id="toylab-fixture"))


@pytest.fixture(scope="module")
def bundles(tmp_path_factory):
    out = {}
    for root in {ROOT, TOY}:
        out[root] = release.build_student_bundle(root, tmp_path_factory.mktemp("bundle") / "student")
    return out


def _texts(folder):
    for path in sorted(folder.rglob("*")):
        if path.is_file() and path.suffix in (".py", ".ipynb", ".md", ".txt", ".toml", ".json", ".cfg", ""):
            yield path, path.read_text(encoding="utf-8", errors="replace")


@pytest.mark.parametrize("root, lab", CASES)
def test_no_solution_code_or_hidden_check_is_released(bundles, root, lab):
    bundle = bundles[root]
    assert not (bundle / "solutions").exists() and not (bundle / "autograder" / "mutants").exists()
    secrets = _solution_lines(root, lab)
    hidden = _hidden_check_names(root, lab)
    assert hidden, f"{lab} has no hidden checks to protect"
    for folder in (bundle, root / "labs" / lab):
        for path, text in _texts(folder):
            rel = path.relative_to(folder).parts
            released_material = path.suffix == ".ipynb" and "chapters" not in rel or "autograder" in rel
            if not released_material:
                continue  # chapters teach and may share a generic line with a solution
            for marker in MARKERS:
                assert marker not in text, f"{path} contains {marker!r}"
            if True:
                for line in secrets:
                    assert line not in text, f"{path} contains the solution line {line!r}"
            for name in hidden:
                assert not re.search(rf"\b{re.escape(name)}\b", text), f"{path} names the hidden check {name}"


@pytest.mark.parametrize("root, lab", CASES)
def test_public_check_module_keeps_exactly_the_public_checks(bundles, root, lab):
    public = bundles[root] / "autograder" / "checks" / f"{lab}.py"
    tree = ast.parse(public.read_text())
    names = {n.name for n in tree.body if isinstance(n, ast.FunctionDef) and n.name.startswith("test_")}
    expected = {f.__name__ for f in checks_of(runner.load_checks(lab, root), hidden=False)}
    assert names == expected
    assert "hidden=True" not in public.read_text()
