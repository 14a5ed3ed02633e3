"""What depends only on the code, computed once and kept on disk: the sympy derivations, the rendered
course, the panels' MathML (seconds each, the same at every start until the code changes).

``@stored(name, packages)`` wraps a function of hashable arguments: its value is read from a file
``<name>-<args>-<key>.pickle`` of the cache folder, where ``key`` hashes every source file (``*.py``,
``*.md``, ``*.toml``, the catalogues' ``*.po``) of the named packages, Python's and sympy's versions. A
missing, stale or corrupt entry is recomputed and written atomically (a temporary file renamed over it), so a
half-written file is never read; an unwritable folder only costs the recomputation. The value is also kept in
memory.

The folder: ``$IDM2R_CACHE``, else ``$XDG_CACHE_HOME/idm2r``, else ``~/.cache/idm2r``; ``IDM2R_CACHE=off``
keeps nothing on disk. It holds pickles written by this code for this user (a folder of their own, as
pip's cache is). ``f.live(*args)`` computes afresh, ignoring both caches: the tests compare the two.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.metadata
import importlib.util
import logging
import os
import pickle
import sys
import tempfile
import threading
from collections.abc import Callable, Hashable
from pathlib import Path
from typing import Any, Generic, ParamSpec, TypeVar

log = logging.getLogger(__name__)
P = ParamSpec("P")
T = TypeVar("T")
SUFFIXES = (".py", ".md", ".toml", ".po")  # .po: a rendered lesson holds its catalogue's texts
KEEP = 4  # entries kept per name and arguments (several checkouts of the project may share the folder)
FORMAT = "idm2r-cache-1"


def folder() -> Path | None:
    """The cache folder, or None when ``IDM2R_CACHE=off``."""
    chosen = os.environ.get("IDM2R_CACHE")
    if chosen == "off":
        return None
    if chosen:
        return Path(chosen)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "idm2r"


@functools.cache
def code_key(packages: tuple[str, ...]) -> str:
    """A hash of every source file of ``packages`` (found without importing them) and of the versions
    that shape the values (Python's, sympy's)."""
    digest = hashlib.sha256(f"{FORMAT} {sys.version} sympy {_version('sympy')}".encode())
    for package in packages:
        spec = importlib.util.find_spec(package)
        if spec is None or not spec.submodule_search_locations:
            raise ValueError(f"{package!r} is not a package")
        root = Path(next(iter(spec.submodule_search_locations)))
        files = sorted(p for p in root.rglob("*") if p.suffix in SUFFIXES and "__pycache__" not in p.parts)
        for path in files:
            digest.update(f"\0{package}/{path.relative_to(root).as_posix()}\0".encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()


def _version(dist: str) -> str:
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "none"


class Stored(Generic[P, T]):
    """A function whose values are kept on disk and in memory (see the module's docstring)."""

    def __init__(self, name: str, packages: tuple[str, ...], live: Callable[P, T]) -> None:
        self.name, self.packages, self.live = name, packages, live
        self._memo: dict[tuple[Hashable, ...], T] = {}
        self._lock = threading.RLock()  # one computation at a time: a second caller waits for it
        functools.update_wrapper(self, live)

    def __call__(self, *args: P.args, **kwargs: P.kwargs) -> T:
        assert not kwargs, f"{self.name}: stored functions take positional arguments only"
        with self._lock:
            if args not in self._memo:
                self._memo[args] = self._load_or_compute(args)
            return self._memo[args]

    def calls(self) -> tuple[tuple[Hashable, ...], ...]:
        """The arguments it was called with in this process."""
        with self._lock:
            return tuple(self._memo)

    def forget(self) -> None:
        """Drop the values kept in memory (the next call reads the disk again)."""
        with self._lock:
            self._memo.clear()

    def path(self, args: tuple[Hashable, ...]) -> Path | None:
        """The entry's file for these arguments and the code as it is now (None: nothing on disk)."""
        where = folder()
        if where is None:
            return None
        tag = hashlib.sha256(repr(args).encode()).hexdigest()[:12]
        return where / f"{self.name}-{tag}-{code_key(self.packages)[:24]}.pickle"

    def _load_or_compute(self, args: tuple[Hashable, ...]) -> T:
        path = self.path(args)
        if path is not None:
            found = _read(path, (FORMAT, self.name, repr(args), code_key(self.packages)))
            if found is not None:
                return found[0]
        value = self.live(*args)  # pyright: ignore[reportCallIssue]
        if path is not None:
            _write(path, (FORMAT, self.name, repr(args), code_key(self.packages)), value)
        return value


def _read(path: Path, header: tuple[str, ...]) -> tuple[Any] | None:
    """(value,) of the entry at ``path`` if it is whole and its header matches, else None."""
    try:
        with path.open("rb") as file:
            found = pickle.load(file)
    except FileNotFoundError:
        return None
    except Exception as err:  # a corrupt or foreign file: computed again and replaced
        log.warning("cache entry %s unreadable (%s): recomputing it", path.name, err)
        return None
    if not (isinstance(found, tuple) and len(found) == len(header) + 1 and found[:-1] == header):
        log.warning("cache entry %s is not this code's: recomputing it", path.name)
        return None
    return (found[-1],)


def _write(path: Path, header: tuple[str, ...], value: object) -> None:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}-", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as file:
                pickle.dump((*header, value), file, protocol=pickle.HIGHEST_PROTOCOL)
            os.replace(tmp, path)  # whole or not at all: a reader never sees half an entry
        except BaseException:
            os.unlink(tmp)
            raise
        _prune(path)
    except OSError as err:  # a read-only home, a full disk: the value is only kept in memory
        log.warning("cannot write the cache entry %s (%s)", path, err)


def _prune(path: Path) -> None:
    """Keep the ``KEEP`` newest entries of the same name and arguments (other code's keys)."""
    prefix = path.name.rsplit("-", 1)[0] + "-"
    same = sorted(path.parent.glob(f"{prefix}*.pickle"), key=lambda p: p.stat().st_mtime, reverse=True)
    for old in same[KEEP:]:
        old.unlink(missing_ok=True)


REGISTRY: dict[str, Stored[..., Any]] = {}  # every stored function, by name, once its module is imported


def stored(name: str, packages: tuple[str, ...] = ("dynamics",)) -> Callable[[Callable[P, T]], Stored[P, T]]:
    """Keep ``f``'s values on disk, keyed by the source of ``packages`` (those it reads: its own and
    every package it calls into)."""

    def wrap(f: Callable[P, T]) -> Stored[P, T]:
        REGISTRY[name] = kept = Stored(name, packages, f)  # a module imported again replaces its own
        return kept

    return wrap
