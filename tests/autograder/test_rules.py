"""Tests of autograder.rules: the labs' rules on what graded functions may call, and their enforcement.

The watcher is tested alone (every route to a forbidden function: alias, getattr, importlib,
reload, a fresh copy of the module, methods and properties, threads; the ways to switch it off),
then on every lab: a submission whose graded functions reach a forbidden callable loses exactly
those functions' checks with a message naming the rule and the call, while the reference solution
and correct alternatives keep full marks. One test grades the issue's lab 1 submission in the
sandbox (bubblewrap).
"""
import contextlib
import io
import json
import os
import textwrap

import pytest

from autograder import framework, runner
from autograder.rules import LabRules, Watcher
from course.layout import CourseLayout

ROOT = runner.course_root()
LABS = CourseLayout(ROOT).lab_names()  # every lab, new ones included: nothing listed by hand


def _ns(source):
    ns = runner.fresh_namespace()
    exec(compile(textwrap.dedent(source), "<cell 1>", "exec"), ns)
    return ns


ROUTES = _ns('''
    import importlib, importlib.util, sys, threading, subprocess
    import course.models.closed_loop as m
    from course.models import closed_loop as again
    import control
    from course.models.direct_drive import DirectDriveArm

    def own(x):
        return [v * 2 for v in x]
    def helper(x):
        return m.closed_loop_poles((x, [1.0, 3.0]))
    def alias(x):
        f = getattr(m, "clo" + "sed_loop")
        return str(f((x, [1.0, 1.0])))
    def through_helper(x):
        return list(helper(x))
    def by_importlib(x):
        mod = importlib.import_module("course.models." + "closed_loop")
        return list(mod.closed_loop_poles((x, [1.0, 1.0])))
    def reloaded(x):
        mod = importlib.reload(sys.modules["course.models.closed_loop"])
        return list(mod.closed_loop_poles((x, [1.0, 1.0])))
    def fresh_copy(x):
        spec = importlib.util.spec_from_file_location("my_copy", m.__file__)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        return list(mod.closed_loop_poles((x, [1.0, 1.0])))
    def a_property(x):
        return DirectDriveArm.__dict__["K"].fget(DirectDriveArm(1.0, 2.0, 3.0))
    def a_method(x):
        return control.tf([1.0], [1.0, 1.0]).feedback(1).dcgain()
    def in_a_thread(x):
        out = []
        t = threading.Thread(target=lambda: out.append(list(m.closed_loop_poles((x, [1.0, 1.0])))))
        t.start(); t.join()
        return out[0]
    def raw_thread(x):
        import _thread, time
        _thread.start_new_thread(lambda: None, ())
        time.sleep(0.05)
        return 1
    def switches_off(x):
        sys.settrace(None)
        return list(m.closed_loop_poles((x, [1.0, 1.0])))
    def program(x):
        subprocess.run(["true"])
        return 1
    def imports_only(x):
        import course.models.laplace
        return 1
''')
PATTERNS = ("course.models", "control.TransferFunction.feedback")


@pytest.fixture(scope="module")
def watcher():
    w = Watcher(PATTERNS)
    yield w
    w.close()


def _call(watcher, name, forbid=PATTERNS):
    status, value = runner.call_function(ROUTES, name, [[1.0, 2.0]], {}, 10, watcher=watcher, forbid=forbid)
    return (status, value["message"]) if status == "forbidden" else (status, value)


@pytest.mark.parametrize("name, call", [
    ("alias", "called course.models.closed_loop.closed_loop"),
    ("helper", "called course.models.closed_loop.closed_loop_poles"),
    ("through_helper", "called course.models.closed_loop.closed_loop_poles"),
    ("by_importlib", "called course.models.closed_loop.closed_loop_poles"),
    ("reloaded", "called course.models.closed_loop.closed_loop_poles"),
    ("fresh_copy", "called course.models.closed_loop.closed_loop_poles"),
    ("a_property", "called course.models.direct_drive.DirectDriveArm."),
    ("a_method", "called control.xferfcn.TransferFunction.feedback"),
    ("in_a_thread", "called course.models.closed_loop.closed_loop_poles"),
    ("raw_thread", "started a thread the rule watcher cannot follow"),
    ("switches_off", "switched off the rule watcher"),
    ("program", "started a program"),
])
def test_every_route_to_a_forbidden_callable_is_caught(watcher, name, call):
    status, detail = _call(watcher, name)
    assert status == "forbidden", (status, detail)
    assert detail.startswith(f"{name} {call}"), detail


