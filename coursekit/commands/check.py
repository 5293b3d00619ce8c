"""``course check``: solutions score full marks, releases score zero, every mutant is caught."""
from __future__ import annotations

from pathlib import Path

HELP = "Verify each lab: solution full marks, released lab runs and scores 0, mutants caught, labs/ up to date."
#: everything is written and closed when run() returns: the process may end without tearing down
EXIT_AT_ONCE = True


def add_arguments(parser):
    parser.add_argument("labs", nargs="*", metavar="LAB", help="labs to check (default: every lab in solutions/)")
    parser.add_argument("--root", type=Path, default=None, help="course folder (default: this repository)")
    parser.add_argument("--skip-release-compare", action="store_true",
                        help="do not regenerate the release to compare it with labs/")


def run(args):
    from autograder import course_check
    from course.layout import CourseLayout

    layout = CourseLayout(args.root)
    root = layout.root
    labs = args.labs or layout.lab_names()
    if not labs:
        print(f"course check: no labs in {layout.solutions}")
        return 0
    ok = True
    for lab in labs:
        report = course_check.check_lab(lab, root, compare_release=not args.skip_release_compare)
        print(course_check.format_report(report), flush=True)
        ok &= report["ok"]
    return 0 if ok else 1
