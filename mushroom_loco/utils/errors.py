"""``OptionError``: a request that cannot run as asked (an unknown or misspelt option, a count out of
range, a size this machine cannot hold), found before any work. Command lines print it as one line,
without a traceback; code that catches ``TypeError`` or ``ValueError`` for it still does."""

from __future__ import annotations


class OptionError(TypeError, ValueError):
    """A user's option or input refused before the run starts; the message names it."""