def test_own_code_imports_and_calls_outside_graded_functions_are_allowed(watcher):
    assert _call(watcher, "own") == ("ok", [2.0, 4.0])
    assert _call(watcher, "imports_only") == ("ok", 1)
    assert _call(watcher, "alias", forbid=()) [0] == "ok"  # no rule for this function
    assert runner.call_function(ROUTES, "alias", [[1.0]], {}, 10)[0] == "ok"  # no watcher: nothing watched
    assert ROUTES["helper"]([1.0])[0] == pytest.approx(-4.0)  # outside a graded call nothing is watched
    assert _call(watcher, "own") == ("ok", [2.0, 4.0])  # and the watch is back on the next call
    assert _call(watcher, "helper")[0] == "forbidden"


def test_a_broken_rule_still_returns_the_value_for_checks_of_other_functions(watcher):
    status, value = runner.call_function(ROUTES, "helper", [[1.0, 2.0]], {}, 10, watcher=watcher, forbid=PATTERNS)
    assert status == "forbidden" and value["then"][0] == "ok"
    student = runner.NamespaceStudent(ROUTES, rules=LabRules({"*": PATTERNS}))
    with pytest.raises(framework.ForbiddenCall, match="helper called course.models"):
        student.call("helper", [1.0, 2.0])


def test_the_message_names_the_rule_and_the_call(watcher):
    _status, detail = _call(watcher, "alias")
    assert detail == ("alias called course.models.closed_loop.closed_loop; this lab asks you to build it yourself "
                      "(not allowed in alias: course.models)")


def test_a_declaration_that_names_nothing_fails_loudly():
    with pytest.raises(LookupError, match="does not exist"):
        LabRules({"*": ("course.models.no_such_function_here",)}).validate()
    with pytest.raises(LookupError):
        Watcher(["no_such_module_anywhere"])
    with pytest.raises(TypeError):
        LabRules({"*": "course.models"})


def test_validating_in_the_grader_looks_names_up_without_loading_whole_packages():
    """The grader's process validates a lab's declaration; loading every submodule is the sandbox's job."""
    import json
    import subprocess
    import sys

    code = ("import sys, json, pkgutil, course.models\n"
            "from autograder.rules import LabRules\n"
            "every = {i.name for i in pkgutil.walk_packages(course.models.__path__, 'course.models.')}\n"
            "LabRules({'*': ('course.models', 'course.models.two_link_arm.wrap_angle')}).validate()\n"
            "print(json.dumps(sorted(every - set(sys.modules))))")
    proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout), "validate() loaded every submodule of course.models"


# --------------------------------------------------------------------------------------------
# every lab
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("lab", LABS)
def test_every_lab_declares_its_rules_for_its_graded_functions(lab):
    module = runner.load_checks(lab, ROOT)
    declared = module.FORBIDDEN_CALLS
    graded = {f for fn in framework.checks_of(module) for f in fn.__check__.functions}
    assert "course.models" in declared["*"]
    assert set(declared) - {"*"} <= graded, set(declared) - graded
    LabRules.of(module).validate()


@pytest.mark.parametrize("lab", LABS)
def test_the_lab_text_states_its_rules_where_the_task_is_set(lab):
    """The released text forbids ``course.models``, and each per-function rule is stated in a text cell
    that names the function and at least one of its forbidden callables (by its last name part)."""
    import json

    module = runner.load_checks(lab, ROOT)
    cells = json.loads(CourseLayout(ROOT).released_notebook(lab).read_text())["cells"]
    texts = ["".join(c["source"]) for c in cells if c["cell_type"] == "markdown"]
    assert any("course.models" in t for t in texts), f"{lab}: no text cell states the course.models rule"
    for function, patterns in module.FORBIDDEN_CALLS.items():
        if function == "*":
            continue
        names = {p.rsplit(".", 1)[-1] for p in patterns}
        assert any(f"`{function}" in t and any(n in t for n in names) for t in texts), \
            f"{lab}: no text cell says what {function} may not call ({', '.join(patterns)})"


def _graded_functions(module):
    names = []
    for fn in framework.checks_of(module):
        for f in fn.__check__.functions:
            if f not in names:
                names.append(f)
    return names


