"""Exception types.

Every error a user can cause with bad input is a :class:`TailrightInputError`:
the CLI prints it as one line and exits with status 2, never a traceback.
They subclass ``ValueError`` so library users can catch them generically.
"""

from __future__ import annotations


class TailrightInputError(ValueError):
    """Bad user input: a profile, spec, option or override that cannot be used.

    ``source`` names the file (or ``--set``/option) and ``key`` the offending key,
    so that ``str(error)`` reads ``"<source>: <key>: <message>"``.
    """

    def __init__(self, message: str, *, source: str | None = None, key: str | None = None):
        self.message = message
        self.source = source
        self.key = key
        parts = [p for p in (source, key) if p]
        super().__init__(": ".join([*parts, message]))


class ProfileError(TailrightInputError):
    """A hardware profile (YAML file or override) is invalid."""
