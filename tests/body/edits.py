"""A model file copied with one edit, for the tests of bad input."""

from __future__ import annotations

from pathlib import Path


def edited_copy(src: Path, dst: Path, old: str, new: str, count: int = 1) -> Path:
    """`src` written to `dst` with `old` (which must be there) replaced by `new`, `count` times."""
    text = src.read_text()
    assert old in text, old
    dst.write_text(text.replace(old, new, count))
    return dst
