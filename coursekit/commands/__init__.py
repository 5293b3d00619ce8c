"""Sub-commands of the ``course`` command line (one module each)."""
