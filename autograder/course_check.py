"""``course check``: prove that each lab's solution, release, checks and mutants fit together.

For one lab it verifies that

* the instructor notebook scores full marks and no check crashes on it;
* each test cell's nbgrader points equal the points of the checks of the functions it grades;
* the released notebook runs top to bottom without an error and scores zero;
* every mutant (``autograder/mutants/<lab>/*.py``, appended as a last code cell to the solution)
  loses points, and names the checks that caught it;
* every correct alternative (``autograder/alternatives/<lab>/*.py``, same file format with
  ``ALTERNATIVE = "name"`` instead of ``MUTATES``) still scores full marks;
* ``labs/<lab>/`` is byte-identical to what ``course release`` generates now.
"""
from __future__ import annotations

import contextlib
import io
import os
import time
import warnings
from pathlib import Path

from autograder import framework, runner
from autograder.synth import Alternative, Mutant, read_alternative, read_mutant  # noqa: F401  (public here too)
from course import nbcells
from course.layout import CourseLayout

__all__ = ["Mutant", "read_mutant", "Alternative", "read_alternative", "check_lab", "format_report"]


_test_cell_functions = nbcells.graded_cells  # the old private name, kept for callers outside this module


def _check_alternatives(root, lab, module, sol_nb, sol_path, ns, score, total, violations, cell_timeout,
                        student_id="course-check"):
    """Append each alternative to the executed solution, grade with every check; it must lose nothing."""
    entries = []
    for path in CourseLayout(root).alternative_files(lab):
        try:
            alt = read_alternative(path)
        except (ValueError, SyntaxError) as exc:
            violations.append(f"alternative {path.name}: {exc}")
            continue
        snapshot = dict(ns)
        try:
            with _environment(root, lab, sol_path.parent):
                a_errors = runner.execute_cells([(len(sol_nb.cells), alt.source)], ns, cell_timeout=cell_timeout)
                results = framework.run_checks(module, runner.NamespaceStudent(ns), lab=lab, student_id=student_id)
        finally:
            ns.clear()
            ns.update(snapshot)
        a_score = sum(r["points"] for r in results)
        lost = [r for r in results if not r["passed"]]
        entries.append({"name": alt.name, "replaces": list(alt.replaces), "summary": alt.summary, "score": a_score,
                        "failed": [r["name"] for r in lost], "cell_errors": a_errors})
        if a_errors:
            violations.append(f"alternative {alt.name}: its cell raised {a_errors[0]['error']}")
        for r in lost:
            violations.append(f"alternative {alt.name} ({alt.summary}) is correct but fails {r['name']} "
                              f"({r['status']}): {r['message']}")
        if not lost and a_score < score:
            violations.append(f"alternative {alt.name} scores {a_score:g}/{total:g}, less than the solution")
    return entries


@contextlib.contextmanager
def _environment(root, lab, cwd):
    saved = {k: os.environ.get(k) for k in ("COURSE_ROOT", "COURSE_LAB", "MPLBACKEND", "COURSE_STUDENT_ID")}
    old_cwd = os.getcwd()
    os.environ.update(COURSE_ROOT=str(root), COURSE_LAB=lab, MPLBACKEND="Agg")
    os.environ.pop("COURSE_STUDENT_ID", None)
    try:
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()), \
                warnings.catch_warnings():
            warnings.simplefilter("ignore")
            yield
    finally:
        os.chdir(old_cwd)
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _grade(module, ns, lab):
    return framework.run_checks(module, runner.NamespaceStudent(ns), lab=lab, student_id="course-check")


def _keep_tracebacks(report, where, checks):
    """Note the instructor-only traceback of every check that crashed (``course check`` prints them)."""
    for r in checks:
        tb = getattr(r, "traceback", None)
        if r["status"] == "check error" and tb:
            report["tracebacks"].append({"where": where, "check": r["name"], "traceback": tb})


