"""``python -m crease``: the same as the ``crease`` command."""

from crease.cli import main

main()
