"""The one exception type for bad input: it names the file, the JSON path and what was expected."""

from __future__ import annotations

MAX_MESSAGE = 240  # characters of a message or a path: a long value quoted in it is elided, never echoed whole


def _elide(text: str) -> str:
    """The text, or its start and its end (where messages say what was expected) around an ellipsis."""
    return text if len(text) <= MAX_MESSAGE else text[:150] + " … " + text[-(MAX_MESSAGE - 153) :]


class InputError(ValueError):
    """Bad user input.  ``str(err)`` is one line: ``file: path: message``."""

    def __init__(self, message: str, path: str = "", file: str | None = None):
        self.message = _elide(str(message))
        self.path = _elide(path)
        self.file = file
        super().__init__(self._render())

    def _render(self) -> str:
        parts = [p for p in (self.file, self.path) if p]
        return ": ".join(parts + [self.message])

    def at(self, path: str = "", file: str | None = None) -> InputError:
        """Return a copy placed under ``path`` (prefixed) and/or in ``file``."""
        if path and self.path:
            sep = "" if self.path.startswith("[") else "."
            new_path = f"{path}{sep}{self.path}"
        else:
            new_path = path or self.path
        return InputError(self.message, new_path, file or self.file)

    def __reduce__(self):  # pickles whole (a worker of a cluster sends it back to the client)
        return InputError, (self.message, self.path, self.file)

    def __str__(self) -> str:  # keep the message current if fields were edited
        return self._render()
