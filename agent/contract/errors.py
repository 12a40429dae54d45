"""The project's error types, at the ground floor so that every wing can raise them.

A :class:`UsageError` is the user's to fix (a corrupt checkpoint, an unusable network, a service
that is gone): the command line turns it into exit code 2 and its message, never a traceback.
"""


class UsageError(Exception):
    """Bad input found after parsing: exit code 2 with a message naming what is wrong."""


class IncompleteRun(Exception):
    """A run that did less than asked (episodes failed every attempt; what finished is kept):
    the command line turns it into exit code 1 and its message."""
