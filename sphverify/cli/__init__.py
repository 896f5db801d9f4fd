"""Placeholder on branch h-experiments (helper "cli" writes the real package ``__init__``)."""
