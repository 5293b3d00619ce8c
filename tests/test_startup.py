"""Tests of course.startup: the slow optional import is kept out of the kit's processes, and nothing is lost.

Each case runs in a fresh interpreter (this one has imported everything already).
"""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from course.startup import SLOW_OPTIONAL

ROOT = Path(__file__).resolve().parent.parent


def _python(code):
    proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_without_the_helper_nbformat_pays_for_the_grammar():
    # the premise: if jsonschema stops importing it, the helper has no reason to exist
    out = _python("import sys, json, nbformat; print(json.dumps(sorted(set(sys.modules) & set(%r))))"
                  % (SLOW_OPTIONAL,))
    assert out == sorted(SLOW_OPTIONAL)


def test_after_the_helper_notebooks_still_validate_and_the_grammar_is_not_loaded():
    out = _python(
        "import sys, json\n"
        "from course.startup import skip_slow_imports\n"
        "skip_slow_imports()\n"
        "import nbformat, nbgrader.api\n"
        "nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell('x = 1')])\n"
        "nbformat.validate(nb)\n"
        "bad = nbformat.v4.new_notebook(); bad.cells.append({'cell_type': 'code'})\n"
        "try:\n"
        "    nbformat.validate(bad); caught = False\n"
        "except nbformat.ValidationError:\n"
        "    caught = True\n"
        "print(json.dumps([caught] + [sys.modules.get(n, 'absent') is None for n in %r]))" % (SLOW_OPTIONAL,))
    assert out == [True] + [True] * len(SLOW_OPTIONAL)


@pytest.mark.parametrize("version", ["v3", "v4"])
def test_no_notebook_schema_uses_a_format(version):
    """What the helper gives up is jsonschema's IRI format checks: nbformat's schemas use no format at all."""
    import nbformat

    folder = Path(nbformat.__file__).parent / version
    schemas = sorted(folder.glob("*.schema.json"))
    assert schemas

    def formats(node):
        if isinstance(node, dict):
            found = [node["format"]] if isinstance(node.get("format"), str) else []  # a property named "format" is a dict
            return found + [f for v in node.values() for f in formats(v)]
        if isinstance(node, list):
            return [f for v in node for f in formats(v)]
        return []
    for schema in schemas:
        assert formats(json.loads(schema.read_text())) == [], schema.name


def test_the_command_line_marks_it_absent():
    out = _python(
        "import sys, json, contextlib, io\n"
        "from coursekit.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):\n"
        "    main(['--help'])\n"
        "print(json.dumps([sys.modules.get(n, 'absent') is None for n in %r]))" % (SLOW_OPTIONAL,))
    assert out == [True] * len(SLOW_OPTIONAL)


def test_after_the_block_a_student_can_still_import_it():
    """The zygote imports the libraries inside the block; the children it forks run student code after it."""
    out = _python(
        "import sys, json, importlib\n"
        "from course.startup import without_slow_imports\n"
        "with without_slow_imports():\n"
        "    import nbformat\n"
        "    inside = [sys.modules.get(n, 'absent') is None for n in %r]\n"
        "after = [importlib.import_module(n) is not None for n in %r]\n"
        "print(json.dumps(inside + after))" % (SLOW_OPTIONAL, SLOW_OPTIONAL))
    assert out == [True] * (2 * len(SLOW_OPTIONAL))
