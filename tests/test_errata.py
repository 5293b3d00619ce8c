"""docs/errata.md is generated from the worked examples and must not go stale."""
from course.errata import ERRATA_PATH, render_errata
from course.examples import collect


def test_errata_file_is_current():
    assert ERRATA_PATH.exists(), "run `course errata --write`"
    assert ERRATA_PATH.read_text(encoding="utf-8") == render_errata(), "docs/errata.md is stale: run `course errata --write`"


def test_every_disagreement_is_explained():
    for ex in collect():
        if not ex.agrees:
            assert len(ex.note) > 20, f"{ex.key}: an erratum needs a note saying what differs"
        assert ex.computed, f"{ex.key}: no computed value"


def test_keys_are_unique():
    keys = [ex.key for ex in collect()]
    assert len(keys) == len(set(keys))
