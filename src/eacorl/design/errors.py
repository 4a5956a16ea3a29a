"""The one error type of the design package."""


class DesignError(ValueError):
    """A design, a design map or a design space that is not valid; the message names the problem."""