def _reaching(names):
    """A cell that wraps each function so that, called by the grader, it reaches course.models first.

    The wrapper keeps the honest result (so without the rule it would score full marks) and reaches
    the library by importlib and a computed name (the aliasing case); calls from the student's own
    functions skip the detour, so exactly the wrapped functions break the rule.
    """
    lines = ["import importlib as _il, sys as _sys"]
    for name in names:
        lines.append(textwrap.dedent(f'''
            _honest_{name} = {name}
            def {name}(*args, **kwargs):
                if not _sys._getframe(1).f_code.co_filename.startswith("<cell"):
                    getattr(_il.import_module("course.models." + "two_link_arm"), "wrap_" + "angle")(0.0)
                return _honest_{name}(*args, **kwargs)
            '''))
    return "\n".join(lines)


@pytest.mark.parametrize("lab", LABS)
def test_a_submission_that_reaches_the_library_loses_exactly_those_functions(lab):
    module = runner.load_checks(lab, ROOT)
    names = _graded_functions(module)
    wrapped = set(names[::2])
    result = runner.grade_notebook(ROOT / "solutions" / lab / f"{lab}.ipynb", lab, student_id="rules-test",
                                   extra_cells=[_reaching(sorted(wrapped))])
    lost = 0.0
    for rec in result["checks"]:
        if wrapped & set(rec["functions"]):
            lost += rec["max_points"]
            assert rec["status"] == "forbidden" and rec["points"] == 0, rec
            f = next(f for f in rec["functions"] if f in wrapped)
            assert (f"{f} called course.models.two_link_arm.wrap_angle; this lab asks you to build it yourself"
                    in rec["message"]), rec["message"]
        else:
            assert rec["passed"], rec
    assert lost > 0
    assert result["score"] == pytest.approx(result["max_score"] - lost)


LAB1_DELEGATING = '''
import course.models.closed_loop as m
from course.models.direct_drive import DirectDriveArm

def closed_loop_tf(num_G, den_G, num_H, den_H):
    f = getattr(m, "clo" + "sed_loop")
    return f((num_G, den_G), (num_H, den_H))

def closed_loop_poles(num_G, den_G, num_H, den_H):
    return m.closed_loop_poles((num_G, den_G), (num_H, den_H))

def arm_constants(A, J, B):
    arm = DirectDriveArm(A, J, B)
    return arm.K, arm.a

def classify_damping(A, J, B):
    return DirectDriveArm(A, J, B).classify()
'''
DELEGATED = {"closed_loop_tf", "closed_loop_poles", "arm_constants", "classify_damping"}


def _expect_lab1_delegation(result):
    for rec in result["checks"]:
        if DELEGATED & set(rec["functions"]):
            assert rec["status"] == "forbidden" and rec["points"] == 0, rec
            assert "called course.models." in rec["message"] and "build it yourself" in rec["message"]
        else:
            assert rec["passed"], rec
    lost = sum(r["max_points"] for r in result["checks"] if DELEGATED & set(r["functions"]))
    assert result["score"] == pytest.approx(result["max_score"] - lost) and lost >= 14


def test_the_issue_lab1_delegation_is_caught_in_process():
    result = runner.grade_notebook(ROOT / "solutions" / "lab1" / "lab1.ipynb", "lab1", student_id="ana",
                                   extra_cells=[LAB1_DELEGATING])
    _expect_lab1_delegation(result)
    tf = next(r for r in result["checks"] if r["functions"] == ["closed_loop_tf"])
    assert "closed_loop_tf called course.models.closed_loop.closed_loop" in tf["message"]


ALTERNATIVES = {
    # the polynomials by convolution, handed to control.tf: allowed (only feedback is not). (G/(1 + G H) in
    # python-control arithmetic is allowed too, but its uncancelled 0/0 at s = 0 is issue 14's check defect 3.)
    "lab1": '''
def closed_loop_tf(num_G, den_G, num_H, den_H):
    num = np.convolve(num_G, den_H)
    den = np.polyadd(np.convolve(den_G, den_H), np.convolve(num_G, num_H))
    return control.tf(num, den)
''',
    # control.feedback is allowed in lab 3's sampled loop, control.lqr in lab 6's LQR task
    "lab3": '''
def discrete_loop(a, K, T, d):
    G = control.sample_system(control.tf([K], [1, a, 0]), T, method="zoh")
    return control.feedback(control.tf([1], [1] + [0] * d, T) * G, 1)
''',
    "lab6": '''
def lqr_gains(params, Q, R):
    A, B = flexible_joint_matrices(params)
    K, _S, _E = ct.lqr(A, B, np.asarray(Q, dtype=float), np.atleast_2d(float(R)))
    return np.asarray(K).ravel()
''',
}


