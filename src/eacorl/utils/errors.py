"""The error every layer raises for a value a user gave that is not allowed (the CLI prints it plainly)."""


class ConfigError(ValueError):
    """A configuration value that is not allowed; the message names the field and what is allowed."""
