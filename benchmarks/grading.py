"""Benchmark: ``course grade`` against real ``nbgrader autograde`` on the same 40 submissions per lab.

The submissions are made from a released lab (correct, partly correct, wrong = one mutant,
broken = a syntax error and a failing cell). Both graders grade all of them in this run, each as
its own command in a new process (``nbgrader autograde`` and ``course grade``, start-up included); the
scores must agree submission by submission. Prints seconds per submission for each, the peak
memory (PSS summed over every process of a ``course grade`` run: grader, workers, zygote and
sandboxed children), and, as the last line, ``speedup_vs_nbgrader: X``. With ``--lab all`` (or
several labs) it prints one row per lab and X is the smallest ratio over the labs.

    MPLBACKEND=Agg .venv/bin/python benchmarks/grading.py [--lab LAB [LAB ...] | --lab all] [-n 40] [--jobs 2]
"""
from __future__ import annotations

import argparse
import csv
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from course.startup import skip_slow_imports  # noqa: E402

skip_slow_imports()  # run_course_grade grades in this process, as the `course grade` command would

from autograder import batch, synth  # noqa: E402
from autograder.sandbox import Limits, bwrap_path  # noqa: E402
from course.layout import CourseLayout  # noqa: E402

TOY = ROOT / "tests" / "autograder" / "fixtures" / "toycourse"


def benchable_labs(root):
    """The labs with a solution, a released notebook, checks and mutants, in natural order."""
    layout = CourseLayout(root)
    return [lab for lab in layout.lab_names() if layout.released_notebook(lab).is_file()
            and layout.check_module(lab).is_file() and layout.mutant_files(lab)]


def pick_lab(root):
    """The first lab :func:`benchable_labs` names; else the toy lab."""
    labs = benchable_labs(root)
    return (root, labs[0]) if labs else (TOY, "toylab")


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


def _descendants(pid):
    """``pid`` and every process below it (from /proc/<pid>/task/<tid>/children)."""
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        out.append(p)
        try:
            tasks = os.listdir(f"/proc/{p}/task")
        except OSError:
            continue
        for tid in tasks:
            try:
                with open(f"/proc/{p}/task/{tid}/children") as fh:
                    todo.extend(int(c) for c in fh.read().split())
            except (OSError, ValueError):
                pass
    return out


def _pss_kib(pid):
    """A process's PSS in KiB; 0 when it has ended (or holds no memory any more: a zombie); ``None``
    when it cannot be read (permission)."""
    try:
        with open(f"/proc/{pid}/smaps_rollup") as fh:
            for line in fh:
                if line.startswith("Pss:"):
                    return int(line.split()[1])
    except (FileNotFoundError, ProcessLookupError):
        return 0
    except (OSError, ValueError, IndexError):
        return None
    return 0  # no memory map left: the process is exiting


class PeakPss:
    """Sample the summed PSS of a process tree every ``interval`` s; keep the peak.

    The tree is ``root`` (a pid: a command this benchmark started, whose PSS is what is measured;
    the benchmark's own process does not count) and its descendants; by default this process and
    its descendants (grading in this process).
    """

    def __init__(self, interval=0.1, root=None):
        self.interval, self.peak_kib, self.processes, self.unreadable = interval, 0, 0, 0
        self.root = root
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        while not self._stop.is_set():
            values = [_pss_kib(p) for p in _descendants(self.root or os.getpid())]
            readable = [v for v in values if v is not None]
            if sum(readable) > self.peak_kib:
                self.peak_kib, self.processes = sum(readable), len(readable)
            self.unreadable = max(self.unreadable, len(values) - len(readable))
            self._stop.wait(self.interval)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()

    @property
    def peak_mb(self):
        return self.peak_kib / 1024.0


def run_course_grade(root, lab, nb_name, subs, work, jobs, use_bwrap, tag):
    """Grade with ``batch.grade_batch`` in this process (for rules_cost.py, which switches the rules off here)."""
    folder = _write_submissions(lab, nb_name, subs, work / f"submitted-{tag}")
    t0 = time.perf_counter()
    with PeakPss() as memory:
        summary = batch.grade_batch(lab, folder, work / f"course-grade-{tag}", root=root, jobs=jobs, limits=Limits(),
                                    use_bwrap=use_bwrap, progress=False, log=lambda *a: None)
    seconds = time.perf_counter() - t0
    res = summary["results"]
    return {sid: r["score"] for sid, r in res.items()}, seconds, {r["sandbox"] for r in res.values()}, memory


