"""`make demo` runs `course demo`: the main job works end to end and says where its results are."""
import csv
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_course_demo_end_to_end(tmp_path):
    out = tmp_path / "demo"
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, "-m", "course", "demo", "--out", str(out), "--class-size", "9"],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=1500)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    text = done.stdout
    labs = sorted(p.name for p in (ROOT / "solutions").glob("lab*"))
    assert "Worked examples of the source documents" in text
    assert "Gradebook summary" in text
    site = ROOT / "build" / "site" / "index.html"
    assert site.exists() and f"chapter site     : {site}" in text
    assert (ROOT / "dist" / "student").is_dir()
    for lab in labs:
        sheet = out / "grades" / lab / "grades.csv"
        assert f"{lab} grade sheet : {sheet}" in text
        rows = {r["student_id"]: r for r in csv.DictReader(open(sheet, encoding="utf-8"))}
        assert len(rows) == 9
        full = rows["ada_full"]
        assert float(full["score"]) == float(full["max_score"]) > 0, f"{lab}: the reference answers lost points"
        assert float(rows["dmitri_untouched"]["score"]) == 0.0
        assert rows["o'brien_empty"]["status"] != "graded" and float(rows["o'brien_empty"]["score"]) == 0.0
        mistakes = [r for sid, r in rows.items() if sid.startswith("student_")]
        assert mistakes and all(float(r["score"]) < float(r["max_score"]) for r in mistakes)
        assert len(list((out / "grades" / lab / "feedback").glob("*.html"))) == 9
