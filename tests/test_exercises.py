"""Exercises in the chapters come with a worked answer that JupyterLab shows collapsed (issue 16 item 14).

Checked for the chapters that have been converted so far; add a chapter's stem to CONVERTED when its exercises
are tagged.
"""
import json

import pytest

from course.site import chapter_paths

CONVERTED = ("08-tendon-finger", "09-pole-placement", "10-optimal-control")
PATHS = [p for p in chapter_paths() if p.stem in CONVERTED]


def _tags(cell):
    return cell.get("metadata", {}).get("tags", [])


@pytest.mark.parametrize("path", PATHS, ids=[p.stem for p in PATHS])
def test_every_exercise_has_a_collapsed_worked_answer(path):
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    exercises = [i for i, c in enumerate(cells) if "exercise" in _tags(c)]
    assert exercises, f"{path.name}: no cell tagged 'exercise'"
    for i in exercises:
        assert cells[i]["cell_type"] == "markdown"
        answers = []
        for c in cells[i + 1:]:
            if "worked-answer" not in _tags(c):
                break
            answers.append(c)
        assert answers, f"{path.name}: exercise in cell {i} has no worked answer after it"
        assert all(c.get("metadata", {}).get("jupyter", {}).get("source_hidden") for c in answers), \
            f"{path.name}: the worked answer of cell {i} is not collapsed"
        assert any(c["cell_type"] == "code" for c in answers), \
            f"{path.name}: the worked answer of cell {i} computes nothing"


@pytest.mark.parametrize("path", PATHS, ids=[p.stem for p in PATHS])
def test_no_untagged_exercise_lists_remain(path):
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    for c in cells:
        src = "".join(c["source"])
        if c["cell_type"] == "markdown" and "exercise" not in _tags(c):
            assert "\n1. Write `" not in src, f"{path.name}: an exercise list is not split into tagged cells"
