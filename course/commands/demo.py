"""``course demo``: the kit's main job."""
from __future__ import annotations

HELP = "Run the kit end to end; today: print the sources' worked examples recomputed by the models."


def add_arguments(parser):
    parser.add_argument("--examples-only", action="store_true", help="only print the worked examples")


def print_worked_examples():
    from course.examples import collect

    examples = collect()
    print(f"Worked examples of the source documents, recomputed ({len(examples)}):\n")
    for ex in examples:
        mark = "agrees" if ex.agrees else "DIFFERS from the source (see docs/errata.md)"
        print(f"* {ex.title}  [{ex.source}]")
        if ex.printed is not None:
            print(f"    printed : {ex.printed}")
        print(f"    computed: {ex.computed}")
        print(f"    -> {mark}")
        if ex.note and not ex.agrees:
            print(f"    note    : {ex.note}")
        print()
    return examples


def run(args):
    print_worked_examples()
    return 0
