"""``pending``: a figure cell never stops "Run all" because of a student function, and names the function."""
import itertools
import linecache

import numpy as np
import pytest

from course import labtools


_CELLS = itertools.count()


def run_cell(source, namespace):
    """Run ``source`` as IPython runs a cell: its own code object and file name, its lines in linecache."""
    name = f"<cell-{next(_CELLS)}>"
    linecache.cache[name] = (len(source), None, source.splitlines(True), name)
    exec(compile(source, name, "exec"), namespace)


@pytest.fixture
def notebook():
    ns = {"__name__": "__main__", "np": np, "pending": labtools.pending}
    run_cell("def closed_loop_tf(n, d):\n    return (n, d)\n"            # a tuple, not a transfer function
             "def closed_loop_poles(n, d):\n    return np.roots(d)\n"
             "def transform(f):\n    raise ZeroDivisionError('oops')\n"
             "def unfinished(x):\n    raise NotImplementedError('not yet done')\n", ns)
    return ns


def test_wrong_type_names_the_function_on_the_failing_line(notebook, capsys):
    run_cell('with pending("the figure"):\n    p = closed_loop_poles([1], [1, 2])\n'
             '    T = closed_loop_tf([1], [1, 2]).ninputs\n', notebook)
    out = capsys.readouterr().out
    assert out.startswith("(the figure could not use what closed_loop_tf() returned: AttributeError")
    assert 'check("closed_loop_tf")' in out and "closed_loop_poles" not in out


def test_value_used_later_names_every_function_of_the_cell(notebook, capsys):
    # the failing line uses only T; any of the cell's functions (also inside a comprehension) may be at fault
    run_cell('with pending("figure 1"):\n    T = closed_loop_tf([1], [1, 2])\n'
             '    ps = [closed_loop_poles([1], [1, k]) for k in (1, 2)]\n    T.ninputs\n', notebook)
    out = capsys.readouterr().out
    assert "figure 1 stopped with AttributeError" in out
    assert 'check("closed_loop_tf"), check("closed_loop_poles")' in out


def test_exception_inside_a_student_function_names_it(notebook, capsys):
    run_cell('with pending("the table"):\n    closed_loop_poles([1], [1, 2])\n    transform(1)\n', notebook)
    out = capsys.readouterr().out
    assert "the table stopped: transform() raised ZeroDivisionError: oops" in out and 'check("transform")' in out


def test_unwritten_function_is_waited_for(notebook, capsys):
    run_cell('with pending("the poles"):\n    unfinished(1)\n', notebook)
    assert capsys.readouterr().out == "(the poles is waiting for unfinished(), which is not written yet: not yet done)\n"


def test_error_of_the_course_code_itself_is_raised(notebook):
    with pytest.raises(TypeError):
        run_cell('with pending("the figure"):\n    np.zeros(2) @ "text"\n', notebook)
