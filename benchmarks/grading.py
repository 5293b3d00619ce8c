"""Benchmark: ``course grade`` against real ``nbgrader autograde`` on the same 40 submissions.

The submissions are made from a released lab (correct, partly correct, wrong = one mutant,
broken = a syntax error and a failing cell). Both graders grade all of them in this run; the
scores must agree submission by submission. Prints seconds per submission for each and, as the
last line, ``speedup_vs_nbgrader: X``.

    MPLBACKEND=Agg .venv/bin/python benchmarks/grading.py [--lab LAB] [-n 40] [--jobs 2] [--no-bwrap]
"""
from __future__ import annotations

import argparse
import csv
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from autograder import batch, release, synth  # noqa: E402
from autograder.sandbox import Limits, bwrap_path  # noqa: E402

TOY = ROOT / "tests" / "autograder" / "fixtures" / "toycourse"


def pick_lab(root):
    """The first lab with a solution, a released notebook, checks and mutants; else the toy lab."""
    for lab in release.lab_names(root):
        if (root / "labs" / lab).is_dir() and (root / "autograder" / "checks" / f"{lab}.py").is_file() \
                and any((root / "autograder" / "mutants" / lab).glob("*.py")):
            return root, lab
    return TOY, "toylab"


def nbgrader(args, cwd, env):
    exe = Path(sys.executable).with_name("nbgrader")
    proc = subprocess.run([str(exe)] + args, cwd=cwd, env=env, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"nbgrader {' '.join(args)} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return proc


def run_nbgrader(root, lab, nb_name, subs, work):
    """Grade with ``nbgrader generate_assignment`` + ``nbgrader autograde``; return ``({id: score}, seconds)``."""
    course = work / "nbgrader-course"
    shutil.copytree(root / "solutions" / lab, course / "solutions" / lab)
    env = dict(os.environ, COURSE_ROOT=str(root), MPLBACKEND="Agg",
               PATH=str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", ""))
    env.pop("COURSE_STUDENT_ID", None)
    common = [f"--CourseDirectory.root={course}", "--log-level=ERROR"]
    config_dir = ROOT / "course"
    nbgrader(["generate_assignment", lab, "--create", "--force"] + common, config_dir, env)
    for sid, _kind, data in subs:
        folder = course / "submitted" / sid / lab
        folder.mkdir(parents=True)
        (folder / nb_name).write_bytes(data)
    t0 = time.perf_counter()
    nbgrader(["autograde", lab, "--create", "--force"] + common, config_dir, env)
    seconds = time.perf_counter() - t0
    nbgrader(["export", f"--to={work / 'nbgrader.csv'}"] + common, config_dir, env)
    scores = {r["student_id"]: float(r["raw_score"] or 0) for r in csv.DictReader(open(work / "nbgrader.csv"))}
    return scores, seconds


def run_course_grade(root, lab, nb_name, subs, work, jobs, use_bwrap, tag):
    folder = work / f"submitted-{tag}"
    for sid, _kind, data in subs:
        (folder / sid / lab).mkdir(parents=True)
        (folder / sid / lab / nb_name).write_bytes(data)
    t0 = time.perf_counter()
    summary = batch.grade_batch(lab, folder, work / f"course-grade-{tag}", root=root, jobs=jobs, limits=Limits(),
                                use_bwrap=use_bwrap, progress=False, log=lambda *a: None)
    seconds = time.perf_counter() - t0
    res = summary["results"]
    return {sid: r["score"] for sid, r in res.items()}, seconds, {r["sandbox"] for r in res.values()}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--lab", default=None)
    parser.add_argument("--root", type=Path, default=None)
    parser.add_argument("-n", type=int, default=40, help="number of submissions")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    parser.add_argument("--no-bwrap", action="store_true")
    parser.add_argument("--no-rules", action="store_true",
                        help="grade without the lab rules' watcher (to measure its cost; see rules_cost.py)")
    args = parser.parse_args(argv)
    if args.no_rules:
        from autograder import rules

        rules.LabRules.of = classmethod(lambda cls, module: cls())
    root, lab = (args.root.resolve(), args.lab) if args.root else (pick_lab(ROOT) if not args.lab else (ROOT, args.lab))
    released, _solution = synth.load_lab(root, lab)
    nb_name = next(iter(sorted((root / "labs" / lab).glob("*.ipynb")))).name
    subs = synth.standard_variants(root, lab, args.n)
    use_bwrap = False if args.no_bwrap else None
    print(f"lab {lab} ({root}), {len(subs)} submissions, {args.jobs} jobs, bwrap: "
          f"{'yes' if (bwrap_path() and not args.no_bwrap) else 'no'}", flush=True)
    with tempfile.TemporaryDirectory(prefix="grading-bench-") as tmp:
        work = Path(tmp)
        # course grade runs before and after nbgrader and the two times are averaged, so a change in
        # the machine's load during the run (shared CI machines) does not favour either grader
        ours, t_before, sandboxes = run_course_grade(root, lab, nb_name, subs, work, args.jobs, use_bwrap, "before")
        print(f"course grade (1)  : {t_before:7.1f} s total, {t_before / len(subs):6.3f} s/submission "
              f"(sandbox: {', '.join(sorted(sandboxes))})", flush=True)
        theirs, t_theirs = run_nbgrader(root, lab, nb_name, subs, work)
        print(f"nbgrader autograde: {t_theirs:7.1f} s total, {t_theirs / len(subs):6.3f} s/submission", flush=True)
        again, t_after, _ = run_course_grade(root, lab, nb_name, subs, work, args.jobs, use_bwrap, "after")
        print(f"course grade (2)  : {t_after:7.1f} s total, {t_after / len(subs):6.3f} s/submission", flush=True)
        if again != ours:
            print("course grade gave different scores in its two runs")
        t_ours = (t_before + t_after) / 2
        print(f"course grade      : {t_ours / len(subs):6.3f} s/submission (mean of both runs)")
    disagree = []
    kinds = {}
    for sid, kind, _ in subs:
        a, b = ours.get(sid), theirs.get(sid)
        kinds.setdefault(kind, []).append(a)
        if a is None or b is None or abs(a - b) > 1e-6:
            disagree.append((sid, a, b))
    for kind, scores in kinds.items():
        print(f"  {kind:8s}: scores {sorted(set(scores))}")
    if disagree:
        print(f"scores DISAGREE on {len(disagree)} submissions: " + "; ".join(f"{s}: course {a} vs nbgrader {b}"
                                                                    for s, a, b in disagree[:10]))
    else:
        print(f"scores agree on all {len(subs)} submissions")
    print(f"speedup_vs_nbgrader: {t_theirs / t_ours:.1f}")
    return 1 if disagree or again != ours else 0


if __name__ == "__main__":
    raise SystemExit(main())
