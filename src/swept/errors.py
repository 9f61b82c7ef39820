"""Exception types: each names what went wrong in words a user can act on."""


class SweptError(Exception):
    """Base class of every error swept raises on purpose."""


class SpecError(SweptError, ValueError):
    """A spec (file, key, value) is invalid; the message is one line naming all three."""


class DomainError(SweptError, ValueError):
    """Constraints that give no usable domain; ``key`` names the constraint at fault."""

    def __init__(self, key: str, problem: str):
        super().__init__(f"{key}: {problem}")
        self.key = key
        self.problem = problem


class OutputError(SweptError):
    """An output path swept must not or cannot write (a user's folder, a file, no access)."""
