"""The installed version of trackcalc."""

from importlib.metadata import PackageNotFoundError, version

__all__ = ["__version__"]

try:
    #: The installed version of trackcalc (``0+unknown`` in a source tree not installed).
    __version__ = version("trackcalc")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0+unknown"
