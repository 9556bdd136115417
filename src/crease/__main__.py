"""``python -m crease``: the same as the ``crease`` command."""

from crease.cli import app

app()
