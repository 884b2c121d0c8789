"""helm-cli: explain AI plans to users who know the task at a coarser level of detail (HELM)."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("helm-cli")
except PackageNotFoundError:  # pragma: no cover - running from a source tree without install
    __version__ = "0+unknown"

__all__ = ["__version__"]
