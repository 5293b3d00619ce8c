"""The kit's root is an nbgrader course folder: nbgrader finds the course's configuration there, and the
folders nbgrader fills with student work and grades are never committed."""
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent


def test_nbgrader_config_at_the_kit_root_loads_the_course(monkeypatch):
    from traitlets.config.loader import PyFileConfigLoader

    monkeypatch.delenv("NBGRADER_COURSE_ROOT", raising=False)
    config = PyFileConfigLoader("nbgrader_config.py", str(ROOT)).load_config()
    assert config.CourseDirectory.course_id == "feedback-control"
    assert Path(config.CourseDirectory.root) == ROOT
    assert config.CourseDirectory.source_directory == "solutions"
    assert config.CourseDirectory.release_directory == "labs"


def test_student_work_and_grades_are_git_ignored():
    paths = ["submitted/ana/lab1/lab1.ipynb", "autograded/ana/lab1/lab1.ipynb", "feedback/ana/lab1/lab1.html",
             "gradebook.db"]
    proc = subprocess.run(["git", "check-ignore", "--no-index", *paths], cwd=ROOT, capture_output=True, text=True)
    assert sorted(proc.stdout.split()) == sorted(paths), proc.stdout + proc.stderr