def run_course_command(root, lab, nb_name, subs, work, jobs, use_bwrap, tag):
    """Grade with the ``course grade`` command, a new process as an instructor runs it (its start-up counts)."""
    folder = _write_submissions(lab, nb_name, subs, work / f"submitted-{tag}")
    out = work / f"course-grade-{tag}"
    argv = [sys.executable, "-m", "coursekit", "grade", lab, str(folder), "--out", str(out), "--jobs", str(jobs),
            "--root", str(root), "--quiet"] + (["--no-bwrap"] if use_bwrap is False else [])
    env = dict(os.environ, MPLBACKEND="Agg")
    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    with PeakPss(root=proc.pid) as memory:  # the command's processes only, not this benchmark's
        stdout, stderr = proc.communicate()
    seconds = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"course grade {lab} failed ({proc.returncode}):\n{stdout[-3000:]}\n{stderr[-3000:]}")
    with open(out / "grades.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    return {r["student_id"]: float(r["score"]) for r in rows}, seconds, {r["sandbox"] for r in rows}, memory


def _write_submissions(lab, nb_name, subs, folder):
    for sid, _kind, data in subs:
        (folder / sid / lab).mkdir(parents=True)
        (folder / sid / lab / nb_name).write_bytes(data)
    return folder


def bench_lab(root, lab, n, jobs, use_bwrap, grade=run_course_command):
    """Grade ``n`` synthetic submissions of ``lab`` with both graders; return a result row (dict).

    ``grade`` is :func:`run_course_command` (the ``course grade`` command) unless the rules are
    switched off for a measurement, which only works in this process (:func:`run_course_grade`).
    """
    nb_name = next(iter(sorted((root / "labs" / lab).glob("*.ipynb")))).name
    subs = synth.standard_variants(root, lab, n)
    print(f"lab {lab} ({root}), {len(subs)} submissions, {jobs} jobs, bwrap: "
          f"{'yes' if (bwrap_path() and use_bwrap is not False) else 'no'}", flush=True)
    with tempfile.TemporaryDirectory(prefix="grading-bench-") as tmp:
        work = Path(tmp)
        # course grade runs before and after nbgrader and the two times are averaged, so a change in
        # the machine's load during the run (shared CI machines) does not favour either grader
        ours, t_before, sandboxes, mem1 = grade(root, lab, nb_name, subs, work, jobs, use_bwrap, "before")
        print(f"  course grade (1)  : {t_before:7.1f} s total, {t_before / len(subs):6.3f} s/submission "
              f"(sandbox: {', '.join(sorted(sandboxes))}), peak PSS {mem1.peak_mb:.0f} MB "
              f"over {mem1.processes} processes", flush=True)
        theirs, t_theirs = run_nbgrader(root, lab, nb_name, subs, work)
        print(f"  nbgrader autograde: {t_theirs:7.1f} s total, {t_theirs / len(subs):6.3f} s/submission", flush=True)
        again, t_after, _, mem2 = grade(root, lab, nb_name, subs, work, jobs, use_bwrap, "after")
        print(f"  course grade (2)  : {t_after:7.1f} s total, {t_after / len(subs):6.3f} s/submission, "
              f"peak PSS {mem2.peak_mb:.0f} MB", flush=True)
    t_ours = (t_before + t_after) / 2
    disagree = []
    kinds = {}
    for sid, kind, _ in subs:
        a, b = ours.get(sid), theirs.get(sid)
        kinds.setdefault(kind, []).append(a)
        if a is None or b is None or abs(a - b) > 1e-6:
            disagree.append((sid, a, b))
    for kind, scores in kinds.items():
        print(f"    {kind:8s}: scores {sorted(set(scores))}")
    if again != ours:
        print("  course grade gave different scores in its two runs")
    if disagree:
        print(f"  scores DISAGREE on {len(disagree)} submissions: " + "; ".join(
            f"{s}: course {a} vs nbgrader {b}" for s, a, b in disagree[:10]))
    return {"lab": lab, "n": len(subs), "nbgrader": t_theirs / len(subs), "course": t_ours / len(subs),
            "ratio": t_theirs / t_ours, "agree": not disagree and again == ours,
            "peak_mb": max(mem1.peak_mb, mem2.peak_mb), "unreadable": max(mem1.unreadable, mem2.unreadable)}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--lab", nargs="*", default=None, help="lab(s), or 'all' for every lab with mutants")
    parser.add_argument("--root", type=Path, default=None)
    parser.add_argument("-n", type=int, default=40, help="number of submissions per lab")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    parser.add_argument("--no-bwrap", action="store_true")
    parser.add_argument("--no-rules", action="store_true",
                        help="grade without the lab rules' watcher (to measure its cost; see rules_cost.py)")
    args = parser.parse_args(argv)
    if args.no_rules:
        from autograder import rules

        rules.LabRules.of = classmethod(lambda cls, module: cls())
    root = args.root.resolve() if args.root else ROOT
    if not args.lab:
        root, labs = pick_lab(root)[0], [pick_lab(root)[1]]
    elif args.lab == ["all"]:
        labs = benchable_labs(root)
    else:
        labs = args.lab
    use_bwrap = False if args.no_bwrap else None
    grade = run_course_grade if args.no_rules else run_course_command
    rows = [bench_lab(root, lab, args.n, args.jobs, use_bwrap, grade) for lab in labs]
    print(f"load average: {open('/proc/loadavg').read().strip()}")
    print(f"{'lab':8s} {'subs':>4s} {'nbgrader s/sub':>14s} {'course s/sub':>12s} {'ratio':>6s} "
          f"{'scores':>8s} {'peak PSS MB':>11s}")
    for r in rows:
        print(f"{r['lab']:8s} {r['n']:4d} {r['nbgrader']:14.3f} {r['course']:12.3f} {r['ratio']:6.1f} "
              f"{'agree' if r['agree'] else 'DIFFER':>8s} {r['peak_mb']:11.0f}")
    if any(r["unreadable"] for r in rows):
        print(f"(up to {max(r['unreadable'] for r in rows)} processes' PSS could not be read (no permission to read "
              "the sandbox) and are not counted)")
    print(f"peak_pss_mb: {max(r['peak_mb'] for r in rows):.0f}")
    print(f"speedup_vs_nbgrader: {min(r['ratio'] for r in rows):.1f}")
    return 0 if all(r["agree"] for r in rows) else 1


if __name__ == "__main__":
    raise SystemExit(main())
