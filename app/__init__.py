"""heavylift: configurator and design-space explorer for modular heavy-lift multirotors."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("heavylift")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+source"