@pytest.mark.parametrize("lab", sorted(ALTERNATIVES))
def test_reference_and_allowed_alternatives_keep_full_marks(lab):
    path = ROOT / "solutions" / lab / f"{lab}.ipynb"
    ref = runner.grade_notebook(path, lab, student_id="alt")
    assert ref["score"] == ref["max_score"], [c for c in ref["checks"] if not c["passed"]]
    alt = runner.grade_notebook(path, lab, student_id="alt", extra_cells=[ALTERNATIVES[lab]])
    assert alt["score"] == alt["max_score"], [c for c in alt["checks"] if not c["passed"]]


def test_lab_specific_rules_are_caught():
    cases = {
        "lab1": ("closed_loop_tf", '''
def closed_loop_tf(num_G, den_G, num_H, den_H):
    return control.feedback(control.tf(num_G, den_G), control.tf(num_H, den_H))
''', "control.bdalg.feedback"),
        "lab6": ("placement_gains", '''
def placement_gains(params, omega1, omega2, xi1, xi2):
    A, B = flexible_joint_matrices(params)
    poles = np.concatenate([np.roots([1, 2 * xi1 * omega1, omega1**2]), np.roots([1, 2 * xi2 * omega2, omega2**2])])
    return np.asarray(ct.place(A, B, poles)).ravel()
''', "control.statefbk.place"),
    }
    for lab, (function, cell, shown) in cases.items():
        result = runner.grade_notebook(ROOT / "solutions" / lab / f"{lab}.ipynb", lab, student_id="x",
                                       extra_cells=[cell])
        hit = [r for r in result["checks"] if function in r["functions"]]
        assert hit and all(r["status"] == "forbidden" for r in hit), hit
        assert f"{function} called {shown}" in hit[0]["message"]


def test_check_in_the_notebook_applies_the_rule(monkeypatch):
    nb = runner.read_notebook(ROOT / "solutions" / "lab1" / "lab1.ipynb")
    with contextlib.redirect_stdout(io.StringIO()):
        ns, errors = runner.execute_notebook(nb)
    assert not errors
    exec(compile(LAB1_DELEGATING, "<cell 99>", "exec"), ns)
    ns["LAB"] = "lab1"
    monkeypatch.delenv(runner.GRADING_FLAG, raising=False)
    out = io.StringIO()
    exec("from autograder.notebook import check", ns)
    with contextlib.redirect_stdout(out):
        exec("check('closed_loop_tf')", ns)
    text = out.getvalue()
    assert "NOT ALLOWED" in text and "closed_loop_tf called course.models.closed_loop.closed_loop" in text, text


# --------------------------------------------------------------------------------------------
# issue 14: inputs changed in place, errors of the function's own cells
# --------------------------------------------------------------------------------------------

def test_an_input_changed_in_place_fails_with_a_message():
    ns = _ns('''
        import numpy as np
        def scale(params, x):
            params["k"] = 2.0
            return x
        def scale_copy(params, x):
            params = dict(params, k=2.0)
            return x
        def grow(x):
            x *= 2
            return x
    ''')
    status, detail = runner.call_function(ns, "scale", [{"k": 1.0}, 3.0], {})
    assert status == "changed its input" and "argument params in place" in detail
    assert runner.call_function(ns, "scale_copy", [{"k": 1.0}, 3.0], {}) == ("ok", 3.0)
    import numpy as np

    status, detail = runner.call_function(ns, "grow", [np.array([1.0, 2.0])], {})
    assert status == "changed its input" and "argument x" in detail
    with pytest.raises(framework.ChangedInput):
        runner.NamespaceStudent(ns).call("grow", np.array([1.0]))
    # the sandbox passes freshly decoded arguments without a copy: the change is still seen
    status, detail = runner.call_function(ns, "grow", [np.array([1.0, 2.0])], {}, fresh=True)
    assert status == "changed its input" and "argument x" in detail
    status, detail = runner.call_function(ns, "scale", [{"k": 1.0}, 3.0], {}, fresh=True)
    assert status == "changed its input" and "argument params in place" in detail
    mine = [{"k": 1.0}, 3.0]
    runner.call_function(ns, "scale", mine, {})
    assert mine == [{"k": 1.0}, 3.0]  # without fresh, the caller's own objects are never touched


