"""``course release``: student notebooks from the instructor notebooks, and the student bundle."""
from __future__ import annotations

from pathlib import Path

HELP = "Generate labs/<lab>/ with nbgrader from solutions/<lab>/ and the student bundle dist/student/."


def add_arguments(parser):
    parser.add_argument("labs", nargs="*", metavar="LAB", help="labs to release (default: every lab in solutions/)")
    parser.add_argument("--root", type=Path, default=None, help="course folder (default: this repository)")
    parser.add_argument("--dist", type=Path, default=None, help="student bundle folder (default: ROOT/dist/student)")
    parser.add_argument("--no-bundle", action="store_true", help="only write labs/, not the student bundle")


def run(args):
    from autograder import release
    from course.layout import course_root

    root = course_root(args.root)
    try:
        release.release(root, args.labs or None, dist=False if args.no_bundle else args.dist)
    except release.ReleaseError as exc:
        print(f"course release: {exc}")
        return 1
    return 0
