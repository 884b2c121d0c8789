"""`pddl`'s lark parsers, built once per install instead of once per process.

`pddl` 0.5 compiles its LALR grammar (``Lark(grammar.lark, parser="lalr")``) each time a
``DomainParser`` or ``ProblemParser`` is made: 0.1 to 0.3 s, more than loading a task. Lark can
cache the analysed grammar (``Lark(..., cache=PATH)``, lark's documented option), but writes the
file in place (a concurrent reader may see half of it), and its key (a digest of the grammar,
the options, the cache path among them, and lark's and Python's versions) does not cover
`pddl`. So we make the same ``Lark`` that ``pddl.parser.base.BaseParser`` makes, with lark's
cache pointed at a file that we manage:

- the file's name carries a digest of everything the parser depends on: the grammar text, the
  start symbol, the `pddl`, lark and Python versions and our format number, so a change of any
  of them reads another file, never a stale one;
- it is written by lark to a private temporary file in the same folder, given the header lark
  expects at the final path (same length: a SHA-256 in hex), and moved into place with
  ``os.replace`` (atomic): a reader sees a whole file or none, and concurrent writers each
  install a whole one;
- before lark reads it we check it whole: lark's own header (the digest lark computes over the
  grammar, options and its version) and both pickles complete, with nothing after them; a file
  that fails any check is rebuilt and replaced, never trusted (lark would otherwise rebuild and
  rewrite it in place);
- the folder is the first writable of: ``$HELM_CLI_CACHE_DIR`` (when set, the only one; empty:
  no cache), the ``__pycache__`` folder next to this module (the install), then
  ``$XDG_CACHE_HOME/helm-cli`` or ``~/.cache/helm-cli``; with none writable, no cache at all.

Clear it by deleting the ``pddl-*.lark`` files there (:func:`cache_locations` lists where).
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import pickle
import sys
from pathlib import Path
from typing import Any

FORMAT = 1  # bump when the way the file is made or checked changes
SUFFIX = ".lark"
ENV_DIR = "HELM_CLI_CACHE_DIR"


def cache_locations() -> list[Path]:
    """The folders tried for the grammar cache, in order (empty when caching is off)."""
    override = os.environ.get(ENV_DIR)
    if override is not None:
        return [Path(override)] if override else []
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return [Path(__file__).parent / "__pycache__", Path(xdg) / "helm-cli"]


def _versions() -> str:
    import lark
    import pddl

    return f"pddl {pddl.__version__} lark {lark.__version__} python {sys.version_info[:2]}"


def _lark_options(start: str, transformer: Any) -> dict[str, Any]:
    """What ``pddl.parser.base.BaseParser.__init__`` passes to ``Lark``, in the same order."""
    from pddl.parser import PARSERS_DIRECTORY

    return {
        "parser": "lalr",
        "import_paths": [PARSERS_DIRECTORY],
        "start": start,
        "transformer": transformer,
    }


def lark_header(grammar: str, options: dict[str, Any]) -> bytes:
    """The first line of lark's cache file: its digest of the grammar, the options (the cache
    path among them) and lark's version, as ``lark.Lark.__init__`` (lark 1.1) computes it."""
    import lark

    unhashable = ("transformer", "postlex", "lexer_callbacks", "edit_terminals", "_plugins")
    options_str = "".join(k + str(v) for k, v in options.items() if k not in unhashable)
    text = grammar + options_str + lark.__version__ + str(sys.version_info[:2])
    return hashlib.sha256(text.encode("utf8")).hexdigest().encode("utf8")


def file_name(grammar: str, start: str) -> str:
    """A name that changes with anything the cached parser depends on."""
    key = f"{FORMAT}\0{_versions()}\0{start}\0{grammar}"
    return f"pddl-{start}-{hashlib.sha256(key.encode('utf8')).hexdigest()[:32]}{SUFFIX}"


def intact(path: Path, expected_header: bytes) -> bool:
    """The file is one lark wrote for this grammar, whole: header, two pickles, nothing more."""
    try:
        with path.open("rb") as f:
            if f.readline().rstrip(b"\n") != expected_header:
                return False
            used_files = pickle.load(f)
            data = pickle.load(f)
            return (
                f.read(1) == b""
                and isinstance(used_files, dict)
                and isinstance(data, dict)
                and {"data", "memo"} <= data.keys()
            )
    except Exception:  # truncated, garbage, unreadable: all mean "rebuild"
        return False


def _writable(folder: Path) -> bool:
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    return os.access(folder, os.W_OK | os.X_OK)


def build_lark(start: str, transformer: Any) -> Any:
    """The ``Lark`` parser `pddl` would build for ``start``, from the cache when it can be."""
    from lark import Lark
    from pddl.parser import GRAMMAR_FILE

    grammar = GRAMMAR_FILE.read_text()
    options = _lark_options(start, transformer)
    name = file_name(grammar, start)
    folders = cache_locations()
    for folder in folders:
        cached = {**options, "cache": str(folder / name)}
        if intact(folder / name, lark_header(grammar, cached)):
            # lark checks the header again and loads; were it to disagree, it would rebuild
            # the parser (and rewrite the file): slower, never wrong
            return Lark(grammar, **cached)
    for folder in folders:
        if _writable(folder):
            return _build_into(folder / name, grammar, options)
    return Lark(grammar, **options)


def _build_into(path: Path, grammar: str, options: dict[str, Any]) -> Any:
    """Build the parser, lark writing its cache to a private temporary file; give that file the
    header lark expects at ``path`` and move it there in one step."""
    import secrets

    from lark import Lark

    temporary = path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(6)}.tmp")
    parser = Lark(grammar, **{**options, "cache": str(temporary)})  # lark ignores write errors
    try:
        header = lark_header(grammar, {**options, "cache": str(path)})
        with temporary.open("r+b") as f:
            if len(f.readline()) != len(header) + 1:
                return parser
            f.seek(0)
            f.write(header)
        if intact(temporary, header):
            os.replace(temporary, path)
    except OSError:
        pass  # no cache this time; the parser is fine
    finally:
        with contextlib.suppress(OSError):
            temporary.unlink()
    return parser
