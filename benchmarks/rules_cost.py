"""Benchmark: what the lab rules' watcher (autograder.rules) costs ``course grade``.

Grades the same submissions (benchmarks/grading.py's mix: correct, partial, wrong, broken) with
the watcher and without it, alternating the two several times so that a change in the machine's
load does not favour either; prints the median seconds of each and, as the last line,
``rules_overhead_percent: X``. Scores must be equal with and without (none of these submissions
breaks a rule).

    MPLBACKEND=Agg .venv/bin/python benchmarks/rules_cost.py [--lab lab1] [-n 16] [--repeat 3] [--jobs 2]
"""
from __future__ import annotations

import argparse
import contextlib
import os
import statistics
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from autograder import rules, synth  # noqa: E402
from grading import run_course_grade  # noqa: E402


@contextlib.contextmanager
def rules_off():
    """Grade as if no lab declared rules (the benchmark's baseline only; students cannot reach this)."""
    original = rules.LabRules.of
    rules.LabRules.of = classmethod(lambda cls, module: cls())
    try:
        yield
    finally:
        rules.LabRules.of = original


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--lab", default="lab1")
    parser.add_argument("-n", type=int, default=16, help="number of submissions")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    args = parser.parse_args(argv)
    lab = args.lab
    nb_name = next(iter(sorted((ROOT / "labs" / lab).glob("*.ipynb")))).name
    subs = synth.standard_variants(ROOT, lab, args.n)
    times = {"with": [], "without": []}
    scores = {}
    with tempfile.TemporaryDirectory(prefix="rules-bench-") as tmp:
        for i in range(args.repeat):
            for mode in ("with", "without") if i % 2 == 0 else ("without", "with"):
                with rules_off() if mode == "without" else contextlib.nullcontext():
                    got, seconds, *_ = run_course_grade(ROOT, lab, nb_name, subs, Path(tmp), args.jobs, None,
                                                       f"{mode}-{i}")
                times[mode].append(seconds)
                scores.setdefault(mode, got)
                print(f"{lab} {mode:7s} run {i + 1}: {seconds:6.1f} s ({seconds / len(subs):.3f} s/submission)",
                      flush=True)
    if scores["with"] != scores["without"]:
        print("scores DIFFER with and without the watcher")
        return 1
    w, wo = statistics.median(times["with"]), statistics.median(times["without"])
    print(f"{lab}: with the watcher {w:.1f} s, without {wo:.1f} s (median of {args.repeat}, {len(subs)} submissions)")
    print(f"rules_overhead_percent: {100 * (w - wo) / wo:.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
