"""Where the shipped example files are, whether helm-cli was installed from a wheel or not.

The examples have one source, the repository's top-level ``domains/``, ``problems/``, ``plans/``
and ``foils/``. A wheel carries them as package data under ``helm_cli/examples/`` (hatchling's
``force-include`` in pyproject.toml). An editable install or a source checkout imports
``helm_cli`` from the repository, whose top level holds the folders themselves.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

EXAMPLE_FOLDERS = ("domains", "problems", "plans", "foils")


class ExamplesMissing(RuntimeError):
    """The installation lacks its example files: a packaging bug, not a user error."""


def examples_root() -> Path:
    package = resources.files("helm_cli")
    if not isinstance(package, Path):  # e.g. imported from a zip file
        raise ExamplesMissing(f"helm_cli is not installed as files on disk ({package})")
    for candidate in (package / "examples", package.parent):
        if all((candidate / folder).is_dir() for folder in EXAMPLE_FOLDERS):
            return candidate
    raise ExamplesMissing(
        f"no example folders ({', '.join(EXAMPLE_FOLDERS)}) under {package / 'examples'} "
        f"or {package.parent}"
    )


def display_path(path: Path, cwd: Path) -> str:
    """``path`` as a user would type it here: relative below ``cwd``, else absolute."""
    try:
        return str(path.relative_to(cwd))
    except ValueError:
        return str(path)