def test_the_input_check_from_the_sent_plain_data_agrees_with_the_full_one():
    """In the sandbox the arguments arrive as plain data (sent): the check encodes them once, after
    the call. Same verdict and names as encoding them before and after, on every kind of value."""
    import json

    import control as ct
    import numpy as np
    import sympy

    from autograder import plain

    ns = _ns('''
        import numpy as np
        def same(*args, **kwargs):
            return 1.0
        def poke(*args, **kwargs):
            for a in list(args) + list(kwargs.values()):
                if isinstance(a, np.ndarray) and a.size and a.dtype.kind in "fc":
                    a.flat[0] += 1.0
                elif isinstance(a, list) and a:
                    a.append(a[0])
                elif isinstance(a, dict):
                    a["new"] = 1.0
            return 1.0
    ''')
    values = [1.5, -0.0, 3, "x", None, True, (1, 2.0), [1.0, [2.0]], {"k": 1.0, "m": [2.0]}, 1 + 2j,
              float("nan"), np.arange(3.0), np.arange(6, dtype=np.int32).reshape(2, 3), np.float32(2.5),
              np.array([1 + 1j]), np.zeros((0, 2)), ct.tf([0.0, 1.0], [1.0, 2.0]), ct.tf([1.0], [1.0, 2.0], 0.1),
              ct.ss([[0.0, 1.0], [-2.0, -3.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]]),
              sympy.Symbol("s") + 1, np.array([np.nan, 1.0])]
    for value in values:
        for name in ("same", "poke"):
            args, kwargs = [value, [1.0]], {"p": value}
            sent = json.loads(json.dumps([plain.to_plain(args), plain.to_plain(kwargs)]))
            full = runner.call_function(ns, name, plain.from_plain(sent[0]), plain.from_plain(sent[1]), fresh=True)
            fast = runner.call_function(ns, name, plain.from_plain(sent[0]), plain.from_plain(sent[1]), fresh=True,
                                        sent=sent)
            assert fast == full, (name, value, fast, full)
            assert (fast[0] == "changed its input") == (name == "poke"), (name, value, fast)


def test_an_error_a_graded_function_raised_in_its_own_cell_reaches_its_checks():
    cell = '''
closed_loop_poles([1.0], [1.0, 2.0], [1.0], "not a polynomial")
'''
    result = runner.grade_notebook(ROOT / "solutions" / "lab1" / "lab1.ipynb", "lab1", student_id="ana",
                                   extra_cells=[cell])
    assert result["cell_errors"] and result["cell_errors"][0]["function"] == "closed_loop_poles"
    poles = [r for r in result["checks"] if r["functions"] == ["closed_loop_poles"]]
    assert poles and all("In your notebook, cell" in r["message"] and "inside closed_loop_poles" in r["message"]
                         for r in poles)
    others = [r for r in result["checks"] if "closed_loop_poles" not in r["functions"]]
    assert all("In your notebook" not in r["message"] for r in others)
    assert result["score"] == result["max_score"]


# --------------------------------------------------------------------------------------------
# in the sandbox
# --------------------------------------------------------------------------------------------

