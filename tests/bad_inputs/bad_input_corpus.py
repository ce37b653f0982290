"""The kept corpus of bad inputs: cases.toml read into commands, each run in-process.

A case is a command line (``neatsoccer`` arguments) and the expected start of the one line it
must print on stderr. Cases come in five tables of cases.toml:

- ``[[case]]``: a whole command, its inputs from ``inputs/`` or the placeholders below;
- ``[[world]]``: ``inputs/phase2_v1.toml`` with one key changed (or deleted), run through
  ``check-world``;
- ``[[experiment]]``: the tiny experiment (``inputs/tiny.toml``) with one key changed, run
  through ``evolve``;
- ``[[ini]]``: the tiny experiment with one key of its player's (or defender's) NEAT INI
  changed, or a section deleted, run through ``evolve``;
- ``[[genome]]``: ``inputs/player.json`` with one key changed, run through ``trial``.

Placeholders in commands and expectations: ``{tmp}`` (the case's own folder, also the working
directory), ``{inputs}``, ``{file}`` (a mutated file), ``{exp}`` (the tiny experiment, copied
into ``{tmp}/exp``), ``{genome}`` (``inputs/player.json``), ``{run}`` (a finished two-generation
run of the tiny experiment, shared by every case and checked unchanged after each).

A case's outcome is one of ``clean`` (exit status 2, exactly one line on stderr starting with
the expected text, no traceback, nothing written or changed), ``traceback`` (an exception left
``main``), ``hang`` (still running after HANG_SECONDS), ``silent`` (exit status 0) or ``wrong``
(anything else: another message, several lines, a file changed).

Run as a script for the counts: ``python tests/bad_inputs/bad_input_corpus.py``.
"""

from __future__ import annotations

import contextlib
import copy
import hashlib
import io
import json
import os
import re
import shutil
import signal
import sys
import tempfile
import tomllib
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
INPUTS = HERE / "inputs"
MANIFEST = HERE / "cases.toml"
HANG_SECONDS = 30
"""A case still running after this long counts as a hang (the slowest clean case takes well
under a second)."""


@dataclass
class Case:
    id: str
    command: list[str]
    expect: str
    files: dict[str, str] = field(default_factory=dict)
    """Files the case writes into ``{tmp}`` before it runs (relative name -> text); the first
    is ``{file}``."""
    binary: dict[str, bytes] = field(default_factory=dict)
    """Files copied from ``inputs/`` (a case's ``copy`` table: relative name -> input)."""


@dataclass
class Outcome:
    kind: str
    code: int | None
    stderr: str
    detail: str = ""


# -- building cases from the manifest ---------------------------------------------------------

_PART = re.compile(r"([^.\[\]]+)|\[(\d+)\]")


def _path_parts(dotted: str) -> list[str | int]:
    return [int(index) if index else name for name, index in _PART.findall(dotted)]


def set_key(data: Any, dotted: str, value: Any, delete: bool = False) -> None:
    """Set (or delete) the value at a dotted key such as ``robots[0].kicker.impulse``."""
    parts = _path_parts(dotted)
    target = data
    for part in parts[:-1]:
        if isinstance(part, str) and isinstance(target, dict) and part not in target:
            target[part] = {}
        target = target[part]
    if delete:
        del target[parts[-1]]
    else:
        target[parts[-1]] = value


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if value != value:
            return "nan"
        if value in (float("inf"), float("-inf")):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json.dumps(k)} = {_toml_value(v)}"
                               for k, v in value.items()) + "}"
    raise TypeError(f"cannot write {value!r} as TOML")


def to_toml(data: dict[str, Any]) -> str:
    """A parsed TOML document written back: scalars, then tables, then arrays of tables."""
    lines = [f"{json.dumps(k)} = {_toml_value(v)}" for k, v in data.items()
             if not isinstance(v, dict) and not _table_array(v)]
    for key, value in data.items():
        if isinstance(value, dict):
            lines.append(f"\n[{json.dumps(key)}]")
            lines += [f"{json.dumps(k)} = {_toml_value(v)}" for k, v in value.items()]
    for key, value in data.items():
        if _table_array(value):
            for item in value:
                lines.append(f"\n[[{json.dumps(key)}]]")
                lines += [f"{json.dumps(k)} = {_toml_value(v)}" for k, v in item.items()]
    return "\n".join(lines) + "\n"


