"""Exception types: each names what went wrong in words a user can act on.

One hierarchy, rooted at :class:`SweptError` (its message is one line)::

    SweptError
    ├── SpecError (ValueError)       bad input: a spec, a file it names
    │   └── MotionError              a keyframe/marker/table file, a motion that is no motion
    ├── DomainError (ValueError)     constraints that give no usable domain
    ├── ArgumentError (ValueError)   a value passed to the Python API
    ├── BuildError                   a solid that cannot be built (a note, not a failure)
    │   └── EnvelopeError            ... by the envelope method
    ├── OutputError                  a path swept must not or cannot write
    └── TimeLimitError               past the time limit
"""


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


class ArgumentError(SweptError, ValueError):
    """A value passed to the Python API that cannot be used (an array's shape, a method)."""


class MotionError(SpecError):
    """A motion that cannot be used: a keyframe, marker or table file that does not parse,
    a matrix that is not a rotation, a motion of the wrong dimension."""


class BuildError(SweptError):
    """The solid cannot be built (yet) for this sweep; the message says why. ``solve``
    turns it into a note and returns the strata without a solid."""


class EnvelopeError(BuildError):
    """The envelope method cannot build this sweep's solid (the message says why and where)."""


class OutputError(SweptError):
    """An output path swept must not or cannot write (a user's folder, a file, no access)."""


class TimeLimitError(SweptError):
    """A command ran past its time limit and stopped, writing nothing."""
