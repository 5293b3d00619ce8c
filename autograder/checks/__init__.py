"""The checks of each lab, one module per lab (``labN.py``), written against :mod:`autograder.framework`."""
