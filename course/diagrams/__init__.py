"""Diagrams of the course, drawn by code (schemdraw block diagrams and matplotlib patches).

One module per chapter topic; every public function returns a matplotlib figure and is called by
``tests/diagrams/``. Chapters call these functions, so the site and JupyterLab show the same picture.
"""
