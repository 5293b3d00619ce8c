"""A small book for the site's tests: two chapters and two labs with everything the site must render.

Chapter 1 has inline and display math, a figure numbered through MyST-NB metadata and referenced from the
text, an ``interact`` slider, an exercise whose worked answer is a markdown cell and a code cell, and the
phrase the search test looks for. Chapter 2 is short and reads ``Chapter 2: ...`` (the title pattern is
normalised). The labs are ``lab2`` and ``lab10`` (natural order puts lab2 first).
"""
from __future__ import annotations

from pathlib import Path

from course.notebook_authoring import code, markdown, write_notebook

SEARCH_PHRASE = "gain crossover"
FIGURE_NAME = "fig-01-line"
ANSWER_VALUE = "4.5"  # printed by the worked answer's code cell: 3 * 1.5


def _tagged(cell, *tags, hidden=False):
    cell.metadata["tags"] = list(tags)
    if hidden:
        cell.metadata["jupyter"] = {"source_hidden": True}
    return cell


def write_book(root):
    """Write ``chapters/`` and ``labs/`` under ``root``; return ``(chapters_dir, labs_dir)``."""
    root = Path(root)
    chapters, labs = root / "chapters", root / "labs"
    figure = code("import matplotlib.pyplot as plt\nfig, ax = plt.subplots(figsize=(4, 3))\n"
                  "ax.plot([0, 1], [0, 2])\nax.set(xlabel='time t [s]', ylabel='angle [rad]', title='A line')\n"
                  "plt.show()")
    figure.metadata["mystnb"] = {"figure": {"name": FIGURE_NAME, "caption": "A line of slope $2$."}}
    write_notebook(chapters / "01-first.ipynb", [
        markdown("# Chapter 1 — First loops\n\nThe loop gain $G H$ sets the closed loop\n\n"
                 "$$\\frac{C}{R} = \\frac{G}{1+GH}.$$\n\n"
                 f"At the {SEARCH_PHRASE} frequency the loop gain is one."),
        markdown(f"## A figure\n\n[The line](#{FIGURE_NAME}) rises by $2$ rad per second."),
        figure,
        code("import ipywidgets as widgets\n\n"
             "def show(K=2.0):\n    fig, ax = plt.subplots(figsize=(4, 3))\n    ax.plot([0, 1], [0, K])\n"
             "    ax.set(xlabel='time t [s]', ylabel='output [rad]', title=f'K = {K:g}')\n    plt.show()\n\n"
             "widgets.interact(show, K=widgets.FloatSlider(value=2.0, min=0.0, max=5.0, description='K [1/s]'));"),
        _tagged(markdown("### Exercise\n\nWith $K = 3$ and $a = 1.5$, what is $K a$?"), "exercise"),
        _tagged(markdown("The product is computed below: $K a = 3 \\times 1.5$."), "worked-answer", hidden=True),
        _tagged(code("K, a = 3.0, 1.5\nprint(K * a)"), "worked-answer", hidden=True),
        markdown("## After the exercise\n\nThe text goes on with $\\omega_c$."),
    ])
    write_notebook(chapters / "02-second.ipynb", [
        markdown("# Chapter 2: Second thoughts\n\nA short chapter with $x^2$."),
        code("print(6 * 7)"),
    ])
    for name, title in (("lab2", "Lab 2: Sums"), ("lab10", "Lab 10 - Observers")):
        write_notebook(labs / name / f"{name}.ipynb", [
            markdown(f"# {title}\n\nIn this lab you write:\n\n* **A.** a function of $x$;\n* **B.** another one.\n\n"
                     "Conventions: none."),
            code("def f(x):\n    raise NotImplementedError"),
        ])
    return chapters, labs
