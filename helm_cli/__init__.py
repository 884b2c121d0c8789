"""helm-cli: explain AI plans to users who know the task at a coarser level of detail (HELM)."""

# The single source of the version (pyproject.toml reads it through hatch): a literal, so that
# `helm-cli --version` need not import importlib.metadata and scan the installed distributions.
__version__ = "0.1.0"

__all__ = ["__version__"]
