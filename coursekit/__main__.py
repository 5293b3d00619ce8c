"""Allow ``python -m coursekit`` (as the ``course`` program: :func:`coursekit.cli.console`)."""
from coursekit.cli import console

raise SystemExit(console())
