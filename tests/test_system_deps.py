"""tools/system-deps.sh (the Debian packages of `make demo` and `make test`) and the CI rule on skips."""
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "tools" / "system-deps.sh"


def _run(args, path):
    env = dict(os.environ, PATH=path)
    return subprocess.run(["/bin/bash", str(SCRIPT), *args], capture_output=True, text=True, env=env)


def test_check_reports_every_missing_package_with_an_empty_path(tmp_path):
    # A PATH without bwrap, chromium or chromedriver: everything the tests need is reported missing.
    (tmp_path / "id").write_text("#!/bin/sh\necho 1000\n")
    (tmp_path / "id").chmod(0o755)
    done = _run(["test", "--check"], f"{tmp_path}:/usr/bin/env-only-missing")
    assert done.returncode == 1
    assert done.stdout.split() == ["bubblewrap", "chromium", "chromium-driver"]
    demo = _run(["demo", "--check"], f"{tmp_path}")
    assert demo.returncode == 1 and demo.stdout.split() == ["bubblewrap"]


def test_without_root_it_names_the_packages_and_the_command_and_fails(tmp_path):
    # `id -u` answers 1000: the script must not try apt-get, and must say what to run.
    (tmp_path / "id").write_text("#!/bin/sh\necho 1000\n")
    (tmp_path / "id").chmod(0o755)
    done = _run(["test"], str(tmp_path))
    assert done.returncode == 1
    assert "bubblewrap chromium chromium-driver" in done.stderr
    assert "apt-get install -y --no-install-recommends bubblewrap chromium chromium-driver" in done.stderr


def test_nothing_missing_is_silent_success(tmp_path):
    for tool in ("bwrap", "chromium", "chromedriver"):
        (tmp_path / tool).write_text("#!/bin/sh\n")
        (tmp_path / tool).chmod(0o755)
    done = _run(["test"], str(tmp_path))
    assert (done.returncode, done.stdout, done.stderr) == (0, "", "")


def test_unknown_purpose_is_a_usage_error(tmp_path):
    assert _run(["deploy"], str(tmp_path)).returncode == 2


def _pytest(folder, ci):
    env = {k: v for k, v in os.environ.items() if k != "CI"}
    if ci:
        env["CI"] = "true"
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(folder)],
                          capture_output=True, text=True, env=env, cwd=folder)


def _suite(folder, tests):
    folder.mkdir()
    (folder / "conftest.py").write_text((ROOT / "tests" / "conftest.py").read_text())
    (folder / "test_x.py").write_text(tests)
    return folder


def test_a_skip_at_run_time_fails_when_ci_is_set(tmp_path):
    suite = _suite(tmp_path / "run", "import pytest\n"
                   "@pytest.mark.skipif(True, reason='needs frobnicator')\n"
                   "def test_a(): pass\n"
                   "def test_b(): pytest.skip('no widget')\n"
                   "@pytest.mark.xfail(reason='known')\n"
                   "def test_c(): assert False\n")
    outside = _pytest(suite, ci=False)
    assert outside.returncode == 0 and "2 skipped, 1 xfailed" in outside.stdout, outside.stdout
    inside = _pytest(suite, ci=True)
    assert inside.returncode == 1 and "1 failed, 1 xfailed, 1 error" in inside.stdout, inside.stdout
    assert "needs frobnicator" in inside.stdout and "no widget" in inside.stdout


def test_a_skip_at_collection_fails_when_ci_is_set(tmp_path):
    suite = _suite(tmp_path / "collect", "import pytest\npytest.importorskip('no_such_module_anywhere')\n"
                   "def test_a(): pass\n")
    outside = _pytest(suite, ci=False)
    assert "1 skipped" in outside.stdout and outside.returncode in (0, 5), outside.stdout  # 5: nothing ran
    inside = _pytest(suite, ci=True)
    assert inside.returncode != 0 and "no_such_module_anywhere" in inside.stdout, inside.stdout
