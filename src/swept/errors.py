"""Exception types: each names what went wrong in words a user can act on."""


class SweptError(Exception):
    """Base class of every error swept raises on purpose."""


class SpecError(SweptError, ValueError):
    """A spec (file, key, value) is invalid; the message is one line naming all three."""