def check_lab(lab, root, *, compare_release=True, cell_timeout=300):
    """Run every verification of one lab.

    Parameters
    ----------
    lab : str
    root : Path
        Course folder (``solutions/``, ``labs/``, ``autograder/checks``, ``autograder/mutants``).
    compare_release : bool, optional
        Also regenerate the release with nbgrader and compare it with ``labs/<lab>/``.
    cell_timeout : float, optional

    Returns
    -------
    dict
        ``lab, ok, violations (list of str), warnings, solution, released, mutants, alternatives, tracebacks,
        seconds``; ``tracebacks`` holds ``{where, check, traceback}`` of every check that crashed.
    """
    t0 = time.perf_counter()
    root = Path(root).resolve()
    violations, notes = [], []
    report = {"lab": lab, "violations": violations, "warnings": notes, "mutants": [], "tracebacks": []}
    layout = CourseLayout(root)
    sol_path = layout.solution_notebook(lab)
    if sol_path is None:
        violations.append(f"no instructor notebook in {layout.solutions / lab}")
        report.update(ok=False, seconds=0.0)
        return report
    try:
        module = runner.load_checks(lab, root)
    except Exception as exc:
        violations.append(f"the check module autograder/checks/{lab}.py does not import: {type(exc).__name__}: {exc}")
        report.update(ok=False, seconds=round(time.perf_counter() - t0, 2))
        return report
    checks = framework.checks_of(module)
    total = runner.max_score(module)
    if not checks:
        violations.append(f"autograder/checks/{lab}.py defines no checks")
    # --- test cells agree with the checks' points
    sol_nb = runner.read_notebook(sol_path)
    graded = set()
    for grade_id, points, names in nbcells.graded_cells(sol_nb):
        graded.update(names)
        want = sum(f.__check__.points for f in checks if set(f.__check__.functions) & set(names))
        if abs(want - points) > 1e-9:
            violations.append(f"test cell {grade_id} is worth {points:g} points but the checks of "
                              f"{', '.join(names) or '(no grade() call)'} add up to {want:g}")
    for fname in sorted({n for f in checks for n in f.__check__.functions}):
        kinds = {f.__check__.hidden for f in checks if fname in f.__check__.functions}
        if fname not in graded:
            notes.append(f"{fname} has checks but no test cell grades it")
        if kinds != {True, False}:
            notes.append(f"{fname} has only {'hidden' if True in kinds else 'public'} checks")
    # --- the solution scores full marks
    with _environment(root, lab, sol_path.parent):
        ns, errors = runner.execute_notebook(sol_nb, cell_timeout=cell_timeout)
        base = _grade(module, ns, lab)
    score = sum(r["points"] for r in base)
    report["solution"] = {"score": score, "max_score": total, "cell_errors": errors}
    for err in errors:
        violations.append(f"solution: cell {err['cell']} raised {err['error']}")
    for r in base:
        if not r["passed"]:
            violations.append(f"solution fails {r['name']} ({r['status']}): {r['message']}")
    _keep_tracebacks(report, "solution", base)
    # --- mutants lose points (each appended as a last cell of the solution)
    mutant_paths = layout.mutant_files(lab)
    if len(mutant_paths) < 3:
        notes.append(f"{len(mutant_paths)} mutant(s); the course asks for at least three per lab")
    for path in mutant_paths:
        try:
            mutant = read_mutant(path)
        except (ValueError, SyntaxError) as exc:
            violations.append(f"mutant {path.name}: {exc}")
            continue
        snapshot = dict(ns)
        with _environment(root, lab, sol_path.parent):
            m_errors = runner.execute_cells([(len(sol_nb.cells), mutant.source)], ns, cell_timeout=cell_timeout)
            # the checks of the mutated function first; the others only if those miss it (a function
            # that calls the mutated one may still expose it)
            direct = framework.run_checks(module, runner.NamespaceStudent(ns), lab=lab, student_id="course-check",
                                          function=mutant.mutates)
            results = direct
            if all(r["passed"] for r in direct):
                others = [f for f in checks if mutant.mutates not in f.__check__.functions]
                results = direct + [framework.run_check(f, runner.NamespaceStudent(ns), lab=lab,
                                                        student_id="course-check") for f in others]
        ns.clear()
        ns.update(snapshot)
        ran = {r["name"] for r in results}
        m_score = sum(r["points"] for r in results) + sum(r["points"] for r in base if r["name"] not in ran)
        caught = [r["name"] for r in results if not r["passed"]]
        crashed = [r["name"] for r in results if r["status"] == "check error"]
        entry = {"name": mutant.name, "mutates": mutant.mutates, "summary": mutant.summary, "score": m_score,
                 "caught_by": caught, "cell_errors": m_errors}
        report["mutants"].append(entry)
        if m_errors:
            violations.append(f"mutant {mutant.name}: its cell raised {m_errors[0]['error']}")
        if m_score >= score:
            violations.append(f"mutant {mutant.name} ({mutant.summary}) is not caught: it still scores {m_score:g}/{total:g}")
        _keep_tracebacks(report, f"mutant {mutant.name}", results)
        if crashed:
            violations.append(f"mutant {mutant.name}: check(s) {', '.join(crashed)} crashed instead of failing with a message")
    # --- correct alternatives keep full marks
    report["alternatives"] = _check_alternatives(root, lab, module, sol_nb, sol_path, ns, score, total, violations,
                                                 cell_timeout)
    # --- the released notebook runs and scores zero
    lab_dir = layout.labs / lab
    released_path = layout.released_notebook(lab)
    if not released_path.is_file():
        violations.append(f"{released_path.relative_to(root)} is missing: run `course release {lab}`")
    else:
        rel_nb = runner.read_notebook(released_path)
        text = "\n".join(c.source for c in rel_nb.cells)
        for marker in ("### BEGIN SOLUTION", "### END SOLUTION", "### BEGIN HIDDEN TESTS", "### END HIDDEN TESTS"):
            if marker in text:
                violations.append(f"released notebook still contains {marker!r}")
        all_cells = [(i, c.source) for i, c in enumerate(rel_nb.cells) if c.cell_type == "code"]
        with _environment(root, lab, lab_dir):
            rns = runner.fresh_namespace()
            r_errors = runner.execute_cells(all_cells, rns, cell_timeout=cell_timeout)
            r_results = _grade(module, rns, lab)
        _keep_tracebacks(report, "released notebook", r_results)
        r_score = sum(r["points"] for r in r_results)
        report["released"] = {"score": r_score, "cell_errors": r_errors,
                              "not_yet_done": sum(r["status"] == "not yet done" for r in r_results)}
        for err in r_errors:
            violations.append(f"released notebook: cell {err['cell']} raised {err['error']}")
        if r_score != 0:
            passed = [r["name"] for r in r_results if r["passed"]]
            violations.append(f"released notebook scores {r_score:g} (should be 0); passing: {', '.join(passed)}")
    # --- labs/ is what release generates
    if compare_release:
        from autograder import release

        try:
            files = release.generate_lab(lab, root)
        except release.ReleaseError as exc:
            violations.append(str(exc))
            files = None
        if files is not None and lab_dir.is_dir():
            present = {p.relative_to(lab_dir).as_posix(): p.read_bytes() for p in lab_dir.rglob("*")
                       if p.is_file() and "__pycache__" not in p.parts and ".ipynb_checkpoints" not in p.parts}
            for rel in sorted(set(files) | set(present)):
                if files.get(rel) != present.get(rel):
                    violations.append(f"labs/{lab}/{rel} differs from what `course release {lab}` generates")
    report["ok"] = not violations
    report["seconds"] = round(time.perf_counter() - t0, 2)
    return report


