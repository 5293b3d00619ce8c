"""Reference sweep: every lab's solution, graded under many random student ids, scores full marks every time.

The checks draw their inputs from the student id, so a check that is unfair to correct work for a
few ids (a threshold that depends on units, a degenerate draw, a tolerance too tight for one
region) shows up only when many ids are tried. The solution notebook is executed once per lab
(in-process, without the sandbox: it is trusted code), then every check runs against it under each
id. With ``--alternatives`` the correct alternatives of ``autograder/alternatives/<lab>/`` are swept
the same way. Prints, per lab, the ids tried and the failures (id, check, message).

    nice .venv/bin/python benchmarks/reference_sweep.py --labs lab1 lab2 -n 1000 [--alternatives] [--jobs 2]
"""
from __future__ import annotations

import argparse
import multiprocessing
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from autograder import course_check, framework, release, runner  # noqa: E402
from course.layout import CourseLayout  # noqa: E402


def student_ids(n, seed=0):
    """``n`` distinct random student ids (letters and digits, like a registration number), reproducible by ``seed``.

    Parameters
    ----------
    n : int
    seed : int, optional

    Returns
    -------
    list of str
    """
    import numpy as np

    rng = np.random.default_rng(seed)
    alphabet = np.array(list("abcdefghijklmnopqrstuvwxyz0123456789"))
    out, seen = [], set()
    while len(out) < n:
        sid = "".join(rng.choice(alphabet, size=int(rng.integers(5, 12))))
        if sid not in seen:
            seen.add(sid)
            out.append(sid)
    return out


def _solution_namespace(lab, root):
    nb_path = root / "solutions" / lab / f"{lab}.ipynb"
    nb = runner.read_notebook(nb_path)
    with course_check._environment(root, lab, nb_path.parent):
        ns, errors = runner.execute_notebook(nb)
    if errors:
        raise RuntimeError(f"{lab}: the solution notebook raised: {errors[0]['error']}")
    return nb, ns


def _variants(lab, root, alternatives):
    """``[(name, source or None)]``: the solution itself, then each alternative appended to it."""
    out = [("solution", None)]
    if alternatives:
        for path in CourseLayout(root).alternative_files(lab):
            alt = course_check.read_alternative(path)
            out.append((f"alternative {alt.name}", alt.source))
    return out


def _grade_ids(lab, root, module, ns, ids):
    """``[(id, check name, status, message)]`` of every check that failed, for each id."""
    failures = []
    student = runner.NamespaceStudent(ns)
    with course_check._environment(root, lab, None):
        for sid in ids:
            for r in framework.run_checks(module, student, lab=lab, student_id=sid):
                if not r["passed"]:
                    failures.append((sid, r["name"], r["status"], r["message"]))
    return failures


def _worker(payload):
    lab, root, source, ids = payload
    root = Path(root)
    module = runner.load_checks(lab, root)
    nb, ns = _solution_namespace(lab, root)
    if source is not None:
        with course_check._environment(root, lab, None):
            errors = runner.execute_cells([(len(nb.cells), source)], ns)
        if errors:
            return [("-", "(cell)", "cell error", errors[0]["error"])]
    return _grade_ids(lab, root, module, ns, ids)


def sweep(lab, ids, root=ROOT, *, alternatives=False, jobs=1):
    """Grade the solution (and optionally every alternative) of ``lab`` under each student id.

    Parameters
    ----------
    lab : str
    ids : list of str
        Student ids.
    root : Path, optional
        Course folder.
    alternatives : bool, optional
        Also sweep ``autograder/alternatives/<lab>/*.py``.
    jobs : int, optional
        Worker processes (each executes the solution once, then grades its share of the ids).

    Returns
    -------
    list of dict
        One row per variant: ``variant, ids, failures`` (a list of ``(id, check, status, message)``),
        ``seconds``.
    """
    root = Path(root).resolve()
    rows = []
    for name, source in _variants(lab, root, alternatives):
        t0 = time.perf_counter()
        if jobs > 1:
            chunks = [ids[i::jobs] for i in range(jobs)]
            with multiprocessing.get_context("fork").Pool(jobs) as pool:
                parts = pool.map(_worker, [(lab, str(root), source, c) for c in chunks if c])
            failures = [f for part in parts for f in part]
        else:
            failures = _worker((lab, str(root), source, ids))
        rows.append({"variant": name, "ids": len(ids), "failures": failures,
                     "seconds": round(time.perf_counter() - t0, 1)})
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--labs", nargs="*", default=None, help="labs to sweep (default: every lab in solutions/)")
    parser.add_argument("-n", type=int, default=50, help="student ids per lab")
    parser.add_argument("--seed", type=int, default=0, help="seed of the random ids")
    parser.add_argument("--alternatives", action="store_true", help="also sweep the correct alternatives")
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--show", type=int, default=5, help="failures printed per variant")
    args = parser.parse_args(argv)
    os.environ.setdefault("MPLBACKEND", "Agg")
    labs = args.labs or release.lab_names(ROOT)
    ids = student_ids(args.n, args.seed)
    bad = 0
    print(f"reference sweep: {args.n} random student ids per lab (seed {args.seed}), labs {', '.join(labs)}")
    for lab in labs:
        for row in sweep(lab, ids, alternatives=args.alternatives, jobs=args.jobs):
            failing_ids = sorted({f[0] for f in row["failures"]})
            bad += bool(failing_ids)
            print(f"{lab:6s} {row['variant']:45s} ids tried {row['ids']:5d}  failing ids {len(failing_ids):4d}  "
                  f"failed checks {len(row['failures']):4d}  ({row['seconds']:.1f} s)", flush=True)
            for sid, check, status, message in row["failures"][: args.show]:
                print(f"    {sid}: {check} ({status}): {message[:400]}")
    print(f"variants_with_failures: {bad}")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
