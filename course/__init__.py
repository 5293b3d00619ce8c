"""Control-course kit: the models every chapter, lab, check and scene computes with."""

__version__ = "0.1.0"
