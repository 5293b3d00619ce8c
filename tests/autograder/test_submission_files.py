"""Tests of autograder.submission_files: only the student's own regular files are read."""
import os

import pytest

from autograder import submission_files as sf
from autograder.submission_files import RefusedFile, read_submission_file


@pytest.fixture
def tree(tmp_path):
    (tmp_path / "ana" / "lab1").mkdir(parents=True)
    (tmp_path / "ana" / "lab1" / "lab1.ipynb").write_bytes(b"{}")
    (tmp_path / "secret.txt").write_text("the solution")
    return tmp_path


def test_a_regular_file_is_read_and_capped(tree):
    assert read_submission_file(tree, "ana/lab1/lab1.ipynb") == b"{}"
    (tree / "ana" / "big").write_bytes(b"x" * 100)
    assert read_submission_file(tree, "ana/big", limit=10) == b"x" * 11


@pytest.mark.parametrize("make, relpath, message", [
    (lambda t: (t / "ana" / "lab1" / "l.ipynb").symlink_to(t / "secret.txt"), "ana/lab1/l.ipynb",
     "ana/lab1/l.ipynb is a symbolic link"),
    (lambda t: (t / "ana" / "lab2").symlink_to(t / "ana" / "lab1"), "ana/lab2/lab1.ipynb",
     "the folder ana/lab2 is a symbolic link"),
    (lambda t: (t / "bob").symlink_to(t / "ana"), "bob/lab1/lab1.ipynb", "the folder bob is a symbolic link"),
    (lambda t: os.mkfifo(t / "ana" / "p"), "ana/p", "ana/p is a FIFO"),
    (lambda t: os.link(t / "secret.txt", t / "ana" / "h"), "ana/h", "ana/h is a hard link"),
    (lambda t: (t / "ana" / "z").symlink_to("/dev/zero"), "ana/z", "ana/z is a symbolic link"),
])
def test_links_and_special_files_are_refused_without_naming_the_target(tree, make, relpath, message):
    make(tree)
    with pytest.raises(RefusedFile) as info:
        read_submission_file(tree, relpath)
    assert message in str(info.value) and "regular files" in str(info.value)
    assert "secret" not in str(info.value) and "/dev/zero" not in str(info.value)


def test_a_device_is_refused(tree):
    with pytest.raises(RefusedFile, match="is a symbolic link"):
        (tree / "ana" / "null").symlink_to("/dev/null")
        read_submission_file(tree, "ana/null")
    with pytest.raises(RefusedFile, match="is a character device"):
        read_submission_file("/", "dev/null")


def test_a_link_swapped_in_after_the_check_is_refused_by_the_open(tree, monkeypatch):
    """The stat says "regular file"; a link replaces the file before the open: O_NOFOLLOW refuses it."""
    target = tree / "ana" / "lab1" / "lab1.ipynb"
    real_stat = os.stat

    def stat_then_swap(name, *, dir_fd=None, follow_symlinks=True):
        st = real_stat(name, dir_fd=dir_fd, follow_symlinks=follow_symlinks)
        if name == "lab1.ipynb":
            target.unlink()
            target.symlink_to(tree / "secret.txt")
        return st

    monkeypatch.setattr(sf.os, "stat", stat_then_swap)
    with pytest.raises(RefusedFile, match="changed while being read"):
        read_submission_file(tree, "ana/lab1/lab1.ipynb")


def test_paths_that_leave_the_folder_are_programming_errors(tree):
    for bad in ("../secret.txt", "/etc/passwd", "ana/../secret.txt", ""):
        with pytest.raises(ValueError):
            read_submission_file(tree, bad)
    with pytest.raises(FileNotFoundError):
        read_submission_file(tree, "ana/lab1/missing.ipynb")


def test_refusals_travel_to_grading_workers():
    import pickle

    exc = pickle.loads(pickle.dumps(RefusedFile("x is a FIFO")))
    assert isinstance(exc, RefusedFile) and str(exc) == "x is a FIFO"
