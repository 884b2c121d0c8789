"""Checked tasks kept between processes, keyed by everything that makes them.

Loading a task means importing `pddl` and lark, parsing both files and checking them: most of a
``helm-cli validate`` run, and the same work each time CI or a script validates another plan of
the same problem. A successfully loaded :class:`Task` is pickled under a key that is the SHA-256
of the domain's and the problem's text and path (paths appear in messages), the FOND flag, the
versions of Python, helm-cli, `pddl` and lark, and the source of ``helm_cli/loading`` and
``helm_cli/errors.py`` (so an edited checker never serves an old task). A changed file is a new
key: an entry is never stale, only unused. Bad input is never cached: it is loaded, and
reported, the normal way.

Entries live in ``$HELM_CLI_CACHE_DIR`` or ``$XDG_CACHE_HOME/helm-cli`` (``~/.cache/helm-cli``)
as ``task-*.pickle``, written to a temporary file and moved into place (atomic); the oldest are
removed beyond :data:`MAX_ENTRIES`. A file that is unreadable, truncated, or for another key is
ignored and replaced. ``HELM_CLI_TASK_CACHE=0`` turns this cache off; deleting the files clears
it.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import pickle
import sys

from helm_cli.loading.task import Task

# os.path rather than pathlib here: a cache hit is the whole of a fast `validate`, and pathlib
# (with urllib.parse and ipaddress) would be its largest import after click

FORMAT = 1
MAX_ENTRIES = 256
ENV_SWITCH = "HELM_CLI_TASK_CACHE"
_MAGIC = b"helm-cli task cache\n"
_SOURCES = os.path.dirname(os.path.abspath(__file__))


def folder() -> str | None:
    """Where tasks are cached, or None when the task cache is off."""
    if os.environ.get(ENV_SWITCH, "1").strip().lower() in {"0", "no", "off", "false"}:
        return None
    override = os.environ.get("HELM_CLI_CACHE_DIR")
    if override is not None:
        return override or None
    xdg = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(xdg, "helm-cli")


def _code_digest() -> bytes:
    """What the loader is: Python, helm-cli's loading source, and the `pddl` and lark installed
    (the files that hold their versions, found without importing them: a hit needs neither)."""
    from importlib.machinery import PathFinder

    from helm_cli import __version__

    digest = hashlib.sha256(f"{FORMAT} {sys.version} helm-cli {__version__}".encode())
    files = sorted(os.path.join(_SOURCES, n) for n in os.listdir(_SOURCES) if n.endswith(".py"))
    files.append(os.path.join(os.path.dirname(_SOURCES), "errors.py"))
    for package, version_file in (("pddl", "__version__.py"), ("lark", "__init__.py")):
        spec = PathFinder.find_spec(package)
        origin = spec.origin if spec is not None else None
        if origin is None:
            raise OSError(f"{package} is not installed")
        files.append(os.path.join(os.path.dirname(origin), version_file))
    for path in files:
        with open(path, "rb") as f:
            digest.update(path.encode() + b"\0" + f.read() + b"\0")
    return digest.digest()


def key(
    domain_path: str, domain_text: str, problem_path: str, problem_text: str, fond: bool
) -> str:
    digest = hashlib.sha256(_code_digest())
    for part in (domain_path, domain_text, problem_path, problem_text, str(fond)):
        data = part.encode("utf-8", "surrogatepass")
        digest.update(len(data).to_bytes(8, "little") + data)
    return digest.hexdigest()


def _path(where: str, task_key: str) -> str:
    return os.path.join(where, f"task-{task_key[:40]}.pickle")


def get(task_key: str) -> Task | None:
    where = folder()
    if where is None:
        return None
    try:
        with open(_path(where, task_key), "rb") as f:
            if f.readline() != _MAGIC or f.readline().rstrip(b"\n") != task_key.encode():
                return None
            task = pickle.load(f)
            if f.read(1) != b"":
                return None
    except Exception:  # missing, truncated, garbage: load the task the normal way
        return None
    return task if isinstance(task, Task) else None


def put(task_key: str, task: Task) -> None:
    """Store ``task``; any failure (read-only folder, full disk) just means no cache."""
    where = folder()
    if where is None:
        return
    target = _path(where, task_key)
    name = os.path.basename(target)
    temporary = os.path.join(where, f".{name}.{os.getpid()}.{os.urandom(6).hex()}.tmp")
    try:
        os.makedirs(where, exist_ok=True)
        with open(temporary, "wb") as f:
            f.write(_MAGIC + task_key.encode() + b"\n")
            pickle.dump(task, f, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(temporary, target)
        _prune(where)
    except (OSError, pickle.PicklingError, RecursionError):
        pass
    finally:
        with contextlib.suppress(OSError):
            os.unlink(temporary)


def _prune(where: str) -> None:
    entries = [
        os.path.join(where, n)
        for n in os.listdir(where)
        if n.startswith("task-") and n.endswith(".pickle")
    ]
    if len(entries) <= MAX_ENTRIES:
        return
    by_age = sorted(entries, key=os.path.getmtime)
    for old in by_age[: len(entries) - MAX_ENTRIES]:
        with contextlib.suppress(OSError):
            os.unlink(old)
