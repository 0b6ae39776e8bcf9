"""sphcore: a numba weakly-compressible SPH core for coarse-to-fine studies."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("sphcore")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"