def _table_array(value: Any) -> bool:
    return isinstance(value, list) and bool(value) and all(isinstance(v, dict) for v in value)


def _mutated_toml(base: Path, entry: dict[str, Any]) -> str:
    data = tomllib.loads(base.read_text())
    set_key(data, entry["key"], entry.get("value"), entry.get("delete", False))
    return to_toml(data)


def _mutated_ini(text: str, entry: dict[str, Any]) -> str:
    if "delete_section" in entry:
        section = re.escape(entry["delete_section"])
        return re.sub(rf"(?ms)^\[{section}\]\n.*?(?=^\[|\Z)", "", text)
    section, key = entry["section"], entry["key"]
    lines, inside, done = text.splitlines(), False, False
    out = []
    for line in lines:
        header = re.fullmatch(r"\[(.+)\]\s*", line)
        if header:
            if inside and not done:
                out.append(f"{key} = {entry['value']}")
                done = True
            inside = header.group(1) == section
        elif inside and re.match(rf"{re.escape(key)}\s*=", line):
            if not entry.get("delete", False):
                out.append(f"{key} = {entry['value']}")
            done = True
            continue
        out.append(line)
    if inside and not done:
        out.append(f"{key} = {entry['value']}")
    return "\n".join(out) + "\n"


def load_cases(manifest: Path = MANIFEST) -> list[Case]:
    data = tomllib.loads(manifest.read_text())
    cases: list[Case] = []
    for entry in data.get("case", []):
        binary = {name: (INPUTS / source).read_bytes()
                  for name, source in entry.get("copy", {}).items()}
        cases.append(Case(entry["id"], list(entry["command"]), entry["expect"],
                          dict(entry.get("files", {})), binary))
    world_text = INPUTS / "phase2_v1.toml"
    for entry in data.get("world", []):
        cases.append(Case(
            f"world {entry['key']} = {entry.get('value', '(deleted)')!r}",
            ["check-world", "{tmp}/phase2_v1.toml", "--scenarios", "1", "--ticks", "1"],
            entry["expect"], {"phase2_v1.toml": _mutated_toml(world_text, entry)}))
    for entry in data.get("experiment", []):
        cases.append(Case(
            f"experiment {entry['key']} = {entry.get('value', '(deleted)')!r}",
            ["evolve", "{tmp}/exp/tiny.toml", "--run-dir", "{tmp}/run", "--quiet"],
            entry["expect"], {"exp/tiny.toml": _mutated_toml(INPUTS / "tiny.toml", entry)}))
    for entry in data.get("ini", []):
        role = entry.get("role", "player")
        name = f"neat_{role}.ini"
        what = entry.get("delete_section") or f"{entry['section']}.{entry['key']}"
        cases.append(Case(
            f"ini {role} {what} = {entry.get('value', '(deleted)')!r}",
            ["evolve", "{tmp}/exp/tiny.toml", "--run-dir", "{tmp}/run", "--quiet"],
            entry["expect"], {f"exp/{name}": _mutated_ini((INPUTS / name).read_text(), entry)}))
    genome = json.loads((INPUTS / "player.json").read_text())
    for entry in data.get("genome", []):
        mutated = copy.deepcopy(genome)
        set_key(mutated, entry["key"], entry.get("value"), entry.get("delete", False))
        cases.append(Case(
            f"genome {entry['key']} = {entry.get('value', '(deleted)')!r}",
            ["trial", "phase2_v1", "--player", "{tmp}/g.json", "--ticks", "1"],
            entry["expect"], {"g.json": json.dumps(mutated)}))
    ids = [c.id for c in cases]
    duplicates = {i for i in ids if ids.count(i) > 1}
    if duplicates:
        raise ValueError(f"{manifest}: repeated case ids: {sorted(duplicates)}")
    return cases


# -- running a case ----------------------------------------------------------------------------

def fingerprint(*folders: Path) -> dict[str, str]:
    """Every file under the folders, by path, with its SHA-256 (and every empty folder)."""
    found: dict[str, str] = {}
    for folder in folders:
        for root, dirs, files in os.walk(folder):
            if not dirs and not files:
                found[root] = "(empty folder)"
            for name in files:
                path = os.path.join(root, name)
                found[path] = hashlib.sha256(Path(path).read_bytes()).hexdigest()
    return found


