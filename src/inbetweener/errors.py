"""The one exception type for bad input: it names the file, the JSON path and what was expected."""

from __future__ import annotations


class InputError(ValueError):
    """Bad user input.  ``str(err)`` is one line: ``file: path: message``."""

    def __init__(self, message: str, path: str = "", file: str | None = None):
        self.message = message
        self.path = path
        self.file = file
        super().__init__(self._render())

    def _render(self) -> str:
        parts = [p for p in (self.file, self.path) if p]
        return ": ".join(parts + [self.message])

    def at(self, path: str = "", file: str | None = None) -> "InputError":
        """Return a copy placed under ``path`` (prefixed) and/or in ``file``."""
        if path and self.path:
            sep = "" if self.path.startswith("[") else "."
            new_path = f"{path}{sep}{self.path}"
        else:
            new_path = path or self.path
        return InputError(self.message, new_path, file or self.file)

    def __str__(self) -> str:  # keep the message current if fields were edited
        return self._render()
