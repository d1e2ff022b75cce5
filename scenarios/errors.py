"""Errors a user can fix: bad scenario files, bad options, bad run directories.

The command line turns every :class:`UserError` into a message on stderr and
exit status 2; nothing else in the package should print or exit.
"""

from __future__ import annotations


class UserError(Exception):
    """Input the user can correct; the message names what is wrong and what is allowed."""


class ScenarioError(UserError):
    """A scenario file or override that fails to load or validate."""


class StoppedError(UserError):
    """Work stopped by Ctrl-C (or SIGTERM, SIGHUP) with what was kept named; exit status 130."""
