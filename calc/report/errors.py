"""Errors of the note: one base class, so the CLI can report any note failure in one line."""

from __future__ import annotations

__all__ = ["FormulaError", "NoteError"]


class NoteError(RuntimeError):
    """The note could not be rendered or written."""


class FormulaError(NoteError, ValueError):
    """A LaTeX formula that cannot be typeset."""
