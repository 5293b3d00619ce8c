"""``course grade``: grade a class's submissions of one lab in the sandbox (resumable, parallel)."""
from __future__ import annotations

from pathlib import Path

HELP = "Grade submissions (<id>/<LAB>/<nb>.ipynb or <id>.ipynb) into grades.csv, results/, feedback/, gradebook.db."
#: everything is written and closed when run() returns: the process may end without tearing down
EXIT_AT_ONCE = True


def add_arguments(parser):
    parser.add_argument("lab", metavar="LAB")
    parser.add_argument("submissions", metavar="SUBMISSIONS", type=Path)
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--jobs", type=int, default=None, help="concurrent submissions (default: all cores)")
    parser.add_argument("--scheduler", default=None, help="dask.distributed scheduler address for scale-out")
    parser.add_argument("--root", type=Path, default=None, help="course folder (default: this repository)")
    parser.add_argument("--no-bwrap", action="store_true", help="resource limits only, even if bubblewrap is installed")
    parser.add_argument("--cell-timeout", type=float, default=None, help="seconds per notebook cell")
    parser.add_argument("--call-timeout", type=float, default=None, help="upper bound in seconds for one function call")
    parser.add_argument("--notebook-timeout", type=float, default=None, help="seconds for all cells of a notebook")
    parser.add_argument("--submission-timeout", type=float, default=None, help="seconds for one submission overall")
    parser.add_argument("--memory-mb", type=int, default=None, help="memory per submission on top of the libraries")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--force", action="store_true", help="regrade every submission (not only new or changed)")
    parser.add_argument("--student", action="append", default=[], metavar="ID", help="regrade this student (repeatable)")


def run(args):
    from autograder import batch, registry, runner
    from autograder.sandbox import Limits, bwrap_path

    limits = Limits()
    for field in ("cell_timeout", "call_timeout", "notebook_timeout", "submission_timeout", "memory_mb"):
        value = getattr(args, field)
        if value is not None:
            setattr(limits, field, value)
    if not args.submissions.is_dir():
        print(f"course grade: {args.submissions} is not a folder")
        return 2
    use_bwrap = False if args.no_bwrap else None
    if use_bwrap is None and not bwrap_path():
        print("course grade: bubblewrap (bwrap) is not installed: grading with resource limits only")
    from autograder import discovery, gradebook, resume

    try:
        registry.check_module_path(args.lab, args.root)  # the checks are imported while the zygote starts
    except LookupError as exc:
        labs = discovery.known_labs(args.root or runner.course_root())
        print(f"course grade: {exc}; the labs are: {', '.join(labs) or 'none'}")
        return 2
    try:
        summary = batch.grade_batch(args.lab, args.submissions, args.out, root=args.root, jobs=args.jobs,
                                    scheduler=args.scheduler, limits=limits, use_bwrap=use_bwrap,
                                    progress=not args.quiet, force=args.force, students=args.student)
    except (discovery.SubmissionLayoutError, resume.OutFolderError) as exc:
        print(f"course grade: {exc}")
        return 2
    except gradebook.GradebookError as exc:
        print(f"course grade: {exc}\nThe results, grades.csv, the feedback pages and the report are written; "
              "run the same command again once the gradebook is fixed (it records every result, and "
              "regrades nothing that is unchanged).")
        return 1
    results = summary["results"]
    statuses = {}
    for rec in results.values():
        statuses[rec["status"]] = statuses.get(rec["status"], 0) + 1
    why = ", ".join(f"{n} {k}" for k, n in sorted(summary["reasons"].items()))
    print(f"graded {summary['graded']}" + (f" ({why})" if why else "") + f", {summary['skipped']} unchanged; "
          + ", ".join(f"{n} {k}" for k, n in sorted(statuses.items())) + f" -> {args.out / 'grades.csv'}")
    if summary.get("rejected"):
        print(f"{len(summary['rejected'])} result(s) rejected (not for the submission sent): run the command again")
        return 1
    if summary.get("lost"):
        print(f"{len(summary['lost'])} submission(s) not graded (a grading process died): run the command again")
        return 1
    return 0
