"""Errors a user can act on. The CLI prints them as one line and exits with code 2."""

from __future__ import annotations


class InputError(Exception):
    """Bad user input: names the file, the field and what was expected."""

    def __init__(self, file: object, field: str, expected: str):
        self.file, self.field, self.expected = str(file), field, expected
        where = f"{self.file}: {field}" if field else self.file
        super().__init__(f"{where}: {expected}")


class RunError(Exception):
    """A run stopped by a fault of one of its parts (an FMU status, NaN physics, a lost peer)."""


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so every `finally` writes what it has; exit code 143."""
