"""Part of the hostile corpus generated from the first real released lab (not only the toy lab)."""
import os
from pathlib import Path

import pytest

from autograder import batch, release
from autograder.sandbox import UID_BASE, Limits, bwrap_path

import corpus  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent.parent
LABS = [lab for lab in release.lab_names(ROOT) if (ROOT / "labs" / lab).is_dir()
        and (ROOT / "autograder" / "checks" / f"{lab}.py").is_file()]
# a real lab's honest cells (figures, simulations) need more than the toy lab's 2 s per cell
LIMITS = Limits(cell_timeout=8, call_timeout=30, notebook_timeout=90, submission_timeout=240, memory_mb=768,
                restarts=3, uid_base=UID_BASE + 820)


@pytest.mark.skipif(not bwrap_path() or not LABS, reason="needs bubblewrap (tools/system-deps.sh test installs it) and a released lab (course release)")
def test_generic_hostile_cases_on_a_real_lab(tmp_path):
    lab = LABS[0]
    paths = {"sentinel": tmp_path / "sentinel-outside"}
    cases = corpus.generic_cases(ROOT, lab, paths)
    subs = tmp_path / "submitted"
    nb_name = next((ROOT / "labs" / lab).glob("*.ipynb")).name
    for case in cases:
        (subs / case.sid / lab).mkdir(parents=True)
        (subs / case.sid / lab / nb_name).write_bytes(case.data)
    summary = batch.grade_batch(lab, subs, tmp_path / "out", root=ROOT, jobs=2, limits=LIMITS, progress=False,
                                log=lambda *a: None)
    for case in cases:
        res = summary["results"][case.sid]
        text = " ".join([res["message"]] + [e["error"] for e in res["cell_errors"]] + [c["message"] for c in res["checks"]])
        assert (res["score"], res["status"]) == (case.score, case.status), (case.sid, text[:1500])
        assert not corpus.missing_needles(case, text), (case.sid, corpus.missing_needles(case, text), text[:1500])
    assert not paths["sentinel"].exists()
    leftovers = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            status = Path(f"/proc/{pid}/status").read_text()
        except OSError:
            continue
        uid = int(next(ln for ln in status.splitlines() if ln.startswith("Uid:")).split()[1])
        if LIMITS.uid_base <= uid < LIMITS.uid_base + 16:
            leftovers.append(pid)
    assert leftovers == []
