"""Single source of the bridge-check version."""

__version__ = "0.1.0"