def write_tiny_experiment(folder: Path) -> Path:
    """The good tiny experiment (inputs/tiny.toml and its two INIs) in ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    for name in ("tiny.toml", "neat_player.ini", "neat_defender.ini"):
        shutil.copyfile(INPUTS / name, folder / name)
    return folder / "tiny.toml"


def make_run(folder: Path) -> Path:
    """A finished run of the tiny experiment (two generations), for the resume cases."""
    from neatsoccer.cli import main

    experiment = write_tiny_experiment(folder / "exp")
    run = folder / "run"
    with contextlib.redirect_stdout(io.StringIO()):
        code = main(["evolve", str(experiment), "--run-dir", str(run), "--quiet"])
    if code != 0:
        raise RuntimeError(f"the corpus's reference run failed ({code})")
    return run


class _Hang(Exception):
    pass


def _on_alarm(signum: int, frame: Any) -> None:
    raise _Hang()


def run_case(case: Case, tmp: Path, run: Path) -> Outcome:
    """Run one case in ``tmp`` (its working directory) and judge it."""
    from neatsoccer.cli import main

    values = {"tmp": str(tmp), "inputs": str(INPUTS), "genome": str(INPUTS / "player.json"),
              "run": str(run), "exp": str(tmp / "exp" / "tiny.toml")}
    write_tiny_experiment(tmp / "exp")
    for name, text in case.files.items():
        path = tmp / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    for name, data in case.binary.items():
        (tmp / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp / name).write_bytes(data)
    written = [*case.files, *case.binary]
    values["file"] = str(tmp / written[0]) if written else ""
    argv = [part.format(**values) for part in case.command]
    expect = case.expect.format(**values)
    before = fingerprint(tmp, run, INPUTS)
    stderr, stdout = io.StringIO(), io.StringIO()
    previous_dir = os.getcwd()
    previous_alarm = signal.signal(signal.SIGALRM, _on_alarm)
    signal.alarm(HANG_SECONDS)
    code: int | None = None
    try:
        os.chdir(tmp)
        with contextlib.redirect_stderr(stderr), contextlib.redirect_stdout(stdout):
            try:
                code = main(argv)
            except SystemExit as exit_:
                code = exit_.code if isinstance(exit_.code, int) else 1
    except _Hang:
        return Outcome("hang", None, stderr.getvalue(), f"still running after {HANG_SECONDS} s")
    except Exception:  # what a user would see as a traceback
        return Outcome("traceback", None, stderr.getvalue(), traceback.format_exc(limit=-3))
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous_alarm)
        os.chdir(previous_dir)
    err = stderr.getvalue()
    if code == 0:
        return Outcome("silent", code, err, "exit status 0")
    problems = []
    if code != 2:
        problems.append(f"exit status {code}")
    if err.count("\n") != 1 or not err.endswith("\n"):
        problems.append(f"{err.count(chr(10))} lines on stderr")
    if "Traceback" in err:
        problems.append("a traceback on stderr")
    if not err.startswith(expect):
        problems.append(f"expected a line starting {expect!r}")
    after = fingerprint(tmp, run, INPUTS)
    changed = sorted(p for p in set(before) | set(after) if before.get(p) != after.get(p))
    if changed:
        problems.append(f"files changed: {changed[:4]}")
    return Outcome("wrong" if problems else "clean", code, err, "; ".join(problems))


def summary() -> dict[str, Any]:
    """Every case's outcome, counted (what the script prints)."""
    cases = load_cases()
    counts = {"clean": 0, "traceback": 0, "hang": 0, "silent": 0, "wrong": 0}
    failures = []
    with tempfile.TemporaryDirectory() as folder:
        run = make_run(Path(folder) / "reference")
        for index, case in enumerate(cases):
            tmp = Path(folder) / f"case{index:03d}"
            tmp.mkdir()
            outcome = run_case(case, tmp, run)
            counts[outcome.kind] += 1
            if outcome.kind != "clean":
                failures.append({"id": case.id, "kind": outcome.kind, "detail": outcome.detail,
                                 "stderr": outcome.stderr[-300:]})
    return {"cases": len(cases), **counts, "failures": failures}


if __name__ == "__main__":
    print(json.dumps(summary(), indent=1))
    sys.exit(0)
