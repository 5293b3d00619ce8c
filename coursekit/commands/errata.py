"""``course errata``: the sources' printed values that the kit's models do not reproduce."""
from __future__ import annotations

HELP = "Print the errata recomputed from the worked examples (--write updates docs/errata.md)."


def add_arguments(parser):
    parser.add_argument("--write", action="store_true", help="write docs/errata.md")


def run(args):
    from course.errata import ERRATA_PATH, render_errata

    text = render_errata()
    if args.write:
        ERRATA_PATH.write_text(text, encoding="utf-8")
        print(f"wrote {ERRATA_PATH}")
    else:
        print(text)
    return 0
