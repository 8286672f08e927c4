"""The one exception type the command line turns into a clear message."""


class SelrosError(Exception):
    """Bad input or configuration: the message names what is wrong and what would be valid."""
