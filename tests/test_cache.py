"""The code-keyed cache (``dynamics.model.cache``): what it holds is what the live derivation gives, and
an entry of other code, a corrupt one or a missing one is computed again.

The first test derives every stored artefact afresh (sympy: the derivations, the course, the MathML;
~15-25 s on this machine) and compares it with what the cache folder holds, so a cache can never go stale
silently: the suite's other tests read those entries.
"""

from __future__ import annotations

import importlib
import inspect
import pickle
from pathlib import Path

import pytest

from dynamics.model import cache
from dynamics.model.derivation import Derivation


def same(a: object, b: object) -> bool:
    if isinstance(a, Derivation) and isinstance(b, Derivation):
        return a.steps() == b.steps()  # every step: key, expression, equation number, title
    return a == b


# Every module that stores an artefact (imported here: an artefact whose module nothing imported yet would
# be missed; the list is checked against the source below).
STORING = (
    "dynamics.model.derivation", "dynamics.model.newton_euler.symbolic", "dynamics.model.newton_euler.cost",
    "dynamics.model.properties_form", "lessons.course", "app.panels.readouts.equations",
    "app.panels.readouts.newton_euler", "app.panels.readouts.properties",
)  # fmt: skip


def test_every_module_that_stores_is_compared():
    root = Path(__file__).resolve().parents[1]
    found = {
        ".".join(path.relative_to(root).with_suffix("").parts)
        for package in ("app", "dynamics", "lessons")
        for path in (root / package).rglob("*.py")
        if "@stored(" in path.read_text(encoding="utf-8") and path.name != "cache.py"
    }
    assert found == set(STORING)


def test_every_stored_artefact_equals_the_live_derivation():
    for module in STORING:
        importlib.import_module(module)
    from app.server import warm_up

    warm_up()  # the artefacts the server reads before listening, with the arguments it uses
    live: dict[tuple[str, tuple], object] = {}
    pending = True
    while pending:  # a live computation may call other stored functions with new arguments
        pending = False
        for name, kept in list(cache.REGISTRY.items()):
            if name.startswith("test."):
                continue
            no_args = not inspect.signature(kept.live).parameters
            for args in kept.calls() or ([()] if no_args else []):
                if (name, args) not in live:
                    kept(*args)  # on disk now, if it was not
                    live[name, args] = kept.live(*args)
                    pending = True
    for (name, args), value in live.items():
        path = cache.REGISTRY[name].path(args)
        if path is None:
            pytest.skip("IDM2R_CACHE=off: nothing on disk to compare")
        with path.open("rb") as file:
            on_disk = pickle.load(file)[-1]
        assert same(on_disk, value), f"{name}{args}: the cache differs from the derivation"
    assert {name for name, _ in live} >= {
        "dynamics.model.derivation", "dynamics.appendix", "dynamics.model.newton_euler",
        "dynamics.lagrange_cost", "dynamics.model.properties", "lessons.catalog", "app.step_mathml",
        "app.part_mathml",
    }  # fmt: skip


@pytest.fixture
def counted(tmp_path, monkeypatch):
    """A stored function counting its computations, its cache in a folder of its own, its code's key
    ``key[0]``."""
    monkeypatch.setenv("IDM2R_CACHE", str(tmp_path))
    key = ["code-1"]
    monkeypatch.setattr(cache, "code_key", lambda packages: key[0])
    runs: list[int] = []

    def square(n: int) -> int:
        runs.append(n)
        return n * n

    kept = cache.Stored("test.square", ("dynamics",), square)
    return kept, runs, key, tmp_path


def test_an_entry_is_read_back_and_recomputed_when_stale_or_corrupt(counted):
    kept, runs, key, folder = counted
    assert kept(7) == 49 and runs == [7]
    kept.forget()
    assert kept(7) == 49 and runs == [7]  # read from disk, not computed
    key[0] = "code-2"  # the code changed
    kept.forget()
    assert kept(7) == 49 and runs == [7, 7]
    (path,) = [p for p in folder.glob("test.square-*.pickle") if "code-2"[:24] in p.name]
    path.write_bytes(b"\x80\x05 not a pickle")  # a crash mid-write elsewhere, a disk error
    kept.forget()
    assert kept(7) == 49 and runs == [7, 7, 7]
    kept.forget()
    assert kept(7) == 49 and runs == [7, 7, 7]  # the corrupt entry was replaced by a whole one
    assert not list(folder.glob(".*.tmp")), "a temporary file was left behind"


def test_an_entry_of_another_function_under_the_same_file_is_not_taken(counted):
    kept, runs, _, _ = counted
    kept(3)
    path = kept.path((3,))
    assert path is not None
    with path.open("wb") as file:
        pickle.dump(("idm2r-cache-1", "test.other", "(3,)", "code-1", 0), file)
    kept.forget()
    assert kept(3) == 9 and runs == [3, 3]


def test_the_key_changes_with_any_source_file_of_the_package(tmp_path, monkeypatch):
    package = tmp_path / "house_probe"
    package.mkdir()
    (package / "__init__.py").write_text("X = 1\n")
    (package / "lesson.md").write_text("# one\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    cache.code_key.cache_clear()
    keys = [cache.code_key(("house_probe",))]
    for path, text in (("lesson.md", "# two\n"), ("__init__.py", "X = 2\n"), ("new.py", "")):
        (package / path).write_text(text)
        cache.code_key.cache_clear()
        keys.append(cache.code_key(("house_probe",)))
    cache.code_key.cache_clear()
    assert len(set(keys)) == len(keys), keys


def test_off_keeps_nothing_on_disk(tmp_path, monkeypatch):
    monkeypatch.setenv("IDM2R_CACHE", "off")
    kept = cache.Stored("test.off", ("dynamics",), lambda: 1)
    assert kept() == 1 and kept.path(()) is None


def test_an_unwritable_folder_costs_only_the_recomputation(tmp_path, monkeypatch):
    blocked = tmp_path / "file"
    blocked.write_text("")
    monkeypatch.setenv("IDM2R_CACHE", str(blocked / "below"))  # a folder that cannot be made
    runs = []
    kept = cache.Stored("test.blocked", ("dynamics",), lambda: runs.append(1) or 5)
    assert kept() == 5 and runs == [1]
