"""The one error type of wearlib.profiles."""

from __future__ import annotations


class ProfileError(ValueError):
    """A profile (file or points) that cannot be used; the message names the source, the place and the fix.

    ``source`` is the file path or profile name, ``location`` the line / point index ("" if global).
    """

    def __init__(self, source: str, location: str, message: str) -> None:
        self.source = str(source)
        self.location = str(location)
        self.detail = message
        where = f"{self.source}: {self.location}: " if self.location else f"{self.source}: "
        super().__init__(where + message)
