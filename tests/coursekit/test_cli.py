"""Tests of the command line (coursekit): lazy start-up, every command listed, import errors not hidden."""
import subprocess
import sys
import types

import pytest

from coursekit import cli

HEAVY = ("pymunk", "control", "sympy", "numpy", "scipy", "matplotlib", "nbformat", "nbgrader")


def test_help_imports_no_heavy_package():
    code = ("import contextlib, io, sys\n"
            "from coursekit.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()) as out:\n"
            "    try:\n"
            "        main(['--help'])\n"
            "    except SystemExit:\n"
            "        pass\n"
            # nbgrader's package may be registered, deferred (course.startup): it counts once it loads anything
            f"print(sorted(m for m in {HEAVY!r} if m in sys.modules and (m != 'nbgrader' or "
            "any(k.startswith('nbgrader.') for k in sys.modules) or 'load_formgrader' in vars(sys.modules[m]))))\n"
            "print('sim' in out.getvalue() and 'grade' in out.getvalue())\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    loaded, listed = done.stdout.split("\n")[:2]
    assert loaded == "[]", f"course --help imported {loaded}"
    assert listed == "True"


def test_every_command_module_is_listed():
    names = set(cli.available_commands())
    assert {"build", "check", "demo", "errata", "grade", "release", "sim"} <= names


def test_a_command_that_does_not_import_is_an_error(tmp_path, monkeypatch):
    pkg = tmp_path / "fakecommands"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "good.py").write_text("HELP = 'ok'\ndef add_arguments(p): pass\ndef run(args): return 0\n")
    (pkg / "broken.py").write_text("import no_such_module_anywhere\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    import importlib

    fake = importlib.import_module("fakecommands")
    with pytest.raises(ImportError, match="no_such_module_anywhere"):
        cli.available_commands(fake)
    (pkg / "broken.py").write_text("HELP = 'no run'\n")
    sys.modules.pop("fakecommands.broken", None)
    with pytest.raises(TypeError, match="lacks add_arguments, run"):
        cli.available_commands(fake)


def test_only_the_chosen_commands_arguments_are_built(monkeypatch):
    built = []

    def command(name):
        mod = types.SimpleNamespace(HELP=name, run=lambda args: 7)
        mod.add_arguments = lambda p: built.append(name) or p.add_argument("--x", type=int, default=1)
        return mod

    monkeypatch.setattr(cli, "available_commands", lambda: {"one": command("one"), "two": command("two")})
    assert cli.main(["two", "--x", "3"]) == 7
    assert built == ["two"]


def test_no_command_prints_help_and_exits_2(capsys):
    assert cli.main([]) == 2
    assert "COMMAND" in capsys.readouterr().out


def test_python_dash_m_course_still_runs_the_cli():
    done = subprocess.run([sys.executable, "-m", "course", "--help"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0 and "release" in done.stdout


def test_console_ends_a_grade_run_at_once_with_everything_written(tmp_path):
    """`course grade` exits without interpreter teardown; its output, files and gradebook are complete."""
    import csv
    import sqlite3

    from autograder import synth

    toy = cli.__file__.rsplit("/coursekit/", 1)[0] + "/tests/autograder/fixtures/toycourse"
    subs = synth.standard_variants(__import__("pathlib").Path(toy), "toylab", 4)
    for sid, _kind, data in subs:
        (tmp_path / "subs" / sid / "toylab").mkdir(parents=True)
        (tmp_path / "subs" / sid / "toylab" / "toylab.ipynb").write_bytes(data)
    code = ("import atexit, sys\n"
            "atexit.register(lambda: print('teardown ran', flush=True))\n"
            "from coursekit.cli import console\n"
            f"raise SystemExit(console(['grade', 'toylab', {str(tmp_path / 'subs')!r}, '--out', "
            f"{str(tmp_path / 'out')!r}, '--root', {toy!r}, '--quiet', '--no-bwrap', '--jobs', '2']))\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "graded 4 (4 new)" in done.stdout and "teardown ran" not in done.stdout
    rows = list(csv.DictReader(open(tmp_path / "out" / "grades.csv")))
    assert sorted(r["student_id"] for r in rows) == sorted(sid for sid, _, _ in subs)
    assert len(list((tmp_path / "out" / "feedback").glob("*.html"))) == 4
    with sqlite3.connect(tmp_path / "out" / "gradebook.db") as db:
        assert db.execute("pragma integrity_check").fetchone() == ("ok",)
        assert db.execute("select count(*) from submitted_assignment").fetchone() == (4,)
    # a command without EXIT_AT_ONCE ends as usual (its atexit handlers run)
    other = ("import atexit, contextlib\n"
             "atexit.register(lambda: print('teardown ran', flush=True))\n"
             "from coursekit.cli import console\n"
             "with contextlib.redirect_stdout(None), contextlib.suppress(SystemExit):\n"
             "    console(['errata', '--help'])\n")
    done = subprocess.run([sys.executable, "-c", other], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0 and "teardown ran" in done.stdout, done.stderr
