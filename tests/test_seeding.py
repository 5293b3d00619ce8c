"""Per-student seeds: reproducible, distinct across students, labs and purposes."""
import numpy as np

from course.seeding import DEFAULT_STUDENT, current_student_id, student_rng, student_seed


def test_same_inputs_same_seed():
    assert student_seed("lab1", "alice", "x") == student_seed("lab1", "alice", "x")


def test_seed_depends_on_each_part():
    base = student_seed("lab1", "alice", "x")
    assert base != student_seed("lab2", "alice", "x")
    assert base != student_seed("lab1", "bob", "x")
    assert base != student_seed("lab1", "alice", "y")


def test_awkward_ids_are_data():
    ids = ["a b", "o'neil", '"q"', "$(rm -rf /)", "Łukasz", "张伟", ""]
    seeds = {student_seed("lab1", s) for s in ids}
    assert len(seeds) == len(ids)


def test_rng_streams_repeat():
    a = student_rng("lab3", "ana", "roots").normal(size=5)
    b = student_rng("lab3", "ana", "roots").normal(size=5)
    np.testing.assert_array_equal(a, b)


def test_current_student_from_environment(monkeypatch):
    monkeypatch.delenv("COURSE_STUDENT_ID", raising=False)
    monkeypatch.delenv("JUPYTERHUB_USER", raising=False)
    assert current_student_id() == DEFAULT_STUDENT
    monkeypatch.setenv("JUPYTERHUB_USER", "hubuser")
    assert current_student_id() == "hubuser"
    monkeypatch.setenv("COURSE_STUDENT_ID", "graded")
    assert current_student_id() == "graded"


def test_warning_when_no_student_id_is_set(monkeypatch):
    from course.seeding import current_student_id, student_id_warning

    for name in ("COURSE_STUDENT_ID", "JUPYTERHUB_USER"):
        monkeypatch.delenv(name, raising=False)
    text = student_id_warning()
    assert current_student_id() == "anonymous" and "anonymous" in text and "export COURSE_STUDENT_ID=" in text
    monkeypatch.setenv("JUPYTERHUB_USER", "ana")
    assert student_id_warning() is None and current_student_id() == "ana"
    monkeypatch.setenv("COURSE_STUDENT_ID", "s1")
    assert student_id_warning() is None and current_student_id() == "s1"
