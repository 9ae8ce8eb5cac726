"""``python -m inbetweener.cli``: the command line."""

from . import entry

entry()