def format_report(report):
    """Return the human-readable report of :func:`check_lab`."""
    lines = [f"== {report['lab']}: {'OK' if report['ok'] else 'FAILED'} ({report.get('seconds', 0):g} s)"]
    sol = report.get("solution")
    if sol:
        lines.append(f"  solution: {sol['score']:g}/{sol['max_score']:g}")
    rel = report.get("released")
    if rel:
        lines.append(f"  released: {rel['score']:g} points, {rel['not_yet_done']} checks waiting for the student")
    for m in report.get("mutants", []):
        caught = ", ".join(m["caught_by"]) or "nothing"
        lines.append(f"  mutant {m['name']} [{m['mutates']}] -> {m['score']:g}; caught by {caught}")
    for a in report.get("alternatives", []):
        verdict = "full marks" if not a["failed"] else "LOSES " + ", ".join(a["failed"])
        lines.append(f"  alternative {a['name']} [{', '.join(a['replaces'])}] -> {a['score']:g}; {verdict}")
    for w in report.get("warnings", []):
        lines.append(f"  warning: {w}")
    for v in report.get("violations", []):
        lines.append(f"  VIOLATION: {v}")
    for crash in report.get("tracebacks", []):
        lines.append(f"  {crash['where']}: check {crash['check']} crashed:")
        lines.extend("    | " + line for line in crash["traceback"].rstrip("\n").split("\n"))
    return "\n".join(lines)
