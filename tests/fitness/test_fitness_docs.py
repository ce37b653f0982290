"""The fitness docs' examples run as written: the user's module and its tests, and the TOML."""

import importlib
import re
import sys
import tomllib
from pathlib import Path

import pytest

from neatsoccer.fitness import fitness_for_roles

ROOT = Path(__file__).resolve().parents[2]
# The README's fitness section is what users copy: its blocks must run.
CANDIDATES = (ROOT / "README.md",)
BLOCK = re.compile(r"```(\w+)\n(.*?)```", re.DOTALL)


def _blocks():
    for path in CANDIDATES:
        if path.exists():
            blocks = BLOCK.findall(path.read_text(encoding="utf-8"))
            named = {code.splitlines()[0][2:].strip(): code for lang, code in blocks
                     if lang == "python" and code.startswith("# ")}
            if "my_fitness.py" in named:
                tomls = [code for lang, code in blocks
                         if lang == "toml" and "[roles." in code and ".fitness]" in code]
                return path, named, tomls
    pytest.fail("the README lost its fitness section with the my_fitness.py example")


def test_the_example_module_and_its_tests_pass(tmp_path, monkeypatch):
    _, named, _ = _blocks()
    for filename in ("my_fitness.py", "test_my_fitness.py"):
        (tmp_path / filename).write_text(named[filename], encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    try:
        tests = importlib.import_module("test_my_fitness")
        cases = [getattr(tests, n) for n in dir(tests) if n.startswith("test_")]
        assert len(cases) >= 3
        for case in cases:
            case()
    finally:
        for name in ("my_fitness", "test_my_fitness"):
            sys.modules.pop(name, None)


def test_the_example_toml_tables_load(tmp_path, monkeypatch):
    _, named, tomls = _blocks()
    (tmp_path / "my_fitness.py").write_text(named["my_fitness.py"], encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    try:
        assert tomls
        for text in tomls:
            table = {role: section["fitness"]
                     for role, section in tomllib.loads(text)["roles"].items()}
            chosen = fitness_for_roles(table, roles=tuple(table), source="docs")
            assert set(chosen) == set(table)
    finally:
        sys.modules.pop("my_fitness", None)
