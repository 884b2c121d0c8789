"""Output paths: refused before any long work when they cannot be written, written without a
traceback when the disk or the folder fails at the end. Every command that writes a file or a
folder (lattice --dot, abstract --out, batch -o, and plan, foils, bench, demo) calls these."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Literal

from helm_cli.errors import OptionError, SourceLocation


def check_writable(path: str, kind: Literal["file", "folder"], option: str = "") -> None:
    """Refuse an output path that cannot be written, before any long work starts.

    A file's folder must exist (like VAL and git, nothing is created for it); a folder is created
    later with its parents, so its nearest existing ancestor must be a writable folder. Writability
    is probed by creating and removing a temporary entry: permission bits lie for root and for
    filesystems such as /proc.
    """
    target = Path(path)
    named = f"{option} " if option else ""
    if kind == "file":
        if target.is_dir():
            raise OptionError(
                "is a folder, not a file",
                SourceLocation(path),
                f"{named}takes a file name, e.g. {target / 'out'}",
            )
        parent = target.parent
        if not parent.exists():
            raise OptionError(
                f"folder {parent} does not exist",
                SourceLocation(path),
                f"create it first (mkdir -p {parent}) or write somewhere else",
            )
        if not parent.is_dir():
            raise OptionError(
                f"{parent} is a file, not a folder",
                SourceLocation(path),
                "choose a path inside an existing folder",
            )
        if target.exists() and not os.access(target, os.W_OK):
            raise OptionError("file is not writable", SourceLocation(path), "check its permissions")
        probe_dir = parent
    else:
        if target.exists() and not target.is_dir():
            raise OptionError(
                "is a file, not a folder",
                SourceLocation(path),
                f"{named}names the folder to write into; remove the file or choose another name",
            )
        probe_dir = target
        while not probe_dir.exists():
            probe_dir = probe_dir.parent
        if not probe_dir.is_dir():
            raise OptionError(
                f"{probe_dir} is a file, not a folder",
                SourceLocation(path),
                "choose a path whose parents are folders",
            )
    try:
        fd, probe = tempfile.mkstemp(prefix=".helm-cli-probe-", dir=probe_dir)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        where = "" if probe_dir == target else f" (in {probe_dir})"
        raise OptionError(
            f"cannot write here{where}: {exc.strerror or exc}",
            SourceLocation(path),
            "choose a folder you can write to",
        ) from None


def make_folder(path: str | Path) -> None:
    """Create an output folder with its parents; a failure is an error, not a traceback."""
    try:
        Path(path).mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OptionError(
            f"cannot create the folder: {exc.strerror or exc}",
            SourceLocation(str(path)),
            "check the disk space and the folder's permissions",
        ) from None


def write_output(path: str | Path, text: str) -> None:
    """Write a result file; a failure (disk full, removed folder) is an error, not a traceback."""
    try:
        Path(path).write_text(text, encoding="utf-8")
    except OSError as exc:
        raise OptionError(
            f"cannot write: {exc.strerror or exc}",
            SourceLocation(str(path)),
            "check the disk space and the folder's permissions",
        ) from None
