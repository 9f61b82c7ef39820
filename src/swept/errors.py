"""Exception types: each names what went wrong in words a user can act on."""


def one_line(text: str) -> str:
    """``text`` with line breaks and other control characters escaped (``\\n``), so that a
    message quoting the input (a ``type`` with a newline in it) stays one line."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(text))


class SweptError(Exception):
    """Base class of every error swept raises on purpose; its message is one line."""

    def __init__(self, message: object = ""):
        super().__init__(one_line(str(message)))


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


class TimeLimitError(SweptError):
    """A command ran past its time limit and stopped, writing nothing."""
