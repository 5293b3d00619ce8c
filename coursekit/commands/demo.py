"""``course demo``: the kit's main job, end to end."""
from __future__ import annotations

import sys
import time
from pathlib import Path

from course.layout import KIT_ROOT as ROOT

HELP = ("Run the kit end to end: worked examples, chapter site, release, a graded sample class per lab, "
        "and a gradebook summary.")


def add_arguments(parser):
    parser.add_argument("--out", default=str(ROOT / "build" / "demo"), help="where the demo writes (default: build/demo)")
    parser.add_argument("--jobs", type=int, default=2, help="parallel workers")
    parser.add_argument("--class-size", type=int, default=12, help="synthetic students per lab")
    parser.add_argument("--examples-only", action="store_true", help="only print the worked examples")
    parser.add_argument("--skip-site", action="store_true", help="do not build the chapter site")


def print_worked_examples():
    """Print the sources' worked examples as the models recompute them; return them."""
    from course.examples import collect

    examples = collect()
    wrong = sum(not e.agrees for e in examples)
    print(f"Worked examples of the source documents, recomputed: {len(examples)} "
          f"({wrong} disagree with the printed value; see docs/errata.md)\n")
    for ex in examples:
        print(f"* {ex.title}  [{ex.source}]")
        if ex.printed is not None:
            print(f"    printed : {ex.printed}")
        print(f"    computed: {ex.computed}")
        print(f"    -> {'agrees' if ex.agrees else 'DIFFERS from the source'}\n")
    return examples


def _course(*args):
    """Run a ``course`` sub-command in a child process; its progress bars go straight to the terminal."""
    import subprocess

    cmd = [sys.executable, "-m", "coursekit", *map(str, args)]
    done = subprocess.run(cmd, cwd=ROOT)
    if done.returncode != 0:
        raise SystemExit(f"course demo: `course {' '.join(map(str, args))}` failed (exit {done.returncode})")


def summarise_grades(csv_path):
    """Return a one-line summary of a ``grades.csv``: students, mean score, range and statuses.

    Parameters
    ----------
    csv_path : path-like

    Returns
    -------
    dict
        ``students``, ``max_score``, ``mean``, ``min``, ``max``, ``statuses`` (Counter).
    """
    import csv
    from collections import Counter

    with open(csv_path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    scores = [float(r["score"]) for r in rows]
    top = max((float(r["max_score"]) for r in rows), default=0.0)
    return {
        "students": len(rows), "max_score": top,
        "mean": sum(scores) / len(scores) if scores else 0.0,
        "min": min(scores, default=0.0), "max": max(scores, default=0.0),
        "statuses": Counter(r["status"] for r in rows),
    }


def run(args):
    from autograder.synth import write_sample_class
    from course.layout import CourseLayout

    print_worked_examples()
    if args.examples_only:
        return 0
    out = Path(args.out).resolve()
    started = time.monotonic()
    site = ROOT / "build" / "site" / "index.html"
    if not args.skip_site:
        print("\n== Building the chapter site ==", flush=True)
        _course("build", "--jobs", args.jobs)
    print("\n== Releasing the labs through nbgrader ==", flush=True)
    _course("release")
    labs = CourseLayout(ROOT).lab_names()
    submitted = out / "submitted"
    print(f"\n== Grading a sample class of {args.class_size} students for each of {len(labs)} labs ==", flush=True)
    summaries = {}
    for lab in labs:
        kinds = write_sample_class(lab, submitted, root=ROOT, size=args.class_size)
        print(f"\n{lab}: {len(kinds)} submissions", flush=True)
        _course("grade", lab, submitted, "--out", out / "grades" / lab, "--jobs", args.jobs)
        summaries[lab] = summarise_grades(out / "grades" / lab / "grades.csv")

    print("\n== Gradebook summary ==")
    print(f"{'lab':<6} {'students':>8} {'max':>6} {'mean':>7} {'min':>6} {'best':>6}  statuses")
    for lab, s in summaries.items():
        statuses = ", ".join(f"{k}: {v}" for k, v in sorted(s["statuses"].items()))
        print(f"{lab:<6} {s['students']:>8} {s['max_score']:>6.1f} {s['mean']:>7.2f} {s['min']:>6.1f} {s['max']:>6.1f}  {statuses}")

    print(f"\nDone in {time.monotonic() - started:.0f} s. Where things are:")
    if not args.skip_site:
        print(f"  chapter site     : {site}")
    print(f"  student bundle   : {ROOT / 'dist' / 'student'}")
    for lab in labs:
        print(f"  {lab} grade sheet : {out / 'grades' / lab / 'grades.csv'}")
        print(f"  {lab} feedback    : {out / 'grades' / lab / 'feedback'}/")
    return 0