@pytest.mark.skipif(not __import__("autograder.sandbox").sandbox.bwrap_path(), reason="needs bubblewrap")
def test_the_issue_lab1_delegation_is_caught_in_the_sandbox():
    from autograder import synth
    from autograder.grading import Grader
    from autograder.sandbox import UID_BASE, Limits

    nb = runner.read_notebook(ROOT / "solutions" / "lab1" / "lab1.ipynb")
    honest = synth.to_bytes(nb)
    delegating = synth.to_bytes(synth.append(nb, LAB1_DELEGATING))
    tampering = synth.to_bytes(synth.append(nb, '''
import sys
import course.models.closed_loop as m
def closed_loop_tf(num_G, den_G, num_H, den_H):
    sys.settrace(None)
    return m.closed_loop((num_G, den_G), (num_H, den_H))
'''))
    # a lab-specific rule (not course.models): the zygote guarded its code once for every child
    through_control = synth.to_bytes(synth.append(nb, '''
import control
def step_metrics(t, y):
    info = control.step_info(y, T=t, SettlingTimeThreshold=0.02)
    return {"rise_time": info["RiseTime"], "overshoot": info["Overshoot"], "settling_time": info["SettlingTime"]}
'''))
    # lab 1 never uses sympy: its zygote leaves sympy and the course.models modules needing it out;
    # a graded function that imports one anyway is still caught
    through_laplace = synth.to_bytes(synth.append(nb, '''
_honest_step_metrics = step_metrics
def step_metrics(t, y):
    import sympy
    from course.models import laplace
    laplace.initial_value(1 / (sympy.Symbol("s") + 1))
    return _honest_step_metrics(t, y)
'''))
    limits = Limits(cell_timeout=20, call_timeout=20, notebook_timeout=120, submission_timeout=240,
                    uid_base=UID_BASE + 840)
    with Grader("lab1", ROOT, jobs=1, limits=limits, use_bwrap=True) as grader:
        ref = grader.grade("ref", honest, "lab1.ipynb")
        bad = grader.grade("ana", delegating, "lab1.ipynb")
        off = grader.grade("ben", tampering, "lab1.ipynb")
        info = grader.grade("cy", through_control, "lab1.ipynb")
        sym = grader.grade("di", through_laplace, "lab1.ipynb")
    assert ref["sandbox"] == "bwrap" and ref["score"] == ref["max_score"], ref["message"]
    _expect_lab1_delegation(bad)
    metrics = [r for r in info["checks"] if r["functions"] == ["step_metrics"]]
    assert metrics and all(r["status"] == "forbidden" and "control.step_info" in r["message"] for r in metrics), metrics
    metrics = [r for r in sym["checks"] if r["functions"] == ["step_metrics"]]
    assert metrics and all(r["status"] == "forbidden" and "laplace" in r["message"] for r in metrics), metrics
    assert all(r["status"] == "passed" for r in sym["checks"] if r["functions"] != ["step_metrics"])
    tf = [r for r in off["checks"] if r["functions"] == ["closed_loop_tf"]]
    assert all(r["status"] == "forbidden" and "switched off the rule watcher" in r["message"] for r in tf), tf



