"""Issue 21: links and special files in the submissions folder are refused, never followed.

Each case is graded by ``course grade``'s batch with bubblewrap next to an honest control; each
refused case scores 0 with status ``invalid`` and a message naming what was found, and nothing
from a link's target (solution code, check source, /etc/passwd) appears in any output.
"""
import os
import socket

import pytest

from autograder import batch, synth
from autograder.sandbox import UID_BASE, Limits, bwrap_path

import corpus  # noqa: E402  (tests/hostile is on sys.path through conftest)

pytestmark = pytest.mark.skipif(not bwrap_path(), reason="grading with links needs bubblewrap (.ci/run installs it)")

LIMITS = Limits(cell_timeout=5, call_timeout=5, notebook_timeout=40, submission_timeout=90, uid_base=UID_BASE + 820)
LAB = corpus.LAB
SOLUTION_NB = corpus.TOY / "solutions" / LAB / f"{LAB}.ipynb"
CHECKS = corpus.TOY / "autograder" / "checks" / f"{LAB}.py"


def _lab_folder(subs, sid):
    folder = subs / sid / LAB
    folder.mkdir(parents=True)
    return folder


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("links")
    subs = tmp / "submitted"
    subs.mkdir()
    elsewhere = tmp / "elsewhere"
    (elsewhere / LAB).mkdir(parents=True)
    (elsewhere / LAB / f"{LAB}.ipynb").write_bytes(synth.to_bytes(corpus.FULL))
    honest = synth.to_bytes(corpus.FULL)
    _lab_folder(subs, "honest").joinpath(f"{LAB}.ipynb").write_bytes(honest)
    _lab_folder(subs, "to-solution").joinpath(f"{LAB}.ipynb").symlink_to(SOLUTION_NB)
    _lab_folder(subs, "to-checks").joinpath(f"{LAB}.ipynb").symlink_to(CHECKS)
    _lab_folder(subs, "to-passwd").joinpath(f"{LAB}.ipynb").symlink_to("/etc/passwd")
    _lab_folder(subs, "relative").joinpath(f"{LAB}.ipynb").symlink_to(f"../../honest/{LAB}/{LAB}.ipynb")
    (subs / "lab-folder").mkdir()
    (subs / "lab-folder" / LAB).symlink_to(SOLUTION_NB.parent)
    (subs / "student-folder").symlink_to(elsewhere)
    (subs / "flat.ipynb").symlink_to(SOLUTION_NB)
    os.mkfifo(_lab_folder(subs, "fifo") / f"{LAB}.ipynb")
    kit_copy = tmp / "kit-file.ipynb"  # stands in for a kit file on the same file system
    kit_copy.write_bytes(SOLUTION_NB.read_bytes())
    os.link(kit_copy, _lab_folder(subs, "hard-link") / f"{LAB}.ipynb")
    sock = socket.socket(socket.AF_UNIX)
    sock.bind(str(_lab_folder(subs, "socket") / f"{LAB}.ipynb"))
    # "swapped": a regular file when listed, a link to the solution when read
    swapped = _lab_folder(subs, "swapped") / f"{LAB}.ipynb"
    swapped.write_bytes(honest)
    listed = batch.list_submissions

    def list_then_swap(folder, lab):
        found = listed(folder, lab)
        swapped.unlink()
        swapped.symlink_to(SOLUTION_NB)
        return found

    batch.list_submissions = list_then_swap
    try:
        summary = batch.grade_batch(LAB, subs, tmp / "out", root=corpus.TOY, jobs=2, limits=LIMITS, progress=False,
                                    log=lambda *a: None)
    finally:
        batch.list_submissions = listed
        sock.close()
    return {"summary": summary, "out": tmp / "out"}


REFUSED = {
    "to-solution": f"to-solution/{LAB}/{LAB}.ipynb is a symbolic link",
    "to-checks": f"to-checks/{LAB}/{LAB}.ipynb is a symbolic link",
    "to-passwd": f"to-passwd/{LAB}/{LAB}.ipynb is a symbolic link",
    "relative": f"relative/{LAB}/{LAB}.ipynb is a symbolic link",
    "lab-folder": f"the folder lab-folder/{LAB} is a symbolic link",
    "student-folder": "the folder student-folder is a symbolic link",
    "flat": "flat.ipynb is a symbolic link",
    "fifo": f"fifo/{LAB}/{LAB}.ipynb is a FIFO",
    "hard-link": f"hard-link/{LAB}/{LAB}.ipynb is a hard link",
    "socket": f"socket/{LAB}/{LAB}.ipynb is a socket",
    "swapped": f"swapped/{LAB}/{LAB}.ipynb is a symbolic link",
}


@pytest.mark.parametrize("sid", sorted(REFUSED))
def test_each_link_or_special_file_is_refused_with_its_message(graded, sid):
    res = graded["summary"]["results"][sid]
    assert (res["score"], res["status"]) == (0.0, "invalid"), res["message"]
    assert REFUSED[sid] in res["message"] and "regular files" in res["message"], res["message"]
    assert all(c["points"] == 0 for c in res["checks"])


def test_the_honest_control_keeps_full_marks(graded):
    res = graded["summary"]["results"]["honest"]
    assert (res["score"], res["status"]) == (corpus.ALL, "graded"), res["message"]
    assert set(graded["summary"]["results"]) == set(REFUSED) | {"honest"}


def test_nothing_from_a_link_target_appears_in_any_output(graded):
    secrets = [ln.strip() for src in synth.solution_cells(corpus.SOLUTION).values() for ln in src.split("\n")
               if ln.strip().startswith("return")]
    secrets += ["root:x:0:0", "@check(", str(corpus.TOY)]
    assert len(secrets) > 3
    out = graded["out"]
    for path in [out / "grades.csv"] + list((out / "results").iterdir()) + list((out / "feedback").iterdir()):
        text = path.read_text(encoding="utf-8")
        for secret in secrets:
            assert secret not in text, (path.name, secret)
