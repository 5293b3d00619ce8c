"""Tests of course.startup: the slow optional import is kept out of the kit's processes, and nothing is lost.

Each case runs in a fresh interpreter (this one has imported everything already).
"""
import json
import os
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


_NOTE = "Array API Standard Support"  # the heading scipy's xp_capabilities appends to a docstring


def test_without_the_helper_nbgrader_api_loads_the_server_extensions():
    # the premise of defer_nbgrader_init: the day nbgrader's __init__ stops importing them, it can go
    out = _python("import sys, json, nbgrader.api; print(json.dumps('nbgrader.server_extensions' in sys.modules))")
    assert out is True


def test_deferred_nbgrader_imports_its_submodules_without_the_extensions_and_loses_nothing(tmp_path):
    out = _python(
        "import sys, json\n"
        "from course.startup import skip_slow_imports\n"
        "skip_slow_imports()\n"
        "import nbgrader.api, nbgrader.utils\n"
        "from nbgrader.plugins import LateSubmissionPlugin\n"
        "from autograder import nbgrader_db\n"
        "nbgrader.api.get_alembic_version = nbgrader_db.installed_revision  # no alembic script on PATH here\n"
        "gb = nbgrader.api.Gradebook('sqlite:///%s')\n"
        "gb.update_or_create_assignment('lab1'); gb.add_student('ada'); gb.db.commit()\n"
        "before = 'nbgrader.server_extensions' in sys.modules\n"
        "import nbgrader\n"
        "points = nbgrader._jupyter_server_extension_points()\n"
        "print(json.dumps([before, [s.id for s in gb.students], nbgrader.__version__, points,\n"
        "                  'nbgrader.server_extensions' in sys.modules]))" % (tmp_path / "gradebook.db"))
    import nbgrader

    assert out == [False, ["ada"], nbgrader.__version__, [{"module": "nbgrader"}], True]


def test_a_name_nbgrader_never_defines_is_still_an_attribute_error():
    out = _python(
        "import json\n"
        "from course.startup import defer_nbgrader_init\n"
        "assert defer_nbgrader_init()\n"
        "import nbgrader\n"
        "try:\n"
        "    nbgrader.no_such_name; found = True\n"
        "except AttributeError:\n"
        "    found = False\n"
        "print(json.dumps([found, hasattr(nbgrader, '__version__')]))")
    assert out == [False, True]


def test_without_the_helper_scipy_parses_docstrings_to_add_notes():
    out = _python("import json, scipy.signal; print(json.dumps(%r in scipy.signal.lfilter.__doc__))" % _NOTE)
    assert out is True


def test_after_the_helper_scipy_keeps_its_docstrings_as_written_and_computes_the_same():
    code = (
        "import json, sys\n"
        "%s"
        "import numpy as np, scipy.signal, scipy.stats, control\n"
        "y = scipy.signal.lfilter([1.0], [1.0, -0.5], np.ones(4))\n"
        "t, s = control.step_response(control.tf([1], [1, 1]), np.linspace(0, 1, 3))\n"
        "doc = scipy.signal.lfilter.__doc__\n"
        "print(json.dumps([%r in doc, len(doc.split('Examples')[0]), y.tolist(), s.round(12).tolist(),\n"
        "                  scipy.stats.norm.cdf(0.0)]))")
    patched = _python(code % ("from course.startup import skip_slow_imports; skip_slow_imports()\n", _NOTE))
    plain = _python(code % ("", _NOTE))
    assert patched[0] is False and plain[0] is True
    assert patched[2:] == plain[2:]
    assert patched[1] > 500  # the docstring itself is kept (its text up to Examples), only the note is gone


def test_the_scipy_hook_is_undone_after_the_zygote_block():
    out = _python(
        "import json, sys\n"
        "from course.startup import without_slow_imports, _DocAsWritten\n"
        "with without_slow_imports():\n"
        "    import scipy.signal\n"
        "    inside = scipy.signal.lfilter.__doc__\n"
        "import scipy._lib._array_api as a\n"
        "hooks = [type(f).__name__ for f in sys.meta_path if type(f).__name__ == '_AfterImport']\n"
        "print(json.dumps([%r in inside, a.FunctionDoc is not _DocAsWritten, hooks]))" % _NOTE)
    assert out == [False, True, []]


def test_the_command_line_asks_for_one_blas_thread_before_numpy_loads():
    out = _python(
        "import sys, json, os, contextlib, io\n"
        "for name in ('OPENBLAS_NUM_THREADS', 'OMP_NUM_THREADS', 'MKL_NUM_THREADS'):\n"
        "    os.environ.pop(name, None)\n"
        "from coursekit.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):\n"
        "    main(['--help'])\n"
        "before = 'numpy' in sys.modules\n"
        "print(json.dumps([before, os.environ['OPENBLAS_NUM_THREADS'], os.environ['OMP_NUM_THREADS']]))")
    assert out == [False, "1", "1"]


def test_a_thread_count_the_user_set_is_kept():
    out = _python(
        "import os, json\n"
        "os.environ['OPENBLAS_NUM_THREADS'] = '2'\n"
        "from course.startup import one_blas_thread\n"
        "took = one_blas_thread()\n"
        "print(json.dumps([took, os.environ['OPENBLAS_NUM_THREADS'], os.environ['MKL_NUM_THREADS']]))")
    assert out == [True, "2", "1"]


def test_the_checks_of_labs_without_algebra_load_no_sympy():
    # sympy costs about a second in the grader; the models import it only where they derive something
    code = ("import sys; from pathlib import Path; from autograder import registry\n"
            "for lab in ('lab6', 'lab8', 'lab10'): registry.load_checks(lab, Path('.'))\n"
            "assert 'sympy' not in sys.modules, 'sympy was imported'\n"
            "from course.models.flexible_joint import characteristic_polynomial_coefficients as c\n"
            "assert 'sympy' in sys.modules and c.__module__.endswith('symbolic')\n"
            "from course.models import dc_motor, gearbox\n"
            "assert str(dc_motor.power_balance()['Kt']) == 'K_b'\n"
            "assert str(gearbox.derive_optimal_ratio()['eta_star']) == 'sqrt(J_M)/sqrt(J_L)'\n")
    proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120,
                          env={**os.environ, "MPLBACKEND": "Agg"})
    assert proc.returncode == 0, proc.stderr