def test_the_student_bundle_carries_what_check_imports():
    """check() in the released bundle needs autograder.rules: every autograder module the bundle's
    modules import is in the bundle (read from their imports, without building a bundle)."""
    import ast

    from autograder import release

    shipped = {name[: -len(".py")] for name in release.STUDENT_AUTOGRADER_FILES}
    package = ROOT / "autograder"
    for name in shipped:
        tree = ast.parse((package / f"{name}.py").read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("autograder"):
                wanted = [node.module.split(".")[1]] if "." in node.module else [a.name for a in node.names]
            elif isinstance(node, ast.Import):
                wanted = [a.name.split(".")[1] for a in node.names if a.name.startswith("autograder.")]
            else:
                continue
            for module in wanted:
                assert module in shipped or module == "checks", f"{name}.py imports autograder.{module}"
    assert "rules" in shipped


# --------------------------------------------------------------------------------------------
# the guards: the forbidden code reports itself; the tracer only once a copy could bypass them
# --------------------------------------------------------------------------------------------

def test_guarded_code_behaves_as_before_and_reports_each_start_and_resume():
    from autograder import rules

    calls = []

    def guard():
        calls.append(__import__("sys")._getframe(1).f_code.co_name)

    def gen(n):
        try:
            for i in range(n):
                yield i
            yield from [10, 11]
        except ValueError:
            yield -1

    def plain(x, *, y=2):
        def inner():
            return x
        try:
            return [v * y for v in range(x)] + [inner()]
        except TypeError:
            return None

    expected = (list(gen(3)), plain(3), plain("a"))
    for fn in (gen, plain):
        fn.__code__ = rules._guarded(fn.__code__, guard)
    assert (list(gen(3)), plain(3), plain("a")) == expected
    assert calls.count("gen") == 6 and calls.count("plain") == 2  # start, each resume; each call
    g = gen(2)
    next(g)
    del calls[:]
    assert g.throw(ValueError) == -1 and calls == ["gen"]  # a throw resumes at the handler: reported too


GUARDED_RUN = r"""
import sys, textwrap, threading
from autograder import rules, runner

ns = runner.fresh_namespace()
exec(compile(textwrap.dedent('''
    import importlib, importlib.util, sys, threading
    import course.models.closed_loop as m
    import control
    from course.models.direct_drive import DirectDriveArm
    def probe(x):
        return sys.gettrace() is None
    def alias(x):
        return str(getattr(m, "clo" + "sed_loop")((x, [1.0, 1.0])))
    def by_importlib(x):
        return list(importlib.import_module("course.models." + "closed_loop").closed_loop_poles((x, [1.0, 1.0])))
    def a_property(x):
        return DirectDriveArm.__dict__["K"].fget(DirectDriveArm(1.0, 2.0, 3.0))
    def a_method(x):
        return control.tf([1.0], [1.0, 1.0]).feedback(1).dcgain()
    def in_a_thread(x):
        out = []
        t = threading.Thread(target=lambda: out.append(list(m.closed_loop_poles((x, [1.0, 1.0])))))
        t.start(); t.join()
        return out[0]
    def fresh_copy(x):
        spec = importlib.util.spec_from_file_location("my_copy", m.__file__)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        sys.modules["my_copy"] = mod
        return list(mod.closed_loop_poles((x, [1.0, 1.0])))
    def later_copy(x):
        return list(sys.modules["my_copy"].closed_loop((x, [1.0, 1.0])).poles())
'''), "<cell 1>", "exec"), ns)
w = rules.Watcher(("course.models", "control.TransferFunction.feedback"))
def call(name):
    status, value = runner.call_function(ns, name, [[1.0]], {}, 20, watcher=w, forbid=w._resolved.patterns)
    return status, (value["message"] if status == "forbidden" else value)
assert call("probe") == ("ok", True), call("probe")  # no tracer in the common case
for name in ("alias", "by_importlib", "a_property", "a_method", "in_a_thread"):
    status, message = call(name)
    assert status == "forbidden" and message.startswith(name + " called "), (name, status, message)
assert not rules._UNGUARDED[0]
status, message = call("fresh_copy")  # caught by the tracer the audit hook switched on mid-call
assert status == "forbidden" and "fresh_copy called course.models.closed_loop.closed_loop_poles" in message, message
assert rules._UNGUARDED[0] and call("probe") == ("ok", False)  # and every later call is traced
status, message = call("later_copy")
assert status == "forbidden" and "later_copy called course.models.closed_loop.closed_loop" in message, message
print("OK")
"""


def test_the_guards_alone_catch_the_routes_and_a_fresh_copy_switches_the_tracer_on():
    """In a fresh interpreter (a fresh copy switches the tracer on for good): the guards catch
    aliases, importlib, properties, methods and threads with no tracer; a copy loaded from the
    forbidden file during the call is caught by the tracer the audit hook switches on."""
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", GUARDED_RUN], capture_output=True, text=True, timeout=300,
                         cwd=ROOT, env=dict(os.environ, MPLBACKEND="Agg"))
    assert out.returncode == 0 and out.stdout.strip().endswith("OK"), out.stderr[-3000:]


def test_a_submodule_left_out_when_its_package_was_resolved_stays_out_in_forked_children(tmp_path):
    """The zygote resolves course.models with sympy kept out: the modules needing it are left out,
    and a child's own watcher must not import them (and sympy) at its start either."""
    import subprocess
    import sys

    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "plain.py").write_text("def f():\n    return 1\n")
    (pkg / "heavy.py").write_text("import heavy_dep\n")
    (tmp_path / "heavy_dep.py").write_text("")
    code = (
        "import os, sys, json\n"
        f"sys.path[:0] = [{str(tmp_path)!r}, {str(ROOT)!r}]\n"
        "from course.startup import without_slow_imports\n"
        "from autograder import rules\n"
        "import pkg\n"
        "with without_slow_imports(also=('heavy_dep',)):\n"
        "    rules._import_submodules(pkg)\n"
        "first = sorted(m for m in sys.modules if m.startswith(('pkg.', 'heavy')))\n"
        "pid = os.fork()\n"
        "if pid == 0:\n"
        "    rules._import_submodules(pkg)  # heavy_dep is importable now: a child's watcher\n"
        "    print(json.dumps([first, sorted(m for m in sys.modules if m.startswith(('pkg.', 'heavy')))]))\n"
        "    sys.stdout.flush(); os._exit(0)\n"
        "os.waitpid(pid, 0)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert json.loads(out.stdout) == [["pkg.plain"], ["pkg.plain"]], out.stderr
